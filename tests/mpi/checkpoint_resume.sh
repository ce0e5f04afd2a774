#!/usr/bin/env bash
# checkpoint_resume.sh SERIAL_SPHKIT MPI_SPHKIT RANKS OUT_DIR MPIEXEC  (label mpi, docs/mpi.md)
#
# Checkpoints of an MPI run (one file per rank and a manifest) and --resume from them:
#  1. an uninterrupted `mpirun -n RANKS` run of the (coarse) 2D dam break with --checkpoint-every writes
#     checkpoint_NNNNNN.json plus checkpoint_NNNNNN.rankRRRR.sphc per rank, and nothing partial;
#  2. a run stopped by --max-steps (its checkpoint_final), one stopped by SIGUSR1 (interrupted.json)
#     and the periodic checkpoint 1 are resumed on RANKS ranks, on 1 rank and on RANKS + 1 ranks (the files dealt out over another
#     rank count): every frame the resumed runs write is byte-identical to the uninterrupted
#     run's, and to the serial build's (--set numerics.reorder_interval=0);
#     A checkpoint of the serial build resumes on RANKS ranks, and the serial build resumes an
#     MPI checkpoint, bitwise too.
#  3. a missing, a corrupt, a truncated and a mixed checkpoint, one rank's file instead of the
#     manifest, and other --set values are refused with exit 2;
#  then (5-7) DFSPH, PBF, the fountain (emitter, drain) and the rotating paddle (a moving solid)
#     resumed on another rank count and across the builds, bitwise.
# Exit 77 (skipped) when the serial sphkit is missing.
set -euo pipefail
serial=$1 mpi=$2 ranks=$3 out=$4 mpiexec=$5
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
scene="$here/../../scenes/dam_break_2d.json"
rm -rf "$out"
mkdir -p "$out"
if [[ -z $serial || ! -x $serial ]]; then
  echo "SKIP: no serial sphkit (SPH_SERIAL_SPHKIT='$serial'; build the release preset first)"
  exit 77
fi
mpirun() { local n=$1; shift; "$mpiexec" --oversubscribe -n "$n" "$@"; }
fail() { echo "FAIL: $*"; exit 1; }
# 200 particles (4 x the scene's spacing) and about 210 steps, to keep seven MPI runs short
# reorder_interval=0 on every run: the serial build's canonical order (docs/mpi.md); the MPI build
# ignores it, but checkpoints compare it (it is physics to the serial build), so that checkpoints
# of either build resume in the other
base=(run "$scene" --format csv --quiet --fps 50 --set particle_spacing=0.00571 --set kernel.support_radius=0.01143
  --set numerics.reorder_interval=0)
args=("${base[@]}" --end-time 0.06)
every=(--checkpoint-every 0.025)

"$serial" "${args[@]}" "${every[@]}" --out "$out/serial" >"$out/serial.txt"
mpirun "$ranks" "$mpi" "${args[@]}" "${every[@]}" --out "$out/full" >"$out/full.txt"

# 1. the files of a checkpoint: a manifest and one serial-format file per rank, nothing partial
for stem in checkpoint_000001 checkpoint_000002 checkpoint_final; do
  m="$out/full/$stem.json"
  [[ -f $m ]] || fail "$stem.json missing: $(ls "$out/full" | grep -v frame_)"
  python3 - "$m" "$ranks" "$stem" "$(awk '/^particles/ {print $2}' "$out/serial.txt")" <<'PY'
import json, os, struct, sys
m, ranks, stem, particles = sys.argv[1], int(sys.argv[2]), sys.argv[3], int(sys.argv[4])
j = json.load(open(m))
assert j["format"] == "sphkit MPI checkpoint" and j["version"] == 1, j
assert j["ranks"] == ranks and len(j["files"]) == ranks, j
assert j["particles"] == particles == sum(f["particles"] for f in j["files"]), (j, particles)
for r, f in enumerate(j["files"]):
    assert f["file"] == f"{stem}.rank{r:04d}.sphc", f
    data = open(os.path.join(os.path.dirname(m), f["file"]), "rb").read()
    assert data[:8] == b"SPHKCKPT", f  # the serial checkpoint format (core/include/sph/io/checkpoint.hpp)
    assert struct.unpack_from("<Q", data, 24)[0] == len(data) - 40, f
if stem != "checkpoint_final":
    assert 0 < j["time"] and j["step"] > 0, j
PY
done
if ls "$out/full" | grep -q '\.tmp\.'; then fail "temporary files left: $(ls "$out/full" | grep '\.tmp\.')"; fi
(($(ls "$out/full"/checkpoint_000001.rank*.sphc | wc -l) == ranks)) || fail "not one file per rank"

# every frame of `dir` that the uninterrupted run wrote too: byte-identical to it and to the serial build
same_frames() {
  local dir=$1 what=$2 least=${3:-2} n=0
  for f in "$dir"/frame_*.csv; do
    local b
    b=$(basename "$f")
    cmp -s "$f" "$out/full/$b" || { diff "$f" "$out/full/$b" | head -4; fail "$what: $b differs from the uninterrupted run"; }
    cmp -s "$f" "$out/serial/$b" || fail "$what: $b differs from the serial build"
    n=$((n + 1))
  done
  ((n >= least)) || fail "$what: only $n frames compared"
  [[ ! -f $dir/frame_000000.csv ]] || fail "$what: a resumed run rewrote frame 0"
  echo "  $what: $n frames byte-identical to the uninterrupted run and the serial build"
}

# 2a. stopped by --max-steps (a real second process): its checkpoint_final, resumed on RANKS ranks
mpirun "$ranks" "$mpi" "${args[@]}" "${every[@]}" --max-steps 40 --out "$out/stopped" >"$out/stopped.txt"
grep -q '"step": 40' "$out/stopped/checkpoint_final.json" || fail "the stopped run's checkpoint is not at step 40"
mpirun "$ranks" "$mpi" "${args[@]}" "${every[@]}" --resume "$out/stopped/checkpoint_final.json" --out "$out/resumed" \
  >"$out/resumed.txt"
same_frames "$out/resumed" "stopped at step 40, resumed on $ranks ranks"
steps() { awk '/^steps/ {print $2}' "$1"; }
(($(steps "$out/resumed.txt") == $(steps "$out/full.txt") - 40)) ||
  fail "the resumed run took $(steps "$out/resumed.txt") steps, the uninterrupted one $(steps "$out/full.txt") from step 0"
# 2c. SIGUSR1 to mpirun (which passes it to every rank; SIGINT would end the job): every rank stops
# after the same step and the run writes interrupted.json and its rank files, as Ctrl-C does. The run's end time is 1 s (frames
# and steps up to 0.06 s are the same as the others': 0.06 is on the frame grid); it is stopped
# once frame 0 is there (where it stops depends on the machine's speed: at least one of the
# frames at 0.02, 0.04 and 0.06 s must come after), and resumed to 0.06 s.
"$mpiexec" --oversubscribe -n "$ranks" "$mpi" "${base[@]}" --end-time 1 --out "$out/int" >"$out/int.txt" 2>"$out/int.err" &
job=$!
for _ in $(seq 6000); do [[ -f $out/int/frame_000000.csv ]] && break; sleep 0.01; done
kill -USR1 "$job"
rc=0
wait "$job" || rc=$?
((rc == 130)) && grep -q "continue with: mpirun -n $ranks sphkit run" "$out/int.err" ||
  { cat "$out/int.err"; fail "SIGUSR1: exit $rc (want 130 and the command that resumes)"; }
[[ -f $out/int/interrupted.json && -f $out/int/interrupted.rank0000.sphc ]] || fail "SIGUSR1 wrote no checkpoint"
mpirun "$ranks" "$mpi" "${args[@]}" --resume "$out/int/interrupted.json" --out "$out/int2" >"$out/int2.txt"
same_frames "$out/int2" "stopped by SIGUSR1 at $(grep -o 't = [0-9.]* s, step [0-9]*' "$out/int.err"), resumed" 1

# 2b. the periodic checkpoint 1, on RANKS, 1 and RANKS + 1 ranks
# (on RANKS + 1 ranks with numerics.rebalance_imbalance=1, which checkpoints do not compare: a new
# partition whenever a rank holds more than its share, still bitwise)
for n in "$ranks" 1 $((ranks + 1)); do
  extra=()
  ((n == ranks + 1)) && extra=(--set numerics.rebalance_imbalance=1)
  mpirun "$n" "$mpi" "${args[@]}" "${extra[@]}" --resume "$out/full/checkpoint_000001.json" --out "$out/r$n" \
    >"$out/r$n.txt"
  [[ $(awk '/^ranks/ {print $2}' "$out/r$n.txt") == "$n" ]] || fail "the resume did not run on $n ranks"
  same_frames "$out/r$n" "checkpoint 1 of $ranks ranks resumed on $n ranks${extra[*]:+ (${extra[*]})}"
  if ((n == ranks + 1)) && grep -q '^ranks .*, 0 rebalances)' "$out/r$n.txt"; then
    fail "numerics.rebalance_imbalance=1 made no rebalance after the resume"
  fi
  k=$(python3 -c 'import json, sys; print(json.load(open(sys.argv[1]))["step"])' "$out/full/checkpoint_000001.json")
  (($(steps "$out/r$n.txt") == $(steps "$out/full.txt") - k)) || fail "the resume on $n ranks did not start at step $k"
done

# 2d. a checkpoint of the serial build, resumed on RANKS ranks: rank 0 keeps the particles, the
# first step partitions them
mpirun "$ranks" "$mpi" "${args[@]}" --resume "$out/serial/checkpoint_000001.sphc" \
  --out "$out/fromserial" >"$out/fromserial.txt"
same_frames "$out/fromserial" "serial checkpoint 1 resumed on $ranks ranks"

# 2e. and the other way: the serial build resumes checkpoint 1 of RANKS ranks (every rank's file
# into one set, sorted by id: its order with reorder_interval=0)
"$serial" "${args[@]}" --resume "$out/full/checkpoint_000001.json" \
  --out "$out/toserial" >"$out/toserial.txt"
same_frames "$out/toserial" "checkpoint 1 of $ranks ranks resumed by the serial build"

# 3. what cannot be resumed: exit 2 and a message naming the file
refused() {
  local what=$1 text=$2 rc=0
  shift 2
  mpirun "$ranks" "$mpi" "${args[@]}" --resume "$@" --out "$out/bad" --force >"$out/bad.txt" 2>"$out/bad.err" || rc=$?
  ((rc == 2)) && grep -q "cannot resume" "$out/bad.err" && grep -qF -- "$text" "$out/bad.err" ||
    { cat "$out/bad.err"; fail "$what: exit $rc (want 2 and \"$text\")"; }
  echo "  refused ($what): $(grep -m1 'cannot resume' "$out/bad.err")"
}
refused "missing manifest" "checkpoint_000009.json" "$out/full/checkpoint_000009.json"
refused "one rank's file instead of the manifest" "the file of one rank of an MPI checkpoint?" \
  "$out/full/checkpoint_000001.rank0000.sphc"
mkdir -p "$out/broken"
cp "$out/full"/checkpoint_000001.* "$out/broken/"
head -c 100 "$out/full/checkpoint_000001.rank0000.sphc" >"$out/broken/checkpoint_000001.rank0000.sphc"
refused "a truncated rank file" "checkpoint_000001.rank0000.sphc: truncated checkpoint" "$out/broken/checkpoint_000001.json"
cp "$out/full/checkpoint_000002.rank0000.sphc" "$out/broken/checkpoint_000001.rank0000.sphc"
refused "a rank file of another checkpoint" "the manifest says step" "$out/broken/checkpoint_000001.json"
echo '{"format": "sphkit MPI checkpoint", "version": 1, "ranks": 2}' >"$out/broken/checkpoint_000001.json"
refused "other --set values" "different scene" "$out/full/checkpoint_000001.json" --set wcsph.alpha=0.3
refused "a corrupt manifest" "corrupt manifest (/time: missing)" "$out/broken/checkpoint_000001.json"
rc=0
"$serial" "${args[@]}" --resume "$out/broken/checkpoint_000001.json" --out "$out/bad" --force >"$out/bad.txt" \
  2>"$out/bad.err" || rc=$?
((rc == 2)) && grep -qF "corrupt manifest (/time: missing)" "$out/bad.err" ||
  { cat "$out/bad.err"; fail "the serial build resuming a corrupt manifest: exit $rc"; }
echo "  refused by the serial build (a corrupt manifest): $(grep -m1 'cannot resume' "$out/bad.err")"

# 4. a checkpoint that a rank fails to write has no manifest: the job stops (exit 1) before rank 0
# writes it (here rank 1's file name is taken by a folder)
mkdir -p "$out/nowrite/checkpoint_000001.rank0001.sphc"
rc=0
mpirun "$ranks" "$mpi" "${args[@]}" "${every[@]}" --out "$out/nowrite" --force >"$out/nowrite.txt" 2>"$out/nowrite.err" || rc=$?
((rc == 1)) && grep -q "rank 1.*cannot write the checkpoint" "$out/nowrite.err" || { cat "$out/nowrite.err"; fail "a failed checkpoint: exit $rc"; }
[[ ! -e $out/nowrite/checkpoint_000001.json ]] || fail "a checkpoint with a missing rank file has a manifest"
echo "  a rank that cannot write its file: exit 1, no manifest ($(grep -m1 'cannot write' "$out/nowrite.err"))"
# NAME EVERY ARGS...: the run ARGS in the serial build and on RANKS ranks, both with a checkpoint
# every EVERY s; checkpoint 1 of the RANKS ranks resumed on RANKS + 1 ranks and by the serial build,
# and the serial build's checkpoint 1 on RANKS ranks: every frame they write is the serial run's,
# and so is the safety net's count (a scene with solids; no such line otherwise)
resumes_across() {
  local name=$1 every=$2 n=0 f b run
  shift 2
  "$serial" "$@" --checkpoint-every "$every" --out "$out/${name}_serial" >"$out/${name}_serial.txt"
  mpirun "$ranks" "$mpi" "$@" --checkpoint-every "$every" --out "$out/${name}_full" >"$out/${name}_full.txt"
  mpirun $((ranks + 1)) "$mpi" "$@" --resume "$out/${name}_full/checkpoint_000001.json" \
    --out "$out/${name}_more" >"$out/${name}_more.txt"
  "$serial" "$@" --resume "$out/${name}_full/checkpoint_000001.json" --out "$out/${name}_back" >"$out/${name}_back.txt"
  mpirun "$ranks" "$mpi" "$@" --resume "$out/${name}_serial/checkpoint_000001.sphc" \
    --out "$out/${name}_from_serial" >"$out/${name}_from_serial.txt"
  for f in "$out/${name}_more"/frame_*.csv; do
    b=$(basename "$f")
    cmp -s "$f" "$out/${name}_serial/$b" || fail "$name: checkpoint 1 of $ranks ranks resumed on $((ranks + 1)): $b differs"
    cmp -s "$f" "$out/${name}_full/$b" || fail "$name over MPI: $b differs from the serial build's"
    cmp -s "$f" "$out/${name}_back/$b" || fail "$name: the MPI checkpoint resumed by the serial build: $b differs"
    cmp -s "$f" "$out/${name}_from_serial/$b" || fail "$name: the serial checkpoint resumed on $ranks ranks: $b differs"
    n=$((n + 1))
  done
  ((n >= 1)) || fail "$name: the resumed run wrote no frame"
  for run in full more back from_serial; do
    [[ "$(grep '^solid pushbacks' "$out/${name}_$run.txt")" == "$(grep '^solid pushbacks' "$out/${name}_serial.txt")" ]] ||
      fail "$name ($run): the safety net's count differs from the serial run's"
    # the checkpoint carries the series: a resumed run's probes.csv and solid_forces.csv hold the
    # whole run, the serial run's byte for byte (a scene with probes or solids)
    for csv in probes.csv solid_forces.csv; do
      [[ -f $out/${name}_serial/$csv ]] || continue
      cmp -s "$out/${name}_$run/$csv" "$out/${name}_serial/$csv" || fail "$name ($run): $csv differs from the serial run's"
    done
  done
  echo "  $name: checkpoint 1 of $ranks ranks resumed on $((ranks + 1)) ranks and by the serial build, the serial one" \
    "on $ranks ranks: $n frames bitwise (and probes.csv, solid_forces.csv where the scene has them)"
}
# 5. DFSPH and PBF (DFSPH's warm start, kappa and kappa_v, is State and travels with the
# particles; each solver's own state, the same on every rank, is in every rank's file)
for solver in dfsph pbf; do
  resumes_across "$solver" 0.025 "${args[@]}" --set solver=$solver --set wcsph=null
done
# 6. emitters and sinks: the fountain (ids given out by the emitter, some removed by the drain),
# with the same emitted / removed counts
resumes_across fountain 0.2 run "$here/../../scenes/fountain_3d.json" --format csv --quiet --fps 10 --end-time 0.4 \
  --set numerics.reorder_interval=0
grep -q "^emitted / removed *$(awk '/^emitted/ {print $4, $5, $6}' "$out/fountain_serial.txt")" "$out/fountain_more.txt" ||
  fail "the fountain resumed: emitted / removed differ"
# 7. a moving solid (the rotating paddle in a tank cut to 0.4 m, so that a cut crosses it; its
# pose comes from the clock, the safety net's count from every rank's file)
resumes_across paddle 0.2 run "$here/../../scenes/wave_paddle_2d.json" --format csv --quiet --fps 10 --end-time 0.4 \
  --set numerics.reorder_interval=0 --set 'domain.max=[0.4,0.6]' --set 'fluids.0.max=[0.4,0.3]' \
  --set 'probes.points.0.position=[0.3,0]'
echo "ok: checkpoints of $ranks ranks resume bitwise on $ranks, 1 and $((ranks + 1)) ranks and in the serial build," \
  "a serial one on $ranks ranks, DFSPH's, PBF's and a moving solid's too; bad checkpoints exit 2"
