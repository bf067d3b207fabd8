# SPDX-License-Identifier: GPL-3.0-or-later
# Own main (one MpiSession around gtest, as linearSolvers'). The *OnAnyNumberOfRanks* tests run again under
# mpiexec on 2 and on 4 ranks (4 oversubscribed on a 2-core machine: for correctness, not speed).
file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(parallelTests ${sources})
target_link_libraries(parallelTests PRIVATE parallel MPI::MPI_CXX GTest::gtest)
set_target_properties(parallelTests PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
gtest_discover_tests(parallelTests WORKING_DIRECTORY ${CMAKE_BINARY_DIR}/tests DISCOVERY_TIMEOUT 60)
foreach(ranks 2 4)
  add_test(NAME parallelTests.np${ranks}
           COMMAND ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} ${ranks} --oversubscribe ${MPIEXEC_PREFLAGS}
                   $<TARGET_FILE:parallelTests> --gtest_filter=*OnAnyNumberOfRanks* ${MPIEXEC_POSTFLAGS})
  set_tests_properties(parallelTests.np${ranks} PROPERTIES
    ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;CONFLUX_TEST_RANKS=${ranks}" TIMEOUT 120)
endforeach()
