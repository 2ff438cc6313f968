#!/usr/bin/python3
# ctest: output_contract.hdf5_trajectory --cello @CELLO@ --prm @SOURCE@/prms/demo.prm
#   --output @BINARY@/contract-output/hdf5-trajectory
# labels: scene
"""Output/Format = both: cells.h5 holds every frame the .vtp files hold,
the same numbers (positions, velocity, force, aggregate, volume; topology,
cell ids and types once), and cells.xdmf indexes it: one grid per frame at
the .pvd's times, every DataItem naming a dataset of cells.h5 with the
dimensions it declares. Then a restart from a checkpoint in the middle
keeps the frames before it and writes the same ones after it.

usage: hdf5_trajectory.py --cello EXE --prm SCENE --output DIR
"""
import os
import shutil
import subprocess
import sys
import xml.etree.ElementTree as ET

import h5py
import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
import testing  # noqa: E402
from vtk_surface import VtkXml, read_pvd  # noqa: E402

args = testing.arguments("cello", "prm", "output")
problems, check = testing.problems, testing.check


def compare(directory, label):
    series = read_pvd(os.path.join(directory, "cells.pvd"))
    h5 = h5py.File(os.path.join(directory, "cells.h5"), "r")
    frames = sorted(h5["frames"].keys())
    check(len(frames) == len(series), f"{label}: {len(frames)} frames in cells.h5, "
          f"{len(series)} in cells.pvd")
    for (t, vtp), name in zip(series, frames):
        g = h5["frames"][name]
        check(g.attrs["time"] == t, f"{label}: frame {name} at {g.attrs['time']}, .pvd {t}")
        vtk = VtkXml(vtp)
        piece = vtk.root.find("./PolyData/Piece")
        arrays = {a.get("Name"): np.array(vtk.values(a)) for a in piece.iter("DataArray")}
        for key, h5key in (("positions", "positions"), ("velocity", "velocity"),
                           ("force", "force"), ("aggregate", "aggregate"), ("volume", "volume")):
            check(np.array_equal(arrays[key], g[h5key][:].ravel()),
                  f"{label}: frame {name}: {key} differs from the .vtp")
        check(np.array_equal(arrays["connectivity"], h5["topology"][:].ravel()) and
              np.array_equal(arrays["type"], h5["type"][:]) and
              np.array_equal(arrays["cell_id"], h5["cell_id"][:]),
              f"{label}: topology, type or cell_id differ from frame {name}'s .vtp")
    # The index: one grid per frame, every item a dataset of its size.
    root = ET.parse(os.path.join(directory, "cells.xdmf")).getroot()
    grids = root.findall("./Domain/Grid/Grid")
    check(len(grids) == len(series), f"{label}: cells.xdmf lists {len(grids)} frames")
    for grid, (t, _) in zip(grids, series):
        check(float(grid.find("Time").get("Value")) == t, f"{label}: xdmf time {grid.find('Time').get('Value')}")
        for item in grid.iter("DataItem"):
            file, _, path = item.text.partition(":")
            dims = tuple(int(d) for d in item.get("Dimensions").split())
            ok = file == "cells.h5" and path in h5 and \
                tuple(h5[path].shape) == (dims if len(dims) > 1 else dims[:1])
            check(ok, f"{label}: xdmf item {item.text} {dims} is not a dataset of that shape")
    return len(frames)


a = os.path.join(args.output, "A")
shutil.rmtree(args.output, ignore_errors=True)
subprocess.run([args.cello, args.prm, "--quiet", "--output", a, "--set", "Output/Format=both",
                "--set", "Scene/End time=2e-4", "--set", "Scene/Output interval=2e-5",
                "--set", "Output/Checkpoint interval=1e-4", "--set", "Output/Checkpoints kept=10"],
               check=True)
n = compare(a, "run")
b = os.path.join(args.output, "B")
shutil.copytree(a, b)
checkpoint = sorted(os.listdir(os.path.join(b, "checkpoints")))[0]
subprocess.run([args.cello, "--quiet", "--restart", os.path.join(b, "checkpoints", checkpoint),
                "--output", b],
               check=True)
compare(b, "restart")
with h5py.File(os.path.join(a, "cells.h5"), "r") as x, h5py.File(os.path.join(b, "cells.h5"), "r") as y:
    for name in x["frames"]:
        check(np.array_equal(x["frames"][name]["positions"][:], y["frames"][name]["positions"][:]),
              f"restart: frame {name} differs from the uninterrupted run's")
testing.finish("hdf5_trajectory", ok=f"ok: {n} frames")
