#!/usr/bin/python3
# ctest: mpi.same_samples_on_two_ranks --cello @CELLO@ --mpirun @MPIRUN@
#   --prm @SOURCE@/prms/field-point-source.prm --mesh @SOURCE@/meshes/substrate-square.msh
#   --output @BINARY@/scene-output/mpi-samples
# labels: mpi
"""Point evaluation of the diffusion field on two ranks equals one rank on
every domain type: Output/Field samples (value and gradient at 6,400
points of a polar grid over 80-400 µm) after two steps, for the uniform square (points
located by arithmetic), the square refined around the source, the disc and
a gmsh mesh file (points located by the R-tree of the cells' boxes, each on
the one rank that owns it). On two ranks each rank passes half of the
points as its own (Field::values_and_gradients_of_own_points(), the path
distributed cells sample by): a point goes only to the ranks whose part of
the mesh may hold it and is evaluated by its owner. A point found on both
ranks would come out doubled, one found on neither as zero; the fields themselves agree to the
solver's tolerance (1e-12 residual), so values and gradients must agree to
1e-8 of the largest.

usage: mpi_same_samples.py --cello EXE --mpirun MPIRUN --prm SCENE
                           --mesh MSH --output DIR
"""
import csv
import os
import subprocess
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
import testing  # noqa: E402

args = testing.arguments("cello", "mpirun", "prm", "mesh", "output")
env = testing.mpi_environment()
D = "Field/Diffusion/"
domains = {
    "square": [D + "Refinement=6"],
    "refined square": [D + "Refinement=5", D + "Source refinement=2",
                       D + "Source refinement radius=150"],
    "disc": [D + "Domain=disc", D + "Refinement=4"],
    "mesh file": [D + "Domain=mesh file", D + f"Mesh file={args.mesh}", D + "Refinement=5"],
}
common = ["Output/VTK=false", "Output/Field samples=40", "Field/Source radius=40",
          "Output/Field sample annulus=80, 400", D + "Error annulus=80, 400",
          "Scene/End time=2", "Scene/Time step=1"]
problems = testing.problems
for name, settings in domains.items():
    sets = testing.sets(common + settings)
    runs = {}
    for ranks in (1, 2):
        out = os.path.join(args.output, name.replace(" ", "-"), f"np{ranks}")
        command = [args.cello, args.prm, "--quiet", "--output", out, *sets]
        if ranks > 1:
            command = [args.mpirun, "-np", str(ranks)] + command
        subprocess.run(command, check=True, env=env)
        runs[ranks] = list(csv.DictReader(open(os.path.join(out, "field_samples.csv"))))
    one, two = runs[1], runs[2]
    if len(one) != len(two):
        problems.append(f"{name}: {len(one)} samples on one rank, {len(two)} on two")
        continue
    scale = {k: max(abs(float(r[k])) for r in one) for k in ("c", "gx", "gy")}
    worst = {k: 0.0 for k in scale}
    for a, b in zip(one, two):
        if (a["x"], a["y"]) != (b["x"], b["y"]):
            problems.append(f"{name}: the sample points differ")
            break
        for k in scale:
            worst[k] = max(worst[k], abs(float(a[k]) - float(b[k])) / scale[k])
    zero = sum(float(r["c"]) == 0 for r in two)
    print(f"{name}: {len(one)} samples, largest relative difference "
          + ", ".join(f"{k} {worst[k]:.1e}" for k in worst) + f"; {zero} zero on two ranks")
    for k in worst:
        if worst[k] > 1e-8:
            problems.append(f"{name}: {k} differs by {worst[k]:.2e} of its largest value")
testing.finish()
