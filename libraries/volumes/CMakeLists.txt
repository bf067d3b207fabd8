file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
conflux_library(volumes SOURCES ${sources} PUBLIC cloud PRIVATE CGAL::CGAL)
