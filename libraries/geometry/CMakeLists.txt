# SPDX-License-Identifier: GPL-3.0-or-later
file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
# CGAL (header-only): the AABB tree, Side_of_triangle_mesh and Polygon Mesh Processing of TriangulatedSurface.
conflux_library(geometry SOURCES ${sources} PUBLIC core PRIVATE CGAL::CGAL)
