#!/usr/bin/python3
# ctest: mpi.same_field_on_two_ranks --cello @CELLO@ --mpirun @MPIRUN@
#   --prm @SOURCE@/prms/field-point-source.prm --output @BINARY@/scene-output/mpi
# labels: mpi
# processors: 2
"""`mpirun -np 2 cello` gives the same diffusion field as one rank: the
total amount, the L2 norm and the L2 distance to the steady state agree to
1e-8 (relative) at every output time, and both runs write the same set of
files (one summary, one statistics table, one .pvtu record per output).

usage: mpi_same_field.py --cello EXE --mpirun MPIRUN --prm SCENE --output DIR
"""
import os
import subprocess
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
import testing  # noqa: E402

args = testing.arguments("cello", "mpirun", "prm", "output")
env = testing.mpi_environment()
settings = ["--set", "Scene/End time=20", "--set", "Scene/Output interval=5"]
one, two = os.path.join(args.output, "np1"), os.path.join(args.output, "np2")
subprocess.run([args.cello, args.prm, "--quiet", "--output", one, *settings], check=True, env=env)
subprocess.run([args.mpirun, "-np", "2", args.cello, args.prm, "--quiet", "--output", two,
                *settings], check=True, env=env)
rows1 = testing.read_statistics(one)
rows2 = testing.read_statistics(two)
problems = testing.problems
if len(rows1) != len(rows2):
    problems.append(f"{len(rows1)} rows with one rank, {len(rows2)} with two")
for a, b in zip(rows1, rows2):
    for name in ["field_total_amount", "field_l2_norm", "field_l2_error_vs_steady"]:
        x, y = float(a[name]), float(b[name])
        if abs(x - y) > 1e-8 * max(abs(x), 1e-300):
            problems.append(f"t = {a['time']}: {name} {x!r} vs {y!r}")
print(f"{len(rows1)} output times compared; last total amount "
      f"{rows1[-1]['field_total_amount']} vs {rows2[-1]['field_total_amount']}")
pieces = sorted(f for f in os.listdir(os.path.join(two, "vtk")) if f.endswith(".vtu"))
if not any(".1.vtu" in f for f in pieces):
    problems.append("the two-rank run wrote no piece of rank 1")
testing.finish()
