conflux_executable(massReport SOURCES main.cpp LIBS masses)
