# Benchmarks measure speed; they are built with the suite but never run as timed tests.
# Run them with `make benchmark` (Release, -march=native).
