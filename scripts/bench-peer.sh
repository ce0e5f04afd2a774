#!/usr/bin/env bash
# Side-by-side: sphkit and SPlisHSPlasH (the pysplishsplash wheel, run by shared/peers/) on the
# same 3D dam break: 1 m water cube in a 4 x 3 x 1.5 m box, 50,653 particles (spacing 2r,
# r = 0.0131 m, support 4r = 2 spacing), cubic spline, Tait (B = 50,000 Pa, gamma = 7), fixed
# dt = 5e-4 s, same thread count, one after the other. Prints both figures and their ratio.
#
#   scripts/bench-peer.sh [BUILD_DIR] [THREADS] [STEPS]
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build=${1:-$root/build/release}
threads=${2:-2}
steps=${3:-200}
peers=${SPH_PEERS_DIR:-$root/../shared/peers}
sphkit="$build/apps/cli/sphkit"
[[ -x $sphkit ]] || { echo "bench-peer: $sphkit not built (run make build)" >&2; exit 1; }
[[ -x $peers/run_splishsplash.sh || -f $peers/run_splishsplash.sh ]] || {
  echo "bench-peer: SPlisHSPlasH runner not found at $peers (set SPH_PEERS_DIR)" >&2; exit 1; }

export OMP_NUM_THREADS=$threads
echo "# machine: $(nproc) cpus, $(lscpu | sed -n 's/^Model name: *//p'), load $(cut -d' ' -f1-3 /proc/loadavg)"
ours=$("$sphkit" bench --dim 3 --particles 50653 --steps "$steps" --warmup 5 --threads "$threads" --json)
ours_pps=$(printf '%s' "$ours" | python3 -c 'import json,sys; r=json.load(sys.stdin)[0]; print(r["particle_steps_per_s"])')
ours_n=$(printf '%s' "$ours" | python3 -c 'import json,sys; r=json.load(sys.stdin)[0]; print(r["particles"])')
echo "sphkit        WCSPH 3D particles=$ours_n steps=$steps threads=$threads particle_steps_per_s=$ours_pps"
peer_line=$(bash "$peers/run_splishsplash.sh" --method WCSPH --radius 0.0131 --dt 0.0005 --max-steps "$steps" 2>/dev/null | tail -n 1)
echo "splishsplash  $peer_line"
peer_pps=$(printf '%s' "$peer_line" | sed -n 's/.*particle_steps_per_s=\([0-9.eE+-]*\).*/\1/p')
python3 -c "print('ratio sphkit / SPlisHSPlasH = %.2f' % ($ours_pps / $peer_pps))"
