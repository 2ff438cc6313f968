#!/usr/bin/python3
"""What MPI ranks buy with distributed cells: paired runs of the cello
binary on 1 rank and on N ranks (one thread each), one after the other,
ROUNDS times, for the aggregation physics at the shipped scene's density
("scattered", prms/population-100k.prm scaled down) and packed on a
lattice (tests/data/packed_lattice.prm). Each run's wall time of the time
loop and its node-steps come from summary.json (wall time, like every
figure of doc/performance.md); the ghosts and the bytes a ghost refresh
moves come from its 'cells over ranks'. On a shared VM whose speed drifts
by tens of percent between minutes, pairs measured seconds apart are what
can be compared.

usage: compare_ranks.py CELLO_EXE [--ranks 2] [--rounds 3] [--cells 1000,10000]
                        [--steps 100] [--mpirun mpirun]
"""
import argparse
import json
import math
import os
import statistics
import subprocess
import tempfile

parser = argparse.ArgumentParser()
parser.add_argument("cello")
parser.add_argument("--ranks", type=int, default=2)
parser.add_argument("--rounds", type=int, default=3)
parser.add_argument("--cells", default="1000,10000")
parser.add_argument("--steps", type=int, default=100)
parser.add_argument("--mpirun", default="mpirun")
args = parser.parse_args()
root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1",
           OMPI_MCA_rmaps_base_oversubscribe="1")
env.pop("CELLO_CELLS_OVER_RANKS", None)


def scene(layout, cells):
    end = args.steps * 0.02
    common = [f"Cells/Number of cells={cells}", f"Scene/End time={end:g}",
              f"Scene/Output interval={end:g}", "Output/VTK=false", "Output/Postprocess="]
    if layout == "scattered":
        # 1,824 µm² of substrate per cell, as in the shipped scene.
        outer = math.sqrt(40 ** 2 + cells * 1824 / math.pi)
        return os.path.join(root, "prms", "population-100k.prm"), \
            common + [f"Cells/Scatter radii=40, {outer:.0f}"]
    # The benchmark's packed layout (1137 µm at 10,000 cells).
    outer = 1137 * math.sqrt(cells / 10000)
    return os.path.join(root, "tests", "data", "packed_lattice.prm"), \
        common + [f"Cells/Scatter radii=20, {outer:.0f}"]


def run(layout, cells, ranks):
    prm, settings = scene(layout, cells)
    with tempfile.TemporaryDirectory() as out:
        command = [args.cello, prm, "--quiet", "--threads", "1", "--output", out]
        for s in settings:
            command += ["--set", s]
        if ranks > 1:
            command = [args.mpirun, "-np", str(ranks), *command]
        subprocess.run(command, check=True, env=env, stdout=subprocess.DEVNULL,
                       stderr=subprocess.DEVNULL)
        return json.load(open(os.path.join(out, "summary.json")))


print(f"| layout | cells | 1 rank: node-steps/s | {args.ranks} ranks: node-steps/s "
      f"| t{args.ranks} / t1: median [range] | cell exchange (share of the {args.ranks}-rank loop) "
      "| ghosts per rank | refresh bytes per step |")
print("|---|---|---|---|---|---|---|---|")
for layout in ("scattered", "packed"):
    for cells in (int(c) for c in args.cells.split(",")):
        ones, manys, ratios, shares = [], [], [], []
        over = {}
        for _ in range(args.rounds):
            one = run(layout, cells, 1)
            many = run(layout, cells, args.ranks)
            ones.append(one["work"]["node-steps"] / one["wall time"])
            manys.append(many["work"]["node-steps"] / many["wall time"])
            ratios.append(many["wall time"] / one["wall time"])
            shares.append(many["timings"].get("cell exchange", 0) / many["wall time"])
            over = many["cells over ranks"]
        print(f"| {layout} | {cells:,} | {statistics.median(ones) / 1e6:.2f} M "
              f"| {statistics.median(manys) / 1e6:.2f} M "
              f"| {statistics.median(ratios):.2f} [{min(ratios):.2f}, {max(ratios):.2f}] "
              f"| {statistics.median(shares) * 100:.0f} % "
              f"| {over.get('ghost cells per rank', float('nan')):.0f} "
              f"| {over.get('ghost refresh bytes per step', float('nan')):,.0f} |", flush=True)
