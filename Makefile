# Two commands do everything on a fresh Debian 12 machine (as root):
#   make demo   install missing packages, configure, build only the vsrrt program, run the demo
#   make test   the same set-up, then build everything (tests, benchmarks) and run the test suite
BUILD ?= build
JOBS ?= $(shell nproc)
OUT ?= out/demo
CMAKE_FLAGS ?= -DCMAKE_BUILD_TYPE=Release

.PHONY: all deps configure build app demo test bench clean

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

clean:
	rm -rf $(BUILD)
