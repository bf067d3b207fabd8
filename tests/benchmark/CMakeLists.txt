# Benchmarks measure speed; they are built with the suite but never run as timed tests.
# `make benchmark` builds them in Release with -march=native (build-benchmark/) and runs tests/benchmark/run.
conflux_executable(benchmarkPointGeneration SOURCES pointGeneration.cpp LIBS cloud nanoflann::nanoflann)
conflux_executable(benchmarkCloudIO SOURCES cloudIO.cpp LIBS cloud)
