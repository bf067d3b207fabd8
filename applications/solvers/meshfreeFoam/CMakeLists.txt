conflux_executable(meshfreeFoam SOURCES main.cpp LIBS flow)
