#!/usr/bin/env bash
# Runs the whole CTest suite of a build folder. Tests labelled `viewer` need a display: when
# none is set, the suite runs under xvfb-run (installed by install-deps.sh).
set -euo pipefail
build=${1:-build/release}
jobs=${JOBS:-$(nproc 2>/dev/null || echo 2)}
cd "$build"
args=(--output-on-failure -j "$jobs" --timeout 600)
# ctest runs several test processes at once, each with its own OpenMP team: waiting threads
# must sleep, not spin, or they steal the cores the other processes need.
export OMP_WAIT_POLICY=${OMP_WAIT_POLICY:-passive}
if [[ -z "${DISPLAY:-}" ]] && command -v xvfb-run >/dev/null 2>&1; then
  exec xvfb-run -a -s "-screen 0 1280x1024x24" ctest "${args[@]}"
fi
exec ctest "${args[@]}"
