#!/usr/bin/env bash
# Installs the independent readers the cli tests use, only when missing:
#   meshio (VTU and PLY reader) into the project venv .venv/ (as scripts/install-deps.sh does)
#   splashsurf (surface reconstruction, Rust) with cargo into ~/.cargo/bin: this compiles for
#   several minutes the first time. Without cargo it says so; the Splashsurf test then reports
#   itself as skipped with that reason.
set -uo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
say() { echo "[cli setup] $*" >&2; }
status=0

venv="$root/.venv"
if [[ ! -x "$venv/bin/python" ]]; then
  say "creating $venv"
  python3 -m venv "$venv" || { say "cannot create the venv (install python3-venv)"; exit 1; }
fi
if ! "$venv/bin/python" -c 'import meshio, numpy' 2>/dev/null; then
  say "pip installing meshio into .venv"
  "$venv/bin/python" -m pip install -q --disable-pip-version-check "meshio==5.3.5" || { say "pip install meshio failed"; status=1; }
fi

export PATH="$HOME/.cargo/bin:$PATH"
if command -v splashsurf >/dev/null 2>&1; then
  say "splashsurf present: $(splashsurf --version)"
elif command -v cargo >/dev/null 2>&1; then
  say "installing splashsurf with cargo (compiles for several minutes, once)"
  cargo install --locked splashsurf --version 0.14.1 >&2 || { say "cargo install splashsurf failed"; status=1; }
else
  say "cargo (Rust) is not installed: splashsurf cannot be installed, its test will be SKIPPED."
  say "install Rust from https://rustup.rs (or apt-get install cargo) and run this script again"
fi
exit $status
