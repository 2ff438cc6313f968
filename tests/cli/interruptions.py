#!/usr/bin/python3
# ctest: output_contract.interruptions --cello @CELLO@ --prm @SOURCE@/prms/demo.prm
#   --output @BINARY@/contract-output/interruptions
# labels: scene
"""Interrupted runs say so and leave whole files (issue: long runs).

1. SIGINT, SIGTERM and SIGHUP: the run stops at the next step boundary, writes
   that step's frame and a checkpoint, records status "interrupted" in
   summary.json (with the signal and the step), exits with status 4, and
   leaves no temporary file; statistics.csv has one row per .pvd entry, the
   last at the summary's simulated time, and every frame parses; the
   checkpoint continues the run (cello --restart).
2. SIGKILL mid-run leaves every earlier frame whole; a new run in the same
   directory removes the killed run's temporary files and frames. Checkpoints
   by wall time keep the newest Output/Checkpoints kept.
3. The failure/ of an earlier failed run does not survive a later
   successful run in the same directory.
4. A run stopped by SIGINT and restarted from the checkpoint the signal
   wrote ends with the uninterrupted run's files, byte for byte.

usage: interruptions.py --cello EXE --prm SCENE --output DIR
"""
import os
import shutil
import signal
import subprocess
import sys
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
import testing  # noqa: E402
from vtk_surface import read_pvd, read_vtp  # noqa: E402

args = testing.arguments("cello", "prm", "output")

# Long enough never to end by itself within the test; an output every
# 100 steps.
LONG = ["--set", "Scene/End time=100", "--set", "Scene/Output interval=1e-4"]
problems, check = testing.problems, testing.check


def temporaries(directory):
    return [os.path.join(d, f) for d, _, files in os.walk(directory)
            for f in files if f.endswith("tmp")]


def start(directory, extra=()):
    return subprocess.Popen([args.cello, args.prm, "--quiet", "--output", directory,
                             *LONG, *extra], stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True)


def wait_for_frames(directory, process, n=5, limit=60):
    """Waits until the run has written n frames (or ended)."""
    deadline = time.time() + limit
    while time.time() < deadline and process.poll() is None:
        pvd = os.path.join(directory, "cells.pvd")
        if os.path.exists(pvd) and open(pvd).read().count("<DataSet") >= n:
            return
        time.sleep(0.05)


def frames_whole(directory, label):
    rows = testing.read_statistics(directory)
    series = read_pvd(os.path.join(directory, "cells.pvd"))
    for t, f in series:
        try:
            points, triangles, _ = read_vtp(f)
            check(len(points) > 0 and len(triangles) > 0, f"{label}: {f} is empty")
        except Exception as e:  # a half-written frame
            check(False, f"{label}: {f} does not parse: {e}")
    return rows, series


for name, number in (("SIGINT", signal.SIGINT), ("SIGTERM", signal.SIGTERM),
                     ("SIGHUP", signal.SIGHUP)):
    directory = os.path.join(args.output, name.lower())
    shutil.rmtree(directory, ignore_errors=True)
    process = start(directory)
    wait_for_frames(directory, process)
    process.send_signal(number)
    out, err = process.communicate(timeout=60)
    check(process.returncode == 4, f"{name}: exit status {process.returncode}, not 4 ({err.strip()})")
    check(f"interrupted by {name}" in err, f"{name}: the closing line does not say so: {err.strip()}")
    summary = testing.read_summary(directory)
    check(summary["status"] == "interrupted", f"{name}: status '{summary['status']}'")
    check(name in summary.get("error", ""), f"{name}: summary does not name the signal")
    rows, series = frames_whole(directory, name)
    check(len(rows) == len(series) > 1,
          f"{name}: {len(rows)} statistics rows for {len(series)} frames")
    check(abs(float(rows[-1]["time"]) - summary["simulated time"]) <= 1e-12 and
          abs(series[-1][0] - summary["simulated time"]) <= 1e-12,
          f"{name}: the last row ({rows[-1]['time']}) and frame ({series[-1][0]}) "
          f"are not at the summary's time {summary['simulated time']}")
    check(int(float(rows[-1]["step"])) == summary["steps"],
          f"{name}: last row at step {rows[-1]['step']}, summary {summary['steps']}")
    check(not temporaries(directory), f"{name}: left {temporaries(directory)}")
    # The checkpoint written at the interruption continues the run (here
    # for 100 more steps: a restart may change the end time).
    saved = sorted(os.listdir(os.path.join(directory, "checkpoints"))) \
        if os.path.isdir(os.path.join(directory, "checkpoints")) else []
    if check(len(saved) == 1, f"{name}: checkpoints {saved}, expected the interruption's"):
        end = summary["simulated time"] + 100 * 1e-6
        result = subprocess.run([args.cello, "--quiet", "--restart",
                                 os.path.join(directory, "checkpoints", saved[0]),
                                 "--set", f"Scene/End time={end!r}"],
                                capture_output=True, text=True)
        after = testing.read_summary(directory)
        check(result.returncode == 0 and after["status"] == "completed" and
              after["steps"] == summary["steps"] + 100,
              f"{name}: the restart from {saved[0]} ended with {result.returncode}, "
              f"{after['status']} after {after['steps']} steps: {result.stderr.strip()}")
        rows, series = frames_whole(directory, name + " restarted")
        check(len(rows) == len(series), f"{name} restarted: {len(rows)} rows for {len(series)} frames")
    print(f"{name}: stopped at step {summary['steps']} (t = {summary['simulated time']} s), "
          f"{len(series)} frames, status {summary['status']}, exit {process.returncode}; "
          f"restarted from its checkpoint to step {summary['steps'] + 100}")

# SIGKILL at several moments: every frame the .pvd lists is whole; a new
# run in the same directory starts clean.
directory = os.path.join(args.output, "sigkill")
shutil.rmtree(directory, ignore_errors=True)
for delay in (0.0, 0.013, 0.029):
    process = start(directory)
    wait_for_frames(directory, process, 3)
    time.sleep(delay)
    process.kill()
    process.communicate()
    frames_whole(directory, f"SIGKILL after {delay} s")
# A failure dump of an earlier failed run goes with the next run there.
failed = subprocess.run([args.cello, args.prm, "--quiet", "--output", directory,
                         "--set", "Scene/Effects=gravity, fault injection",
                         "--set", "Fault injection/Step=5"], capture_output=True, text=True)
check(failed.returncode == 2 and os.path.isdir(os.path.join(directory, "failure")),
      f"the fault-injected run did not fail with a dump ({failed.returncode}): {failed.stderr}")
result = subprocess.run([args.cello, args.prm, "--quiet", "--output", directory],
                        capture_output=True, text=True)
check(result.returncode == 0, f"rerun after a failure failed: {result.stderr}")
check(not os.path.exists(os.path.join(directory, "failure")),
      "a stale failure/ survived a successful run")
check(not temporaries(directory), f"the rerun left {temporaries(directory)}")
rows, series = frames_whole(directory, "rerun")
names = sorted(os.listdir(os.path.join(directory, "vtk")))
check(len(names) == len(series), f"rerun: {len(names)} files in vtk/ for {len(series)} frames")
check(len(rows) == len(series), f"rerun: {len(rows)} rows for {len(series)} frames")

# A run stopped by SIGINT off the output grid and restarted ends with the
# files of the run that was not stopped, byte for byte (the signal's frame
# is not counted by the checkpoint, and the restart removes it).
stopped = os.path.join(args.output, "sigint-restarted")
shutil.rmtree(stopped, ignore_errors=True)
process = start(stopped)
wait_for_frames(stopped, process, 7)
process.send_signal(signal.SIGINT)
process.communicate(timeout=60)
summary = testing.read_summary(stopped)
end = repr(summary["simulated time"] + 250 * 1e-6)
saved = sorted(os.listdir(os.path.join(stopped, "checkpoints")))
subprocess.run([args.cello, "--quiet", "--restart", os.path.join(stopped, "checkpoints", saved[-1]),
                "--set", f"Scene/End time={end}"], check=True)
whole = os.path.join(args.output, "sigint-uninterrupted")
shutil.rmtree(whole, ignore_errors=True)
subprocess.run([args.cello, args.prm, "--quiet", "--output", whole, *LONG,
                "--set", f"Scene/End time={end}"], check=True)
for name in ["statistics.csv", "cells.pvd"] + \
        ["vtk/" + f for f in sorted(os.listdir(os.path.join(whole, "vtk")))]:
    same = os.path.exists(os.path.join(stopped, name)) and \
        open(os.path.join(stopped, name), "rb").read() == open(os.path.join(whole, name), "rb").read()
    check(same, f"SIGINT at step {summary['steps']} and restart: {name} differs from the "
          "uninterrupted run's")
check(sorted(os.listdir(os.path.join(stopped, "vtk"))) == sorted(os.listdir(os.path.join(whole, "vtk"))),
      "SIGINT and restart: other frames than the uninterrupted run's")
print(f"SIGINT at step {summary['steps']} (off the output grid: "
      f"{summary['steps'] % 100 != 0}), restarted to t = {end} s: byte for byte the "
      "uninterrupted run's files")

# Checkpoints by wall time, the newest Checkpoints kept of them staying.
directory = os.path.join(args.output, "wall")
shutil.rmtree(directory, ignore_errors=True)
subprocess.run([args.cello, args.prm, "--quiet", "--output", directory,
                "--set", "Scene/End time=1", "--set", "Output/Checkpoint wall interval=0.002",
                "--set", "Output/Checkpoints kept=2"], check=True)
saved = sorted(os.listdir(os.path.join(directory, "checkpoints")))
check(1 <= len(saved) <= 2, f"wall-time checkpoints: {saved} (at most 2 kept)")
print(f"wall-time checkpoints kept: {saved}")

testing.finish("interruptions")
