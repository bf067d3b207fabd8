# SPDX-License-Identifier: GPL-3.0-or-later
# Applications and tutorials as a user runs them (shell scripts, judged by exit code).
add_test(NAME pointCloudGenerate.commandLineAndBadInput
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/pointCloudGenerate.sh ${CMAKE_BINARY_DIR}/bin)
foreach(tutorial adaptiveRefinement damBreak damBreak3D droplet dropsFalling hydrostatic movingTank movingTank3D openChannel rotatingTank screwConveyor standingWave stirredTank waterCrossing wavemaker)
  add_test(NAME tutorial.${tutorial} COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tutorials.sh ${CONFLUX_ROOT} ${CMAKE_BINARY_DIR}/bin ${tutorial})
endforeach()
add_test(NAME stl.tanksAsStlFilesAndBadInput COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/stl.sh ${CONFLUX_ROOT} ${CMAKE_BINARY_DIR}/bin)
add_test(NAME meshfreeFoam.runRestartAndBadInput
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/meshfreeFoam.sh ${CONFLUX_ROOT} ${CMAKE_BINARY_DIR}/bin)
add_test(NAME meshfreeFoam.killsRestartsAndWriteFailures
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/restart.sh ${CONFLUX_ROOT} ${CMAKE_BINARY_DIR}/bin)
add_test(NAME meshfreeFoam.claimedStops COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/claims.sh ${CONFLUX_ROOT} ${CMAKE_BINARY_DIR}/bin)
add_test(NAME volumeCheck.optionsToleranceAndBadInput
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/volumeCheck.sh ${CONFLUX_ROOT} ${CMAKE_BINARY_DIR}/bin)
add_test(NAME licence.gplFileAndSpdxIdentifiers COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/licence.sh ${CONFLUX_ROOT})
add_test(NAME setCloudFields.thrownDropAndBadInput
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/setCloudFields.sh ${CONFLUX_ROOT} ${CMAKE_BINARY_DIR}/bin)
add_test(NAME film.layerAndInclineBothMethods COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/film.sh ${CONFLUX_ROOT} ${CMAKE_BINARY_DIR}/bin)
add_test(NAME massReport.optionsToleranceAndBadInput
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/massReport.sh ${CONFLUX_ROOT} ${CMAKE_BINARY_DIR}/bin)
# The speed-versus-error report (make report): the tutorial READMEs' blocks against report/README.md, and the
# generator on one small case into a temporary directory.
add_test(NAME report.readmeBlocksMatchTheReport COMMAND bash ${CONFLUX_ROOT}/tests/report/check ${CONFLUX_ROOT})
add_test(NAME report.generatorSmokeRun
         COMMAND bash ${CONFLUX_ROOT}/tests/report/smoke ${CONFLUX_ROOT} ${CMAKE_BINARY_DIR}/bin)
# The longest tests first (ctest -j schedules by cost; a fresh clone has no timings of its own yet).
set_tests_properties(tutorial.wavemaker PROPERTIES COST 600)
set_tests_properties(tutorial.movingTank3D PROPERTIES COST 200)
set_tests_properties(tutorial.rotatingTank PROPERTIES COST 200)
set_tests_properties(tutorial.damBreak PROPERTIES COST 90)
# decomposeCloud, reconstructCloud, meshfreeFoam -parallel and the -parallel utilities, on 1, 2 and 4 ranks (4
# oversubscribed): about a minute alone.
add_test(NAME parallel.decomposeReconstructAndParallelUtilities
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/parallel.sh ${CONFLUX_ROOT} ${CMAKE_BINARY_DIR}/bin ${MPIEXEC_EXECUTABLE})
# Run alone: its MPI runs (4 and 6 ranks oversubscribed on 2 cores) beside another test took 775 s, alone 56 s.
set_tests_properties(parallel.decomposeReconstructAndParallelUtilities PROPERTIES COST 300 TIMEOUT 1500 RUN_SERIAL TRUE)
