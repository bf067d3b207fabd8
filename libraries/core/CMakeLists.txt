# SPDX-License-Identifier: GPL-3.0-or-later
file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
conflux_library(core SOURCES ${sources} PUBLIC Eigen3::Eigen PRIVATE Boost::program_options)
