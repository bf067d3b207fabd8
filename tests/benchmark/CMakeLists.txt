# SPDX-License-Identifier: GPL-3.0-or-later
# Benchmarks measure speed; they are built with the suite but never run as timed tests.
# `make benchmark` builds them in Release with -march=native (build-benchmark/) and runs tests/benchmark/run.
conflux_executable(benchmarkPointGeneration SOURCES pointGeneration.cpp LIBS cloud nanoflann::nanoflann)
conflux_executable(benchmarkCloudIO SOURCES cloudIO.cpp LIBS cloud)
conflux_executable(benchmarkGfdmStencils SOURCES gfdmStencils.cpp LIBS gfdm)
conflux_executable(benchmarkPoissonAnchor SOURCES poissonAnchor.cpp LIBS linearSolvers)
conflux_executable(benchmarkGfdmPoisson SOURCES gfdmPoisson.cpp LIBS linearSolvers)
conflux_executable(benchmarkAmgReuse SOURCES amgReuse.cpp LIBS linearSolvers)
conflux_executable(benchmarkFluidComplex SOURCES fluidComplex.cpp LIBS cloud CGAL::CGAL)
conflux_executable(benchmarkStlCost SOURCES stlCost.cpp LIBS cloud nanoflann::nanoflann)
