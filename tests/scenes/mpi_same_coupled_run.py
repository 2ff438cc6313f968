#!/usr/bin/python3
# ctest: mpi.same_coupled_run_on_two_ranks --cello @CELLO@ --mpirun @MPIRUN@
#   --prm @SOURCE@/prms/aggregation-diffusion.prm --output @BINARY@/scene-output/mpi-coupled
# labels: mpi
# processors: 2
"""`mpirun -np 2 cello` runs the coupled aggregation scene as one rank does.
With two-way coupling on, over the first 60 s:
- the field's amount and secretion agree to 1e-8 (relative) at every
  output time;
- the cells' mean distance to the clump, their mean speed and the field
  points outside agree to 1e-8 at every output time before the first
  on/off event in either run (a contact, a node on the substrate, a
  link), which must leave at least two output times after the start.

The two runs differ at round-off from the start: the field's CG runs on
another partition. An on/off event can turn that into far more: a contact
that ends one step earlier in one run. A one-rank run whose round-off
differs (another version's arithmetic) parts the same way at the same
event. Which event parts them depends on the trajectory, so the cells are
compared up to the first event.

usage: mpi_same_coupled_run.py --cello EXE --mpirun MPIRUN --prm SCENE --output DIR
"""
import os
import subprocess
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
import testing  # noqa: E402

args = testing.arguments("cello", "mpirun", "prm", "output")
env = testing.mpi_environment()
settings = ["--set", "Scene/End time=60", "--set", "Scene/Output interval=2",
            "--set", "Coupling/Type=two-way", "--set", "Output/VTK=false",
            "--set", "Output/Postprocess="]
one, two = os.path.join(args.output, "np1"), os.path.join(args.output, "np2")
subprocess.run([args.cello, args.prm, "--quiet", "--output", one, *settings], check=True, env=env)
subprocess.run([args.mpirun, "-np", "2", args.cello, args.prm, "--quiet", "--output", two,
                *settings], check=True, env=env)
rows1 = testing.read_statistics(one)
rows2 = testing.read_statistics(two)
problems = testing.problems
if len(rows1) != len(rows2):
    problems.append(f"{len(rows1)} rows with one rank, {len(rows2)} with two")
field_names = ["field_total_amount", "field_secretion_rate"]
cell_names = ["mean_distance_to_clump", "mean_cell_speed", "field_points_outside"]
events = ["contact_pairs", "substrate_contact_nodes", "links"]
worst = 0
event_seen = False
cells_compared = 0
for a, b in zip(rows1, rows2):
    event_seen = event_seen or any(float(r[e]) > 0 for r in (a, b) for e in events)
    names = field_names if event_seen else field_names + cell_names
    if not event_seen and float(a["time"]) > 0:
        cells_compared += 1
    for name in names:
        x, y = float(a[name]), float(b[name])
        difference = abs(x - y) / max(abs(x), 1e-300) if x != y else 0
        worst = max(worst, difference)
        if difference > 1e-8:
            problems.append(f"t = {a['time']}: {name} {x!r} vs {y!r}")
if cells_compared < 2:
    problems.append(f"the cells were compared at {cells_compared} output times after the "
                    "start before the first event: too few to test anything")
if float(rows1[-1]["field_secretion_rate"]) <= 0:
    problems.append("no cell secreted: the two-way path was not exercised")
print(f"{len(rows1)} output times compared (the cells at {cells_compared} after the start, "
      f"before the first event), largest relative difference {worst:.1e}")
testing.finish()
