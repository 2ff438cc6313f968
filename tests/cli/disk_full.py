#!/usr/bin/python3
# ctest: output_contract.disk_full --cello @CELLO@ --prm @SOURCE@/prms/demo.prm
#   --output @BINARY@/contract-output/disk-full
# labels: scene
# skip return code: 77
"""A full disk: a run whose output cannot fit on it is refused before it
starts (exit 1, naming Scene/Output interval, writing nothing); one that
fills it anyway (here: told by Scene/Disk limit that there is room, as when
another process fills the disk) stops (exit 2) with a message that names
the first file that could not be written, and every frame written before
it is whole (cells.pvd lists only whole frames, statistics.csv only whole
rows).

The output goes to a tmpfs of a few hundred kB mounted for the test (root
only); where mounting is not allowed the test is skipped (exit 77).

usage: disk_full.py --cello EXE --prm SCENE --output DIR
"""
import os
import subprocess
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
import testing  # noqa: E402
from vtk_surface import read_pvd, read_vtp  # noqa: E402

args = testing.arguments("cello", "prm", "output")

mount = os.path.join(args.output, "tiny")
os.makedirs(mount, exist_ok=True)
subprocess.run(["umount", mount], capture_output=True)
if subprocess.run(["mount", "-t", "tmpfs", "-o", "size=400k", "tmpfs", mount],
                  capture_output=True).returncode != 0:
    print("disk_full: cannot mount a tmpfs here (not root, or no CAP_SYS_ADMIN): skipped")
    sys.exit(77)
problems = testing.problems
try:
    directory = os.path.join(mount, "run")
    command = [args.cello, args.prm, "--quiet", "--output", directory,
               "--set", "Scene/End time=1e-2", "--set", "Scene/Output interval=1e-5",
               "--set", "Output/VTK encoding=ascii"]
    refused = subprocess.run(command, capture_output=True, text=True)
    if refused.returncode != 1 or "entry 'Scene/Output interval'" not in refused.stderr \
            or "free where it writes" not in refused.stderr or os.path.exists(directory):
        problems.append(f"the run that cannot fit was not refused at the start, naming "
                        f"Scene/Output interval (exit {refused.returncode}): "
                        f"{refused.stderr.strip()}")
    print(refused.stderr.strip())
    result = subprocess.run(command + ["--set", "Scene/Disk limit=1000"],
                            capture_output=True, text=True)
    err = result.stderr.strip()
    print(err)
    if result.returncode != 2:
        problems.append(f"exit status {result.returncode}, not 2")
    first = err.split("cannot write '", 1)[1].split("'", 1)[0] if "cannot write '" in err else ""
    if not first:
        problems.append("the message names no file that could not be written")
    series = read_pvd(os.path.join(directory, "cells.pvd"))
    for t, f in series:
        try:
            read_vtp(f)
        except Exception as e:
            problems.append(f"{f} (listed in cells.pvd) is not whole: {e}")
    rows = testing.read_statistics(directory)
    if any(None in r.values() or len(r) != len(rows[0]) for r in rows):
        problems.append("statistics.csv has a cut row")
    if not (len(series) - 1 <= len(rows) <= len(series)):
        problems.append(f"{len(rows)} statistics rows for {len(series)} frames")
    leftovers = [os.path.join(d, f) for d, _, fs in os.walk(directory) for f in fs
                 if f.endswith("tmp")]
    if leftovers:
        problems.append(f"left {leftovers}")
    print(f"disk_full: stopped with {len(series)} whole frames and {len(rows)} rows; "
          f"the first file that could not be written: {first}")
finally:
    subprocess.run(["umount", mount], capture_output=True)
testing.finish("disk_full")
