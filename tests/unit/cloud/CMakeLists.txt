# SPDX-License-Identifier: GPL-3.0-or-later
file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
conflux_unit_test(cloudTests SOURCES ${sources} LIBS cloud)
# The I/O tests write and inspect files with VTK directly, as ParaView would.
target_link_libraries(cloudTests PRIVATE ${VTK_LIBRARIES})
