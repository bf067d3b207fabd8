# SPDX-License-Identifier: GPL-3.0-or-later
# Own main (one MpiSession around gtest, as linearSolvers'). The *OnAnyNumberOfRanks* tests run again under
# mpiexec on 2 and on 4 ranks (4 oversubscribed on a 2-core machine: for correctness, not speed).
file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(parallelTests ${sources})
target_link_libraries(parallelTests PRIVATE parallel MPI::MPI_CXX GTest::gtest)
set_target_properties(parallelTests PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
gtest_discover_tests(parallelTests WORKING_DIRECTORY ${CMAKE_BINARY_DIR}/tests DISCOVERY_TIMEOUT 60)
conflux_test_on_ranks(parallelTests 2 4)
