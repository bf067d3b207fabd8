# SPDX-License-Identifier: GPL-3.0-or-later
# Zoltan (Debian libtrilinos-zoltan-dev): its CMake package lists the TPLs it was built with (PT-Scotch's
# development libraries among them), which a machine need not have; find its header and library by hand,
# as hypre's. Its headers are system headers: their warnings are not ours.
find_path(ZOLTAN_INCLUDE_DIR zoltan.h PATH_SUFFIXES trilinos REQUIRED)
find_library(ZOLTAN_LIBRARY NAMES trilinos_zoltan zoltan REQUIRED)
file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
conflux_library(parallel SOURCES ${sources} PUBLIC cloud linearSolvers PRIVATE ${ZOLTAN_LIBRARY} MPI::MPI_CXX)
target_include_directories(parallel SYSTEM PRIVATE ${ZOLTAN_INCLUDE_DIR})
