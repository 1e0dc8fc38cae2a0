# Two commands do everything on a fresh Debian 12 machine (as root):
#   make demo   install missing packages, configure, build only the vsrrt program, run the demo
#   make test   the same set-up, then build everything (tests, benchmarks) and run the test suite
# Reliability (docs/RELIABILITY.md):
#   make fuzz FUZZ_SECONDS=N   the libFuzzer harnesses (fuzz/), built with clang in build-fuzz, N s each
#   make sanitize              the whole suite built with ASan + UBSan in build-sanitize
#   make soak                  seeds 10000-10999 through vsrrt batch -j2, the table (~35 min)
#   make fault-matrix          each fault of the matrix over 20 seeds, the table
BUILD ?= build
JOBS ?= $(shell nproc)
OUT ?= out/demo
CMAKE_FLAGS ?= -DCMAKE_BUILD_TYPE=Release

# Extra cmake flags for the fuzz and sanitize builds, e.g. -DCMAKE_CXX_COMPILER_LAUNCHER=ccache.
EXTRA_CMAKE_FLAGS ?=
FUZZ_BUILD ?= build-fuzz
FUZZ_SECONDS ?= 60
SANITIZE_BUILD ?= build-sanitize
# ctest arguments for make sanitize, e.g. -R 'fuzz|common' for a part of the suite.
SANITIZE_CTEST_ARGS ?=
# A report exits 86 (LeakSanitizer's 23): never 1, 2 or 3, so no test of an expected exit status can pass on one.
SANITIZER_ENV = ASAN_OPTIONS=detect_leaks=1:strict_string_checks=1:exitcode=86 \
  LSAN_OPTIONS=suppressions=$(CURDIR)/scripts/reliability/lsan.supp:print_suppressions=0 \
  UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1:exitcode=86

.PHONY: all deps configure build app demo test bench clean fuzz sanitize soak fault-matrix

all: build

deps:
	@bash scripts/install-deps.sh

$(BUILD)/CMakeCache.txt: | deps
	cmake -S . -B $(BUILD) $(CMAKE_FLAGS)

configure: deps $(BUILD)/CMakeCache.txt

# Everything: the libraries, the program, every test and benchmark.
build: configure
	cmake --build $(BUILD) -j $(JOBS)

# Only what the demo needs: the vsrrt program and the libraries it links.
app: configure
	cmake --build $(BUILD) -j $(JOBS) --target vsrrt

demo: app
	$(BUILD)/apps/vsrrt/vsrrt demo --out $(OUT)

test: build
	ctest --test-dir $(BUILD) --output-on-failure -j $(JOBS)

bench: build
	bash scripts/run-benchmarks.sh $(BUILD)

fuzz: deps
	cmake -S . -B $(FUZZ_BUILD) -DCMAKE_CXX_COMPILER=clang++-14 -DCMAKE_BUILD_TYPE=RelWithDebInfo \
	  -DVSRRT_FUZZ=ON -DVSRRT_SANITIZE=address,undefined $(EXTRA_CMAKE_FLAGS)
	cmake --build $(FUZZ_BUILD) -j $(JOBS) --target vsrrt_fuzzers
	bash scripts/reliability/run-fuzzers.sh $(FUZZ_BUILD) $(FUZZ_SECONDS)

sanitize: deps
	cmake -S . -B $(SANITIZE_BUILD) -DCMAKE_BUILD_TYPE=RelWithDebInfo -DVSRRT_SANITIZE=address,undefined $(EXTRA_CMAKE_FLAGS)
	cmake --build $(SANITIZE_BUILD) -j $(JOBS)
	$(SANITIZER_ENV) ctest --test-dir $(SANITIZE_BUILD) --output-on-failure -j $(JOBS) $(SANITIZE_CTEST_ARGS)

soak: app
	bash scripts/reliability/soak.sh $(BUILD) $(BUILD)/soak

fault-matrix: app
	bash scripts/reliability/fault-matrix.sh $(BUILD) $(BUILD)/fault-matrix

clean:
	rm -rf $(BUILD)
