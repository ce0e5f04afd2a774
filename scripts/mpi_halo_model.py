#!/usr/bin/env python3
"""What a decomposed run's halos cost at rank counts this machine cannot run (docs/performance.md,
"Over MPI"). A model, not a measurement: it partitions a cube of N lattice particles the way
Zoltan's RCB does (recursive bisection of the longest side at the particle-count median; a part
of P ranks splits into floor(P/2) and ceil(P/2)), and counts, per rank, exactly:

  owned       the lattice points of its box,
  ghosts      the points of other boxes within the ghost radius h = 2 dx of its box (the
              shipped scenes' support: 2 spacings; Euclidean distance, as the halo test),
  neighbours  the other boxes within h (one message each per halo exchange or refresh).

From these, per step: messages = neighbours x (exchanges + refreshes of that solver per step)
and the bytes a rank receives (a ghost arrives with position, velocity, mass and id: 36 bytes in
3D; a refresh sends 4 bytes a ghost per scalar, 12 per vector). The refreshes per step follow
docs/mpi.md (WCSPH with density summation: density and pressure; DFSPH: the density once, then
kappa and the velocities after every pressure pass, with the mean iterations measured on
scenes/bench_dam_break_3d.json). `--efficiency-loss B` adds a projected parallel efficiency
1 / (1 + B g), g = ghosts / owned of the busiest rank, with B fitted from a measured 2-rank run
(docs/performance.md): it assumes what that run lost grows with the halo fraction alone
(neither network latency nor load imbalance beyond RCB's is modelled).

    python3 scripts/mpi_halo_model.py --particles 1e7 1e8 --ranks 2 64 1024
"""
import argparse
import itertools
import math


def rcb(box, parts):
    """Boxes (lo, hi) in lattice indices, half-open, of an RCB into `parts` parts."""
    if parts == 1:
        return [box]
    lo, hi = box
    axis = max(range(3), key=lambda k: hi[k] - lo[k])
    left = parts // 2
    cut = lo[axis] + round((hi[axis] - lo[axis]) * left / parts)
    a_hi = list(hi)
    a_hi[axis] = cut
    b_lo = list(lo)
    b_lo[axis] = cut
    return rcb((lo, tuple(a_hi)), left) + rcb((tuple(b_lo), hi), parts - left)


def halo(box, block, radius):
    """Lattice points of `block` outside `box` within `radius` (lattice units) of it."""
    lo, hi = box
    r = int(math.floor(radius))
    count = 0
    # per axis: inside (the box's extent), or t = 1..r points beyond either side, within the block
    options = []
    for k in range(3):
        opts = [(0, hi[k] - lo[k])]
        for t in range(1, r + 1):
            n = (lo[k] - t >= block[0][k]) + (hi[k] - 1 + t < block[1][k])
            if n:
                opts.append((t, n))
        options.append(opts)
    for combo in itertools.product(*options):
        if all(t == 0 for t, _ in combo) or sum(t * t for t, _ in combo) > radius * radius:
            continue
        count += math.prod(n for _, n in combo)
    return count


def gap(a, b):
    """Euclidean distance between two boxes' point sets (lattice units)."""
    d2 = 0
    for k in range(3):
        d = max(a[0][k] - (b[1][k] - 1), b[0][k] - (a[1][k] - 1), 0)
        d2 += d * d
    return math.sqrt(d2)


def model(particles, ranks, radius=2.0):
    n = round(particles ** (1 / 3))
    block = ((0, 0, 0), (n, n, n))
    boxes = rcb(block, ranks)
    rows = []
    for b in boxes:
        owned = math.prod(b[1][k] - b[0][k] for k in range(3))
        rows.append((owned, halo(b, block, radius), sum(1 for c in boxes if c is not b and gap(b, c) <= radius)))
    return n**3, rows


SOLVERS = {
    # name: (messages per neighbour per step, bytes per ghost per step)
    "wcsph": (3, 36 + 4 + 4),
    # DFSPH: halo + density + prediction's velocity + per pressure pass kappa and velocity;
    # 2.69 density and 1.54 divergence iterations a step and the two warm starts (bench scene)
    "dfsph": (3 + 2 * (2.69 + 1.54 + 2), 36 + 4 + 12 + 16 * (2.69 + 1.54 + 2)),
}


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--particles", type=float, nargs="+", default=[1e7, 1e8])
    ap.add_argument("--ranks", type=int, nargs="+", default=[2, 64, 1024])
    ap.add_argument("--efficiency-loss", type=float, default=0.0, help="B of the projected efficiency 1 / (1 + B g)")
    a = ap.parse_args()
    print("| particles | ranks | owned per rank | ghosts / owned (busiest, mean) | neighbours (max) |"
          " WCSPH messages, MB received per step (busiest) | DFSPH messages, MB per step |"
          + (" projected efficiency |" if a.efficiency_loss else ""))
    print("|---|---|---|---|---|---|---|" + ("---|" if a.efficiency_loss else ""))
    for p in a.particles:
        for r in a.ranks:
            total, rows = model(int(p), r)
            owned = [o for o, _, _ in rows]
            ratio = [g / o for o, g, _ in rows]
            busiest = max(range(len(rows)), key=lambda i: rows[i][1])
            gb, nb = rows[busiest][1], max(x for _, _, x in rows)
            cells = [f"{total:.3g}", str(r), f"{min(owned):,} - {max(owned):,}",
                     f"{max(ratio):.3f}, {sum(ratio) / len(ratio):.3f}", str(nb)]
            for s in ("wcsph", "dfsph"):
                m, b = SOLVERS[s]
                cells.append(f"{m * nb:.0f}, {b * gb / 1e6:.2f}")
            if a.efficiency_loss:
                cells.append(f"{1 / (1 + a.efficiency_loss * max(ratio)):.2f}")
            print("| " + " | ".join(cells) + " |")


if __name__ == "__main__":
    main()
