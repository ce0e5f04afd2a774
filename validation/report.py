#!/usr/bin/env python3
"""Turns the results of `sphkit validate` (summary.json and the CSVs beside it) into
docs/validation/report.md with one plot per case.

    .venv/bin/python validation/report.py --in out/validation --out docs/validation

Reference data: validation/data/ (copies of the published tables, provenance in their headers).

A run of some of the cases updates their sections and keeps the others: the results of every case
reported so far are kept in docs/validation/summary.json beside the report (with the command, commit
and date of the run each came from, shown in its section), and the plots of the cases not run stay
as they are. Sections written before summary.json existed are kept verbatim from report.md.
--replace reports only the cases of this run.

The commit is git's HEAD (marked dirty when the solver or the cases have uncommitted changes) and the
date the one in summary.json. To render a run's results again with new text, name what they came
from: SPH_COMMIT=abc1234 (and, for a summary.json older than its "date" key, SPH_DATE="2026-12-24
16:03 UTC").
"""
import argparse
import datetime
import json
import math
import os
import subprocess
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
DATA = os.path.join(HERE, "data")


def load_csv(path):
    """Columns of a CSV whose leading lines starting with '#' are comments, as a dict of arrays."""
    with open(path) as f:
        lines = [l for l in f if not l.startswith("#") and l.strip()]
    names = lines[0].strip().split(",")
    rows = [l.rstrip("\n").split(",") for l in lines[1:]]
    cols = {}
    for i, n in enumerate(names):
        vals = []
        for r in rows:
            try:
                vals.append(float(r[i]) if i < len(r) and r[i] != "" else math.nan)
            except ValueError:
                vals.append(r[i])
        cols[n] = np.array(vals) if all(isinstance(v, float) for v in vals) else vals
    return cols


def fmt(v, unit=""):
    if v is None or (isinstance(v, float) and math.isnan(v)):
        return "n/a"
    a = abs(v)
    s = f"{v:.3g}" if a >= 1e-3 or a == 0 else f"{v:.2e}"
    return s + (f" {unit}" if unit and unit not in ("",) else "")


def metric_table(case, keys=None):
    runs = case["runs"]
    if not runs:
        return ""
    keys = keys or [m["key"] for m in runs[0]["metrics"]]
    head = "| metric | " + " | ".join(r["label"] for r in runs) + " | what |\n"
    head += "|---|" + "---|" * len(runs) + "---|\n"
    rows = []
    for k in keys:
        cells, what = [], ""
        for r in runs:
            m = next((m for m in r["metrics"] if m["key"] == k), None)
            cells.append(fmt(m["value"], m["unit"]) if m else "")
            what = what or (m["what"] if m else "")
        what = what.replace("|", "\\|")  # |x| inside a table cell
        rows.append(f"| `{k}` | " + " | ".join(cells) + f" | {what} |")
    return head + "\n".join(rows) + "\n"


def cost_table(case):
    s = "| run | particles | dx (m) | c0 (m/s) | steps | wall time (s) |\n|---|---|---|---|---|---|\n"
    for r in case["runs"]:
        # an incompressible solver (dfsph, pbf) has no sound speed: "-"
        c0 = "-" if r.get("sound_speed") is None else f"{r['sound_speed']:.3g}"
        s += (f"| {r['label']} | {r['particles']} | {r['spacing']:.4g} | {c0} | {r['steps']} | "
              f"{r['wall_time_s']:.1f} |\n")
    return s


def metric(case, label_index, key):
    r = case["runs"][label_index]
    m = next((m for m in r["metrics"] if m["key"] == key), None)
    return m["value"] if m else math.nan


# ------------------------------------------------------------------------------------------------



def finish_figure(fig, axes, outdir, name, legend_size=8, grid="major"):
    """Grid and legend on every axis, then the figure saved as outdir/name (dpi 110) and closed;
    returns name."""
    for a in axes:
        a.grid(alpha=0.3, which=grid)
        a.legend(fontsize=legend_size)
    return save_figure(fig, outdir, name)


def save_figure(fig, outdir, name):
    fig.tight_layout()
    fig.savefig(os.path.join(outdir, name), dpi=110)
    plt.close(fig)
    return name

def plot_dam_break(case, indir, outdir):
    mm = load_csv(os.path.join(DATA, "martin_moyce_1952_n2eq2_surge_front_table2.csv"))
    ko = load_csv(os.path.join(DATA, "koshizuka_oka_1996_front_dualsphysics.csv"))
    mps = load_csv(os.path.join(DATA, "koshizuka_oka_1996_mps_pysph.csv"))
    h6 = load_csv(os.path.join(DATA, "martin_moyce_1952_n2eq2_residual_height_table6.csv"))
    fig, ax = plt.subplots(1, 2, figsize=(11, 4.2))
    for r in case["runs"]:
        d = load_csv(os.path.join(indir, "dam_break", r["csv"][0]))
        ax[0].plot(d["T"], d["Z"], label=f"sphkit {r['label']}")
        ax[1].plot(d["tau"], d["H"], label=f"sphkit {r['label']}")
    ax[0].plot(mm["T"], mm["Z"], "ko", mfc="none", label="Martin & Moyce 1952, Table 2")
    ax[0].plot(ko["T"], ko["Z"], "k^", mfc="none", ms=5, label="M&M as re-plotted by Koshizuka & Oka 1996")
    ax[0].plot(mps["T"], mps["Z"], "k:", label="MPS computation, Koshizuka & Oka 1996")
    if case["runs"]:
        d = load_csv(os.path.join(indir, "dam_break", case["runs"][-1]["csv"][0]))
        ax[0].plot(d["T"] + 0.175, d["Z"], "--", color="0.4", lw=1,
                   label=f"sphkit {case['runs'][-1]['label']}, T + 0.175 (gate release)")
    ax[0].set(xlabel=r"$T = t\sqrt{2g/a}$", ylabel=r"$Z = z/a$", title="surge front", xlim=(0, 4), ylim=(1, 5))
    ax[1].plot(h6["tau"], h6["H"], "ko", mfc="none", label="Martin & Moyce 1952, Table 6")
    ax[1].set(xlabel=r"$\tau = t\sqrt{g/a}$", ylabel=r"$H = h/2a$", title="residual column height at the back wall",
              xlim=(0, 5.5), ylim=(0, 1.05))
    return finish_figure(fig, ax, outdir, "dam_break.png")


def plot_hydrostatic(case, indir, outdir):
    name = case["name"]
    fig, ax = plt.subplots(1, 4, figsize=(17, 4.2))
    last = case["runs"][-1]
    tag = next(c for c in last["csv"] if c.startswith("particles"))
    parts = load_csv(os.path.join(indir, name, tag))
    ax[0].plot(parts["p_over_rho0gH"], parts["y_over_H"], ".", ms=1.5, color="0.6", label=f"particles ({last['label']})")
    for r in case["runs"]:
        prof = load_csv(os.path.join(indir, name, next(c for c in r["csv"] if c.startswith("profile"))))
        ax[0].plot(prof["p_over_rho0gH"], prof["y_over_H"], "-", label=f"layer means {r['label']}")
        ax[1].plot(100 * (prof["p_over_rho0gH"] - prof["p_exact_over_rho0gH"]), prof["y_over_H"], ".-",
                   label=r["label"])
        ts = load_csv(os.path.join(indir, name, next(c for c in r["csv"] if c.startswith("timeseries"))))
        ax[2].semilogy(ts["t"], np.maximum(ts["ke_over_MgH"], 1e-12), label=r["label"])
        if "p_mid_over_exact" in ts:
            ax[3].plot(ts["t"], ts["p_mid_over_exact"], label=r["label"])
        pl = next((c for c in r["csv"] if c.startswith("probe_line")), None)
        if pl:
            line = load_csv(os.path.join(indir, name, pl))
            ax[1].plot(100 * (line["p_over_rho0gH"] - line["p_exact_over_rho0gH"]), line["y_over_H"], ":",
                       label=f"probe on the centre line {r['label']}")
    y = np.linspace(0, 1, 50)
    ax[0].plot(1 - y, y, "k--", label=r"$\rho_0 g (H - y)$")
    ax[0].set(xlabel=r"$p / \rho_0 g H$", ylabel=r"$y / H$", title="pressure at the end")
    ax[1].axvline(0, color="k", lw=0.8)
    ax[1].set(xlabel=r"$(p - \rho_0 g (H-y)) / \rho_0 g H$  [%]", ylabel=r"$y / H$", title="deviation from the exact profile", xlim=(-10, 10))
    ax[2].set(xlabel="t (s)", ylabel=r"kinetic energy / $M g H$", title="kinetic energy")
    ax[3].axhline(1, color="k", lw=0.8)
    ax[3].set(xlabel="t (s)", ylabel=r"$p / \rho_0 g (H - y)$", title="pressure sensor at half depth")
    return finish_figure(fig, ax, outdir, f"{name}.png")


def plot_lobovsky(case, indir, outdir):
    pe = load_csv(os.path.join(DATA, "lobovsky2014_H300_pressure_event5.csv"))
    we = load_csv(os.path.join(DATA, "lobovsky2014_H300_water_levels.csv"))
    fig, ax = plt.subplots(2, 3, figsize=(14, 7))
    ax = ax.ravel()
    runs = [(r, load_csv(os.path.join(indir, "lobovsky", r["csv"][0]))) for r in case["runs"]]
    for k, (col, title) in enumerate([("p_sensor1", "sensor 1 (y = 3 mm)"), ("p_sensor3", "sensor 3 (y = 30 mm)")]):
        ax[k].plot(pe["T"], pe[col], color="0.5", lw=0.7, label="Lobovsky et al. 2014 (event 5)")
        for r, d in runs:
            ax[k].plot(d["T"], d["p1" if k == 0 else "p3"], label=f"sphkit {r['label']}")
        ax[k].set(xlabel=r"$t\sqrt{g/H}$", ylabel=r"$p / \rho g H$", title="wall pressure, " + title, xlim=(0, 8))
    gauges = [("h_H1_2", "h1", "H1 (x = 0.300 m)"), ("h_H2_3", "h2", "H2 (x = 0.865 m)"),
              ("h_H3_3", "h3", "H3 (x = 1.114 m)"), ("h_H4_4", "h4", "H4 (x = 1.3625 m)")]
    for k, (col, sim, title) in enumerate(gauges):
        a = ax[2 + k]
        a.plot(we["T"], we[col], color="0.5", lw=0.9, label="Lobovsky et al. 2014")
        for r, d in runs:
            a.plot(d["T"], d[sim], label=f"sphkit {r['label']}")
        a.set(xlabel=r"$t\sqrt{g/H}$", ylabel=r"$h / H$", title="water height, gauge " + title, xlim=(0, 8))
    return finish_figure(fig, ax, outdir, "lobovsky.png", legend_size=7)


def plot_spheric_test2(case, indir, outdir):
    e = load_csv(os.path.join(DATA, "spheric_test2_kleefsman2005_exp_full.csv"))
    fig, ax = plt.subplots(2, 4, figsize=(18, 7.5))
    ax = ax.ravel()
    runs = [(r, load_csv(os.path.join(indir, "spheric_test2", r["csv"][0]))) for r in case["runs"]]
    for k, (col, sim, title) in enumerate([("P1_Pa", "P1", "P1 (box face, z = 0.021 m)"),
                                           ("P3_Pa", "P3", "P3 (box face, z = 0.101 m)"),
                                           ("P5_Pa", "P5", "P5 (box top, x = 0.8035 m)"),
                                           ("P7_Pa", "P7", "P7 (box top, x = 0.7235 m)")]):
        # the experiment drawn over the runs, so that it stays visible
        ax[k].plot(e["time_s"], e[col] / 1000, color="k", lw=0.8, zorder=5, label="Kleefsman et al. 2005")
        for r, d in runs:
            ax[k].plot(d["t"], d[sim] / 1000, lw=0.9, label=f"sphkit {r['label']}")
        ax[k].set(xlabel="t (s)", ylabel="p (kPa)", title="pressure " + title, xlim=(0, 6))
    gauges = [("H1_x0496_m", "H1", "H1 (x = 0.496 m)"), ("H2_x0992_m", "H2", "H2 (x = 0.992 m)"),
              ("H3_x1488_m", "H3", "H3 (x = 1.488 m)"), ("H4_x2638_m", "H4", "H4 (x = 2.638 m)")]
    for k, (col, sim, title) in enumerate(gauges):
        a = ax[4 + k]
        a.plot(e["time_s"], e[col], color="k", lw=1.0, zorder=5, label="Kleefsman et al. 2005")
        for r, d in runs:
            a.plot(d["t"], d[sim], lw=0.9, label=f"sphkit {r['label']}")
        a.set(xlabel="t (s)", ylabel="h (m)", title="water height, gauge " + title, xlim=(0, 6))
    return finish_figure(fig, ax, outdir, "spheric_test2.png", legend_size=7)


def poiseuille_series(eta, s, terms=200):
    """u/u_max of the start-up series (the header of analytic_poiseuille_startup_morris1997.csv)."""
    u = 4 * eta * (1 - eta)
    if s is None or not math.isfinite(s):
        return u
    for n in range(terms):
        k = 2 * n + 1
        u = u - 32 / (math.pi ** 3 * k ** 3) * np.sin(k * math.pi * eta) * math.exp(-k * k * math.pi ** 2 * s)
    return u


def plot_poiseuille(case, indir, outdir):
    fig, ax = plt.subplots(1, 3, figsize=(16, 4.6))
    runs = case["runs"]
    last = runs[-1]
    prof = load_csv(os.path.join(indir, "poiseuille", next(c for c in last["csv"] if c.startswith("profiles"))))
    times = sorted(float(k[len("u_s"):]) for k in prof if k.startswith("u_s"))
    every = max(1, len(prof["eta"]) // 40)  # markers: at most about 40 per profile
    eta = np.linspace(0, 1, 201)
    colors = plt.cm.viridis(np.linspace(0, 0.9, len(times) + 1))
    for c, s in zip(colors, times):
        key = f"u_s{s:g}"
        ax[0].plot(eta, poiseuille_series(eta, s), "-", color=c, lw=1)
        ax[0].plot(prof["eta"][::every], prof[key][::every], "o", color=c, ms=3.5, mfc="none", label=f"s = {s:g}")
    ax[0].plot(eta, poiseuille_series(eta, None), "-", color=colors[-1], lw=1)
    ax[0].plot(prof["eta"][::every], prof["u_end"][::every], "s", color=colors[-1], ms=3, mfc="none",
               label="end (s = 1) / steady")
    ax[0].plot([], [], "k-", lw=1, label="series (Morris et al. 1997)")
    ax[0].set(xlabel=r"$y / L$", ylabel=r"$u / u_{max}$", title=f"velocity profiles, sphkit {last['label']} (markers)",
              xlim=(0, 1), ylim=(0, 1.32))
    for r in runs:
        cen = load_csv(os.path.join(indir, "poiseuille", next(c for c in r["csv"] if c.startswith("centre"))))
        ax[1].plot(cen["s"], cen["u_centre_over_umax"], "-", label=f"sphkit {r['label']}")
        ax[2].semilogy(cen["s"][1:], 100 * cen["l2"][1:], "-", label=r["label"])
    s = np.linspace(0, 1, 401)
    ax[1].plot(s, [poiseuille_series(0.5, x) for x in s], "k--", lw=1, label="series at y = L/2")
    ax[1].set(xlabel=r"$s = \nu t / L^2$", ylabel=r"$u(L/2) / u_{max}$", title="centre-line velocity (middle layers)")
    ax[2].set(xlabel=r"$s = \nu t / L^2$", ylabel=r"$\|u - u_{exact}\| / \|u_{exact}\|$  [%]", title="L2 error of the profile")
    ax[0].legend(fontsize=7, ncol=3, loc="upper center")
    for a in ax:
        a.grid(alpha=0.3)
    for a in ax[1:]:
        a.legend(fontsize=8)
    return save_figure(fig, outdir, "poiseuille.png")


def plot_taylor_green(case, indir, outdir):
    tg = load_csv(os.path.join(DATA, "analytic_taylor_green_2d_Re100.csv"))
    fig, ax = plt.subplots(1, 3, figsize=(16, 4.6))
    tend = 0
    for r in case["runs"]:
        d = load_csv(os.path.join(indir, "taylor_green", r["csv"][0]))
        tend = max(tend, d["t"][-1])
        l, = ax[0].semilogy(d["t"], d["umax_over_U"], "-", label=f"sphkit {r['label']}: max |v|")
        ax[0].semilogy(d["t"], d["mode_over_U"], ":", color=l.get_color(), label=f"{r['label']}: mode amplitude")
        ax[1].semilogy(d["t"], d["ke_over_ke0"], "-", color=l.get_color(), label=f"sphkit {r['label']}")
        ax[2].plot(d["t"], d["umax_over_U"] / d["exact_umax"], "-", color=l.get_color(), label=f"{r['label']}: max |v|")
        ax[2].plot(d["t"], d["mode_over_U"] / d["exact_umax"], ":", color=l.get_color(), label=f"{r['label']}: mode")
    keep = tg["t"] <= tend + 1e-9
    ax[0].semilogy(tg["t"][keep], tg["umax_over_U"][keep], "ko", mfc="none", ms=4, label=r"exact $e^{bt}$, $b = -8\pi^2/Re$")
    ax[1].semilogy(tg["t"][keep], tg["Ek_over_Ek0"][keep], "ko", mfc="none", ms=4, label=r"exact $e^{2bt}$")
    ax[2].axhline(1, color="k", lw=0.8)
    ax[0].set(xlabel=r"$t U / L$", ylabel=r"$u_{max} / U$", title="maximum velocity")
    ax[1].set(xlabel=r"$t U / L$", ylabel=r"$E_k / E_{k0}$", title="kinetic energy")
    ax[2].set(xlabel=r"$t U / L$", ylabel=r"$u / (U e^{bt})$", title="relative to the exact decay")
    return finish_figure(fig, ax, outdir, "taylor_green.png", legend_size=7, grid="both")


# ------------------------------------------------------------------------------------------------

INTRO = {
    "dam_break": """A water column of width a = 0.05715 m and height 2a (n² = 2) collapses at the left wall of a
dry tank 10a long (`validation/scenes/martin_moyce_2d.json`; the front never reaches the far wall
in the compared window). The surge front is the furthest particle on the bed (within one
support radius h of it) that has at least three neighbours within h, plus half a spacing (the
cell the particle stands for), so Z = 1 at T = 0; the residual height is the water height on
the line x = h (the first line with a full kernel), by the colour-function gauge of
`core/include/sph/scene/probes.hpp`. No gate-release time shift is applied to the
simulation; `front_shift_T` reports the shift that would fit best, as a diagnostic.""",
    "hydrostatic_2d": """A tank 0.2 m wide filled 0.2 m deep, started at hydrostatic pressure
(`validation/scenes/hydrostatic_2d.json`) and run for 3 s. At the end the particles are
binned into layers of height dx; each layer's mean pressure is compared with ρ0 g (H − y) at the
layer's mean height; a least-squares line through the particles gives the profile's slope and bottom value, and the
interpolated pressure on the centre line (`probePressure`) what a sensor would read. Density deviation is measured against the density the equation of state
needs for the exact pressure. Surface flatness: the water height the colour-function gauge
(`probeWaterHeight`) reads every dx along the centre line (`surface_gauge_std`), and the top particle of each
lattice column (`surface_std`, which also counts how the particles are packed under the surface).
Runs labelled "summation" use the specification's density summation without diffusion or shifting
(`--set wcsph.density=summation`); the others the defaults (continuity density, δ-SPH δ = 0.1, particle shifting).""",
    "hydrostatic_3d": """The same in 3D: a 0.1 × 0.1 m tank filled 0.1 m deep
(`validation/scenes/hydrostatic_3d.json`), 3 s.""",
    "lobovsky": """Lobovsky et al. (2014), H = 0.3 m: tank 1.61 m × 0.6 m, column 0.6 m × 0.3 m at the left wall
(`validation/scenes/lobovsky_2d.json`). Pressure is the Shepard-interpolated SPH pressure at the
sensor points on the right wall (`probePressure`), water heights come from the colour-function
gauges (`probeWaterHeight`), sampled every 0.005 in t√(g/H). Single impact peaks scatter
strongly between repetitions of the experiment, so the metrics are the arrival time and the
mean post-impact level (3 ≤ T ≤ 5) at sensor 1, and the RMS deviation of the gauge heights.
Runs labelled "summation" use the specification's density summation without diffusion or shifting; the others the
defaults (continuity density, δ-SPH δ = 0.1, particle shifting).""",
    "poiseuille": """Start-up of plane Poiseuille flow (Morris, Fox & Zhu 1997): plates at y = 0 and y = L = 1 mm,
periodic along x (0.5 mm), ν = 1e-6 m²/s, body force F = 1e-4 m/s² along x switched on at t = 0 on fluid
at rest, so u_max = F L²/(8ν) = 1.25e-5 m/s, Re = 0.0125 and s = νt/L² = t in seconds
(`validation/scenes/poiseuille_2d.json`: no-slip walls by antisymmetric mirror ghosts, cubic spline
with support 2 dx, the default density scheme, α = 0, c0 = 1e-3 m/s = 80 u_max). The particles are binned into
rows of height dx; each row's mean vx is compared with the series solution (the header of
`validation/data/analytic_poiseuille_startup_morris1997.csv`, 200 terms, evaluated at the row's mean
height) at the table's times, and the end state (s = 1) with the steady profile 4η(1 − η). Metric:
the L2 error ‖u − u_exact‖/‖u_exact‖ over the rows.""",
    "spheric_test2": """SPHERIC Test 2 (Kleefsman et al. 2005, the MARIN experiment; `validation/scenes/spheric_test2_3d.json`,
the same as `scenes/spheric_test2_3d.json`): a tank 3.22 × 1 × 1 m, water 1.228 m long, 1 m wide and 0.55 m deep at
the far end, released at t = 0 onto a box 0.161 × 0.403 × 0.161 m standing on the floor (a solid of shape box: its
shell of boundary particles, the wall model of Adami et al. 2012; the tank is the domain's mirror walls). Pressure is
the Shepard-interpolated SPH pressure of the fluid within h of each sensor point (P1-P4 on the box face towards the
water, P5-P8 on its top, y = 0.471 m), water heights come from the colour-function gauges on the centre line
(H1-H4), all sampled every 2 ms; the experiment's file is recorded at about 1 kHz. Metrics: the first impact on the
box (first t with P1 ≥ 1 kPa; goal: within 0.02 s), the mean pressure over 0.5 ≤ t ≤ 1.5 s after the impact (goal
for P1: within 20 %), and the RMS deviation of each water height over the run divided by that gauge's largest
measured height (goal: within 10 %).

Findings (the runs of this section): WCSPH's water heights follow the experiment (H3-H4 within 10 % at every
resolution, H2 7.7 / 8.6 / 11.0 % at 4 / 2.5 / 2 cm; H1 17.4 / 10.4 / 10.6 %, its largest errors at 1-3 s, when
the flow over and around the box reaches the first gauge late: in the runs the box's shadow stays dry until water that
ran up the back wall falls back onto H1, at 1.14-1.15 s at 2.5 and 2 cm (1.07-1.10 s without the edge line below), as a jump to
0.30-0.34 m, where the experiment
rises as a bore from 0.95 s; the streams past the box's sides, 4-5 spacings deep, keep moving outwards and do not
spread into the shadow (a 0.1 m layer released on a dry floor, 4 spacings deep, covers in 0.3 s about 80 % of the
distance it covers at 8 spacings in 3D and 60 % in 2D; in 2D whatever the viscosity, diffusion, shifting or kernel).
A run at 1.25 cm (345,000 particles, to 1.2 s; stepped from Python, not part of this validate) brings H1's first
water to 1.03 s, still water falling onto the gauge (0.29 m at 1.04 s, 0.53 m at 1.10 s, against 0.17-0.20 m
measured), and H2 there reads sheets of the splash up to the tank's lid (1.0 m at 0.84 s): over 0-1.2 s its heights
are farther off than at 2 cm (H1 10.0 against 7.4 points, H2 24 against 6.3, in the normalisation of the 6 s RMS).
Refining alone does not fill the shadow in time, and the gauges, which read the top of the highest water on their
line, read more of the splash the finer it is resolved.
At 2 cm 6.3 points of H2's 11.0 % (added in quadrature over 0-1 s) come from a sheet of the impact's splash that
crosses the gauge's line at 0.54-0.60 s, up to 0.72 m high for 12 ms (the gauge reads the top of the highest water
on its line; the experiment's H2 is 0.08-0.12 m then). The first impact on P1 comes 6-8 ms late and its post-impact
level reads +10 / +19 / +20 %: the goals are met at 2.5 cm except H1 (10.4 %), at 2 cm except H1 and H2. The impact
spike (100-150 kPa against the measured 11 kPa) is acoustic (c0 = 32 m/s), caught by the 2 ms sampling. P4 (z =
0.141 m, 0.5-0.8 dx below the top edge) reads 37 / 22 / 9 % low at 4 / 2.5 / 2 cm (48-58 % without the edge line
below): its support reaches over the edge into the air above. P5-P8 on the top read the fluid within h of the top face, at 4 cm down the lee face too. The box's
faces lie between the lattice's planes (at 2 cm its front face is 0.225 dx from one); the shell's layers are put at
depths dx/2 and 3 dx/2 under each face (scene-format.md, "Walls"), so the fluid meets the box where it is. Along the
box's edges a point nearest to one face is also moved towards the other face's layer where it lies deeper than that
layer (Solid::ontoLayer): before, at 2 cm the columns along the front face's edges stood 0.225 dx back from it and
the fluid pressed into the box there, 14,559 safety-net pushbacks in 6 s. Along each convex edge between two faces
a line of boundary particles a quarter spacing under both faces (Solid::convexEdgePoints, 2026-12-24) holds the
fluid off the edge as the layers hold it off a face: without it the edge line was 0.71 dx from the nearest boundary
particle against 0.5 dx for a face, and the fluid running round the box slipped in there. WCSPH pushbacks in 6 s
at 4 / 2.5 / 2 cm: 0 / 15 / 1 with the edge line, 0 / 58 / 140 without (the heights moved by up to 3 points, H2 at 2
cm 8.0 -> 11.0 % by the splash sheet above; P1's level +8.0 / +18.1 / +17.6 -> +10.2 / +19.3 / +19.6 %). These runs
have WCSPH's short-range repulsion from the boundary particles (`boundary.solid_repulsion`, 0.75 dx), for films on a
solid's floor (the poured glass, glass_3d.json: 1,444 pushbacks in 2 s without it, 63 with it).

The other solvers at 4 and 2.5 cm (runs "dfsph", "pbf"; their wall models for solids in docs/scene-format.md): DFSPH
(static boundary samples carrying the pressure of Adami et al. 2012 extrapolated from the fluid) takes 1,342 / 2,101
steps and 24 / 208 s against WCSPH's 6,563 / 10,957 steps and 86 / 593 s: 3.6 / 2.9 x less wall time (wall times
follow this machine's load: the WCSPH runs, the same bits as at d2dcfa3, took 89 / 523 s then). Since 2026-12-25 each
DFSPH step checks the density its move gives and continues the solve, or takes the step again, where the move
compresses more than the solve predicted (docs/dfsph.md, "The density the move gives"); the runs before it, at
d2dcfa3, took 1,333 / 1,971 steps and 16.7 / 134 s, so the check costs about 30 / 40 % here beyond the machine's
load. Its first impact comes 19 / 14 ms late (goal met), P1's post-impact level reads +29 / +32 % (goal met at
neither; +20 / +34 % before the check; WCSPH +10 / +19 %), the water heights H1-H4 are 19, 27, 18, 9 % / 19, 44, 15,
4 % off (before: 13, 45, 18, 9 % / 21, 44, 27, 4 %), 90 / 696 pushbacks (before: 43 / 1,031), largest compression
10 / 20 % (before: 33 / 33 %). PBF (samples in the density constraint, the solids as collision constraints) takes 1,264 /
1,762 steps and 43 / 383 s, 0 pushbacks; its first impact comes 49 / 29 ms late, P1 reads +115 / +154 % (PBF's
pressure output is the constraint's multiplier per step, not a pressure field), the heights are 19, 35, 36, 11 % /
24, 32, 21, 7 % off. With the edge line (above) DFSPH's and PBF's heights moved by up to 21 points, of the order of
their scatter (below: up to 12.5 points between two runs), and DFSPH's pushbacks at 2.5 cm rose from 597 to 1,031 (at 4 cm
48 -> 43; both before the moved-density check). Those are not at the edges: in a rerun stepped from Python (700 pushbacks), 83 % of them came at 4.2-5.0 s,
and 94 % of the particles found on the box's surface after a pushback lay on its top face away from its edges, where
a thin film of the water sloshing back runs over the box (docs/dfsph.md: DFSPH's pushbacks are on films).
Refining brings neither solver nearer the experiment. Their height errors come from the first 1.5 s, the impact's
splash, which crosses H1 and H2 as a sheet thick enough for the gauges' colour function (in the runs before the edge
change, before 1.5 s H2 read up to 0.7 / 0.94 m with DFSPH, 1.0 m with PBF, 0.23 / 0.22 m with WCSPH; the experiment
at most 0.2 m; RMS over t < 1.5 s / over 1.5-6 s, same normalisation: DFSPH 2.5 cm H1 54 / 8.5 %, H2 73 / 10.8 %, H3
25 / 10.0 %, H4 1.1 / 3.6 %; PBF 2.5 cm H1 33 / 9.7 %, H2 62 / 10.0 %; WCSPH 2.5 cm H1 16 / 7.6 %, H2 3.8 / 10.3 %).
After the splash the three solvers agree with the experiment alike.

How far one run's figures can be trusted (2026-12-24): this validate again with gravity 9.8101 m/s² instead of 9.81
(`--set 'gravity=[0,0,-9.8101]'`, a change of 1e-5 that the flow's chaos after the impact amplifies; the 2 cm run
left out), and the WCSPH and DFSPH runs once more stepped from Python with the frame schedule of `sphkit run` (the
same settings, every step also capped at the scene's frame times: 34-58 more steps in 6 s), each figure as this report's run / the
perturbed run / the Python run (the DFSPH rows: the runs of d2dcfa3, before the moved-density check; with it, this
report's DFSPH runs read 19.3 / 14.0 ms, +29.2 / +32.5 %, 19.0 / 26.9 / 18.0 / 9.0 and 18.9 / 44.4 / 15.3 / 3.9 %,
inside that spread except P1's level at 4 cm, 9 points worse, and H1 and H3 at 2.5 cm, 2-3 points better):

| run | P1 first impact (ms late) | P1 level | H1 / H2 / H3 / H4 RMS (%) |
|---|---|---|---|
| WCSPH 4 cm | 6.6 / 4.8 | +10.2 / +10.4 % | 17.4 / 16.0 / 16.0, 7.7 / 8.0 / 7.6, 8.8 / 7.8 / 8.2, 6.5 / 6.4 / 6.3 |
| WCSPH 2.5 cm | 6.3 / 4.1 | +19.3 / +18.2 % | 10.4 / 10.2 / 10.5, 8.6 / 8.8 / 10.2, 5.9 / 6.0 / 6.8, 5.5 / 5.4 / 5.0 |
| DFSPH 4 cm | 19.2 / 19.5 | +20.2 / +20.8 % | 12.6 / 13.2 / 20.6, 44.9 / 37.2 / 24.4, 18.2 / 10.9 / 20.2, 8.7 / 8.6 / 8.6 |
| DFSPH 2.5 cm | 13.9 / 14.2 | +33.5 / +33.4 % | 21.0 / 26.7 / 25.8, 44.4 / 38.3 / 41.2, 27.3 / 17.7 / 16.9, 4.2 / 4.0 / 4.2 |
| PBF 4 cm | 48.9 / 48.9 | +115 / +116 % | 18.6 / 14.4, 34.6 / 28.6, 36.0 / 23.5, 10.7 / 10.8 |
| PBF 2.5 cm | 28.8 / 28.7 | +154 / +149 % | 24.1 / 18.3, 32.5 / 29.1, 21.1 / 21.0, 6.9 / 7.1 |

The first impact and P1's level hold to 2.2 ms and 5 points. WCSPH's heights hold to 1.6 points (H1 at 2.5 cm reads
10.2-10.5 % in all three: its miss of the goal is not scatter). DFSPH's and PBF's move by up to 20 points (DFSPH's
H2 at 4 cm 24-45 %): each of their heights is one sample of a wide spread, and differences between their runs
smaller than that (between settings, resolutions or commits) say nothing.

What the gauges read (2026-12-24). The heights above are the top of the highest water on each gauge's line. A wire
gauge reads its wetted length instead (the conductance between its wires grows with the length in water), and a sheet
of splash in the air then counts with its thickness, not its height. Which kind MARIN's gauges were is not in the
validation data's description, so the goal stays measured with the top-down reading; the runs also write the
wetted length (columns H1w-H4w, metrics `hK_wetted_rms_pct` in the tables above). Top-down / wetted, RMS in %, this
report's runs:

| run | H1 | H2 | H3 | H4 |
|---|---|---|---|---|
| WCSPH 4 cm | 17.4 / 17.6 | 7.7 / 7.7 | 8.8 / 8.8 | 6.5 / 6.5 |
| WCSPH 2.5 cm | 10.4 / 10.7 | 8.6 / 8.6 | 5.9 / 5.9 | 5.5 / 5.5 |
| WCSPH 2 cm | 10.6 / 11.8 | 11.0 / 9.1 | 5.9 / 5.9 | 5.5 / 5.5 |
| DFSPH 4 cm | 19.0 / 11.7 | 26.9 / 13.6 | 18.0 / 11.0 | 9.0 / 9.0 |
| DFSPH 2.5 cm | 18.9 / 9.8 | 44.4 / 12.9 | 15.3 / 9.5 | 3.9 / 3.9 |
| PBF 4 cm | 18.6 / 14.3 | 34.6 / 13.2 | 36.0 / 15.0 | 10.7 / 10.7 |
| PBF 2.5 cm | 24.1 / 10.2 | 32.5 / 9.1 | 21.1 / 11.9 | 6.9 / 7.0 |

WCSPH's heights hardly depend on the reading, except at 2 cm: there the splash sheet over H2 (above) counts with its
thickness (11.0 -> 9.1 %), and H1 reads 10.6 -> 11.8 % (not looked into). DFSPH's and
PBF's errors are mostly their splash: read as wetted lengths they fall to 4-15 % (from up to 45 %), at 2.5 cm to
within 4.3 (DFSPH) and 6.0 (PBF) points of WCSPH's (DFSPH's H2 over 0-1.5 s, in a run stepped from Python: 40.1 -> 8.9 points). So the
incompressible solvers throw sheets of water higher than the experiment's gauges saw, or MARIN's gauges, if they
were wire gauges, did not read them as height.

With DFSPH at 4 cm (before the edge change) the
metrics scatter under small changes of its settings (`sphkit validate spheric_test2 --set ...`, 2026-12-24):
`dfsph.viscosity` 1e-4 / 1e-3 / 5e-3 m²/s (water's 1e-6 by default; WCSPH's α = 0.02 is about α h c0 / 10 = 5e-3 at
4 cm, h the support, on approaching pairs only) gives P1 +26 / +23 / +12 %, first impact 20 / 21 / 30 ms late, H1 24
/ 28 / 18 %, H2 24 / 19 / 11 %; `time.cfl_factor=0.2` P1 +20 %, H2 46 %; `dfsph.max_density_error=0.01` P1 +32 %, H1
15 %, H2 21 %. The viscosity that calms the splash as WCSPH's does delays the impact past the goal (it acts on shear
near the floor too), so none of these is a default. At both resolutions WCSPH is the most accurate of the three,
DFSPH the fastest.""",
    "taylor_green": """Taylor–Green vortex, periodic [0, 1]², U = L = ρ0 = 1, ν = 0.01 (Re = 100), c0 = 10 U
(`validation/scenes/taylor_green_2d.json`: continuity density with δ-SPH diffusion δ = 0.1, Wendland C2
kernel, α = 0, no background pressure, negative pressures kept, the default particle shifting). The runner sets the analytic velocity
u = −U cos 2πx sin 2πy, v = U sin 2πx cos 2πy on the square lattice and the density of the analytic
pressure p = −(ρU²/4)(cos 4πx + cos 4πy). Exact decay: U e^{bt} with b = −8π²ν/L². Three measures of
the decay: the particle maximum max|v| (what the reference table gives), the kinetic energy
(∝ e^{2bt}) and the amplitude of the Taylor–Green mode (the mass-weighted projection of the particle
velocities onto it, which ignores the velocity noise of a disordered particle arrangement); decay
rates are least-squares fits of their logarithms over 0.1 ≤ t ≤ 1. The support radius h is given in
particle spacings: 4 dx is the usual δ-SPH set-up (Wendland with h/dx = 2), 10 dx the scene's
(chosen before shifting existed, when 4 dx decayed 27-40 % too fast: see the findings).""",
}


def git_commit():
    if os.environ.get("SPH_COMMIT"):
        return os.environ["SPH_COMMIT"]
    try:
        c = subprocess.check_output(["git", "-C", HERE, "rev-parse", "--short", "HEAD"], text=True).strip()
        # uncommitted changes to what the results depend on (the solver, the command, the cases)
        dirty = subprocess.check_output(["git", "-C", os.path.dirname(HERE), "status", "--porcelain", "--", "core",
                                         "apps", "validation/src", "validation/include", "validation/scenes",
                                         "validation/data"], text=True).strip()
        return c + (" (with uncommitted changes)" if dirty else "")
    except Exception:
        return "unknown"


# The order of the sections in the report; cases not listed here follow in the order they come.
CASE_ORDER = ["dam_break", "hydrostatic_2d", "hydrostatic_3d", "lobovsky", "spheric_test2", "poiseuille",
              "taylor_green"]
PLOTTERS = {"dam_break": plot_dam_break, "hydrostatic_2d": plot_hydrostatic, "hydrostatic_3d": plot_hydrostatic,
            "lobovsky": plot_lobovsky, "spheric_test2": plot_spheric_test2, "poiseuille": plot_poiseuille,
            "taylor_green": plot_taylor_green}


def headline(c):
    # cases run with both density schemes: the finest run of each
    if c["name"].startswith("hydrostatic") or c["name"] == "lobovsky":
        plain = configuration_runs(c)
        delta = [r for r in c["runs"] if r not in plain]
        parts = [f"{r['label']}: {run_headline(c, r)}" for r in (plain[-1:] + delta[-1:])]
        return "; ".join(parts)
    if c["name"] == "spheric_test2":
        # the finest WCSPH run (the other solvers' runs are labelled with their name)
        wcsph = [r for r in c["runs"] if "," not in r["label"]]
        return run_headline(c, wcsph[-1]) + "; DFSPH and PBF at 4 and 2.5 cm in the section"
    return run_headline(c, c["runs"][-1])


def finest_label(c):
    # the run the headline reads: for SPHERIC the finest WCSPH run, as in headline()
    if c["name"] == "spheric_test2":
        return [r for r in c["runs"] if "," not in r["label"]][-1]["label"]
    return c["runs"][-1]["label"]


def run_headline(c, r):
    m = {x["key"]: x for x in r["metrics"]}
    if c["name"] == "dam_break":
        return (f"front (no shift): RMS dev {fmt(m['front_rms_dev']['value'])} in Z, max "
                f"{fmt(m['front_max_rel_T25']['value'], '%')} for T ≤ 2.5; with the gate-release shift +0.175: RMS "
                f"{fmt(m['front_gate_rms_rel']['value'], '%')}; against the MPS computation: max "
                f"{fmt(m['front_mps_max_rel']['value'], '%')}; residual height RMS {fmt(m['height_rms_dev']['value'])}, "
                f"max {fmt(m['height_max_dev']['value'])}")
    if c["name"].startswith("hydrostatic"):
        surface = (f"surface std {fmt(m['surface_gauge_std']['value'], 'dx')} (gauges)" if "surface_gauge_std" in m
                   else f"surface std {fmt(m['surface_std']['value'], 'dx')}")
        return (f"profile slope {fmt(m['pressure_fit_slope_dev']['value'], '%')}, bottom value "
                f"{fmt(m['pressure_fit_bottom_dev']['value'], '%')}; pointwise: layers up to "
                f"{fmt(m['pressure_interior_max_rel']['value'], '%')}, sensor up to "
                f"{fmt(m['pressure_probe_max_rel']['value'], '%')}; KE/MgH at end {fmt(m['ke_final']['value'])}; "
                + surface)
    if c["name"] == "lobovsky":
        return (f"sensor 1 arrival {fmt(m['p1_arrival_T']['value'])} (dev {fmt(m['p1_arrival_dev']['value'])}), "
                f"post-impact level dev {fmt(m['p1_post_dev']['value'], '%')}")
    if c["name"] == "spheric_test2":
        return (f"P1 first impact {fmt(m['p1_arrival_t']['value'], 's')} (dev {fmt(m['p1_arrival_dev']['value'], 's')}), "
                f"post-impact level dev {fmt(m['p1_post_dev']['value'], '%')}; water heights RMS "
                + ", ".join(f"H{k} {fmt(m[f'h{k}_rms_pct']['value'], '%')}" for k in range(1, 5))
                # the wetted lengths, in runs since 2026-12-24 (older summaries lack them)
                + ("; wetted lengths " + ", ".join(f"H{k} {fmt(m[f'h{k}_wetted_rms_pct']['value'], '%')}"
                                                    for k in range(1, 5)) if "h1_wetted_rms_pct" in m else "")
                + f"; {fmt(m['solid_pushbacks']['value'])} pushbacks")
    if c["name"] == "poiseuille":
        return (f"profile L2 error at the reference times up to {fmt(m['l2_max']['value'], '%')}, at steady state "
                f"{fmt(m['l2_steady']['value'], '%')}")
    if c["name"] == "taylor_green":
        return (f"decay rate of max |v| {fmt(m['decay_umax_dev']['value'], '%')}, of E_k "
                f"{fmt(m['decay_ke_dev']['value'], '%')}, of the mode {fmt(m['decay_mode_dev']['value'], '%')} "
                f"(relative to b); max |v| within {fmt(m['umax_max_rel']['value'], '%')} of U e^(bt)")
    return ""


def configuration_runs(case):
    """The runs of a case that a configuration's overrides define: all but the ones the runner adds
    with its own density scheme (labelled "summation"; "delta-SPH" in reports before δ-SPH and shifting
    became the defaults), which a configuration overrides anyway."""
    return [r for r in case["runs"] if "delta-SPH" not in r["label"] and "summation" not in r["label"]]


def compare_configurations(configs, outdir, note=""):
    """configurations.md: for each case and each of its runs, the metrics of every
    configuration side by side, then particles, steps and wall time. configs: [(name, indir)],
    each indir a `sphkit validate --out` folder of one configuration (its summary.json)."""
    loaded = []
    for name, indir in configs:
        with open(os.path.join(indir, "summary.json")) as f:
            loaded.append((name, json.load(f)))
    names = [c["name"] for c in loaded[0][1]["cases"]]
    names = [n for n in CASE_ORDER if n in names] + [n for n in names if n not in CASE_ORDER]
    md = ["## Configurations", '<a id="configurations"></a>', ""]
    md.append("Every case run once per configuration, the same resolutions, one configuration after the other "
              "(`scripts/validate-configurations.sh`). A configuration is a set of scene overrides applied to every "
              "case (the runner's extra runs with its own density scheme are left out here: a configuration sets the density scheme "
              "itself):")
    md.append("")
    md.append("| configuration | overrides | command |\n|---|---|---|")
    for name, s in loaded:
        ov = " ".join(f"`{x}`" for x in s.get("overrides", []))
        md.append(f"| **{name}** | {ov} | `{s.get('command', '')}` ({s.get('threads', '?')} threads) |")
    md.append("")
    if note:
        md.append(note)
        md.append("")
    for n in names:
        per = []
        for name, s in loaded:
            c = next((c for c in s["cases"] if c["name"] == n), None)
            per.append((name, c))
        first = next(c for _, c in per if c)
        # every run of the case (each resolution, each support ratio): one table each
        labels = [r["label"] for r in configuration_runs(first)]
        md.append(f"### {first['title']}")
        md.append("")
        for lab in labels:
            runs = []
            for name, c in per:
                r = next((r for r in configuration_runs(c) if r["label"] == lab), None) if c else None
                runs.append((name, r))
            ref = next(r for _, r in runs if r)
            md.append(f"{lab}:")
            md.append("")
            # the report's metric table, one column per configuration (empty where it lacks the run)
            columns = {"runs": [{"label": name, "metrics": r["metrics"] if r else []} for name, r in runs]}
            md.append(metric_table(columns, [m["key"] for m in ref["metrics"]]).rstrip("\n"))
            for key, what in (("particles", "particles"), ("steps", "time steps"),
                              ("wall_time_s", "wall time (s), one configuration after the other")):
                cells = []
                for _, r in runs:
                    v = r[key] if r else None
                    cells.append("" if v is None else (f"{v:.1f}" if key == "wall_time_s" else str(v)))
                md.append(f"| *{key}* | " + " | ".join(cells) + f" | {what} |")
            md.append("")
    text = "\n".join(md) + "\n"
    os.makedirs(outdir, exist_ok=True)
    with open(os.path.join(outdir, "configurations.md"), "w") as f:
        f.write(text)
    print(f"wrote {os.path.join(outdir, 'configurations.md')}")
    return text


def legacy_sections(report_md):
    """The case sections of an earlier report.md (written before summary.json was kept beside it):
    {name: (summary-table row, section text, provenance)}. Lets a run of a subset of the cases keep
    the others' sections, whose CSVs are gone, verbatim."""
    if not os.path.exists(report_md):
        return {}
    with open(report_md) as f:
        lines = f.read().split("\n")
    prov = next((l for l in lines if l.startswith("Produced by ")), "")
    prov = prov.split("; plots and tables")[0].replace("Produced by ", "")
    rows, out = {}, {}
    for l in lines:
        if l.startswith("| [") and "](#" in l:
            rows[l.split("](#")[1].split(")")[0]] = l
    i = 0
    while i < len(lines):
        if lines[i].startswith("## ") and i + 1 < len(lines) and lines[i + 1].startswith('<a id="'):
            name = lines[i + 1].split('"')[1]
            j = i + 1
            while j < len(lines) and not lines[j].startswith("## "):
                j += 1
            body, own = [], prov
            for b in lines[i:j]:
                if b.startswith("*Section from "):  # written by this script: re-added by main()
                    own = b[len("*Section from "):].rstrip("*").rstrip(".")
                elif b.strip() or (body and body[-1].strip()):  # no runs of blank lines
                    body.append(b)
            while body and not body[-1].strip():
                body.pop()
            if name != "configurations":  # written from configurations.md every time
                out[name] = (rows.get(name, ""), "\n".join(body), own)
            i = j
        else:
            i += 1
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--in", dest="indir", default="out/validation")
    ap.add_argument("--out", dest="outdir", default=os.path.join(os.path.dirname(HERE), "docs", "validation"))
    ap.add_argument("--findings", default=os.path.join(HERE, "findings.md"),
                    help="hand-written findings appended to the report")
    ap.add_argument("--replace", action="store_true",
                    help="report only the cases of this run (default: keep the other cases' sections from the "
                         "earlier report, docs/validation/summary.json)")
    ap.add_argument("--compare", nargs="+", metavar="NAME=DIR",
                    help="write OUT/configurations.md from one `sphkit validate --out DIR` folder per configuration "
                         "(the section report.md includes) instead of the report")
    ap.add_argument("--note", help="a paragraph for configurations.md under the list of configurations (how the "
                                   "runs were made, when not one after the other)")
    a = ap.parse_args()
    if a.compare:
        configs = [tuple(x.split("=", 1)) for x in a.compare]
        if any(len(c) != 2 for c in configs):
            ap.error("--compare takes NAME=DIR pairs")
        compare_configurations(configs, a.outdir, a.note or "")
        return 0
    with open(os.path.join(a.indir, "summary.json")) as f:
        summary = json.load(f)
    os.makedirs(a.outdir, exist_ok=True)
    commit = git_commit()
    stamp = datetime.datetime.now(datetime.timezone.utc).strftime('%Y-%m-%d %H:%M UTC')
    # the run's date: its summary's (sphkit validate writes it), else SPH_DATE (a summary of a run
    # from before that, rendered again), else now
    run_date = summary.get("date") or os.environ.get("SPH_DATE") or stamp
    for c in summary["cases"]:
        c["provenance"] = {"command": summary["command"], "threads": summary["threads"], "commit": commit,
                           "date": run_date, "overrides": summary.get("overrides", [])}

    # The cases of this run replace their earlier results; the others are kept: from the merged
    # summary beside the report (summary.json), or, for sections older than that file, verbatim
    # from the earlier report.md.
    merged_path = os.path.join(a.outdir, "summary.json")
    kept, legacy = {}, {}
    if not a.replace:
        if os.path.exists(merged_path):
            with open(merged_path) as f:
                kept = {c["name"]: c for c in json.load(f)["cases"]}
        legacy = legacy_sections(os.path.join(a.outdir, "report.md"))
    fresh = {c["name"] for c in summary["cases"]}
    for c in summary["cases"]:
        kept[c["name"]] = c
        legacy.pop(c["name"], None)
    for n in kept:
        legacy.pop(n, None)
    names = [n for n in CASE_ORDER if n in kept or n in legacy]
    names += [n for n in list(kept) + list(legacy) if n not in names]
    with open(merged_path, "w") as f:
        json.dump({"cases": [kept[n] for n in names if n in kept]}, f, indent=1)
        f.write("\n")

    def provenance_line(n):
        if n in kept:
            p = kept[n]["provenance"]
            wall = sum(r["wall_time_s"] for r in kept[n]["runs"]) / 60
            ov = (", overrides " + ", ".join(f"`{x}`" for x in p["overrides"])) if p.get("overrides") else ""
            return (f"*Section from `{p['command']}` ({p['threads']} threads{ov}) at commit {p['commit']}, {p['date']}; "
                    f"{wall:.1f} minutes of wall time.*")
        return f"*Section from {legacy[n][2]}.*"

    md = ["# sphkit validation report", ""]
    md.append("Produced by `sphkit validate` and `validation/report.py`; each case's section names the run it comes "
              "from (command, commit, date), as a run of some of the cases keeps the other cases' sections. "
              f"Report written {stamp}. Reproduce with `make validate` (high resolution) or "
              "`sphkit validate [CASE ...] --resolution low|high`. The resolutions are chosen so that no single run "
              "takes much more than a few minutes (on a shared machine; wall times in each section's cost table).")
    md.append("")
    md.append("Solver: WCSPH as in the README. The free-surface cases (dam breaks, hydrostatic tanks) use its defaults: "
              "cubic spline, support h = 2 dx, continuity density with δ-SPH diffusion δ = 0.1, particle shifting "
              "(Lind et al. 2012 with the flow's largest speed as the velocity scale, A = 4), linear equation of "
              "state with c0 = 10 √(2 g H_fluid), Monaghan artificial viscosity α = 0.02 plus ν = 1e-6 m²/s, mirror "
              "ghost walls, symplectic Euler, CFL 0.4 (chosen by the configuration comparison below). "
              "The hydrostatic and Lobovsky cases also run with the specification's density summation (no diffusion, "
              "no shifting; runs labelled \"summation\"). "
              "The Poiseuille and Taylor–Green scenes set their own options (periodic axes, no-slip walls, kernel, "
              "density method), listed in their sections; nothing is tuned per resolution.")
    md.append("")
    md.append("## Summary")
    md.append("")
    md.append("| case | finest run | headline |\n|---|---|---|")
    for n in names:
        if n in kept:
            c = kept[n]
            md.append(f"| [{c['title']}](#{n}) | {finest_label(c)} | {headline(c)} |")
        elif legacy[n][0]:
            md.append(legacy[n][0])
    md.append("")
    for n in names:
        if n not in kept:
            text = legacy[n][1].split("\n")
            md += text[:2] + ["", provenance_line(n)] + text[2:] + [""]
            continue
        c = kept[n]
        md.append(f"## {c['title']}")
        md.append(f'<a id="{n}"></a>')
        md.append("")
        md.append(provenance_line(n))
        md.append("")
        md.append(INTRO.get(n, ""))
        md.append("")
        if n in PLOTTERS:
            # a case of this run is plotted from its CSVs; a kept case keeps its earlier plot
            fn = PLOTTERS[n](c, a.indir, a.outdir) if n in fresh else f"{n}.png"
            md.append(f"![{c['title']}]({fn})")
            md.append("")
        md.append(metric_table(c))
        md.append(cost_table(c))
        for note in c.get("notes", []):
            md.append(note)
            md.append("")
    # the configuration comparison (report.py --compare, scripts/validate-configurations.sh), kept
    # beside the report and written into it
    conf = os.path.join(a.outdir, "configurations.md")
    if os.path.exists(conf):
        with open(conf) as f:
            md.append(f.read())
    if os.path.exists(a.findings):
        with open(a.findings) as f:
            md.append(f.read())
    with open(os.path.join(a.outdir, "report.md"), "w") as f:
        f.write("\n".join(md) + "\n")
    print(f"wrote {os.path.join(a.outdir, 'report.md')} and {merged_path}")


if __name__ == "__main__":
    sys.exit(main())
