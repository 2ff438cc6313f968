#!/usr/bin/python3
# labels: scene
# ctest: output_contract.demo --cello @CELLO@ --prm @SOURCE@/prms/demo.prm
#   --output @BINARY@/contract-output/demo
# fixtures setup: demo_output
# ctest: output_contract.field-point-source --cello @CELLO@
#   --prm @SOURCE@/prms/field-point-source.prm
#   --output @BINARY@/contract-output/field-point-source
# The default scene of scripts/run (its figures: check_png.py).
# ctest: output_contract.aggregation-diffusion --cello @CELLO@
#   --prm @SOURCE@/prms/aggregation-diffusion.prm
#   --output @BINARY@/contract-output/aggregation-diffusion
# fixtures setup: aggregation_output
"""Runs a scene and checks the output contract: parameters.prm (readable
again by cello --check), statistics.csv (header and one row per output
time, all finite), summary.json (the required keys), cells.pvd (and
field.pvd when present) parsing as XML with every referenced file present,
parsing as VTK XML with consistent sizes, and no temporary file left.

usage: check_output_contract.py --cello EXE --prm SCENE --output DIR
"""
import csv
import math
import os
import shutil
import subprocess
import sys
import xml.etree.ElementTree as ET

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
import testing  # noqa: E402
from vtk_surface import VtkXml  # noqa: E402

args = testing.arguments("cello", "prm", "output")

problems, check = testing.problems, testing.check

shutil.rmtree(args.output, ignore_errors=True)
testing.run([args.cello, args.prm, "--output", args.output, "--quiet"])

def path(name):
    return os.path.join(args.output, name)

for name in ["parameters.prm", "statistics.csv", "summary.json", "cells.pvd"]:
    check(os.path.isfile(path(name)), f"{name} is missing")
leftovers = [f for _, _, files in os.walk(args.output) for f in files if f.endswith("tmp")]
check(not leftovers, f"temporary files left: {leftovers}")

recheck = subprocess.run([args.cello, "--check", "--quiet", path("parameters.prm")],
                         capture_output=True, text=True)
check(recheck.returncode == 0, f"parameters.prm does not pass --check: {recheck.stderr}")

summary = testing.read_summary(args.output)
for key in ["scene", "status", "effects", "field", "integrator", "steps",
            "simulated time", "wall time", "timings", "observables"]:
    check(key in summary, f"summary.json lacks '{key}'")
check(summary.get("status") == "completed", f"status is {summary.get('status')}")

rows = list(csv.reader(open(path("statistics.csv"))))
header, data = rows[0], rows[1:]
check("time" in header and "step" in header, f"statistics.csv header: {header}")
check(all(len(r) == len(header) for r in data), "ragged statistics.csv")
check(all(math.isfinite(float(v)) for r in data for v in r), "non-finite statistics")

def check_series(pvd):
    tree = ET.parse(path(pvd))
    datasets = tree.getroot().findall("./Collection/DataSet")
    check(len(datasets) == len(data), f"{pvd} lists {len(datasets)} files for {len(data)} rows")
    times = [float(d.get("timestep")) for d in datasets]
    check(times == sorted(times), f"{pvd} times are not increasing")
    for d in datasets:
        f = path(d.get("file"))
        if not check(os.path.isfile(f), f"{pvd} refers to missing {f}"):
            continue
        root = VtkXml(f).root
        check(root.tag == "VTKFile", f"{f} is not a VTK XML file")
        if root.get("type", "") in ("PUnstructuredGrid", "PPolyData", "PStructuredGrid",
                                    "PRectilinearGrid", "PImageData"):
            # A parallel record: every piece it names exists and parses.
            for piece in root.iter("Piece"):
                source = os.path.join(os.path.dirname(f), piece.get("Source"))
                if check(os.path.isfile(source), f"{f} refers to missing {source}"):
                    check(ET.parse(source).getroot().tag == "VTKFile",
                          f"{source} is not a VTK XML file")
            continue
        vtk = VtkXml(f)
        for piece in vtk.root.iter("Piece"):
            n_points = int(piece.get("NumberOfPoints"))
            n_polys = int(piece.get("NumberOfPolys", "0"))
            points = vtk.values(piece.find("./Points/DataArray"))
            check(len(points) == 3 * n_points, f"{f}: {len(points)} coordinates for {n_points} points")
            for array in piece.findall("./PointData/DataArray"):
                n = int(array.get("NumberOfComponents", "1"))
                check(len(vtk.values(array)) == n * n_points, f"{f}: size of {array.get('Name')}")
            for array in piece.findall("./CellData/DataArray"):
                check(len(vtk.values(array)) == n_polys, f"{f}: size of {array.get('Name')}")
    return len(datasets)

check_series("cells.pvd")
if os.path.isfile(path("field.pvd")):
    check_series("field.pvd")

testing.finish(ok=f"ok: {len(data)} output times in {args.output}")
