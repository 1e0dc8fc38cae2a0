# Two commands do everything on a fresh Debian 12 machine (as root):
#   make demo   install missing packages, configure, build, run the demo on the default scene
#   make test   the same set-up, then the whole test suite through ctest
BUILD ?= build
JOBS ?= $(shell nproc)
OUT ?= out/demo
CMAKE_FLAGS ?= -DCMAKE_BUILD_TYPE=Release

.PHONY: all deps configure build demo test bench clean

all: build

deps:
	@bash scripts/install-deps.sh

$(BUILD)/CMakeCache.txt: | deps
	cmake -S . -B $(BUILD) $(CMAKE_FLAGS)

configure: deps $(BUILD)/CMakeCache.txt

build: configure
	cmake --build $(BUILD) -j $(JOBS)

demo: build
	$(BUILD)/apps/vsrrt/vsrrt demo --out $(OUT)

test: build
	ctest --test-dir $(BUILD) --output-on-failure -j $(JOBS)

bench: build
	bash scripts/run-benchmarks.sh $(BUILD)

clean:
	rm -rf $(BUILD)
