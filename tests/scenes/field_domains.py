#!/usr/bin/python3
# ctest: scene.field_domains --cello @CELLO@ --prm @SOURCE@/prms/field-point-source.prm
#   --output @BINARY@/scene-output/field_domains
#   --mesh @SOURCE@/meshes/substrate-square.msh
# labels: scene
"""The diffusion field's domains beyond the generated square:

- a gmsh mesh read with GridIn (meshes/substrate-square.msh, the square
  [−500, 500]² as 2×2 quadrilaterals) refined N − 1 times is the generated
  square refined N times, so the two fields agree to round-off (total
  amount, L2 norm, maximum: relative 1e-10);
- its boundary ids are gmsh's physical ids: c = 0 on id 1 (the walls
  x = ±500) and zero flux on id 2 keeps c ≥ 0 with min c = 0 and removes
  amount through the walls (less than Q/λ (1 − e^{−λt}) remains), while
  c = 0 on an id the mesh does not have changes nothing;
- local refinement around the source (hanging nodes) conserves the amount
  exactly as the uniform mesh does: with zero flux the amount obeys the
  scheme's scalar recurrence for dm/dt = Q − λ m whatever the mesh, so all
  levels agree to 1e-10; and each level brings the field closer to the
  exact steady state.

usage: field_domains.py --cello EXE --prm SCENE --mesh MSH --output DIR
"""
import math
import os
import subprocess
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
import testing  # noqa: E402

args = testing.arguments("cello", "prm", "mesh", "output")


def run(name, settings):
    out = os.path.join(args.output, name)
    command = [args.cello, args.prm, "--quiet", "--output", out,
               "--set", "Field/Source radius=40", "--set", "Output/VTK=false",
               "--set", "Field/Diffusion/Error annulus=80,400", *testing.sets(settings)]
    subprocess.run(command, check=True)
    return testing.read_summary(out)["observables"]


problems = testing.problems
mesh = [f"Field/Diffusion/Domain=mesh file", f"Field/Diffusion/Mesh file={args.mesh}",
        "Field/Diffusion/Refinement=5"]
square = run("square", ["Field/Diffusion/Refinement=6"])
from_file = run("mesh-file", mesh)
for key in ["field_total_amount", "field_l2_norm", "field_max", "field_dofs"]:
    a, b = square[key], from_file[key]
    print(f"{key}: square {a:.12g}, mesh file {b:.12g}")
    if abs(a - b) > 1e-10 * abs(a):
        problems.append(f"{key} differs between the generated square and the mesh file")

expected = 1 / 0.1 * (1 - math.exp(-0.1 * 100))  # Q/λ (1 − e^{−λ t}), t = 100
walls = run("walls", mesh + ["Field/Diffusion/Zero value boundary ids=1"])
print(f"c = 0 on id 1: min {walls['field_min']:.3g}, amount {walls['field_total_amount']:.6g}")
if walls["field_min"] < -1e-14 or walls["field_min"] > 1e-14:
    problems.append(f"min c = {walls['field_min']} with c = 0 on the walls x = ±500 (expected 0)")
if not walls["field_total_amount"] < expected * (1 - 1e-3):
    problems.append("c = 0 on the walls x = ±500 removed nothing")
absent = run("absent-id", mesh + ["Field/Diffusion/Zero value boundary ids=7"])
if abs(absent["field_total_amount"] - from_file["field_total_amount"]) > 1e-12 * expected:
    problems.append("c = 0 on a boundary id the mesh does not have changed the field")

errors, amounts = [], []
for level in [0, 1, 2]:
    o = run(f"source-refinement-{level}", ["Field/Diffusion/Refinement=5",
                                             f"Field/Diffusion/Source refinement={level}"])
    errors.append(o["field_l2_error_vs_steady"])
    amounts.append(o["field_total_amount"])
    balance = abs(amounts[-1] - amounts[0]) / amounts[0]
    print(f"source refinement {level}: {o['field_dofs']:.0f} DoFs, "
          f"L2 error {errors[-1]:.3e}, amount {amounts[-1]:.12g}")
    if balance > 1e-10:
        problems.append(f"source refinement {level}: amount differs from the uniform mesh's "
                        f"by {balance:.1e} (relative)")
if any(b >= a for a, b in zip(errors, errors[1:])):
    problems.append(f"local refinement does not reduce the error: {errors}")
testing.finish()
