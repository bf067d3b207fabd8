# SPDX-License-Identifier: GPL-3.0-or-later
# libFuzzer targets of the input readers, built when CONFLUX_FUZZ is on (see the top CMakeLists.txt and
# `make fuzz`): the dictionary parser, the cloud.vtp reader and the STL reader. The readers' sources are
# compiled here again, with coverage instrumentation, AddressSanitizer and UndefinedBehaviorSanitizer, into
# static libraries of only what the targets need; any sanitizer report aborts the run (no recovery).
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "CONFLUX_FUZZ needs clang (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++")
endif()

set(sanitizers -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
# -O1 with assertions on (a Debug build otherwise): fast enough to fuzz, and CONFLUX_ASSERT stays armed.
add_compile_options(-O1 -g ${sanitizers})
add_compile_definitions(CONFLUX_VERSION="${PROJECT_VERSION}")
add_link_options(${sanitizers})

file(GLOB coreSources CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/libraries/core/*.cpp)
add_library(fuzzLibCore STATIC ${coreSources})
target_include_directories(fuzzLibCore PUBLIC ${PROJECT_SOURCE_DIR}/libraries)
target_compile_options(fuzzLibCore PRIVATE -fsanitize=fuzzer-no-link)
target_link_libraries(fuzzLibCore PUBLIC Eigen3::Eigen Boost::program_options)

add_library(fuzzLibGeometry STATIC ${PROJECT_SOURCE_DIR}/libraries/geometry/StlFile.cpp)
target_compile_options(fuzzLibGeometry PRIVATE -fsanitize=fuzzer-no-link)
target_link_libraries(fuzzLibGeometry PUBLIC fuzzLibCore)

add_library(fuzzLibCloud STATIC ${PROJECT_SOURCE_DIR}/libraries/cloud/Cloud.cpp ${PROJECT_SOURCE_DIR}/libraries/cloud/CloudIO.cpp ${PROJECT_SOURCE_DIR}/libraries/cloud/CloudFileChecks.cpp
                             ${PROJECT_SOURCE_DIR}/libraries/cloud/VtkMessages.cpp)
target_compile_options(fuzzLibCloud PRIVATE -fsanitize=fuzzer-no-link)
target_link_libraries(fuzzLibCloud PUBLIC fuzzLibCore PRIVATE ${VTK_LIBRARIES})

function(conflux_fuzz_target name)
  cmake_parse_arguments(ARG "" "" "LIBS" ${ARGN})
  add_executable(${name} ${CMAKE_CURRENT_SOURCE_DIR}/${name}.cpp)
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(${name} PRIVATE ${ARG_LIBS})
endfunction()

conflux_fuzz_target(fuzzDictionary LIBS fuzzLibCore)
conflux_fuzz_target(fuzzCloud LIBS fuzzLibCloud)
conflux_fuzz_target(fuzzStl LIBS fuzzLibGeometry)

# The seed corpus of fuzzCloud, written at run time (tests/fuzz/run).
add_executable(fuzzCloudSeeds ${CMAKE_CURRENT_SOURCE_DIR}/fuzzCloudSeeds.cpp)
target_link_libraries(fuzzCloudSeeds PRIVATE fuzzLibCloud ${VTK_LIBRARIES})
