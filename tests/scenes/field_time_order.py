#!/usr/bin/python3
# ctest: scene.field_time_order --cello @CELLO@ --prm @SOURCE@/prms/field-point-source.prm
#   --output @BINARY@/scene-output/field_time_order
# labels: scene
"""Time order of the diffusion field's schemes against the exact heat
kernel with decay (a Gaussian of width 50 µm spreading for 4 s, no source,
far from the walls; Q2 on a mesh fine enough that the spatial error stays
well below the temporal one): observed order >= 0.9 for implicit Euler
and >= 1.8 for Crank-Nicolson and BDF2, with dt halved twice.

usage: field_time_order.py --cello EXE --prm SCENE --output DIR
"""
import math
import os
import subprocess
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
import testing  # noqa: E402

args = testing.arguments("cello", "prm", "output")

problems = testing.problems
for scheme, required in [("implicit Euler", 0.9), ("Crank-Nicolson", 1.8), ("BDF2", 1.8)]:
    errors = []
    for steps in [10, 20, 40]:
        out = os.path.join(args.output, f"{scheme.replace(' ', '_')}-{steps}")
        subprocess.run([args.cello, args.prm, "--quiet", "--output", out,
                        "--set", f"Field/Diffusion/Time scheme={scheme}",
                        "--set", "Field/Diffusion/Initial condition=gaussian",
                        "--set", "Field/Source rate=0",
                        "--set", "Field/Diffusion/Degree=2",
                        "--set", "Field/Diffusion/Refinement=7",
                        "--set", "Scene/End time=4", "--set", f"Scene/Time step={4 / steps!r}",
                        "--set", "Scene/Output interval=0", "--set", "Output/VTK=false"],
                       check=True)
        errors.append(testing.read_summary(out)["observables"]["field_l2_error_vs_gaussian"])
    orders = [math.log2(a / b) for a, b in zip(errors, errors[1:])]
    print(f"{scheme}: errors {['%.3e' % e for e in errors]}, orders {['%.2f' % p for p in orders]}")
    if min(orders) < required:
        problems.append(f"{scheme}: order {min(orders):.2f} < {required}")
testing.finish()
