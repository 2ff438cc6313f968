#!/usr/bin/python3
# labels: scene
# ctest: scene.threads_bit_identical --cello @CELLO@ --prm @SOURCE@/prms/aggregation-fixed.prm
#   --output @BINARY@/scene-output/threads_bit_identical
# Every cell in contact with its neighbours (tests/data/packed_lattice.prm).
# ctest: scene.threads_bit_identical_packed --cello @CELLO@
#   --prm @TESTS@/data/packed_lattice.prm
#   --output @BINARY@/scene-output/threads_bit_identical_packed --end-time 20
# 4,000 packed cells: enough contacts (about 19,000 pushes a step) for
# contact's pushes to be added in parallel, by node shares.
# ctest: scene.threads_bit_identical_packed_4000 --cello @CELLO@
#   --prm @TESTS@/data/packed_lattice.prm
#   --output @BINARY@/scene-output/threads_bit_identical_packed_4000 --end-time 2
#   --set "Cells/Number of cells=4000" --set "Cells/Scatter radii=20, 700"
#   --set "Scene/Output interval=1"
"""`cello --threads 2` gives the same run as `--threads 1`, bit for bit:
the aggregation scene for 300 s (cells meet and link by then), its
statistics.csv and every cell .vtp byte-identical. Each parallel loop
over cells writes only its own cells' nodes, each cell draws from its own
random stream, the parallel loops over cell pairs (contact's narrow phase,
adhesion's new and re-anchored links) write into per-range buffers read in
pair order, and the reductions (largest volume error, penetration) do not
depend on the order. With --set the scene is changed (a packed lattice,
where every cell is in contact: the contact forces of many pairs meet at
the same nodes). Two threads run twice: as the loops' records choose, and
with every loop worth a parallel region forced into one
(CELLO_PARALLEL_LOOPS=always).

usage: threads_bit_identical.py --cello EXE --prm SCENE --output DIR
           [--end-time S] [--set ENTRY=VALUE ...]
"""
import filecmp
import os
import subprocess
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
import testing  # noqa: E402

parser = testing.parser("cello", "prm", "output")
parser.add_argument("--end-time", default="300")
parser.add_argument("--set", action="append", default=[])
args = parser.parse_args()
changes = testing.sets(args.set)
# Two threads as each loop's record chooses, and with every loop above
# the worth of a parallel region forced into it (CELLO_PARALLEL_LOOPS),
# so that the parallel paths run whatever the machine's timings say.
runs = {}
for label, threads, always in [("1 thread", 1, False), ("2 threads", 2, False),
                               ("2 threads, every loop in parallel", 2, True)]:
    out = os.path.join(args.output, f"threads-{threads}" + ("-always" if always else ""))
    env = dict(os.environ)
    env.pop("CELLO_PARALLEL_LOOPS", None)
    if always:
        env["CELLO_PARALLEL_LOOPS"] = "always"
    subprocess.run([args.cello, args.prm, "--quiet", "--threads", str(threads),
                    "--output", out, "--set", f"Scene/End time={args.end_time}",
                    "--set", "Output/Postprocess="] + changes, check=True, env=env)
    runs[label] = out
problems = testing.problems
one = runs["1 thread"]
files = ["statistics.csv"] + sorted(os.path.join("vtk", f) for f in
                                    os.listdir(os.path.join(one, "vtk")) if f.endswith(".vtp"))
for label, out in runs.items():
    for name in files:
        if out != one and not filecmp.cmp(os.path.join(one, name), os.path.join(out, name),
                                          shallow=False):
            problems.append(f"{name} differs between 1 thread and {label}")
last = open(os.path.join(one, "statistics.csv")).read().splitlines()
header, final = last[0].split(","), last[-1].split(",")
for column in ("contact_pairs", "links"):
    if column in header:
        print(f"{column} at the end: {final[header.index(column)]}")
print(f"{len(files)} files compared")
testing.finish()
