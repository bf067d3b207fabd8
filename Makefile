# SPDX-License-Identifier: GPL-3.0-or-later
# Conflux: top-level driver. The user never needs to call CMake directly.
#   make deps       install the missing Debian packages listed in etc/debian-packages
#   make            build everything (Release) into build/
#   make test       deps + build + all tests (ctest)
#   make run        deps + build + the default tutorials (hydrostatic: the solver; damBreak: its cloud)
#   make benchmark  Release build with -march=native in build-benchmark/, then the benchmarks
#   make report     build + the speed-versus-error report (report/README.md; coarse, <= 30 min on 2 cores;
#                   FULL=1: the tutorials' own resolutions and end times)
#   make clean      remove build directories and tutorial results

BUILD     ?= build
BUILDTYPE ?= Release
JOBS      ?= $(shell nproc)
CMAKE_FLAGS ?=

.PHONY: all build deps configure test run benchmark report clean

all: build

deps:
	@etc/install-deps

configure: deps
	@if [ ! -f $(BUILD)/CMakeCache.txt ]; then \
	    cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=$(BUILDTYPE) $(CMAKE_FLAGS); fi

build: configure
	@cmake --build $(BUILD) -j $(JOBS)

test: build
	@ctest --test-dir $(BUILD) --output-on-failure -j $(JOBS) --timeout 900

run: build
	@cd tutorials/hydrostatic && ./Allclean && ./Allrun
	@cd tutorials/damBreak && ./Allclean && ./Allrun

report: build
	@tests/report/run $(if $(FULL),-full)

benchmark: deps
	@cmake -S . -B build-benchmark -DCMAKE_BUILD_TYPE=Release -DCONFLUX_NATIVE=ON >/dev/null
	@cmake --build build-benchmark -j $(JOBS)
	@tests/benchmark/run build-benchmark

clean:
	rm -rf $(BUILD) build-benchmark
	@if [ -x tutorials/Allclean ]; then tutorials/Allclean; fi
