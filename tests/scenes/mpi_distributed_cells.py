#!/usr/bin/python3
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

usage: mpi_distributed_cells.py --cello EXE --mpirun MPIRUN --prms DIR --output DIR
"""
import argparse
import csv
import filecmp
import json
import os
import shutil
import subprocess
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..",
                                "postprocess"))
from vtk_surface import frame_files, pieces, read_cells  # noqa: E402

parser = argparse.ArgumentParser()
parser.add_argument("--cello", required=True)
parser.add_argument("--mpirun", required=True)
parser.add_argument("--prms", required=True)
parser.add_argument("--output", required=True)
args = parser.parse_args()
env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1",
           OMPI_MCA_rmaps_base_oversubscribe="1")
env.pop("CELLO_CELLS_OVER_RANKS", None)
problems = []


def check(condition, message):
    if not condition:
        problems.append(message)
    return condition


def run(scene, directory, ranks, settings, extra_env=None):
    shutil.rmtree(directory, ignore_errors=True)
    sets = [x for s in settings + ["Output/Postprocess="] for x in ("--set", s)]
    command = [args.cello, scene, "--quiet", "--output", directory, *sets]
    if ranks > 1:
        command = [args.mpirun, "-np", str(ranks), *command]
    subprocess.run(command, check=True, env=dict(env, **(extra_env or {})),
                   stdout=subprocess.DEVNULL)
    return json.load(open(os.path.join(directory, "summary.json")))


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


def last_row(directory):
    return list(csv.DictReader(open(os.path.join(directory, "statistics.csv"))))[-1]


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
# bitwise; against one rank, the field's partition effect.
scene = os.path.join(args.prms, "aggregation-diffusion.prm")
settings = ["Scene/End time=100", "Scene/Output interval=20"]
base = os.path.join(args.output, "aggregation-diffusion")
run(scene, os.path.join(base, "np1"), 1, settings)
rows1 = list(csv.DictReader(open(os.path.join(base, "np1", "statistics.csv"))))
# Round-off residuals (sums that are zero but for rounding) have no scale
# to compare against; the solver's iteration counts are the partition's.
skip = {"elastic_net_force", "elastic_net_torque", "max_relative_volume_error",
        "field_solver_iterations", "field_solver_iterations_total"}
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
    rows = list(csv.DictReader(open(os.path.join(mine, "statistics.csv"))))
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

if problems:
    sys.exit("FAILED:\n  " + "\n  ".join(problems))
print("ok")
