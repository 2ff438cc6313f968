#!/usr/bin/python3
"""`mpirun -np 2 cello` runs the coupled aggregation scene as one rank does:
every rank holds the whole population, each evaluates the field at the
nodes in its part of the mesh and at the footprints it owns, and MPI sums
make the rest. With two-way coupling on, the first 60 s (before the first
collisions, whose on/off events would amplify round-off) agree to 1e-8
(relative) in the field's amount and secretion and in the cells' mean
distance to the clump and mean speed, at every output time.

usage: mpi_same_coupled_run.py --cello EXE --mpirun MPIRUN --prm SCENE --output DIR
"""
import argparse
import csv
import os
import subprocess
import sys

parser = argparse.ArgumentParser()
parser.add_argument("--cello", required=True)
parser.add_argument("--mpirun", required=True)
parser.add_argument("--prm", required=True)
parser.add_argument("--output", required=True)
args = parser.parse_args()
env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1",
           OMPI_MCA_rmaps_base_oversubscribe="1")
settings = ["--set", "Scene/End time=60", "--set", "Scene/Output interval=10",
            "--set", "Coupling/Type=two-way", "--set", "Output/VTK=false",
            "--set", "Output/Postprocess="]
one, two = os.path.join(args.output, "np1"), os.path.join(args.output, "np2")
subprocess.run([args.cello, args.prm, "--quiet", "--output", one, *settings], check=True, env=env)
subprocess.run([args.mpirun, "-np", "2", args.cello, args.prm, "--quiet", "--output", two,
                *settings], check=True, env=env)
rows1 = list(csv.DictReader(open(os.path.join(one, "statistics.csv"))))
rows2 = list(csv.DictReader(open(os.path.join(two, "statistics.csv"))))
problems = []
if len(rows1) != len(rows2):
    problems.append(f"{len(rows1)} rows with one rank, {len(rows2)} with two")
names = ["field_total_amount", "field_secretion_rate", "mean_distance_to_clump",
         "mean_cell_speed", "field_points_outside"]
worst = 0
for a, b in zip(rows1, rows2):
    for name in names:
        x, y = float(a[name]), float(b[name])
        difference = abs(x - y) / max(abs(x), 1e-300) if x != y else 0
        worst = max(worst, difference)
        if difference > 1e-8:
            problems.append(f"t = {a['time']}: {name} {x!r} vs {y!r}")
if float(rows1[-1]["field_secretion_rate"]) <= 0:
    problems.append("no cell secreted: the two-way path was not exercised")
print(f"{len(rows1)} output times compared, largest relative difference {worst:.1e}")
if problems:
    sys.exit("FAILED:\n  " + "\n  ".join(problems))
print("ok")
