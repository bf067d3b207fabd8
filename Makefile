# SPDX-License-Identifier: GPL-3.0-or-later
# Conflux: top-level driver. The user never needs to call CMake directly.
#   make deps       install the missing Debian packages listed in etc/debian-packages
#   make            build everything (Release) into build/
#   make test       deps + build + all tests (ctest), then a smoke run of the fuzz targets (FUZZ_SMOKE_SECONDS
#                   each, default 20)
#   make fuzz       the libFuzzer targets (tests/fuzz: dictionaries, cloud.vtp, STL; clang + ASan + UBSan) in
#                   build-fuzz/, each for FUZZ_SECONDS (default 600; FUZZ_RUNS=N: or until N executions)
#   make run        deps + build + the default tutorials (hydrostatic: the solver; damBreak: its cloud)
#   make benchmark  Release build with -march=native in build-benchmark/, then the benchmarks
#   make report     build + the speed-versus-error report (report/README.md; coarse, <= 30 min on 2 cores;
#                   FULL=1: the tutorials' own resolutions and end times)
#   make test-sanitize  deps + an AddressSanitizer/UndefinedBehaviorSanitizer build in build-sanitize/, then
#                   all tests under it (any sanitizer report fails its test)
#   make clean      remove build directories and tutorial results

BUILD     ?= build
BUILDTYPE ?= Release
JOBS      ?= $(shell nproc)
CMAKE_FLAGS ?=
FUZZ_BUILD ?= build-fuzz
FUZZ_SECONDS ?= 600
FUZZ_SMOKE_SECONDS ?= 20
FUZZ_RUNS ?=

.PHONY: all build deps configure test test-sanitize run benchmark report clean fuzz fuzz-build fuzz-smoke

all: build

deps:
	@etc/install-deps

configure: deps
	@if [ ! -f $(BUILD)/CMakeCache.txt ]; then \
	    cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=$(BUILDTYPE) $(CMAKE_FLAGS); fi

build: configure
	@cmake --build $(BUILD) -j $(JOBS)

test: build fuzz-build
	@ctest --test-dir $(BUILD) --output-on-failure -j $(JOBS) --timeout 900
	@FUZZ_SEED=1 tests/fuzz/run $(FUZZ_BUILD) $(FUZZ_SMOKE_SECONDS)

# The fuzz targets need clang (etc/debian-packages lists it); only the readers' sources are compiled.
fuzz-build: deps
	@if [ ! -f $(FUZZ_BUILD)/CMakeCache.txt ]; then \
	    cmake -S . -B $(FUZZ_BUILD) -DCONFLUX_FUZZ=ON -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=Debug >/dev/null; fi
	@cmake --build $(FUZZ_BUILD) -j $(JOBS)

fuzz: fuzz-build
	@FUZZ_RUNS=$(FUZZ_RUNS) tests/fuzz/run $(FUZZ_BUILD) $(FUZZ_SECONDS)

fuzz-smoke: fuzz-build
	@FUZZ_SEED=1 tests/fuzz/run $(FUZZ_BUILD) $(FUZZ_SMOKE_SECONDS)

# Sanitized runs are 2-4 times slower: a longer per-test timeout. Leaks are reported (etc/sanitizers/lsan.supp
# lists the third-party libraries' by-design ones); an error makes the process exit 1, failing its test.
# The slow unwinder on malloc: Open MPI's components allocate at MPI_Init through frames the fast (frame-pointer)
# unwinder cannot walk ("<unknown module>"), and only the full stack reaches the libmpi frame the suppressions name.
# The build needs the same environment: gtest_discover_tests runs each test program to list its tests.
SANITIZE_ENV = ASAN_OPTIONS=detect_leaks=1:abort_on_error=0:strict_string_checks=1:detect_stack_use_after_return=0:fast_unwind_on_malloc=0 \
	LSAN_OPTIONS=suppressions=$(CURDIR)/etc/sanitizers/lsan.supp:print_suppressions=0:fast_unwind_on_malloc=0 \
	UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
test-sanitize: deps
	@if [ ! -f build-sanitize/CMakeCache.txt ]; then \
	    cmake -S . -B build-sanitize -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCONFLUX_SANITIZE=ON $(CMAKE_FLAGS); fi
	@$(SANITIZE_ENV) cmake --build build-sanitize -j $(JOBS)
	@$(SANITIZE_ENV) ctest --test-dir build-sanitize --output-on-failure -j $(JOBS) --timeout 3600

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
	rm -rf $(BUILD) build-benchmark build-sanitize $(FUZZ_BUILD)
	@if [ -x tutorials/Allclean ]; then tutorials/Allclean; fi
