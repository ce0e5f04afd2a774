# sphkit front door. `make run` and `make test` install what is missing, configure, build, and
# then run the default scene or the whole test suite.
PRESET ?= release
BUILD_DIR := build/$(PRESET)
JOBS ?= $(shell nproc 2>/dev/null || echo 2)
SPHKIT := $(BUILD_DIR)/apps/cli/sphkit

.PHONY: all deps configure build run test test-unit test-mpi build-mpi bench bench-peer clean format validate wheel

all: build

deps:
	@scripts/install-deps.sh

configure: deps
	@cmake --preset $(PRESET) >/dev/null

build: configure
	@cmake --build --preset $(PRESET) -j $(JOBS)
	@scripts/link-python.sh $(BUILD_DIR)

run: build
	$(SPHKIT) run

# The whole suite; then, when the MPI packages are installed (SPH_MPI=1 make test installs them),
# the MPI build's tests (label mpi, docs/mpi.md) against this build's sphkit.
test: build
	@scripts/run-tests.sh $(BUILD_DIR)
	@if scripts/install-deps.sh --mpi-present; then $(MAKE) --no-print-directory test-mpi; \
	else echo "[make test] label mpi skipped: the MPI packages are not installed (SPH_MPI=1 make test installs them)"; fi

# The MPI build (build/mpi: SPH_MPI=ON, no viewer, no Python) and its tests, which compare
# `mpirun -n 1, 2, 3 sphkit run` with this preset's serial sphkit.
build-mpi:
	@SPH_MPI=1 scripts/install-deps.sh
	@cmake --preset mpi -DSPH_SERIAL_SPHKIT=$(abspath $(SPHKIT)) >/dev/null
	@cmake --build --preset mpi -j $(JOBS) --target sphkit mpi_tests

test-mpi: build build-mpi
	cd build/mpi && OMP_WAIT_POLICY=passive ctest -L mpi --output-on-failure -j $(JOBS) --timeout 600

# The validation cases against experiments and analytic solutions: writes docs/validation/report.md
# (RESOLUTION=low for a quick look).
RESOLUTION ?= high
validate: build
	$(SPHKIT) validate --resolution $(RESOLUTION) --update-docs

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

# The Python package as a wheel in dist/ (scikit-build-core with the pinned tools in .venv, no
# download); `pip install .` builds the same with its own isolated copies of them.
wheel: deps
	CMAKE_BUILD_PARALLEL_LEVEL=$(JOBS) .venv/bin/python -m pip wheel --no-deps --no-build-isolation --disable-pip-version-check -w dist .

clean:
	rm -rf build

format:
	clang-format -i $$(git ls-files '*.cpp' '*.hpp')
