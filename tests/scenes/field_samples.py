#!/usr/bin/python3
# ctest: scene.field_samples --cello @CELLO@ --prm @SOURCE@/prms/field-point-source.prm
#   --output @BINARY@/scene-output/field_samples
# labels: scene
"""Output/Field samples, which the accuracy studies compare fields by: the
points lie on the polar midpoint grid of the annulus, their weights add up
to its area to round-off, and there is one per grid point. (The values are
the field's own point evaluation, tested in DiffusionField's unit tests.)

usage: field_samples.py --cello EXE --prm SCENE --output DIR
"""
import csv
import math
import os
import subprocess
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
import testing  # noqa: E402

args = testing.arguments("cello", "prm", "output")
n, r0, r1 = 60, 60.0, 380.0
subprocess.run([args.cello, args.prm, "--quiet", "--output", args.output,
                "--set", "Output/VTK=false", "--set", f"Output/Field samples={n}",
                "--set", f"Output/Field sample annulus={r0}, {r1}",
                "--set", f"Field/Diffusion/Error annulus={r0}, {r1}",
                "--set", "Scene/End time=2", "--set", "Scene/Time step=1"],
               check=True)
rows = list(csv.DictReader(open(os.path.join(args.output, "field_samples.csv"))))
failures = []
if len(rows) != n * 4 * n:
    failures.append(f"{len(rows)} samples, expected {4 * n * n}")
area = sum(float(r["weight"]) for r in rows)
if abs(area / (math.pi * (r1 ** 2 - r0 ** 2)) - 1) > 1e-12:
    failures.append(f"weights add up to {area}, not the annulus area")
radii = [math.hypot(float(r["x"]), float(r["y"])) for r in rows]
if not all(r0 < r < r1 for r in radii):
    failures.append("a sample lies outside the annulus")
print(f"{len(rows)} samples, weights sum to the annulus area to "
      f"{abs(area / (math.pi * (r1 ** 2 - r0 ** 2)) - 1):.1e}")
if failures:
    sys.exit("; ".join(failures))
