#!/usr/bin/env bash
# Runs every validation case once per WCSPH configuration (one after the other, so their wall
# times compare) and writes the comparison table, configurations.md, that report.md includes.
#
#   scripts/validate-configurations.sh [--build DIR] [--resolution low|high] [--out DIR]
#                                      [--threads N] [--only NAME,NAME] [--update-docs]
#
# --out (default out/configurations) gets one `sphkit validate` folder per configuration and
# report/configurations.md; --update-docs writes configurations.md into docs/validation (the
# committed report; run `make validate` or report.py afterwards to put it into report.md).
# The configurations (scene overrides applied to every case):
#   spec         density summation, cubic spline, no shifting: the specification's method
#   delta        continuity density with delta-SPH (delta = 0.1), cubic spline
#   shift        summation with shifting (Lind et al. 2012, U = the flow's largest speed, A = 4)
#   delta_shift  delta-SPH and that shifting
#   wendland     delta_shift with the Wendland C2 kernel at support 4 dx (h = 2 dx)
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
build="$root/build/release" resolution=low out=out/configurations threads="" only="" update=0
while [ $# -gt 0 ]; do
  case "$1" in
    --build) build="$2"; shift 2 ;;
    --resolution) resolution="$2"; shift 2 ;;
    --out) out="$2"; shift 2 ;;
    --threads) threads="--threads $2"; shift 2 ;;
    --only) only="$2"; shift 2 ;;
    --update-docs) update=1; shift ;;
    -h|--help) sed -n '2,16p' "$0"; exit 0 ;;
    *) echo "validate-configurations: unknown argument \"$1\" (--help lists them)" >&2; exit 2 ;;
  esac
done
sphkit="$build/apps/cli/sphkit"
[ -x "$sphkit" ] || { echo "validate-configurations: no sphkit at $sphkit (make build first)" >&2; exit 2; }
python="$root/.venv/bin/python"
[ -x "$python" ] || python=python3

cubic="--set kernel.type=cubic_spline"
summation="--set wcsph.density=summation --set wcsph.density_diffusion=0"
delta="--set wcsph.density=continuity --set wcsph.density_diffusion=0.1"
noshift="--set wcsph.shifting=none"
shifting="--set wcsph.shifting=lind --set wcsph.shifting_velocity=max --set wcsph.shifting_coefficient=4"
declare -A config=(
  [spec]="$summation $cubic $noshift"
  [delta]="$delta $cubic $noshift"
  [shift]="$summation $cubic $shifting"
  [delta_shift]="$delta $cubic $shifting"
  [wendland]="$delta --set kernel.type=wendland_c2 $shifting --support-ratio 4"
)
order=(spec delta shift delta_shift wendland)
if [ -n "$only" ]; then IFS=, read -r -a order <<< "$only"; fi

pairs=()
for name in "${order[@]}"; do
  [ -n "${config[$name]+x}" ] || { echo "validate-configurations: unknown configuration \"$name\"" >&2; exit 2; }
  echo "[validate-configurations] $name: sphkit validate --resolution $resolution ${config[$name]}" >&2
  # shellcheck disable=SC2086
  "$sphkit" validate --resolution "$resolution" $threads --no-scheme-runs --no-report --out "$out/$name" \
    ${config[$name]}
  pairs+=("$name=$out/$name")
done
report="$out/report"
[ "$update" = 1 ] && report="$root/docs/validation"
"$python" "$root/validation/report.py" --compare "${pairs[@]}" --out "$report"
