#!/usr/bin/python3
# ctest: output_contract.paraview_open --cello @CELLO@
#   --prm @SOURCE@/prms/aggregation-diffusion.prm
#   --output @BINARY@/contract-output/paraview-open
# labels: scene
# skip return code: 77
"""ParaView opens what cello writes: postprocess/paraview_open.py --check,
run by ParaView's pvbatch, reads the compressed binary .vtp frames with
their type names and the field's .pvtu (its array c), and the HDF5
trajectory through cells.xdmf. Skipped (77) where ParaView is not
installed (it is not a dependency: Debian's paraview and python3-paraview).

usage: paraview_open.py --cello EXE --prm SCENE --output DIR
"""
import os
import shutil
import subprocess
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
import testing  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
args = testing.arguments("cello", "prm", "output")
pvbatch = shutil.which("pvbatch")
if pvbatch is None:
    print("paraview_open: no pvbatch (Debian's paraview, python3-paraview): skipped")
    sys.exit(77)
script = os.path.join(HERE, "..", "..", "postprocess", "paraview_open.py")
run = os.path.join(args.output, "run")
shutil.rmtree(args.output, ignore_errors=True)
subprocess.run([args.cello, args.prm, "--quiet", "--output", run, "--set", "Scene/End time=100",
                "--set", "Output/Format=both", "--set", "Output/Postprocess="], check=True)
hdf5_only = os.path.join(args.output, "hdf5-only")
os.makedirs(hdf5_only)
for name in ("cells.h5", "cells.xdmf"):
    shutil.copy(os.path.join(run, name), hdf5_only)
problems = testing.problems
for directory, expected in ((run, ["3 frames", "'type'", "'A'", "'B'", "field: point arrays ['c']"]),
                            (hdf5_only, ["3 frames", "'type'", "'aggregate'"])):
    result = subprocess.run([pvbatch, script, directory, "--check"], capture_output=True, text=True)
    lines = [l for l in result.stdout.splitlines() if l.startswith(("cells:", "field:"))]
    print("\n".join(lines))
    missing = [e for e in expected if not any(e in l for l in lines)]
    if result.returncode != 0 or missing:
        problems.append(f"{directory}: exit {result.returncode}, missing {missing}: "
                        f"{result.stderr.strip()[-400:]}")
testing.finish("paraview_open")
