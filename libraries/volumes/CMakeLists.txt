# SPDX-License-Identifier: GPL-3.0-or-later
file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
# voro++ (Debian voro++-dev) ships a static library and no CMake or pkg-config files.
find_path(VORO_INCLUDE_DIR voro++/voro++.hh REQUIRED)
find_library(VORO_LIBRARY NAMES voro++ REQUIRED)
conflux_library(volumes SOURCES ${sources} PUBLIC cloud PRIVATE gfdm CGAL::CGAL ${VORO_LIBRARY})
target_include_directories(volumes SYSTEM PRIVATE ${VORO_INCLUDE_DIR})
