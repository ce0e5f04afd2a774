# sphkit front door. `make run` and `make test` install what is missing, configure, build, and
# then run the default scene or the whole test suite.
PRESET ?= release
BUILD_DIR := build/$(PRESET)
JOBS ?= $(shell nproc 2>/dev/null || echo 2)
SPHKIT := $(BUILD_DIR)/apps/cli/sphkit

.PHONY: all deps configure build run test test-unit bench bench-peer clean format validate

all: build

deps:
	@scripts/install-deps.sh

configure: deps
	@cmake --preset $(PRESET) >/dev/null

build: configure
	@cmake --build --preset $(PRESET) -j $(JOBS)

run: build
	$(SPHKIT) run

test: build
	@scripts/run-tests.sh $(BUILD_DIR)

# The validation cases against experiments and analytic solutions: writes docs/validation/report.md
# (RESOLUTION=low for a quick look).
RESOLUTION ?= high
validate: build
	$(SPHKIT) validate --resolution $(RESOLUTION)

# Google Benchmark micro-benchmarks (grid, neighbour list, density, forces) and the whole-step
# figures of `sphkit bench`; not part of `make test`.
bench: deps
	@cmake --preset bench >/dev/null
	@cmake --build --preset bench -j $(JOBS)
	build/bench/bench/sph_micro_bench
	build/bench/apps/cli/sphkit bench

# sphkit and SPlisHSPlasH (PyPI wheel, ../shared/peers) on the same 3D dam break, one after the other.
bench-peer: build
	scripts/bench-peer.sh $(BUILD_DIR)

test-unit: build
	cd $(BUILD_DIR) && ctest -L unit --output-on-failure -j $(JOBS)

clean:
	rm -rf build

format:
	clang-format -i $$(git ls-files '*.cpp' '*.hpp')
