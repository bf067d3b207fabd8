# SPDX-License-Identifier: GPL-3.0-or-later
cmake_minimum_required(VERSION 3.25)
project(Conflux VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
option(CONFLUX_NATIVE "Optimise for the build machine (-march=native)" OFF)

# Everything lands in build/bin and build/lib; executables find the libraries through
# their RPATH, so tutorials run them without any environment set-up.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_BUILD_RPATH ${CMAKE_BINARY_DIR}/lib)
set(BUILD_SHARED_LIBS ON)

add_compile_options(-Wall -Wextra -Wpedantic -Werror)
if(CONFLUX_NATIVE)
  add_compile_options(-march=native)
  # GCC 12.2 (Debian 12) reports its own AVX/AVX-512 intrinsics as used uninitialised (the don't-care
  # operand `__Y = __Y` of avx512fintrin.h) and Eigen's guarded packet loads of small fixed-size vectors
  # as out of bounds, once they are inlined: false positives, which -Werror turned into a failed
  # `make benchmark` on any machine with AVX-512.
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    add_compile_options(-Wno-maybe-uninitialized -Wno-uninitialized -Wno-array-bounds)
  endif()
endif()

# make test-sanitize: AddressSanitizer and UndefinedBehaviorSanitizer over the whole suite (build-sanitize/).
# Every undefined behaviour is fatal (-fno-sanitize-recover), so a report fails the test that caused it.
option(CONFLUX_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
if(CONFLUX_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Boost 1.74 REQUIRED COMPONENTS program_options)
find_package(nanoflann REQUIRED)
find_package(VTK REQUIRED COMPONENTS CommonCore CommonDataModel IOXML)

# libFuzzer targets of the input readers (tests/fuzz): clang only, in a build directory of their own
# (`make fuzz` uses build-fuzz). Only the sources the readers need are compiled, with the sanitizers.
option(CONFLUX_FUZZ "Build only the libFuzzer targets of tests/fuzz (clang, a separate build directory)" OFF)
if(CONFLUX_FUZZ)
  add_subdirectory(tests/fuzz)
  return()
endif()
set(CGAL_DO_NOT_WARN_ABOUT_CMAKE_BUILD_TYPE TRUE)
find_package(CGAL REQUIRED)
find_package(GTest REQUIRED)
find_package(OpenMP REQUIRED)
find_package(MPI REQUIRED COMPONENTS CXX)

# Third-party headers are system headers: their warnings are not ours.
set(CONFLUX_ROOT ${CMAKE_CURRENT_SOURCE_DIR})
add_compile_definitions(CONFLUX_VERSION="${PROJECT_VERSION}")

function(conflux_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;PUBLIC;PRIVATE" ${ARGN})
  add_library(${name} ${ARG_SOURCES})
  target_include_directories(${name} PUBLIC ${CONFLUX_ROOT}/libraries)
  target_link_libraries(${name} PUBLIC ${ARG_PUBLIC} PRIVATE ${ARG_PRIVATE})
  set_target_properties(${name} PROPERTIES OUTPUT_NAME conflux${name})
endfunction()

function(conflux_executable name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS})
endfunction()

enable_testing()
include(GoogleTest)
# A test binary's *OnAnyNumberOfRanks* tests again under mpiexec, as <target>.np<N> for each N given (more ranks than
# cores are oversubscribed: for correctness, not speed). Open MPI refuses to run as root unless told (the variables
# change nothing for other users); CONFLUX_TEST_RANKS lets the tests check that they do run on N ranks.
function(conflux_test_on_ranks target)
  if(NOT MPIEXEC_EXECUTABLE)
    message(FATAL_ERROR "conflux: mpiexec not found (MPIEXEC_EXECUTABLE), which the tests ${target}.np* need")
  endif()
  foreach(ranks ${ARGN})
    add_test(NAME ${target}.np${ranks}
             COMMAND ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} ${ranks} --oversubscribe ${MPIEXEC_PREFLAGS}
                     $<TARGET_FILE:${target}> --gtest_filter=*OnAnyNumberOfRanks* ${MPIEXEC_POSTFLAGS})
    set_tests_properties(${target}.np${ranks} PROPERTIES
      ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;CONFLUX_TEST_RANKS=${ranks}" TIMEOUT 120)
  endforeach()
endfunction()

function(conflux_unit_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE CONFLUX_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  gtest_discover_tests(${name} WORKING_DIRECTORY ${CMAKE_BINARY_DIR}/tests DISCOVERY_TIMEOUT 60)
endfunction()

add_subdirectory(libraries/core)
add_subdirectory(libraries/geometry)
add_subdirectory(libraries/cloud)
add_subdirectory(libraries/gfdm)
add_subdirectory(libraries/linearSolvers)
add_subdirectory(libraries/volumes)
add_subdirectory(libraries/masses)
add_subdirectory(libraries/parallel)
add_subdirectory(libraries/flow)
add_subdirectory(applications/solvers/meshfreeFoam)
add_subdirectory(applications/utilities/pointCloudGenerate)
add_subdirectory(applications/utilities/volumeCheck)
add_subdirectory(applications/utilities/massReport)
add_subdirectory(applications/utilities/setCloudFields)
add_subdirectory(applications/utilities/decomposeCloud)
add_subdirectory(applications/utilities/reconstructCloud)
add_subdirectory(tests)
