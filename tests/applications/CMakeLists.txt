# Applications and tutorials as a user runs them (shell scripts, judged by exit code).
add_test(NAME pointCloudGenerate.commandLineAndBadInput
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/pointCloudGenerate.sh ${CMAKE_BINARY_DIR}/bin)
foreach(tutorial adaptiveRefinement damBreak damBreak3D droplet hydrostatic movingTank movingTank3D wavemaker)
  add_test(NAME tutorial.${tutorial} COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tutorials.sh ${CONFLUX_ROOT} ${CMAKE_BINARY_DIR}/bin ${tutorial})
endforeach()
add_test(NAME meshfreeFoam.runRestartAndBadInput
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/meshfreeFoam.sh ${CONFLUX_ROOT} ${CMAKE_BINARY_DIR}/bin)
add_test(NAME volumeCheck.optionsToleranceAndBadInput
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/volumeCheck.sh ${CONFLUX_ROOT} ${CMAKE_BINARY_DIR}/bin)
add_test(NAME massReport.optionsToleranceAndBadInput
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/massReport.sh ${CONFLUX_ROOT} ${CMAKE_BINARY_DIR}/bin)
