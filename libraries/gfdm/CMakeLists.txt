# SPDX-License-Identifier: GPL-3.0-or-later
file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
# OpenMP parallelises the per-point loops (neighbour lists, stencils, sweeps); without it they run serially.
set(gfdmOpenMP)
if(TARGET OpenMP::OpenMP_CXX)
  set(gfdmOpenMP OpenMP::OpenMP_CXX)
endif()
conflux_library(gfdm SOURCES ${sources} PUBLIC cloud PRIVATE nanoflann::nanoflann ${gfdmOpenMP})
