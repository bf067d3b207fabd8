add_subdirectory(unit/core)
add_subdirectory(unit/geometry)
add_subdirectory(unit/cloud)
add_subdirectory(benchmark)
