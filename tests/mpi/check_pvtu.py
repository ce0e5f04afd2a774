#!/usr/bin/env python3
"""check_pvtu.py SERIAL_DIR MPI_DIR RANKS  (label mpi, from compare_serial.sh; docs/mpi.md)

Every frame_NNNNNN.vtu of the serial run against frame_NNNNNN.pvtu of the MPI run on RANKS
ranks: the .pvtu lists one piece per rank (frame_NNNNNN.rankRRRR.vtu) and declares the pieces'
point arrays (name, type, components) in their order; each piece lists its particles by id; the
pieces together hold every particle once, and their point arrays and positions, put in id order,
are byte for byte the serial frame's; the pieces carry the serial frame's time. The MPI run's
.pvd lists the .pvtu files where the serial one lists the .vtu files.
"""
import base64
import pathlib
import re
import struct
import sys
import xml.etree.ElementTree as ET

SIZES = {"Float32": 4, "Float64": 8, "UInt64": 8, "Int64": 8, "UInt8": 1, "Int32": 4}


def fail(msg):
    print("FAIL: " + msg)
    sys.exit(1)


def decode(a):
    raw = base64.b64decode(a.text.strip())
    size = struct.unpack("<Q", raw[:8])[0]
    return raw[8 : 8 + size]


def read_vtu(path):
    """(time, n, {name: (type, components, bytes)}) of the point arrays and the points."""
    root = ET.parse(path).getroot()
    grid = root.find("UnstructuredGrid")
    time = struct.unpack("<d", decode(grid.find("FieldData/DataArray")))[0]
    piece = grid.find("Piece")
    n = int(piece.get("NumberOfPoints"))
    arrays = {}
    for a in list(piece.find("PointData")) + list(piece.find("Points")):
        arrays[a.get("Name")] = (a.get("type"), int(a.get("NumberOfComponents", "1")), decode(a))
    return time, n, arrays


def main():
    serial, mpi, ranks = pathlib.Path(sys.argv[1]), pathlib.Path(sys.argv[2]), int(sys.argv[3])
    frames = sorted(serial.glob("frame_*.vtu"))
    if len(frames) < 3:
        fail(f"only {len(frames)} serial .vtu frames")
    particles = 0
    for f in frames:
        pvtu = mpi / (f.stem + ".pvtu")
        if not pvtu.is_file():
            fail(f"{pvtu.name} missing from the MPI run")
        if (mpi / f.name).exists():
            fail(f"the MPI run wrote {f.name} beside {pvtu.name}")
        grid = ET.parse(pvtu).getroot().find("PUnstructuredGrid")
        sources = [p.get("Source") for p in grid.findall("Piece")]
        want = [f"{f.stem}.rank{r:04d}.vtu" for r in range(ranks)]
        if sources != want:
            fail(f"{pvtu.name} lists {sources}, want {want}")
        declared = [(a.get("Name"), a.get("type"), int(a.get("NumberOfComponents", "1")))
                    for a in list(grid.find("PPointData")) + list(grid.find("PPoints"))]
        t0, n0, ref = read_vtu(f)
        if [(k, v[0], v[1]) for k, v in ref.items()] != declared:
            fail(f"{pvtu.name} declares {declared}, the serial frame has {[(k, v[0], v[1]) for k, v in ref.items()]}")
        # every particle of every piece: (id, {name: its bytes})
        records = []
        for s in sources:
            t, n, arrays = read_vtu(mpi / s)
            if t != t0:
                fail(f"{s}: time {t!r}, the serial frame's {t0!r}")
            if [(k, v[0], v[1]) for k, v in arrays.items()] != declared:
                fail(f"{s}: arrays differ from the .pvtu's")
            ids = struct.unpack(f"<{n}Q", arrays["id"][2])
            if list(ids) != sorted(ids):
                fail(f"{s}: particles not in id order")
            for i in range(n):
                rec = {}
                for name, (typ, comps, data) in arrays.items():
                    w = SIZES[typ] * comps
                    rec[name] = data[i * w : (i + 1) * w]
                records.append((ids[i], rec))
        records.sort(key=lambda r: r[0])
        if len(records) != n0 or len({r[0] for r in records}) != n0:
            fail(f"{pvtu.name}: the pieces hold {len(records)} particles ({len({r[0] for r in records})} ids), "
                 f"the serial frame {n0}")
        for name, (_, _, data) in ref.items():
            if b"".join(r[1][name] for r in records) != data:
                fail(f"{pvtu.name}: {name} differs from {f.name}")
        particles = n0
    pvd_serial = next(serial.glob("*.pvd")).read_text()
    pvd_mpi = next(mpi.glob("*.pvd")).read_text()
    # the same series, the frames as .pvtu (the solids' files are the serial ones)
    if re.sub(r"(frame_\d+)\.vtu\"", r'\1.pvtu"', pvd_serial) != pvd_mpi:
        fail("the MPI run's .pvd is not the serial one with .pvtu frames")
    print(f"{len(frames)} .pvtu frames of {ranks} pieces ({particles} particles) equal the serial .vtu frames")


if __name__ == "__main__":
    main()
