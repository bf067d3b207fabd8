# SPDX-License-Identifier: GPL-3.0-or-later
# Defined by hand rather than with conflux_unit_test: the tests need their own main (one MpiSession for
# the whole process, around gtest), so they link GTest::gtest without gtest_main. They also call hypre
# directly to test the return-code wrapper.
file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(linearSolversTests ${sources})
target_link_libraries(linearSolversTests PRIVATE linearSolvers conflux::hypre MPI::MPI_CXX GTest::gtest)
set_target_properties(linearSolversTests PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
gtest_discover_tests(linearSolversTests WORKING_DIRECTORY ${CMAKE_BINARY_DIR}/tests DISCOVERY_TIMEOUT 60)

# The distributed tests again on 2 ranks (the other tests assume the serial run). Open MPI refuses to
# run as root unless told; the variables change nothing for other users. Without mpiexec the distributed
# rows would be tested on one rank only, silently: a configuration error instead (issue 28, item 5).
# CONFLUX_TEST_RANKS makes those tests check that they do run on 2 ranks (an mpiexec that started two
# singletons would pass them as the serial case).
if(NOT MPIEXEC_EXECUTABLE)
  message(FATAL_ERROR "conflux: mpiexec not found (MPIEXEC_EXECUTABLE), which the test linearSolversParallel needs")
endif()
add_test(NAME linearSolversParallel
         COMMAND ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} 2 --oversubscribe ${MPIEXEC_PREFLAGS}
                 $<TARGET_FILE:linearSolversTests> --gtest_filter=*OnAnyNumberOfRanks* ${MPIEXEC_POSTFLAGS})
set_tests_properties(linearSolversParallel PROPERTIES
  ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;CONFLUX_TEST_RANKS=2" TIMEOUT 120)
