#!/usr/bin/env python3
"""Writes scenes/assets/glass.obj, the glass of scenes/glass_3d.json: a closed surface of
revolution about z (a tumbler: outer radius R, height H, wall thickness t, bottom thickness b),
the profile turned in `segments` steps, wound outwards. Checks what it writes: every edge shared
by exactly two triangles, opposite ways, and the enclosed volume (divergence theorem) against the
turned polygon's (Pappus: 2 pi x the area-weighted radius of the inscribed profile).

    python3 scripts/make_glass_mesh.py [--out scenes/assets/glass.obj]
"""
import argparse
import math
import os

R, H, T, B = 0.05, 0.12, 0.012, 0.015  # m: outer radius, height, wall, bottom (both at least h of the scene)
SEGMENTS = 48


def profile():
    """(r, z) from the bottom's centre out, up the outside, over the rim, down the inside, to the
    inner bottom's centre (the first and last points on the axis)."""
    return [(0.0, 0.0), (R, 0.0), (R, H), (R - T, H), (R - T, B), (0.0, B)]


def turn(prof, n):
    verts, tris = [], []
    index = {}
    for j, (r, z) in enumerate(prof):
        if r == 0:
            index[j, None] = len(verts)
            verts.append((0.0, 0.0, z))
        else:
            for k in range(n):
                index[j, k] = len(verts)
                a = 2 * math.pi * k / n
                verts.append((r * math.cos(a), r * math.sin(a), z))
    at = lambda j, k: index[j, None] if prof[j][0] == 0 else index[j, k % n]
    for j in range(len(prof) - 1):
        for k in range(n):
            a, b, c, d = at(j, k), at(j, k + 1), at(j + 1, k + 1), at(j + 1, k)
            for tri in ((a, b, c), (a, c, d)):
                if len(set(tri)) == 3:
                    tris.append(tri)
    return verts, tris


def signed_volume(verts, tris):
    v = 0.0
    for a, b, c in tris:
        (ax, ay, az), (bx, by, bz), (cx, cy, cz) = verts[a], verts[b], verts[c]
        v += (ax * (by * cz - bz * cy) - ay * (bx * cz - bz * cx) + az * (bx * cy - by * cx)) / 6
    return v


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    here = os.path.dirname(os.path.abspath(__file__))
    ap.add_argument("--out", default=os.path.join(here, "..", "scenes", "assets", "glass.obj"))
    out = ap.parse_args().out
    prof = profile()
    verts, tris = turn(prof, SEGMENTS)
    vol = signed_volume(verts, tris)
    if vol < 0:  # wound inwards: turn every triangle round
        tris = [(a, c, b) for a, b, c in tris]
        vol = -vol
    # closed and consistently wound: each directed edge once, its reverse once
    directed = {}
    for a, b, c in tris:
        for e in ((a, b), (b, c), (c, a)):
            directed[e] = directed.get(e, 0) + 1
    assert all(v == 1 and directed.get((e[1], e[0])) == 1 for e, v in directed.items()), "not closed"
    # Pappus over the profile polygon inscribed in n sectors: the turned area of each profile
    # segment's trapezoid scales by n sin(2 pi / n) / (2 pi) against the exact solid of revolution
    exact = math.pi * (R * R * H - (R - T) ** 2 * (H - B))
    inscribed = exact * SEGMENTS * math.sin(2 * math.pi / SEGMENTS) / (2 * math.pi)
    assert abs(vol - inscribed) < 1e-9, (vol, inscribed)
    os.makedirs(os.path.dirname(out), exist_ok=True)
    tmp = out + ".tmp"
    with open(tmp, "w") as f:
        f.write(f"# glass of scenes/glass_3d.json, written by scripts/make_glass_mesh.py: R = {R} m, H = {H} m,\n"
                f"# wall {T} m, bottom {B} m, {SEGMENTS} segments; volume {vol:.9g} m^3\n")
        for x, y, z in verts:
            f.write(f"v {x:.9g} {y:.9g} {z:.9g}\n")
        for a, b, c in tris:
            f.write(f"f {a + 1} {b + 1} {c + 1}\n")
    os.replace(tmp, out)
    print(f"{out}: {len(verts)} vertices, {len(tris)} triangles, volume {vol:.6g} m^3")


if __name__ == "__main__":
    main()
