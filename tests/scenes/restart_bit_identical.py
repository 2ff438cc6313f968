#!/usr/bin/python3
# ctest: mpi.restart_bit_identical --cello @CELLO@ --mpirun @MPIRUN@
#   --prms @SOURCE@/prms --output @BINARY@/scene-output/restart
# labels: mpi scene
# processors: 2
# run serial
"""Checkpoints and restart (cello --restart): a run restarted from any of
its checkpoints writes the same statistics.csv, cells.pvd and cell .vtp
files, byte for byte, as the run that was not interrupted.

For each case: run A writes a checkpoint every Output/Checkpoint interval;
a copy of A's directory is restarted from a middle checkpoint (B, with 1
or 2 threads, or on 1 or 2 MPI ranks) and from the last but one (C), and
their files are compared with A's. Then a run is killed with SIGKILL at a
random moment after its first checkpoint, restarted from its newest
checkpoint, and must end with A's files. A checkpoint written with the
cells distributed over 2 ranks restarts on 4 and on 1 with A's files. A
checkpoint written on 2 MPI ranks restarted on 1 rank (and one of 1 on 2)
continues from the same state; the field's solver then sums in another
order, so the field after
the restart agrees with A's to 1e-10 (relative), not bitwise, and the
cells in contact amplify that (doc/restart.md). And the
refusals: a truncated checkpoint, a changed parameter that cannot change
mid-run, a checkpoint of another version, a scene file next to --restart.

usage: restart_bit_identical.py --cello EXE --mpirun MPIRUN --prms DIR --output DIR
"""
import filecmp
import glob
import os
import random
import shutil
import signal
import subprocess
import sys
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
import testing  # noqa: E402
from vtk_surface import frame_files, read_cells, read_pvd  # noqa: E402

args = testing.arguments("cello", "mpirun", "prms", "output")
env = testing.mpi_environment()
problems, check = testing.problems, testing.check


def cello(arguments, ranks=0, threads=1, check_status=True):
    command = ([args.mpirun, "-np", str(ranks)] if ranks else []) + \
        [args.cello, "--quiet", "--threads", str(threads), *arguments]
    result = subprocess.run(command, capture_output=True, text=True, env=env)
    if check_status and result.returncode != 0:
        sys.exit(f"restart_bit_identical: {' '.join(command)} failed:\n{result.stderr}")
    return result


def same_files(a, b, label, same_ranks=True):
    """statistics.csv, cells.pvd and every cells .vtp of a and b are equal,
    byte for byte. Written on other numbers of ranks with the cells
    distributed (one .vtp piece per rank under a .pvtp), the frames are
    compared cell by cell, exactly, and cells.pvd by its times."""
    check(filecmp.cmp(os.path.join(a, "statistics.csv"), os.path.join(b, "statistics.csv"),
                      shallow=False), f"{label}: statistics.csv differs")
    if same_ranks:
        check(filecmp.cmp(os.path.join(a, "cells.pvd"), os.path.join(b, "cells.pvd"),
                          shallow=False), f"{label}: cells.pvd differs")
        frames_a = sorted(f for f in os.listdir(os.path.join(a, "vtk")) if f.startswith("cells_"))
        frames_b = sorted(f for f in os.listdir(os.path.join(b, "vtk")) if f.startswith("cells_"))
        check(frames_a == frames_b, f"{label}: frames {len(frames_b)} against {len(frames_a)}")
        differing = [f for f in frames_a if f in frames_b and not filecmp.cmp(
            os.path.join(a, "vtk", f), os.path.join(b, "vtk", f), shallow=False)]
    else:
        times = [[t for t, _ in read_pvd(os.path.join(d, "cells.pvd"))] for d in (a, b)]
        check(times[0] == times[1], f"{label}: cells.pvd lists other times")
        frames_a, frames_b = frame_files(a), frame_files(b)
        check(sorted(frames_a) == sorted(frames_b),
              f"{label}: frames {len(frames_b)} against {len(frames_a)}")
        differing = [n for n in sorted(frames_a) if n in frames_b and
                     read_cells(frames_a[n]) != read_cells(frames_b[n])]
    check(not differing, f"{label}: {len(differing)} frames differ, first {differing[:1]}")
    leftovers = [f for f in glob.glob(os.path.join(b, "**", "*tmp"), recursive=True)]
    check(not leftovers, f"{label}: left {leftovers}")


def checkpoints(directory):
    return sorted(glob.glob(os.path.join(directory, "checkpoints", "checkpoint_*.h5")))


def restarted(a, name, checkpoint, ranks=0, threads=1):
    b = os.path.join(args.output, name)
    shutil.rmtree(b, ignore_errors=True)
    shutil.copytree(a, b)
    cello(["--restart", os.path.join(b, "checkpoints", os.path.basename(checkpoint)),
           "--output", b], ranks, threads)
    return b


# (name, scene, settings, ranks of A, restarts as (ranks, threads))
CASES = [
    ("demo", "demo.prm", ["Scene/End time=0.05", "Output/Checkpoint interval=0.01"], 0,
     [(0, 1)]),
    ("optical-tweezers-membrane (static)", "optical-tweezers-membrane.prm",
     ["Output/Checkpoint interval=1"], 0, [(0, 1), (0, 2)]),
    ("rbc-stretching (sub-stepped)", "rbc-stretching.prm",
     ["Scene/End time=0.2", "Output/Checkpoint interval=0.04", "Scene/Output interval=0.02",
      "Cells/Mesh=red cell 2"], 0, [(0, 1)]),
    ("compression-cell1", "compression-cell1.prm",
     ["Scene/End time=0.4", "Output/Checkpoint interval=0.05"], 0, [(0, 1), (0, 2)]),
    ("aggregation-fixed", "aggregation-fixed.prm",
     ["Scene/End time=600", "Output/Checkpoint interval=100"], 0, [(0, 1), (0, 2)]),
    ("aggregation-diffusion", "aggregation-diffusion.prm",
     ["Scene/End time=600", "Output/Checkpoint interval=100"], 0, [(0, 1), (2, 1)]),
    ("aggregation-diffusion-np2", "aggregation-diffusion.prm",
     ["Scene/End time=600", "Output/Checkpoint interval=100"], 2, [(2, 1), (0, 1)]),
    # Cells distributed over 2 ranks (no field to partition): the
    # checkpoint holds the cells gathered by id, and 4 ranks or 1 go on
    # from it bit for bit.
    ("aggregation-fixed-np2 (distributed cells)", "aggregation-fixed.prm",
     ["Scene/End time=600", "Output/Checkpoint interval=100"], 2, [(4, 1), (0, 1)]),
]
for name, scene, settings, ranks, restarts in CASES:
    a = os.path.join(args.output, name, "A")
    shutil.rmtree(os.path.dirname(a), ignore_errors=True)
    sets = [x for s in settings + ["Output/Checkpoints kept=100", "Output/Postprocess="]
            for x in ("--set", s)]
    cello([os.path.join(args.prms, scene), "--output", a, *sets], ranks)
    written = checkpoints(a)
    if not check(len(written) >= 3, f"{name}: {len(written)} checkpoints written"):
        continue
    for r, threads in restarts:
        for which in (len(written) // 2, len(written) - 2):
            label = f"{name}: restart from {os.path.basename(written[which])} " \
                    f"on {r or 1} rank(s), {threads} thread(s), written on {ranks or 1}"
            b = restarted(a, os.path.join(name, f"B{which}-np{r}-t{threads}"),
                          written[which], r, threads)
            if (r or 1) == (ranks or 1) or "fixed" in scene:
                same_files(a, b, label, (r or 1) == (ranks or 1))
            else:
                # Another number of ranks: the same state goes on, but the
                # field's CG sums its dot products in another order, so
                # the field agrees to round-off amplified by the solve
                # (its Solver tolerance is a relative residual of 1e-12;
                # the bound is 1e-10), and the cells in contact amplify it
                # (reported, not bounded: contact events are thresholds).
                rows_a = testing.read_statistics(a)
                rows_b = testing.read_statistics(b)
                check(len(rows_a) == len(rows_b), f"{label}: {len(rows_b)} rows for {len(rows_a)}")
                worst, cells = 0.0, 0.0
                for x, y in zip(rows_a, rows_b):
                    for column in ("field_total_amount", "field_l2_norm", "field_max"):
                        u, v = float(x[column]), float(y[column])
                        worst = max(worst, abs(u - v) / max(abs(u), 1e-300))
                    u, v = float(x["mean_distance_to_clump"]), float(y["mean_distance_to_clump"])
                    cells = max(cells, abs(u - v) / max(abs(u), 1e-300))
                check(worst <= 1e-10, f"{label}: the field differs by {worst:.2e} (relative) > 1e-10")
                print(f"{label}: the field agrees to {worst:.1e}, the cells' mean distance "
                      f"to the clump to {cells:.1e} (relative)")
            print(f"{label}: checked")

# SIGKILL at a random moment after the first checkpoint, then a restart
# from the newest one: the same final files.
rng = random.Random(20261215)
scene = os.path.join(args.prms, "aggregation-fixed.prm")
sets = ["--set", "Scene/End time=600", "--set", "Output/Checkpoint interval=100",
        "--set", "Output/Checkpoints kept=2", "--set", "Output/Postprocess="]
a = os.path.join(args.output, "aggregation-fixed", "A")
for attempt in range(2):
    k = os.path.join(args.output, f"sigkill-{attempt}")
    shutil.rmtree(k, ignore_errors=True)
    process = subprocess.Popen([args.cello, scene, "--quiet", "--output", k, *sets],
                               stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    deadline = time.time() + 120
    while time.time() < deadline and not checkpoints(k) and process.poll() is None:
        time.sleep(0.02)
    time.sleep(rng.uniform(0, 1.5))
    process.send_signal(signal.SIGKILL)
    process.wait()
    newest = checkpoints(k)
    if not check(newest, f"SIGKILL {attempt}: no checkpoint to restart from"):
        continue
    cello(["--restart", newest[-1]])
    same_files(a, k, f"SIGKILL {attempt} (restarted from {os.path.basename(newest[-1])})")
    print(f"SIGKILL {attempt}: restarted from {os.path.basename(newest[-1])}: checked")

# Refusals, one line each, exit status 1.
source = checkpoints(a)[0]
bad = os.path.join(args.output, "refusals")
shutil.rmtree(bad, ignore_errors=True)
os.makedirs(bad)
truncated = os.path.join(bad, "truncated.h5")
data = open(source, "rb").read()
open(truncated, "wb").write(data[: len(data) // 2])
import h5py  # noqa: E402
# A byte inside the node positions' stored data (where HDF5 put it: the
# middle of the file may be padding no dataset owns).
with h5py.File(source, "r") as f:
    positions = f["population/positions"]
    offset = positions.id.get_offset()
    check(offset is not None, "population/positions has no contiguous storage to corrupt")
    offset += positions.id.get_storage_size() // 2
flipped = os.path.join(bad, "flipped.h5")
corrupt = bytearray(data)
corrupt[offset] ^= 0xFF
open(flipped, "wb").write(bytes(corrupt))
other_version = os.path.join(bad, "other_version.h5")
shutil.copyfile(source, other_version)
with h5py.File(other_version, "r+") as f:
    f.attrs["cello version"] = "0.0.1"
for label, arguments, expected in [
        ("truncated", ["--restart", truncated, "--output", os.path.join(bad, "o1")], "truncated.h5"),
        ("a flipped byte", ["--restart", flipped, "--output", os.path.join(bad, "o2")], "flipped.h5"),
        ("another version", ["--restart", other_version, "--output", os.path.join(bad, "o3")],
         "written by cello 0.0.1"),
        # (In the run's own folder: any other is refused before the scene
        # is read; tests/cli/output_folder.py.)
        ("a changed number of cells", ["--restart", source, "--set", "Cells/Number of cells=40"],
         "Cells/Number of cells"),
        ("a scene file too", [scene, "--restart", source], "takes no scene file")]:
    result = cello(arguments, check_status=False)
    lines = [l for l in result.stderr.splitlines() if not l.startswith("cello: note:")]
    check(result.returncode == 1 and len(lines) == 1 and expected in lines[0],
          f"refusal of {label}: exit {result.returncode}, {result.stderr.strip()!r}")
    print(f"refused {label}: {lines[0] if lines else '(nothing)'}")

testing.finish("restart_bit_identical")
