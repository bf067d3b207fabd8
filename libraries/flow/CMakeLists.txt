# SPDX-License-Identifier: GPL-3.0-or-later
file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
conflux_library(flow SOURCES ${sources} PUBLIC volumes masses gfdm linearSolvers parallel PRIVATE OpenMP::OpenMP_CXX)
