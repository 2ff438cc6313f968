#!/usr/bin/python3
"""The diffusion field against the exact steady state of its source in the
zero-flux square (A K0(r/ℓ) summed over the source and its wall images),
on the annulus 50 < r < 400 µm, under refinement:

- observed L2 order >= 1.8 for Q1 (two ratios) and >= 2.7 for Q2 (one);
- zero-flux mass balance in the steady state: the total amount is Q/λ to
  1e-6 (relative), since decay alone removes what the clump releases.

The clump is 30 µm in radius with a 32 µm taper, so that the source is
resolved by at least two cells on every mesh and the same on all of them.

usage: field_convergence.py --cello EXE --prm SCENE --output DIR
"""
import argparse
import json
import math
import os
import subprocess
import sys

parser = argparse.ArgumentParser()
parser.add_argument("--cello", required=True)
parser.add_argument("--prm", required=True)
parser.add_argument("--output", required=True)
args = parser.parse_args()


def run(degree, refinement):
    out = os.path.join(args.output, f"Q{degree}-r{refinement}")
    subprocess.run([args.cello, args.prm, "--quiet", "--output", out,
                    "--set", f"Field/Diffusion/Degree={degree}",
                    "--set", f"Field/Diffusion/Refinement={refinement}",
                    "--set", "Field/Source radius=30",
                    "--set", "Field/Diffusion/Source smoothing=32",
                    "--set", "Scene/End time=200", "--set", "Scene/Time step=2",
                    "--set", "Output/VTK=false"], check=True)
    return json.load(open(os.path.join(out, "summary.json")))["observables"]


problems = []
for degree, refinements, required in [(1, [6, 7, 8], 1.8), (2, [6, 7], 2.7)]:
    results = [run(degree, r) for r in refinements]
    errors = [o["field_l2_error_vs_steady"] for o in results]
    orders = [math.log2(a / b) for a, b in zip(errors, errors[1:])]
    print(f"Q{degree}: errors {['%.3e' % e for e in errors]}, orders {['%.2f' % p for p in orders]}")
    if min(orders) < required:
        problems.append(f"Q{degree} order {min(orders):.2f} < {required}")
    for o in results:
        balance = abs(o["field_total_amount"] - 1 / 0.1) / (1 / 0.1)
        if balance > 1e-6:
            problems.append(f"Q{degree}: total amount {o['field_total_amount']} is not Q/λ = 10 "
                            f"(relative {balance:.1e})")
if problems:
    sys.exit("FAILED:\n  " + "\n  ".join(problems))
print("ok")
