#!/usr/bin/env python3
"""End-to-end tests of the sphkit command and its output files.

Run one test:  cli_test.py --sphkit build/x/apps/cli/sphkit RoundTrip
The output files are read back with independent readers: meshio (VTU, PLY), Python's csv,
a checkpoint parser written here from the documented layout, and splashsurf.
Exit code 77 means skipped (CTest SKIP_RETURN_CODE), always with the reason on stderr.
"""
import argparse
import csv
import json
import os
import shutil
import shlex
import signal
import struct
import subprocess
import sys
import tempfile
import time
import xml.etree.ElementTree as ET
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
SCENES = ROOT / "scenes"
BROKEN = Path(__file__).resolve().parent / "broken_scenes"
SKIP = 77
SPHKIT = None


class Failure(Exception):
    pass


def check(cond, msg):
    if not cond:
        raise Failure(msg)


def sphkit(*args, cwd=None, timeout=300):
    p = subprocess.run([SPHKIT, *map(str, args)], cwd=cwd, capture_output=True, text=True, timeout=timeout)
    return p.returncode, p.stdout, p.stderr


def run_ok(*args, cwd=None):
    rc, out, err = sphkit(*args, cwd=cwd)
    check(rc == 0, f"sphkit {' '.join(map(str, args))} exited {rc}\nstdout:\n{out}\nstderr:\n{err}")
    return out, err


def read_csv(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    return rows


def has_viewer():
    """Whether this build has the viewer's commands (view, render)."""
    out, _ = run_ok("--help")
    return "render" in out


def read_checkpoint(path):
    """Parses a checkpoint from the layout documented in core/include/sph/io/checkpoint.hpp."""
    import numpy as np

    data = Path(path).read_bytes()
    check(data[:8] == b"SPHKCKPT", "checkpoint magic")
    version, dim, real, _ = struct.unpack_from("<4I", data, 8)
    payload, _checksum = struct.unpack_from("<2Q", data, 24)
    check(version == 3 and dim in (2, 3) and real in (4, 8), f"checkpoint header {version} {dim} {real}")
    check(payload == len(data) - 40, "checkpoint length")
    pos = 40
    (scene_len,) = struct.unpack_from("<Q", data, pos)
    pos += 8
    scene = json.loads(data[pos:pos + scene_len])
    pos += scene_len
    (name_len,) = struct.unpack_from("<Q", data, pos)
    solver = data[pos + 8:pos + 8 + name_len].decode()
    pos += 8 + name_len
    (state_len,) = struct.unpack_from("<Q", data, pos)
    pos += 8 + state_len  # the solver's own state (WCSPH: the resolved stiffness)
    (t,) = struct.unpack_from("<d", data, pos)
    (steps,) = struct.unpack_from("<Q", data, pos + 8)
    pos += 16
    next_id, next_frame, ckpts, n_em = struct.unpack_from("<4Q", data, pos)
    pos += 32 + 8 * n_em + 16 + 24  # layers, emitted, removed, the density-error maxima (max, mean, p99)
    series = []
    for _ in range(2):  # the probe samples, the solid-load rows: rows x width f64
        rows, width = struct.unpack_from("<2Q", data, pos)
        series.append(np.frombuffer(data, dtype=np.float64, count=rows * width, offset=pos + 16).reshape(rows, width))
        pos += 16 + 8 * rows * width
    (n_solids,) = struct.unpack_from("<Q", data, pos)
    pos += 8 + 48 * n_solids + 8  # the solid loads' open interval: force, torque per solid; its length
    (n,) = struct.unpack_from("<Q", data, pos)
    pos += 8
    dt = np.float32 if real == 4 else np.float64
    fields = {}
    # every state field as (name, bytes per particle, data): the built-in ones first, in order
    builtin = [("position", dim, dt), ("velocity", dim, dt), ("acceleration", dim, dt), ("density", 1, dt),
               ("pressure", 1, dt), ("mass", 1, dt), ("id", 1, np.uint64)]
    while pos < len(data):
        (fl,) = struct.unpack_from("<Q", data, pos)
        name = data[pos + 8:pos + 8 + fl].decode()
        pos += 8 + fl
        (size,) = struct.unpack_from("<Q", data, pos)
        pos += 8
        known = {b[0]: b for b in builtin}
        comps, typ = (known[name][1], known[name][2]) if name in known else (size // np.dtype(dt).itemsize, dt)
        check(size == comps * np.dtype(typ).itemsize, f"checkpoint field {name}: {size} bytes per particle")
        arr = np.frombuffer(data, dtype=typ, count=n * comps, offset=pos)
        pos += arr.nbytes
        fields[name] = arr.reshape(n, comps) if comps > 1 else arr
    check([b[0] for b in builtin] == list(fields)[:7], f"the built-in fields first: {list(fields)}")
    check(pos == len(data), "checkpoint parsed to its end")
    return {"time": t, "steps": steps, "n": n, "dim": dim, "scene": scene, "solver": solver, "probe_rows": series[0],
            "load_rows": series[1], **fields}


# ---------------------------------------------------------------------------------------------
def test_version_help_usage(tmp):
    out, _ = run_ok("--version")
    check(out.strip().startswith("sphkit "), f"--version printed {out!r}")
    for sub in ("run", "info"):
        out, _ = run_ok(sub, "--help")
        check("--set" in out, f"{sub} --help lists --set:\n{out}")
    out, _ = run_ok("--help")
    check("run" in out and "info" in out, "--help lists the subcommands")
    # 100,000 threads segfaulted in libgomp: --threads is at most 1024 in every command
    for sub in ("run", "validate", "bench"):
        rc, _, err = sphkit(sub, "--threads", 100000)
        check(rc == 2 and "1024" in err, f"{sub} --threads 100000: exit {rc}, {err}")
    # a bench size beyond the memory (200 million particles in 3D, about 40 GB) is refused at once
    # (on a machine with less memory available than that, as this project's 24 GB)
    avail = next(int(l.split()[1]) * 1024 for l in open("/proc/meminfo") if l.startswith("MemAvailable:"))
    if avail < 35e9:
        rc, _, err = sphkit("bench", "--dim", 3, "--particles", 200_000_000, "--steps", 1, timeout=60)
        check(rc == 2 and "too many particles" in err and "GB" in err, f"bench beyond the memory: exit {rc}, {err}")
    # progress on stderr: plain lines (no carriage returns) when stderr is not a terminal
    out, err = run_ok("run", "--end-time", 0.005, "--format", "none")
    lines = [l for l in err.splitlines() if l.startswith("  t = ")]
    check(len(lines) >= 5 and "\r" not in err and all("%" in l and "steps/s" in l and "ETA" in l and "particles" in l
                                                     for l in lines), f"progress lines:\n{err}")
    check("particles             3200" in out and "density error         mean" in out and "particle-steps/s" in out, out)
    out, _ = run_ok("info", SCENES / "dam_break_2d.json")
    for text in ["fluid 0               3200 particles (box, spacing 0.00142875 m",  # 40 x 80
                 "support radius h      0.0028575 m (2 x spacing)", "validation            ok"]:
        check(text in out, f"info lacks {text!r}:\n{out}")
    import re
    dt = float(re.search(r"time step +([0-9.e+-]+) s", out).group(1))
    c0 = float(re.search(r"sound speed +([0-9.e+-]+) m/s", out).group(1))
    # the physics is tuned elsewhere: only the CFL bound (cfl_factor <= 1) is checked here
    check(c0 > 0 and 0 < dt <= 0.0028575 / c0 * 1.001, f"info c0 {c0}, dt {dt}")
    # info runs nothing: the figures of a run (iterations, rejected steps, the last step, pushbacks)
    # are the run's summary's; info listed them as 0 beside its own estimate of the step
    for solver in ("dfsph", "pbf"):
        o, _ = run_ok("info", SCENES / "dam_break_obstacle_2d.json", "--set", f"solver={solver}", "--set", "wcsph=null",
                      "--set", "time.fixed_dt=0")
        check(not any(t in o for t in ("mean density iterations", "mean iterations", "rejected steps", "(the last step)",
                                       "solid pushbacks"))
              and "boundary particles    300" in o and o.count("time step ") == 1, f"info --set solver={solver}:\n{o}")
    mass = float(re.search(r"particle mass ([0-9.e+-]+) kg", out).group(1))
    check(abs(mass / (1000 * 0.00142875 ** 2) - 1) < 0.05, f"particle mass {mass} ~ rho0 dx^2")
    # bench with another solver, for a simulated time: its steps, wall time and iteration counts
    import json
    out, _ = run_ok("bench", "--dim", 2, "--particles", 1000, "--solver", "dfsph", "--sim-time", 0.02, "--threads", 1,
                    "--json")
    r = json.loads(out)[0]
    check(r["solver"] == "dfsph" and r["steps"] > 0 and r["sim_time_s"] == 0.02 and r["wall_time_s"] > 0
          and r["solver_diagnostics"]["mean_density_iterations"] >= 1, f"bench --solver dfsph: {r}")
    # a simulated time shorter than a step times one step (it timed none: "inf ms/step", nulls in --json)
    out, _ = run_ok("bench", "--dim", 2, "--particles", 1000, "--sim-time", 1e-30, "--threads", 1, "--json")
    r = json.loads(out)[0]
    check(r["steps"] == 1 and r["ms_per_step"] is not None and r["ms_per_step"] > 0, f"bench --sim-time 1e-30: {r}")
    # fewer than 100 particles is a usage error (1 passed the check, then failed on the walls' width)
    rc, out, err = sphkit("bench", "--dim", 2, "--particles", 1, "--steps", 1)
    check(rc == 2 and "--particles" in err and "100" in err, f"bench --particles 1: exit {rc}, {err}")
    rc, out, err = sphkit("bench", "--dim", 2, "--particles", 1000, "--solver", "nope", "--steps", 1)
    check(rc == 2 and '"wcsph"' in err and '"dfsph"' in err and '"pbf"' in err and "nope" in err,
          f"bench --solver nope should exit 2 naming the solvers, got {rc}: {err}")
    # info --params lists the defaults: a scene given with it was ignored without a word
    rc, out, err = sphkit("info", "--params", SCENES / "dam_break_2d.json")
    check(rc == 2 and "takes no scene" in err and not out, f"info --params SCENE: exit {rc}, {err}")
    # an unknown command is named, with the known ones (it read "A subcommand is required")
    rc, out, err = sphkit("frobnicate")
    check(rc == 2 and "unknown command 'frobnicate'; the commands are run, info, validate, bench" in err,
          f"sphkit frobnicate: exit {rc}, {err}")
    # --format: none takes no other format, and no item is empty (none,vtk and vtk, wrote VTK;
    # an empty value kept the scene's formats)
    for value in ("none,vtk", "vtk,", "", "vtk,,csv"):
        rc, out, err = sphkit("run", "--format", value, "--max-steps", 1, "--out", tmp / "fmt", "--quiet")
        check(rc == 2 and "--format" in err and not (tmp / "fmt").exists(), f"--format {value!r}: exit {rc}, {err}")
    for args, what in [(["frobnicate"], ""), (["run", "--threads", "0"], "threads"), (["run", "--bogus"], "bogus"),
                       (["run", "--end-time", "abc"], "end-time"), ([], "")]:
        rc, out, err = sphkit(*args)
        check(rc == 2, f"sphkit {args} should exit 2 (usage), got {rc}: {err}")
        check(what in (out + err), f"sphkit {args}: message should name {what!r}: {err}")
    # a value out of an option's range: the rule and the value, in one short line
    for args, text in [(["run", "--fps", "-1"], "--fps: must be >= 0, got -1"),
                       (["run", "--end-time", "0"], "--end-time: must be > 0, got 0"),
                       (["run", "--max-steps", "0"], "--max-steps: must be > 0, got 0")]:
        rc, out, err = sphkit(*args)
        check(rc == 2 and text in err and len(err) < 200, f"sphkit {args}: exit 2 with {text!r}, got {rc}: {err}")


def test_broken_scenes(tmp):
    expected = {}
    for line in (BROKEN / "expected.txt").read_text().splitlines():
        if line and not line.startswith("#"):
            name, text = line.split("\t", 1)
            expected.setdefault(name, []).append(text)
    files = sorted(p.name for p in BROKEN.glob("*.json"))
    check(len(files) >= 15, f"at least 15 broken scenes, found {len(files)}")
    check(set(files) == set(expected), f"every broken scene has an expected message: {set(files) ^ set(expected)}")
    for name in files:
        for sub in ("info", "run"):
            extra = ["--out", tmp / "never"] if sub == "run" else []
            rc, out, err = sphkit(sub, BROKEN / name, *extra, cwd=tmp)
            check(rc == 2, f"{sub} {name}: exit {rc} (want 2)\n{err}")
            for text in expected[name]:
                check(text in err, f"{sub} {name}: stderr lacks {text!r}:\n{err}")
    check(not (tmp / "never").exists(), "a refused scene writes nothing")
    # a missing file and a folder instead of a file
    for sub in ("info", "run"):
        rc, _, err = sphkit(sub, tmp / "no_such_scene.json")
        check(rc == 2 and "no such scene file" in err, f"{sub} missing file: {rc} {err}")
        rc, _, err = sphkit(sub, tmp)
        check(rc == 2 and "is a folder" in err, f"{sub} folder: {rc} {err}")
    # --set problems name the path too
    rc, _, err = sphkit("run", SCENES / "dam_break_2d.json", "--set", "wcsph.stifness=2e5")
    check(rc == 2 and "/wcsph/stifness: unknown key" in err, f"--set unknown key: {rc} {err}")
    rc, _, err = sphkit("run", "--set", "fluids.0.spacing=-0.01")
    check(rc == 2 and "/fluids/0/spacing: must be > 0, got -0.01" in err, f"--set bad value: {rc} {err}")
    rc, _, err = sphkit("run", SCENES / "dam_break_2d.json", "--set", "solver=pbf", "--set", "pbf.max_iterations=0")
    check(rc == 2 and "/pbf/max_iterations: must be >= 1, got 0" in err, f"--set bad pbf value: {rc} {err}")
    # an unreadable checkpoint is bad input too
    (tmp / "garbage.sphc").write_bytes(b"not a checkpoint at all")
    rc, _, err = sphkit("run", "--resume", tmp / "garbage.sphc", "--format", "none")
    check(rc == 2 and "not a sphkit checkpoint" in err, f"garbage checkpoint: {rc} {err}")


def test_every_scene_runs(tmp):
    scenes = sorted(SCENES.glob("*.json"))
    names = {p.stem for p in scenes}
    want = {"dam_break_2d", "dam_break_3d", "double_dam_break_3d", "drop_into_pool_2d", "drop_into_pool_3d",
            "hydrostatic_2d", "hydrostatic_3d", "fountain_3d"}
    check(want <= names, f"scenes/ lacks {want - names}")
    for p in scenes:
        out, _ = run_ok("info", p)
        check("validation            ok" in out, f"info {p.name}:\n{out}")
        out, _ = run_ok("run", p, "--max-steps", 3, "--format", "none", "--json", "--quiet", cwd=tmp)
        s = json.loads(out)
        for key in ("particles", "steps", "sim_time", "wall_time_s", "particle_steps_per_s", "max_density_error_pct",
                    "output_dir"):
            check(key in s, f"{p.name}: JSON summary lacks {key}")
        check(s["steps"] == 3 and s["particles"] > 0 and s["sim_time"] > 0, f"{p.name}: {s}")
        check(s["output_dir"] is None, f"{p.name}: --format none writes nothing: {s}")
    check(not (tmp / "out").exists(), "--format none created no folder")
    # the scenes' generated assets are what their scripts write (scripts/make_glass_mesh.py checks
    # the glass it writes: closed, wound outwards, its volume)
    proc = subprocess.run([sys.executable, str(SCENES.parent / "scripts" / "make_glass_mesh.py"), "--out",
                           str(tmp / "glass.obj")], capture_output=True, text=True)
    check(proc.returncode == 0, f"make_glass_mesh.py: {proc.stderr}")
    check((tmp / "glass.obj").read_bytes() == (SCENES / "assets" / "glass.obj").read_bytes(),
          "scenes/assets/glass.obj is what scripts/make_glass_mesh.py writes")
    # any scene runs with another solver from the command line (README, "Position-based fluids")
    out, _ = run_ok("run", SCENES / "dam_break_2d.json", "--set", "solver=pbf", "--set", "wcsph=null", "--max-steps", 3,
                    "--format", "none", "--json", "--quiet", cwd=tmp)
    s = json.loads(out)
    check(s["solver"] == "pbf" and s["steps"] == 3 and "mean_iterations" in s["solver_diagnostics"], f"pbf: {s}")


def test_round_trip(tmp):
    import meshio
    import numpy as np

    out_dir = tmp / "rt"
    out, _ = run_ok("run", SCENES / "drop_into_pool_3d.json", "--end-time", 0.01, "--fps", 200, "--format", "vtk,ply,csv",
                    "--checkpoint-every", 1, "--out", out_dir, "--json", "--quiet")
    s = json.loads(out)
    n = s["particles"]
    check(n == 12800 + 925, f"particles {n}")  # the pool's 40 x 40 x 8 lattice + the sphere
    frames = sorted(out_dir.glob("frame_*.vtu"))
    check(len(frames) == 3, f"frames at t = 0, 0.005, 0.01: {frames}")
    # the .pvd series lists them with their times
    pvd = ET.parse(out_dir / "drop_into_pool_3d.pvd").getroot()
    sets = pvd.findall("./Collection/DataSet")
    check([d.get("file") for d in sets] == [f.name for f in frames], "pvd files")
    check(np.allclose([float(d.get("timestep")) for d in sets], [0, 0.005, 0.01]), "pvd times")

    state = read_checkpoint(out_dir / "checkpoint_final.sphc")  # the simulator's own state at the end
    check(state["n"] == n and abs(state["time"] - 0.01) < 1e-9, f"checkpoint {state['n']} {state['time']}")
    last = frames[-1].stem
    vtu = meshio.read(out_dir / f"{last}.vtu")
    ply = meshio.read(out_dir / f"{last}.ply")
    rows = read_csv(out_dir / f"{last}.csv")
    check(len(vtu.points) == len(ply.points) == len(rows) == n, "counts agree")
    check(vtu.cells[0].type == "vertex" and len(vtu.cells[0].data) == n, "one vertex cell per particle")
    ids = state["id"]
    order = {int(i): k for k, i in enumerate(ids)}
    f32 = np.float32
    for name, pts, vel, rho, p, pid in [
        ("vtu", vtu.points, vtu.point_data["velocity"], vtu.point_data["density"], vtu.point_data["pressure"],
         vtu.point_data["id"]),
        ("ply", ply.points, np.stack([ply.point_data[k] for k in ("vx", "vy", "vz")], 1), ply.point_data["density"],
         ply.point_data["pressure"], ply.point_data["id"]),
        ("csv", np.array([[f32(r["x"]), f32(r["y"]), f32(r["z"])] for r in rows]),
         np.array([[f32(r["vx"]), f32(r["vy"]), f32(r["vz"])] for r in rows]),
         np.array([f32(r["density"]) for r in rows]), np.array([f32(r["pressure"]) for r in rows]),
         np.array([int(r["id"]) for r in rows])),
    ]:
        idx = np.array([order[int(i)] for i in pid])
        check(len(set(idx)) == n, f"{name}: every id once")
        # bit-for-bit the simulator's float32 values (CSV has 9 significant digits: exact)
        check(np.array_equal(np.asarray(pts, f32), state["position"][idx]), f"{name}: positions")
        check(np.array_equal(np.asarray(vel, f32), state["velocity"][idx]), f"{name}: velocities")
        check(np.array_equal(np.asarray(rho, f32), state["density"][idx]), f"{name}: densities")
        check(np.array_equal(np.asarray(p, f32), state["pressure"][idx]), f"{name}: pressures")
    rho = state["density"]
    check(np.all(rho > 0) and abs(np.median(rho) - 1000) < 20 and np.all(state["pressure"] >= 0),
          f"plausible densities ({rho.min()} .. {rho.max()}, median {np.median(rho)}) and pressures")

    # frame 0 holds the initial lattice, computed here independently: the pool's particles at
    # (k + 1/2) dx on a 40 x 40 x 8 lattice, the sphere's at centre + k dx within the radius
    v0 = meshio.read(frames[0])
    dx = f32(0.01)
    pool = sorted((float((f32(i) + f32(0.5)) * dx), float((f32(j) + f32(0.5)) * dx), float((f32(k) + f32(0.5)) * dx))
                  for k in range(8) for j in range(40) for i in range(40))
    ball = sorted((float(f32(0.2) + f32(i) * dx), float(f32(0.2) + f32(j) * dx), float(f32(0.25) + f32(k) * dx))
                  for i in range(-6, 7) for j in range(-6, 7) for k in range(-6, 7)
                  if (i * i + j * j + k * k) * 1e-4 <= 0.06 ** 2 * (1 + 1e-5))
    got = sorted(map(tuple, np.asarray(v0.points, dtype=float)))
    check(len(got) == len(pool) + len(ball), f"frame 0 count {len(got)} vs {len(pool)} + {len(ball)}")
    check(np.allclose(sorted(pool + ball), got, atol=1e-6, rtol=0), "frame 0 positions are the lattice")
    v0v = np.asarray(v0.point_data["velocity"])
    check(np.sum(np.isclose(v0v[:, 2], -1.0)) == len(ball), "the sphere starts at -1 m/s, the pool at rest")


def test_splashsurf(tmp):
    exe = shutil.which("splashsurf") or str(Path.home() / ".cargo/bin/splashsurf")
    if not os.access(exe, os.X_OK):
        if not (shutil.which("cargo") or (Path.home() / ".cargo/bin/cargo").exists()):
            print("SKIPPED: cargo (Rust) is not installed, so splashsurf could not be installed; install Rust "
                  "(https://rustup.rs) and run tests/cli/setup_tools.sh", file=sys.stderr)
        else:
            print("SKIPPED: splashsurf is not installed although cargo is: tests/cli/setup_tools.sh failed "
                  "(see the cli_setup_tools test output)", file=sys.stderr)
        return SKIP
    out_dir = tmp / "ss"
    run_ok("run", SCENES / "dam_break_3d.json", "--end-time", 0.001, "--format", "ply", "--fps", 0, "--out", out_dir, "--quiet")
    plys = sorted(out_dir.glob("frame_*.ply"))
    check(len(plys) == 1, f"one PLY frame: {plys}")
    mesh = tmp / "mesh.obj"
    # particle radius: half the spacing (8 mm)
    p = subprocess.run([exe, "reconstruct", str(plys[0]), "-r=0.004", "-l=2", "-c=0.5", "-t=0.6", "-o", str(mesh), "-q"],
                       capture_output=True, text=True, timeout=300)
    check(p.returncode == 0, f"splashsurf failed ({p.returncode}):\n{p.stdout}\n{p.stderr}")
    lines = mesh.read_text().splitlines()
    verts = [l for l in lines if l.startswith("v ")]
    faces = [l for l in lines if l.startswith("f ")]
    check(len(verts) > 1000 and len(faces) > 1000, f"mesh has {len(verts)} vertices, {len(faces)} faces")
    # the surface wraps the water column 0.1 x 0.2 x 0.2 m
    xs = [float(v.split()[1]) for v in verts]
    zs = [float(v.split()[3]) for v in verts]
    check(max(xs) > 0.09 and max(xs) < 0.13 and max(zs) > 0.18 and max(zs) < 0.23, f"mesh extent x {max(xs)}, z {max(zs)}")


def test_resume_bitwise(tmp):
    a, b = tmp / "a", tmp / "b"
    common = ["--end-time", 0.02, "--fps", 100, "--format", "csv", "--quiet"]
    run_ok("run", *common, "--checkpoint-every", 0.01, "--out", a)
    ckpt = a / "checkpoint_000001.sphc"
    check(ckpt.exists(), f"checkpoint written: {sorted(os.listdir(a))}")
    mid = read_checkpoint(ckpt)
    check(0.01 <= mid["time"] < 0.0125 and mid["steps"] > 0, f"checkpoint at t = {mid['time']}")
    run_ok("run", *common, "--checkpoint-every", 0.01, "--resume", ckpt, "--out", b)
    for name in ("frame_000002.csv", "checkpoint_final.sphc"):
        check((a / name).read_bytes() == (b / name).read_bytes(), f"{name}: resumed run differs from the uninterrupted one")
    check(not (b / "frame_000000.csv").exists(), "a resumed run does not rewrite the frames before its checkpoint")
    # an interval too short for the checkpoint count (1e-22 s): one every step, not none (its count overflowed)
    d = tmp / "d"
    run_ok("run", "--end-time", 0.002, "--format", "none", "--checkpoint-every", 1e-22, "--max-steps", 4, "--out", d,
           "--quiet")
    periodic = [f for f in os.listdir(d) if f.startswith("checkpoint_") and f != "checkpoint_final.sphc"]
    check(len(periodic) >= 3, f"a checkpoint a step at --checkpoint-every 1e-22: {sorted(os.listdir(d))}")
    # a run resumed to a later end time, into its own folder: the first run's end (0.015 s, off
    # the 100 fps grid) was its frame 2; the resumed run writes the grid's frame 2 (0.02 s) over it,
    # and the .pvd lists each file at the time the file holds (it listed the old file at 0.02 s)
    import meshio
    e = tmp / "e"
    run_ok("run", "--end-time", 0.015, "--fps", 100, "--format", "vtk", "--quiet", "--checkpoint-every", 0.01,
           "--out", e)
    out, _ = run_ok("run", "--end-time", 0.03, "--fps", 100, "--format", "vtk", "--quiet", "--json", "--resume",
                    e / "checkpoint_final.sphc", "--out", e)
    check(json.loads(out)["frames"] == 2, f"frames 0.02 and 0.03 s written after the resume: {out}")
    listed = [(float(d.get("timestep")), d.get("file")) for d in ET.parse(e / "dam_break_2d.pvd").iter("DataSet")]
    check([t for t, _ in listed] == [0, 0.01, 0.02, 0.03], f"the resumed series: {listed}")
    for t, f in listed:
        held = float(meshio.read(e / f).field_data["TimeValue"].ravel()[0])
        check(abs(held - t) < 1e-9, f"{f}: listed at t = {t}, holds t = {held}")
    # resumed into a new folder: the .pvd lists the frames this run wrote, each once, at the
    # time its file holds (it listed frame k once per later frame: n (n + 1) / 2 entries)
    f = tmp / "f"
    run_ok("run", "--end-time", 0.05, "--fps", 100, "--format", "vtk", "--quiet", "--resume",
           e / "checkpoint_000001.sphc", "--out", f)
    listed = [(float(d.get("timestep")), d.get("file")) for d in ET.parse(f / "dam_break_2d.pvd").iter("DataSet")]
    check([t for t, _ in listed] == [0.02, 0.03, 0.04, 0.05], f"the series resumed into a new folder: {listed}")
    for t, name in listed:
        held = float(meshio.read(f / name).field_data["TimeValue"].ravel()[0])
        check(abs(held - t) < 1e-9, f"{name}: listed at t = {t}, holds t = {held}")
    # a resume into that folder at another frame rate would list its frames at the wrong times
    # and overwrite them: refused, naming both rates
    before = {n: (f / n).read_bytes() for n in os.listdir(f)}
    rc, _, err = sphkit("run", "--end-time", 0.08, "--fps", 30, "--format", "vtk", "--quiet", "--resume",
                        e / "checkpoint_final.sphc", "--out", f)
    check(rc == 2 and "at 100 frames per simulated second" in err and "--fps 100" in err, f"another fps: {rc} {err}")
    check({n: (f / n).read_bytes() for n in os.listdir(f)} == before, "the refused resume changed the folder")
    # and the same run without checkpoints at all
    c = tmp / "c"
    run_ok("run", *common, "--out", c)
    check((a / "frame_000002.csv").read_bytes() == (c / "frame_000002.csv").read_bytes(), "checkpoints change nothing")
    # corrupt and truncated checkpoints are refused with a clear message
    data = bytearray(ckpt.read_bytes())
    data[len(data) // 2] ^= 0xFF
    (tmp / "flipped.sphc").write_bytes(bytes(data))
    (tmp / "short.sphc").write_bytes(ckpt.read_bytes()[: len(data) // 3])
    for f, text in [("flipped.sphc", "checksum"), ("short.sphc", "truncated")]:
        rc, _, err = sphkit("run", *common, "--resume", tmp / f, "--out", tmp / "x")
        check(rc == 2 and text in err and "cannot resume" in err, f"{f}: {rc} {err}")
    rc, _, err = sphkit("run", *common, "--resume", ckpt, "--set", "wcsph.alpha=0.3", "--out", tmp / "y")
    check(rc == 2 and "different scene" in err, f"resume with other physics: {rc} {err}")
    rc, _, err = sphkit("run", SCENES / "hydrostatic_3d.json", "--resume", ckpt, "--out", tmp / "z")
    check(rc == 2 and "2D, the scene 3D" in err, f"resume into another dimension: {rc} {err}")


def test_resume_manifest(tmp):
    """The manifest of an MPI checkpoint (docs/mpi.md): the serial build reads every rank's file
    into one set. A serial checkpoint is such a file, so a one-rank manifest of it resumes exactly
    as the file does (the MPI tests resume real 2- and 3-rank checkpoints in this build)."""
    a, b = tmp / "a", tmp / "b"
    common = ["--end-time", 0.02, "--fps", 100, "--format", "csv", "--quiet", "--set", "numerics.reorder_interval=0"]
    run_ok("run", *common, "--checkpoint-every", 0.01, "--out", a)
    mid = read_checkpoint(a / "checkpoint_000001.sphc")
    good = {"format": "sphkit MPI checkpoint", "version": 1, "scene": "dam_break_2d", "dimension": 2, "ranks": 1,
            "time": mid["time"], "step": mid["steps"], "particles": int(mid["n"]),
            "files": [{"file": "checkpoint_000001.sphc", "particles": int(mid["n"])}]}
    (a / "manifest.json").write_text(json.dumps(good))
    run_ok("run", *common, "--resume", a / "manifest.json", "--out", b)
    check((a / "frame_000002.csv").read_bytes() == (b / "frame_000002.csv").read_bytes(),
          "frame 2, resumed from the manifest, differs from the uninterrupted run's")
    check(not (b / "frame_000001.csv").exists(), "a resumed run does not rewrite the frames before its checkpoint")
    # what is wrong is named with its JSON path or the file, exit 2
    for what, change, text in [("no time", {"time": None}, "corrupt manifest (/time: missing)"),
                               ("another step", {"step": mid["steps"] + 1}, "the manifest says step"),
                               ("another count", {"particles": int(mid["n"]) + 1}, "the manifest says"),
                               ("two ranks, one file", {"ranks": 2}, "/files: not a list of 2 files"),
                               ("a path", {"files": [{"file": "../x.sphc", "particles": 1}]}, "/files/0/file"),
                               ("not a manifest", {"format": "x"}, "/format")]:
        bad = {k: v for k, v in {**good, **change}.items() if v is not None}
        (a / "bad.json").write_text(json.dumps(bad))
        rc, _, err = sphkit("run", *common, "--resume", a / "bad.json", "--out", tmp / "x", "--force")
        check(rc == 2 and "cannot resume" in err and text in err, f"manifest with {what}: {rc} {err}")


def test_fountain_count(tmp):
    out_dir = tmp / "f"
    out, _ = run_ok("run", SCENES / "fountain_3d.json", "--set", "emitters.0.stop=0.25", "--end-time", 0.7, "--fps", 20,
                    "--format", "csv", "--out", out_dir, "--json", "--quiet")
    s = json.loads(out)
    frames = [read_csv(out_dir / f"frame_{k:06d}.csv") for k in range(15)]
    counts = [len(f) for f in frames]
    # 12 particles a layer, a layer every spacing / speed = 0.005 s while t < 0.25: at a frame
    # time t = k / 20 the layers t_j = j / 200 < t have left, 120 k particles. Ids are handed out
    # in order and never reused, so max id + 1 counts every particle emitted so far, whether or
    # not the drain has removed it since (the newest layer is still at the nozzle).
    for k in range(1, 7):
        want = 12 * min(10 * k, 50)
        emitted = max(int(r["id"]) for r in frames[k]) + 1
        check(emitted == want, f"frame {k} (t = {k / 20}): {emitted} particles emitted, want {want}")
        check(counts[k] <= want, f"frame {k}: {counts[k]} particles > {want} emitted")
    check(counts[:5] == [0, 120, 240, 360, 480], f"nothing reaches the drain before t = 0.2 s: {counts}")
    check(counts[-1] < max(counts) - 200, f"the drain removes particles after the emitter stops: {counts}")
    check(all(b <= a for a, b in zip(counts[6:], counts[7:])), f"no particle appears after the stop: {counts}")
    check(s["particles_emitted"] == 600 and s["particles"] == 600 - s["particles_removed"] == counts[-1],
          f"summary bookkeeping: {s}, last frame {counts[-1]}")


def test_divergence(tmp):
    out_dir = tmp / "d"
    probe = '{"interval": 0.01, "points": [{"name": "p", "type": "pressure", "position": [0.2, 0.1]}]}'
    rc, out, err = sphkit("run", SCENES / "hydrostatic_2d.json", "--set", "time.fixed_dt=0.01", "--fps", 100, "--out", out_dir,
                          "--set", f"probes={probe}", "--quiet")
    check(rc == 3, f"a fixed step 50 x too large diverges: exit {rc}\n{err}")
    check("diverged at t =" in err and "step" in err, f"the message says when: {err}")
    # the probe's rows up to the divergence are kept with the frames: one every 0.01 s before it
    t_div = float(err.split("diverged at t = ")[1].split(" ")[0])
    rows = read_csv(out_dir / "probes.csv") if (out_dir / "probes.csv").exists() else []
    check(len(rows) >= 1 and all(0 < float(r["t"]) <= t_div for r in rows)
          and len(rows) == round(max(float(r["t"]) for r in rows) / 0.01), f"probes.csv up to t = {t_div}: {rows}")
    import meshio
    frames = sorted(out_dir.glob("frame_*.vtu"))
    check(len(frames) >= 1, "frames before the blow-up are kept")
    for f in frames:
        check(len(meshio.read(f).points) == 1600, f"{f.name} is intact")
    check(not list(out_dir.glob("*.tmp.*")), "no temporary files left")


def test_interrupt_and_output_folder(tmp):
    # Ctrl-C: finishes the step, writes a checkpoint, exits 130; the checkpoint resumes
    p = subprocess.Popen([SPHKIT, "run", "--end-time", "5", "--format", "none", "--out", str(tmp / "i"), "--quiet"],
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    time.sleep(2.0)
    p.send_signal(signal.SIGINT)
    out, err = p.communicate(timeout=60)
    check(p.returncode == 130, f"Ctrl-C exits 130, got {p.returncode}: {err}")
    check((tmp / "i" / "interrupted.sphc").exists() and "--resume" in err, f"checkpoint on Ctrl-C: {err}")
    t = read_checkpoint(tmp / "i" / "interrupted.sphc")["time"]
    # the printed command continues this run: its --out, --set, --end-time and --fps (it named
    # the scene and the checkpoint alone, so a run with --set could not resume with it)
    j = tmp / "j"
    p = subprocess.Popen([SPHKIT, "run", SCENES / "dam_break_2d.json", "--end-time", "5", "--fps", "7", "--format", "csv",
                          "--out", str(j), "--set", "wcsph.alpha=0.05", "--quiet"],
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    time.sleep(2.0)
    p.send_signal(signal.SIGTERM)  # as `timeout` and batch schedulers stop a run: like Ctrl-C
    out, err = p.communicate(timeout=60)
    check(p.returncode == 130 and (j / "interrupted.sphc").exists(), f"SIGTERM: exit 130 and a checkpoint: {p.returncode} {err}")
    command = shlex.split(err.split("continue with: ")[1].strip())
    check(command[:2] == ["sphkit", "run"] and "--set" in command and "--fps" in command, f"continue with: {command}")
    out, _ = run_ok(*command[1:], "--max-steps", 3, "--json")
    check(json.loads(out)["output_dir"] == str(j), f"the printed command resumes into {j}: {out}")
    out, _ = run_ok("run", "--end-time", 5, "--format", "none", "--resume", tmp / "i" / "interrupted.sphc", "--max-steps", 3,
                    "--out", tmp / "i", "--json", "--quiet")
    check(json.loads(out)["sim_time"] > t, "resumed after the interruption")
    # the folder the --format none run made for its checkpoint says whose it is, and a resume that
    # writes frames may use it (it was "not empty: files sphkit did not write")
    check(json.loads((tmp / "i" / "sphkit_run.json").read_text())["scene"] == "dam_break_2d", "marker of the interrupt")
    out, _ = run_ok("run", "--end-time", 5, "--format", "csv", "--resume", tmp / "i" / "interrupted.sphc",
                    "--max-steps", 3, "--out", tmp / "i", "--json", "--quiet")
    check(json.loads(out)["output_dir"] == str(tmp / "i"), f"resumed with frames into the checkpoint's folder: {out}")
    # so may a checkpoint copied into an empty folder, which has no marker
    (tmp / "copy").mkdir()
    shutil.copy(tmp / "i" / "interrupted.sphc", tmp / "copy" / "interrupted.sphc")
    run_ok("run", "--end-time", 5, "--format", "csv", "--resume", tmp / "copy" / "interrupted.sphc", "--max-steps", 3,
           "--out", tmp / "copy", "--quiet")
    # but not into a folder of sphkit's files without a marker when not resuming, and the message says what is there
    (tmp / "copy" / "sphkit_run.json").unlink()
    rc, _, err = sphkit("run", "--max-steps", 1, "--out", tmp / "copy", "--quiet")
    check(rc == 2 and "sphkit's files but no sphkit_run.json" in err, f"no marker, no resume: {rc} {err}")
    # resuming to an end the checkpoint has already passed would run nothing: exit 2, saying so
    rc, _, err = sphkit("run", "--end-time", t / 2, "--format", "none", "--resume", tmp / "i" / "interrupted.sphc",
                        "--out", tmp / "i", "--quiet")
    check(rc == 2 and "nothing to resume" in err, f"resume past --end-time: exit 2, got {rc}: {err}")

    # the default output folder: two default runs in a row both work (make run twice)
    for _ in range(2):
        out, _ = run_ok("run", "--end-time", 0.01, "--quiet", cwd=tmp)
        check("out/dam_break_2d" in out, f"default output folder in the summary: {out}")
    check(len(list((tmp / "out" / "dam_break_2d").glob("frame_*.vtu"))) == 2, "frames at t = 0 and at the end, 0.01 s")
    # so do two runs of a scene that names its own output.folder (the second needed --force)
    for _ in range(2):
        run_ok("run", "--end-time", 0.01, "--set", f"output.folder=\"{tmp / 'own'}\"", "--quiet")
    check(len(list((tmp / "own").glob("frame_*.vtu"))) == 2, "the scene's own folder, run twice")
    # another scene into that folder, or an explicit --out there, needs --force
    rc, _, err = sphkit("run", SCENES / "hydrostatic_2d.json", "--max-steps", 1, "--out", tmp / "out" / "dam_break_2d", "--quiet")
    check(rc == 2 and "not empty" in err and "dam_break_2d" in err, f"foreign run: {rc} {err}")
    # a folder with someone else's files
    other = tmp / "other"
    other.mkdir()
    (other / "notes.txt").write_text("keep me")
    rc, _, err = sphkit("run", "--max-steps", 1, "--out", other, "--quiet")
    check(rc == 2 and "not empty" in err and "--force" in err, f"non-empty folder: {rc} {err}")
    run_ok("run", "--max-steps", 1, "--out", other, "--force", "--quiet")
    check((other / "notes.txt").read_text() == "keep me" and (other / "frame_000000.vtu").exists(), "--force keeps others' files")
    (tmp / "afile").write_text("x")
    rc, _, err = sphkit("run", "--max-steps", 1, "--out", tmp / "afile", "--quiet")
    check(rc == 2 and "not a folder" in err, f"--out names a file: {rc} {err}")
    # a folder inside a file is bad input too, for each command with an output folder, before it
    # runs anything (run exited 1 "cannot create", validate 1 with a raw "filesystem error" after
    # its first case had run, render 1 the same)
    inside = tmp / "afile" / "sub"
    for args in (["run", "--max-steps", 1, "--out", inside, "--quiet"], ["validate", "poiseuille", "--out", inside],
                 ["validate", "poiseuille", "--out", tmp / "v", "--report", inside]) + (
                     (["render", "--out", inside, "--end-time", 0, "--no-video", "--quiet"],) if has_viewer() else ()):
        rc, out, err = sphkit(*args)
        check(rc == 2 and f"{tmp / 'afile'} is a file, not a folder" in err and "running" not in out,
              f"{args[0]} --out inside a file: {rc} {err}")
    check(not (tmp / "v").exists(), "validate made no folder before refusing its --report")


def read_vtp(path):
    """The binary arrays of a VTK PolyData file as written by sphkit (UInt64 header, base64)."""
    import base64
    import numpy as np
    types = {"Float32": np.float32, "Float64": np.float64, "Int32": np.int32, "Int64": np.int64}
    out = {}
    for a in ET.parse(path).getroot().iter("DataArray"):
        raw = base64.b64decode(a.text.strip())
        data = np.frombuffer(raw[8:8 + int(np.frombuffer(raw[:8], np.uint64)[0])], types[a.get("type")])
        comps = int(a.get("NumberOfComponents", "1"))
        out[a.get("Name")] = data.reshape(-1, comps) if comps > 1 else data
    return out


def test_solid_forces(tmp):
    # a scene with a solid writes solid_forces.csv beside its frames: a row per solid and frame
    # after t = 0, finite, and the wedge in the dam break's path is pushed downstream and down
    out_dir = tmp / "o"
    run_ok("run", SCENES / "dam_break_obstacle_2d.json", "--end-time", 0.3, "--fps", 20, "--format", "csv",
           "--out", out_dir, "--quiet")
    rows = read_csv(out_dir / "solid_forces.csv")
    check(list(rows[0]) == ["t", "solid", "fx", "fy", "tz"], f"solid_forces.csv header: {list(rows[0])}")
    check([round(float(r["t"]), 6) for r in rows] == [round(0.05 * k, 6) for k in range(1, 7)],
          f"one row per frame after t = 0: {[r['t'] for r in rows]}")
    vals = [float(r[k]) for r in rows for k in ("fx", "fy", "tz")]
    check(all(v == v and abs(v) < 1e30 for v in vals), "finite loads")
    late = rows[-1]
    check(float(late["fx"]) > 0 and float(late["fy"]) < 0, f"the surge pushes the wedge downstream and down: {late}")
    # the text summary counts the fluid dropped inside solids, as --json does (a block's particles
    # that start inside the wedge: the scene's fluid is moved into it by --set)
    inside = ["--set", "fluids.0.max=[0.25,0.1143]", "--max-steps", 1, "--format", "none", "--quiet"]
    out, _ = run_ok("run", SCENES / "dam_break_obstacle_2d.json", *inside)
    dropped = json.loads(run_ok("run", SCENES / "dam_break_obstacle_2d.json", *inside, "--json")[0])["particles_dropped_in_solids"]
    check(dropped > 0 and f"dropped in solids     {dropped} " in out, f"{dropped} dropped, summary:\n{out}")
    # --format none writes no files, checkpoints or not: no probes.csv or solid_forces.csv beside them
    run_ok("run", SCENES / "wave_maker_2d.json", "--end-time", 0.02, "--format", "none", "--checkpoint-every", 0.01,
           "--out", tmp / "fn", "--quiet")
    check((tmp / "fn" / "checkpoint_final.sphc").exists() and not (tmp / "fn" / "probes.csv").exists()
          and not (tmp / "fn" / "solid_forces.csv").exists(), f"--format none: {sorted(os.listdir(tmp / 'fn'))}")
    # a moving solid's pose follows from the time: a resume is bitwise (the wave maker, coarse)
    coarse = ["--set", "particle_spacing=0.02", "--set", "kernel.support_radius=0.04", "--set", "fluids.0.spacing=0.02",
              "--end-time", 0.3, "--fps", 10, "--format", "csv", "--quiet"]
    # checkpoints every 0.05 s: checkpoint 1 lies halfway through the first frame interval
    run_ok("run", SCENES / "wave_maker_2d.json", *coarse, "--out", tmp / "wa", "--checkpoint-every", 0.05)
    run_ok("run", SCENES / "wave_maker_2d.json", *coarse, "--out", tmp / "wb", "--checkpoint-every", 0.05, "--resume",
           tmp / "wa" / "checkpoint_000001.sphc")
    check((tmp / "wa" / "frame_000003.csv").read_bytes() == (tmp / "wb" / "frame_000003.csv").read_bytes(),
          "a resume with a moving solid is bitwise")
    # the checkpoint carries the rows so far and the interval under way: the resumed run's
    # solid_forces.csv and probes.csv are the uninterrupted run's, byte for byte, from t = 0 (before,
    # they started at the resume, and their first row averaged 0.05-0.1 s only, labelled 0.1)
    full, resumed = read_csv(tmp / "wa" / "solid_forces.csv"), read_csv(tmp / "wb" / "solid_forces.csv")
    check([round(float(r["t"]), 6) for r in resumed] == [0.1, 0.2, 0.3], f"the resumed run's rows: {resumed}")
    for name in ("solid_forces.csv", "probes.csv"):
        check((tmp / "wa" / name).read_bytes() == (tmp / "wb" / name).read_bytes(),
              f"{name} of the resumed run is the uninterrupted run's: {full} / {resumed}")
    # the solids beside the frames: solids_NNNNNN.vtu (read back with meshio), part 1 of the .pvd;
    # the paddle where its motion puts it, x(t) = 0.03 sin(2 pi t), moving at its velocity
    import math
    import meshio
    run_ok("run", SCENES / "wave_maker_2d.json", *coarse[:6], "--end-time", 0.2, "--fps", 10, "--format", "vtk",
           "--out", tmp / "wv", "--quiet")
    a, b = meshio.read(tmp / "wv" / "solids_000000.vtu"), meshio.read(tmp / "wv" / "solids_000002.vtu")
    shift = b.points[:, 0] - a.points[:, 0]
    check(abs(shift.min() - 0.03 * math.sin(0.4 * math.pi)) < 1e-5 and abs(shift.max() - shift.min()) < 1e-6,
          f"the paddle moved {shift.min()}..{shift.max()}")
    v = b.point_data["velocity"][:, 0]
    check(abs(v.min() - 0.06 * math.pi * math.cos(0.4 * math.pi)) < 1e-5, f"the paddle's velocity {v.min()}")
    check(set(b.point_data) >= {"pressure", "solid"} and b.point_data["pressure"].max() > 0, f"{list(b.point_data)}")
    pvd = ET.parse(tmp / "wv" / "wave_maker_2d.pvd").getroot()
    parts = [(d.get("part"), d.get("file")) for d in pvd.iter("DataSet")]
    check(("1", "solids_000002.vtu") in parts and ("0", "frame_000002.vtu") in parts, f"pvd parts: {parts}")
    # and their surfaces, part 2: one file per frame when a solid moves, the paddle's box (4 corners,
    # 4 segments) moved by the same shift
    sa, sb = read_vtp(tmp / "wv" / "solid_surfaces_000000.vtp"), read_vtp(tmp / "wv" / "solid_surfaces_000002.vtp")
    check(len(sb["Points"]) == 4 and len(sb["connectivity"]) == 8, f"the paddle's outline: {sb}")
    moved = sb["Points"][:, 0] - sa["Points"][:, 0]
    check(abs(moved.min() - 0.03 * math.sin(0.4 * math.pi)) < 1e-5 and abs(moved.max() - moved.min()) < 1e-6,
          f"the outline moved {moved}")
    check(("2", "solid_surfaces_000002.vtp") in parts, f"pvd parts: {parts}")
    # a static solid: one file that every frame lists, the wedge's corners as the scene gives them
    run_ok("run", SCENES / "dam_break_obstacle_2d.json", "--end-time", 0.1, "--fps", 20, "--format", "vtk",
           "--out", tmp / "ov", "--quiet")
    wedge = read_vtp(tmp / "ov" / "solid_surfaces.vtp")
    spec = json.loads((SCENES / "dam_break_obstacle_2d.json").read_text())["solids"][0]
    corners = sorted(tuple(round(float(c), 5) for c in q[:2]) for q in wedge["Points"])
    check(corners == sorted(tuple(round(float(c), 5) for c in q) for q in spec["points"]) and "translation" not in spec,
          f"the wedge's outline {corners} against the scene's {spec['points']}")
    parts = [(d.get("part"), d.get("file")) for d in ET.parse(tmp / "ov" / "dam_break_obstacle_2d.pvd").getroot().iter("DataSet")]
    check([f for p, f in parts if p == "2"] == ["solid_surfaces.vtp"] * 3, f"pvd parts: {parts}")
    check(not list((tmp / "ov").glob("solid_surfaces_*")), "a static surface is written once")
    # info lists each solid's boundary particles; one solid: all of them
    out, _ = run_ok("info", SCENES / "dam_break_obstacle_2d.json")
    total = [l for l in out.splitlines() if l.startswith("boundary particles")]
    per = [l for l in out.splitlines() if l.startswith("solid 0   boundary")]
    check(len(total) == 1 and len(per) == 1 and total[0].split()[2] == per[0].split()[3],
          f"info's boundary particles: {total} {per}")
    # a scene with solids run twice into its default folder (make run twice): the solids' files
    # (solid_surfaces*.vtp too) are sphkit's, so the second run replaces the first run's, a
    # moving solid's surface of a frame the second run does not reach included
    twice = tmp / "twice"
    twice.mkdir()
    for scene, sets in (("wave_maker_2d", coarse[:6]), ("dam_break_obstacle_2d", [])):
        for end in (0.1, 0.05):
            run_ok("run", SCENES / f"{scene}.json", *sets, "--end-time", end, "--fps", 20, "--format", "vtk", "--quiet",
                   cwd=twice)
        folder = twice / "out" / scene
        check((folder / "frame_000001.vtu").exists() and not (folder / "frame_000002.vtu").exists(),
              f"{scene} run twice: {sorted(p.name for p in folder.iterdir())}")
    check(not (twice / "out" / "wave_maker_2d" / "solid_surfaces_000002.vtp").exists() and
          (twice / "out" / "wave_maker_2d" / "solid_surfaces_000001.vtp").exists(), "the first run's surfaces went")
    # --format none writes nothing, solids or not
    out, _ = run_ok("run", SCENES / "dam_break_obstacle_2d.json", "--max-steps", 3, "--format", "none", "--json",
                    "--quiet", cwd=tmp)
    check(json.loads(out)["output_dir"] is None and not (tmp / "out").exists(), "--format none: no folder")


TESTS = {
    "SolidForces": test_solid_forces,
    "VersionHelpUsage": test_version_help_usage,
    "BrokenScenes": test_broken_scenes,
    "EveryScene": test_every_scene_runs,
    "RoundTrip": test_round_trip,
    "Splashsurf": test_splashsurf,
    "ResumeBitwise": test_resume_bitwise,
    "ResumeManifest": test_resume_manifest,
    "FountainCount": test_fountain_count,
    "Divergence": test_divergence,
    "InterruptAndOutputFolder": test_interrupt_and_output_folder,
}


def main():
    global SPHKIT
    ap = argparse.ArgumentParser()
    ap.add_argument("--sphkit", required=True)
    ap.add_argument("tests", nargs="*", default=list(TESTS))
    a = ap.parse_args()
    SPHKIT = str(Path(a.sphkit).resolve())
    rc = 0
    for name in a.tests:
        with tempfile.TemporaryDirectory(prefix=f"sphkit_{name}_") as d:
            t0 = time.time()
            try:
                r = TESTS[name](Path(d))
                if r == SKIP:
                    print(f"{name}: SKIPPED", file=sys.stderr)
                    rc = rc or SKIP
                    continue
                print(f"{name}: ok ({time.time() - t0:.1f} s)")
            except Failure as e:
                print(f"{name}: FAILED: {e}", file=sys.stderr)
                rc = 1
    return rc


if __name__ == "__main__":
    sys.exit(main())
