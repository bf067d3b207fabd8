# SPDX-License-Identifier: GPL-3.0-or-later
# hypre (Debian libhypre-dev) ships no CMake package: find its headers and library by hand. Its
# headers are included as system headers, so their warnings are not ours.
find_path(HYPRE_INCLUDE_DIR HYPRE_parcsr_ls.h PATH_SUFFIXES hypre REQUIRED)
find_library(HYPRE_LIBRARY NAMES HYPRE REQUIRED)
if(NOT TARGET conflux::hypre)
  add_library(conflux::hypre UNKNOWN IMPORTED GLOBAL)
  set_target_properties(conflux::hypre PROPERTIES
    IMPORTED_LOCATION ${HYPRE_LIBRARY}
    INTERFACE_INCLUDE_DIRECTORIES ${HYPRE_INCLUDE_DIR}
    INTERFACE_SYSTEM_INCLUDE_DIRECTORIES ${HYPRE_INCLUDE_DIR}
    INTERFACE_LINK_LIBRARIES MPI::MPI_CXX)
endif()

file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
conflux_library(linearSolvers SOURCES ${sources} PUBLIC gfdm Eigen3::Eigen PRIVATE conflux::hypre MPI::MPI_CXX OpenMP::OpenMP_CXX)
