#!/usr/bin/python3
# ctest: mpi.failure_dump_of_the_failing_rank --cello @CELLO@ --mpirun @MPIRUN@
#   --prms @SOURCE@/prms --output @BINARY@/scene-output/mpi-failure
# labels: mpi stability
# processors: 2
"""A run with distributed cells that fails on one MPI rank stops every rank
with the exit status of a run that stopped (2) and one line (with
mpirun -q), and the failing rank leaves what one rank would:
its cells as they failed and at the last good step, and a summary.json
with status 'failed' that names the rank and the error.

The aggregation scene (fixed field) on 2 ranks with a NaN put into one
cell's force at step 20 (Fault injection, the cell by its index in the
scene). The step guard must stop the run in that step on the rank that
owns the cell, naming the cell by that same index; failure/rank-R/ must
hold the owned cells of that rank (a .vtp of each state, and the last
good state as numbers, that cell among them); the other rank writes no
dump. The same scene on one rank fails with the same message. And a
SIGTERM to the ranks (as a batch system sends it) stops them at a step
boundary with status 'interrupted' and mpirun's exit status 4.

usage: mpi_failure_dump.py --cello EXE --mpirun MPIRUN --prms DIR --output DIR
"""
import csv
import os
import re
import shutil
import signal
import subprocess
import sys
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
import testing  # noqa: E402

args = testing.arguments("cello", "mpirun", "prms", "output")
env = testing.mpi_environment(oversubscribe=False)
env.pop("CELLO_CELLS_OVER_RANKS", None)
problems, check = testing.problems, testing.check


CELL, STEP = 23, 20
effects = ("shape memory, gravity, random motility, chemotaxis, contact, adhesion, "
           "fixed nodes, substrate, incompressibility, fault injection")
settings = [f"Scene/Effects={effects}", f"Fault injection/Cell={CELL}",
            f"Fault injection/Step={STEP}", "Fault injection/Node=3",
            "Scene/End time=100", "Output/Postprocess="]


def run(directory, ranks):
    shutil.rmtree(directory, ignore_errors=True)
    command = [args.cello, os.path.join(args.prms, "aggregation-fixed.prm"), "--quiet",
               "--output", directory, *testing.sets(settings)]
    if ranks > 1:
        command = [args.mpirun, "-q", "-np", str(ranks), *command]
    result = subprocess.run(command, env=env, capture_output=True, text=True, timeout=600)
    return result


one = run(os.path.join(args.output, "np1"), 1)
check(one.returncode != 0, "one rank: the run did not fail")
expected = f"step {STEP} "
check(expected in one.stderr and f"node 3 of cell {CELL} has a non-finite force" in one.stderr,
      f"one rank: the error does not name step {STEP} and cell {CELL}: {one.stderr!r}")

directory = os.path.join(args.output, "np2")
two = run(directory, 2)
# The status of a run that stopped, as on one rank; with mpirun -q, the
# one line of the rank that failed and nothing else.
check(two.returncode == 2, f"two ranks: exit status {two.returncode}, not 2")
said = re.findall(r"^cello: run stopped \(MPI rank (\d)\): (.*)$", two.stderr, re.M)
check(len(said) == 1, f"two ranks: not one rank's error line: {two.stderr!r}")
others = [x for x in two.stderr.splitlines() if x and not x.startswith("cello: ")]
check(not others, f"two ranks (mpirun -q): more than cello's line: {others[:3]}")
if said:
    rank, message = int(said[0][0]), said[0][1]
    check(expected in message and f"node 3 of cell {CELL} has a non-finite force" in message,
          f"two ranks: the error does not name step {STEP} and cell {CELL}: {message!r}")
    dump = os.path.join(directory, "failure", f"rank-{rank}")
    check(f"{dump}/" in message, f"two ranks: the error does not name {dump}/: {message!r}")
    others = [d for d in os.listdir(os.path.join(directory, "failure"))
              if d != f"rank-{rank}"] if os.path.isdir(os.path.join(directory, "failure")) else []
    check(not others, f"two ranks: dumps of ranks that did not fail: {others}")
    for name in ("cells_failed.vtp", "cells_last_good.vtp", "state_last_good.csv"):
        path = os.path.join(dump, name)
        check(os.path.isfile(path) and os.path.getsize(path) > 0, f"two ranks: no {path}")
    rows = []
    if os.path.isfile(os.path.join(dump, "state_last_good.csv")):
        with open(os.path.join(dump, "state_last_good.csv")) as f:
            header = f.readline()
            check(header.startswith(f"# step {STEP - 1},"),
                  f"two ranks: the last good state is not step {STEP - 1}: {header!r}")
            rows = list(csv.DictReader(f))
    ids = {int(r["cell"]) for r in rows}
    check(CELL in ids, f"two ranks: cell {CELL} is not among rank {rank}'s cells")
    check(0 < len(ids) < 43, f"two ranks: rank {rank} dumped {len(ids)} cells, "
                             "not its part of the 43")
    check(all(all(map(lambda v: v == v, map(float, (r["x"], r["y"], r["z"])))) for r in rows),
          "two ranks: the last good state holds a NaN")
    summary_path = os.path.join(directory, "summary.json")
    if check(os.path.isfile(summary_path), "two ranks: no summary.json"):
        summary = testing.read_summary(directory)
        check(summary.get("status") == "failed", f"two ranks: status {summary.get('status')}")
        check(summary.get("error") == message,
              f"two ranks: summary error {summary.get('error')!r} against {message!r}")
        over = summary.get("cells over ranks", {})
        check(over.get("failed on rank") == rank and over.get("cells") == "distributed",
              f"two ranks: 'cells over ranks' {over}")
    print(f"rank {rank} failed at step {STEP} and wrote {len(ids)} cells to {dump}/")

# SIGTERM to the ranks (not to mpirun, whose own status on a signal is
# its own: 1 for Open MPI; the README says so).
directory = os.path.join(args.output, "sigterm")
shutil.rmtree(directory, ignore_errors=True)
process = subprocess.Popen([args.mpirun, "-q", "-np", "2", args.cello,
                            os.path.join(args.prms, "aggregation-fixed.prm"), "--quiet",
                            "--output", directory, "--set", "Scene/End time=100000",
                            "--set", "Output/Postprocess="], env=env,
                           stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
deadline = time.time() + 120
while time.time() < deadline and not os.path.exists(os.path.join(directory, "statistics.csv")):
    time.sleep(0.1)
time.sleep(1)
ranks = subprocess.run(["pgrep", "-P", str(process.pid)], capture_output=True,
                       text=True).stdout.split()
for pid in ranks:
    os.kill(int(pid), signal.SIGTERM)
out, err = process.communicate(timeout=120)
check(len(ranks) == 2, f"SIGTERM: found ranks {ranks}")
check(process.returncode == 4, f"SIGTERM to the ranks: mpirun exit {process.returncode}, not 4: "
      f"{err.strip()[-300:]}")
if os.path.exists(os.path.join(directory, "summary.json")):
    status = testing.read_summary(directory).get("status")
    check(status == "interrupted", f"SIGTERM to the ranks: status {status}")
print(f"SIGTERM to the 2 ranks: mpirun exit {process.returncode}")

testing.finish(ok="OK")
