# SPDX-License-Identifier: GPL-3.0-or-later
# Own main (one MpiSession around gtest, as in linearSolvers): the flow classes solve with hypre.
file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(flowTests ${sources})
target_link_libraries(flowTests PRIVATE flow GTest::gtest)
target_compile_definitions(flowTests PRIVATE CONFLUX_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
set_target_properties(flowTests PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
gtest_discover_tests(flowTests WORKING_DIRECTORY ${CMAKE_BINARY_DIR}/tests DISCOVERY_TIMEOUT 60)
# The decomposed solves again on 2 and 4 ranks (4 oversubscribed), as linearSolvers' and parallel's.
conflux_test_on_ranks(flowTests 2 4)
