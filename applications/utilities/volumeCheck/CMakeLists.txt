conflux_executable(volumeCheck SOURCES main.cpp ExpectedVolume.cpp RestLevel.cpp LIBS flow)
