#!/usr/bin/env bash
# Installs what sphkit needs to build and test, and only what is missing.
#
#   scripts/install-deps.sh            core build + tests (+ viewer, bench tools when their groups are set)
#   SPH_DEPS_DRY_RUN=1 scripts/...     print what would be installed, install nothing
#   SPH_MPI=1 scripts/install-deps.sh  also the MPI build's packages (OpenMPI, Zoltan; docs/mpi.md)
#   scripts/install-deps.sh --mpi-present   exit 0 when the MPI build's packages are installed
#                                           (installs nothing; `make test` asks before label mpi)
#
# On Debian/Ubuntu it uses apt-get (as root, or through sudo). Elsewhere it prints the
# packages to install and stops with exit code 1.
set -euo pipefail

# Debian package groups. Each later feature appends to its own group.
CORE_PKGS=(build-essential cmake ninja-build pkg-config libglm-dev libgtest-dev nlohmann-json3-dev libcli11-dev clang-format)
VIEWER_PKGS=(libglfw3-dev libimgui-dev libstb-dev libgl-dev libegl-dev libpng-dev xvfb xauth libgl1-mesa-dri)
BENCH_PKGS=(libbenchmark-dev)
# the Python package (python/): the interpreter's headers and venv support
PYTHON_PKGS=(python3-dev python3-venv)
# Mesh solids (target sph::geometry, docs/geometry.md): assimp reads OBJ/STL/PLY, OpenVDB builds
# the distance field. libopenvdb-dev brings libtbb-dev, libimath-dev and libblosc-dev, but not
# the Boost headers its own headers include and its CMake module requires (Boost iostreams).
# About 280 MB installed, most of it the Boost headers (135 MB) and ICU (47 MB) they pull in.
MESH_PKGS=(libassimp-dev libopenvdb-dev libboost-iostreams-dev)
EXTRA_PKGS=()
# The MPI build (SPH_MPI=ON, preset mpi, docs/mpi.md), only when asked (SPH_MPI=1): OpenMPI and
# Trilinos Zoltan built against it; Zoltan's CMake config names PT-Scotch, Scotch and zlib's
# libraries by path, so their -dev packages must be there too.
MPI_PKGS=(libopenmpi-dev openmpi-bin libtrilinos-zoltan-dev libptscotch-dev libscotch-dev zlib1g-dev)
if [[ ${1:-} == --mpi-present ]]; then
  for p in "${MPI_PKGS[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || exit 1
  done
  exit 0
fi
if [[ -n ${SPH_MPI:-} && ${SPH_MPI} != 0 ]]; then EXTRA_PKGS+=("${MPI_PKGS[@]}"); fi

ALL_PKGS=("${CORE_PKGS[@]}" "${VIEWER_PKGS[@]}" "${BENCH_PKGS[@]}" "${PYTHON_PKGS[@]}" "${MESH_PKGS[@]}" "${EXTRA_PKGS[@]}")

say() { echo "[install-deps] $*" >&2; }

SUDO=()
if [[ $(id -u) -ne 0 ]] && command -v sudo >/dev/null 2>&1; then SUDO=(sudo); fi

missing=()
if command -v dpkg-query >/dev/null 2>&1; then
  for p in "${ALL_PKGS[@]}"; do
    if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
      missing+=("$p")
    fi
  done
else
  say "this is not a Debian or Ubuntu system (no dpkg)."
  say "install these packages (or your system's equivalents) and run again:"
  say "  ${ALL_PKGS[*]}"
  say "  (a C++20 compiler, CMake >= 3.25, Ninja, glm, GoogleTest, nlohmann-json, CLI11;"
  say "   for mesh solids assimp 5, OpenVDB 10 with TBB and Boost iostreams)"
  exit 1
fi

if ((${#missing[@]} == 0)); then
  say "all system packages present"
else
  if [[ -n "${SPH_DEPS_DRY_RUN:-}" ]]; then
    say "would install: ${missing[*]}"
    exit 0
  fi
  if [[ $(id -u) -ne 0 ]] && ((${#SUDO[@]} == 0)); then
    say "missing packages: ${missing[*]}"
    say "run as root or install them with: apt-get install ${missing[*]}"
    exit 1
  fi
  say "installing: ${missing[*]}"
  # Refresh the package lists once per machine (or when they are older than a day).
  lists=(/var/lib/apt/lists/*Packages)
  if [[ ! -e ${lists[0]} ]] || [[ -z $(find /var/lib/apt/lists -maxdepth 1 -name '*Packages' -mmin -1440 2>/dev/null | head -n1) ]]; then
    "${SUDO[@]}" apt-get update -qq
  fi
  DEBIAN_FRONTEND=noninteractive "${SUDO[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}" >&2
fi

# Python tools used by the build or tests go into a project virtual environment, .venv/ at the
# repository root (git-ignored), so the system Python is never touched. CMake and the tests use
# .venv/bin/python. Each feature appends its packages (pinned) here.
PIP_PKGS=(glad2==2.0.8 meshio==5.3.5 numpy==2.4.6 matplotlib==3.11.2)
# the Python package: its build tools (pyproject.toml pins the same versions) and its tests
PIP_PKGS+=(nanobind==3.1.0 scikit-build-core==1.2.0 pytest==9.2.0)
if ((${#PIP_PKGS[@]})); then
  root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
  venv="$root/.venv"
  if [[ ! -x "$venv/bin/python" ]]; then
    if ! python3 -m venv --help >/dev/null 2>&1 || ! python3 -c 'import ensurepip' >/dev/null 2>&1; then
      say "python3 venv support missing: installing python3-venv"
      DEBIAN_FRONTEND=noninteractive "${SUDO[@]}" apt-get install -y -qq --no-install-recommends python3-venv >&2
    fi
    say "creating $venv"
    python3 -m venv "$venv"
  fi
  # a venv made without pip (or interrupted while making it) gets pip from ensurepip
  if ! "$venv/bin/python" -m pip --version >/dev/null 2>&1; then
    "$venv/bin/python" -m ensurepip --upgrade >&2 || { say "cannot install pip into $venv"; exit 1; }
  fi
  need=()
  for p in "${PIP_PKGS[@]}"; do
    name=${p%%[=<>]*}
    "$venv/bin/python" -m pip show -q "$name" >/dev/null 2>&1 || need+=("$p")
  done
  if ((${#need[@]})); then
    say "pip installing into .venv: ${need[*]}"
    "$venv/bin/python" -m pip install -q --disable-pip-version-check "${need[@]}" >&2
  fi
fi
