#!/usr/bin/python3
# ctest: mpi.distributed_cells_as_one_rank --cello @CELLO@ --mpirun @MPIRUN@
#   --prms @SOURCE@/prms --output @BINARY@/scene-output/mpi-distributed
# labels: mpi scene
# processors: 2
# run serial
"""Cells distributed over MPI ranks (scenes/cell_distribution.h) give the
run one rank gives.

- The shipped aggregation scene with the fixed central field, 600 s, and a
  packed lattice of 10,000 cells, 50 steps, on 1, 2 and 4 ranks: the
  statistics.csv is equal byte for byte, and so is every cell of every
  frame (its nodes' positions, velocities and forces, its facets, type,
  aggregate and volume), which a multi-rank run writes as one .vtp piece
  per rank under a .pvtp (the pieces must be there: the cells are not
  gathered for output). Each multi-rank run must really have distributed
  its cells (summary.json: 'cells over ranks'), refreshed ghosts, and, in
  the aggregation scene, moved cells between ranks as they crawled, with
  links made, and no rank may have built the whole population (each builds
  one block of the cells by id, summary.json 'built': 'in blocks'); its statistics (sums, maxima, aggregates, the sorting
  measurement) are reductions over the ranks, not over gathered cells.
- The aggregation scene with the diffusion field, 100 s, on 2 ranks: with
  distributed cells the files equal those of the same run with the cells
  replicated on both ranks (CELLO_CELLS_OVER_RANKS=replicated), byte for
  byte. On 4 ranks the field alone is not reproducible bit for bit (two
  runs of the same scene, cells replicated, differ at round-off: PETSc adds
  what ranks send it in the order it arrives, which with one sender is
  fixed), so there only the comparison below is made. Against one rank the
  field itself differs (its CG runs on another partition), so on 2 and 4
  ranks the cells' statistics are compared to a relative 1e-10 of each
  column's scale and the largest difference is reported.
- The same on 2 ranks with two-way coupling, the cells' sources as points
  and smoothed (Field/Diffusion/Secretion smoothing 0 and 8 µm): each rank
  sends its own cells' sources only to where they are released, and the
  files equal those of replicated cells byte for byte.
- The same diffusion scene with the cells following the field's partition
  (Parallel/Cell ownership = field partition), on 2 and 4 ranks: at the
  first frame (the cells just spread, not yet moved) every cell is in the
  piece of the rank whose piece of the field's mesh holds its centroid,
  read from the field's own .vtu pieces; on 2 ranks the files equal the
  bisection's byte for byte, and on 2 and 4 the statistics agree with one
  rank to 1e-10 as above.

usage: mpi_distributed_cells.py --cello EXE --mpirun MPIRUN --prms DIR --output DIR
"""
import base64
import filecmp
import math
import os
import shutil
import struct
import subprocess
import sys
import xml.etree.ElementTree as ET
import zlib

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
import testing  # noqa: E402
from vtk_surface import _TYPES, frame_files, pieces, read_cells  # noqa: E402

args = testing.arguments("cello", "mpirun", "prms", "output")
env = testing.mpi_environment()
env.pop("CELLO_CELLS_OVER_RANKS", None)
problems, check = testing.problems, testing.check


def run(scene, directory, ranks, settings, extra_env=None):
    shutil.rmtree(directory, ignore_errors=True)
    sets = testing.sets(settings + ["Output/Postprocess="])
    command = [args.cello, scene, "--quiet", "--output", directory, *sets]
    if ranks > 1:
        command = [args.mpirun, "-np", str(ranks), *command]
    subprocess.run(command, check=True, env=dict(env, **(extra_env or {})),
                   stdout=subprocess.DEVNULL)
    return testing.read_summary(directory)


def same_files(a, b, label, ranks_b=1):
    """statistics.csv byte for byte; every frame cell by cell (exact
    values); b's frames in one piece per rank when its cells were spread."""
    check(filecmp.cmp(os.path.join(a, "statistics.csv"), os.path.join(b, "statistics.csv"),
                      shallow=False), f"{label}: statistics.csv differs")
    frames_a, frames_b = frame_files(a), frame_files(b)
    check(len(frames_a) >= 2 and sorted(frames_a) == sorted(frames_b),
          f"{label}: frames {sorted(frames_b)} against {sorted(frames_a)}")
    if ranks_b > 1:
        split = [n for n, f in frames_b.items() if len(pieces(f)) != ranks_b]
        check(not split, f"{label}: frames {split[:3]} are not in {ranks_b} pieces")
    differing = [n for n in sorted(frames_a) if n in frames_b and
                 read_cells(frames_a[n]) != read_cells(frames_b[n])]
    check(not differing, f"{label}: {len(differing)} of {len(frames_a)} frames differ, "
                         f"first {differing[:1]}")
    return len(frames_a)


def distributed(summary, label, ranks):
    over = summary.get("cells over ranks", {})
    check(over.get("ranks") == ranks and over.get("cells") == "distributed",
          f"{label}: cells not distributed ({over})")
    check(over.get("ghost refresh bytes sent by rank 0", 0) > 0,
          f"{label}: rank 0 refreshed no ghosts")
    # No rank held the whole population: each built one block of the cells.
    check(over.get("built") == "in blocks",
          f"{label}: the cells were not built in blocks ({over.get('built')})")
    built = over.get("cells built per rank", [])
    total = summary["cells"]
    check(len(built) == ranks and sum(built) == total and
          max(built) <= -(-total // ranks),
          f"{label}: {built} cells built per rank, not {ranks} blocks of {total}")
    return over


def deal_ii_values(array, compressed):
    """The numbers of a DataArray deal.II wrote inline as base64 (UInt32
    headers: with zlib, blocks, block size, last block size and each
    block's compressed size; without, the byte count)."""
    kind = _TYPES[array.get("type")]
    if array.get("format") == "ascii":
        return [float(v) for v in (array.text or "").split()]
    text = "".join((array.text or "").split())
    if compressed:
        (blocks,) = struct.unpack_from("<I", base64.b64decode(text[:8]))
        header_chars = 4 * -(-4 * (3 + blocks) // 3)
        header = struct.unpack(f"<{3 + blocks}I",
                               base64.b64decode(text[:header_chars])[:4 * (3 + blocks)])
        blob, at, data = base64.b64decode(text[header_chars:]), 0, b""
        for size in header[3:]:
            data += zlib.decompress(blob[at:at + size])
            at += size
    else:
        raw = base64.b64decode(text)
        (size,) = struct.unpack_from("<I", raw)
        data = raw[4:4 + size]
    return list(struct.unpack(f"<{len(data) // struct.calcsize(kind)}{kind}", data))


def field_parts(pvtu):
    """Per rank, the (x, y) corners of each VTK cell of its piece of a
    field frame (deal.II's .pvtu: one .vtu per rank, in rank order)."""
    base, parts = os.path.dirname(pvtu), []
    for piece in ET.parse(pvtu).getroot().findall("./PUnstructuredGrid/Piece"):
        root = ET.parse(os.path.join(base, piece.get("Source"))).getroot()
        compressed = root.get("compressor") == "vtkZLibDataCompressor"
        grid = root.find("./UnstructuredGrid/Piece")
        xyz = deal_ii_values(grid.find("./Points/DataArray"), compressed)
        cells = grid.find("./Cells")
        connectivity = deal_ii_values(cells.find("./DataArray[@Name='connectivity']"),
                                      compressed)
        offsets = deal_ii_values(cells.find("./DataArray[@Name='offsets']"), compressed)
        polygons, start = [], 0
        for end in offsets:
            polygons.append([(xyz[3 * int(i)], xyz[3 * int(i) + 1])
                             for i in connectivity[start:int(end)]])
            start = int(end)
        parts.append(polygons)
    return parts


def inside(polygon, x, y, hair):
    """Whether (x, y) lies in the convex @p polygon (to @p hair)."""
    if not (min(p[0] for p in polygon) - hair <= x <= max(p[0] for p in polygon) + hair and
            min(p[1] for p in polygon) - hair <= y <= max(p[1] for p in polygon) + hair):
        return False
    # A VTK cell lists its corners around it.
    sides = []
    for (ax, ay), (bx, by) in zip(polygon, polygon[1:] + polygon[:1]):
        length = math.hypot(bx - ax, by - ay) or 1.0
        sides.append(((bx - ax) * (y - ay) - (by - ay) * (x - ax)) / length)
    return all(d >= -hair for d in sides) or all(d <= hair for d in sides)


def owners_follow_field(directory, ranks, label):
    """At the first frame, written just after the cells were spread and
    before they moved, every cell is in the piece of the rank whose part
    of the field's mesh holds its centroid (the mean of its nodes): the
    field's partition, read from the field's own pieces. Returns the cells
    checked and the cells whose centroid no part holds (outside the mesh)."""
    first = sorted(frame_files(directory))[0]
    cell_pieces = pieces(frame_files(directory)[first])
    field = sorted(f for f in os.listdir(os.path.join(directory, "vtk"))
                   if f.startswith("field_") and f.endswith(".pvtu"))[0]
    parts = field_parts(os.path.join(directory, "vtk", field))
    check(len(cell_pieces) == ranks and len(parts) == ranks,
          f"{label}: {len(cell_pieces)} cell pieces and {len(parts)} field pieces")
    checked = outside = 0
    for rank, piece in enumerate(cell_pieces):
        for cell, (nodes, _, _) in read_cells(piece).items():
            x = sum(n[0][0] for n in nodes) / len(nodes)
            y = sum(n[0][1] for n in nodes) / len(nodes)
            holders = [r for r, polygons in enumerate(parts)
                       if any(inside(q, x, y, 1e-4) for q in polygons)]
            checked += 1
            if not holders:
                outside += 1
                continue
            check(rank in holders, f"{label}: cell {cell} at ({x:.3f}, {y:.3f}) is on rank "
                                   f"{rank}, the field's part of rank(s) {holders} holds it")
    check(checked > 0 and outside < checked, f"{label}: {checked} cells, {outside} outside")
    return checked, outside


def last_row(directory):
    return testing.read_statistics(directory)[-1]


# 1. The shipped aggregation scene, fixed field.
scene = os.path.join(args.prms, "aggregation-fixed.prm")
settings = ["Scene/End time=600"]
one = os.path.join(args.output, "aggregation-fixed", "np1")
run(scene, one, 1, settings)
end = last_row(one)
check(float(end["links"]) > 0 and float(end["contact_pairs"]) > 0,
      f"aggregation-fixed: no links or contacts by the end ({end['links']}, "
      f"{end['contact_pairs']}): nothing crossed a rank boundary")
for ranks in (2, 4):
    label = f"aggregation-fixed on {ranks} ranks"
    directory = os.path.join(args.output, "aggregation-fixed", f"np{ranks}")
    over = distributed(run(scene, directory, ranks, settings), label, ranks)
    check(over.get("cells migrated as they moved", 0) > 0,
          f"{label}: no cell changed rank as the cells moved ({over})")
    n = same_files(one, directory, label, ranks)
    print(f"{label}: {n} frames and statistics.csv equal to one rank's; {over}")

# 2. 10,000 packed cells.
scene = os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))),
                     "data", "packed_lattice.prm")
settings = ["Cells/Number of cells=10000", "Cells/Scatter radii=20, 1000",
            "Scene/End time=1", "Scene/Output interval=0.5"]
one = os.path.join(args.output, "packed-10000", "np1")
run(scene, one, 1, settings)
end = last_row(one)
check(float(end["contact_pairs"]) > 10000, f"packed: only {end['contact_pairs']} contacts")
for ranks in (2, 4):
    label = f"10,000 packed cells on {ranks} ranks"
    directory = os.path.join(args.output, "packed-10000", f"np{ranks}")
    over = distributed(run(scene, directory, ranks, settings), label, ranks)
    n = same_files(one, directory, label, ranks)
    print(f"{label}: {n} frames and statistics.csv equal to one rank's; {over}")

# 3. The diffusion field: distributed = replicated on the same ranks,
# bitwise; against one rank, the field's partition effect. The cells both
# by the bisection and following the field's partition.
scene = os.path.join(args.prms, "aggregation-diffusion.prm")
settings = ["Scene/End time=100", "Scene/Output interval=20"]
base = os.path.join(args.output, "aggregation-diffusion")
run(scene, os.path.join(base, "np1"), 1, settings)
rows1 = testing.read_statistics(os.path.join(base, "np1"))
# Round-off residuals (sums that are zero but for rounding) have no scale
# to compare against; the solver's iteration counts are the partition's.
skip = {"elastic_net_force", "elastic_net_torque", "max_relative_volume_error",
        "field_solver_iterations", "field_solver_iterations_total"}


def against_one_rank(directory, label):
    rows = testing.read_statistics(directory)
    worst, where = 0.0, ""
    check(len(rows1) == len(rows), f"{label}: {len(rows)} rows, {len(rows1)} on 1 rank")
    for name in rows1[0]:
        if name in skip:
            continue
        scale = max(abs(float(r[name])) for r in rows1) or 1.0
        for a, b in zip(rows1, rows):
            d = abs(float(a[name]) - float(b[name])) / scale
            if d > worst:
                worst, where = d, f"{name} at t = {a['time']}"
    check(worst <= 1e-10, f"{label}: differs from 1 rank by {worst:.1e} ({where})")
    print(f"{label}, against 1 rank: largest relative difference {worst:.1e} ({where})")


for ranks in (2, 4):
    label = f"diffusion on {ranks} ranks"
    mine = os.path.join(base, f"np{ranks}")
    distributed(run(scene, mine, ranks, settings), label, ranks)
    if ranks == 2:
        replicated = run(scene, mine + "-replicated", ranks, settings,
                         {"CELLO_CELLS_OVER_RANKS": "replicated"})
        check(replicated["cells over ranks"]["cells"] == "replicated",
              "CELLO_CELLS_OVER_RANKS=replicated did not replicate")
        n = same_files(mine + "-replicated", mine,
                       f"{label}: distributed against replicated cells", ranks)
        print(f"{label}: {n} frames and statistics.csv of distributed cells equal those of "
              "replicated ones")
        # Two-way coupling: each rank sends its cells' sources only where
        # they are released (δ), or to all (smoothed), and the field adds
        # them in the order one rank lists them.
        for smoothing in ("0", "8"):
            two_way = settings + ["Coupling/Type=two-way",
                                  f"Field/Diffusion/Secretion smoothing={smoothing}"]
            kind = f"{label}, two-way coupling, secretion smoothing {smoothing}"
            spread = mine + f"-two-way-{smoothing}"
            distributed(run(scene, spread, ranks, two_way), kind, ranks)
            run(scene, spread + "-replicated", ranks, two_way,
                {"CELLO_CELLS_OVER_RANKS": "replicated"})
            check(float(last_row(spread)["field_secretion_rate"]) > 0,
                  f"{kind}: no cell secreted")
            n = same_files(spread + "-replicated", spread,
                           f"{kind}: distributed against replicated cells", ranks)
            print(f"{kind}: {n} frames and statistics.csv of distributed cells equal those "
                  "of replicated ones")
    against_one_rank(mine, label)
    # Following the field's partition (Parallel/Cell ownership): each cell
    # on the rank of the mesh cell under its centroid; on 2 ranks the
    # bisection's files byte for byte (on 4 the field itself is not
    # reproducible bit for bit, see above).
    follow = mine + "-field-partition"
    over = distributed(run(scene, follow, ranks,
                           settings + ["Parallel/Cell ownership=field partition"]),
                       f"{label}, field partition", ranks)
    check(over.get("ownership") == "field partition",
          f"{label}: ownership {over.get('ownership')}, not the field partition")
    checked, outside = owners_follow_field(follow, ranks, f"{label}, field partition")
    print(f"{label}: the cells follow the field's partition ({checked} cells checked, "
          f"{outside} outside the mesh); largest part "
          f"{over['largest part over the mean part']:.2f} of the mean against "
          f"{testing.read_summary(mine)['cells over ranks']['largest part over the mean part']:.2f}, "
          f"{over['field points sent to other ranks per sample']:.0f} field points sent a "
          "sampling")
    if ranks == 2:
        n = same_files(mine, follow, f"{label}: field partition against bisection", ranks)
        print(f"{label}: field partition, {n} frames and statistics.csv equal to the "
              "bisection's")
    against_one_rank(follow, f"{label}, field partition")

testing.finish()
