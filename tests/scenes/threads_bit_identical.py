#!/usr/bin/python3
"""`cello --threads 2` gives the same run as `--threads 1`, bit for bit:
the aggregation scene for 300 s (cells meet and link by then), its
statistics.csv and every cell .vtp byte-identical. Each parallel loop
writes only its own cells' nodes, each cell draws from its own random
stream, and the one reduction (the largest volume error) does not depend
on the order.

usage: threads_bit_identical.py --cello EXE --prm SCENE --output DIR
"""
import argparse
import filecmp
import os
import subprocess
import sys

parser = argparse.ArgumentParser()
parser.add_argument("--cello", required=True)
parser.add_argument("--prm", required=True)
parser.add_argument("--output", required=True)
args = parser.parse_args()
runs = {}
for threads in [1, 2]:
    out = os.path.join(args.output, f"threads-{threads}")
    subprocess.run([args.cello, args.prm, "--quiet", "--threads", str(threads),
                    "--output", out, "--set", "Scene/End time=300",
                    "--set", "Output/Postprocess="], check=True)
    runs[threads] = out
problems = []
files = ["statistics.csv"] + sorted(os.path.join("vtk", f) for f in
                                    os.listdir(os.path.join(runs[1], "vtk")) if f.endswith(".vtp"))
for name in files:
    if not filecmp.cmp(os.path.join(runs[1], name), os.path.join(runs[2], name), shallow=False):
        problems.append(f"{name} differs between 1 and 2 threads")
print(f"{len(files)} files compared")
if problems:
    sys.exit("FAILED:\n  " + "\n  ".join(problems))
print("ok")
