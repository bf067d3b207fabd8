conflux_executable(pointCloudGenerate SOURCES main.cpp LIBS cloud)
