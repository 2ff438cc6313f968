#!/usr/bin/python3
# The time grid in integers: a short last step lands on End time, outputs
# every Output interval / Time step steps and at the end; one step of 1e12 s
# (implicit Euler) is one step, with no loop over the outputs it spans.
# labels: unit
# ctest: run.short_last_step_and_output_grid --steps 11 --outputs 7
#   --output @BINARY@/run-output/short-last-step
#   -- @CELLO@ @SOURCE@/prms/demo.prm
#   --set "Scene/End time=1.05e-5" --set "Scene/Output interval=2e-6"
# ctest: run.one_step_of_1e12_s --steps 1 --field-steps 1 --outputs 2
#   --output @BINARY@/run-output/one-huge-step
#   -- @CELLO@ @SOURCE@/prms/field-point-source.prm
#   --set "Scene/End time=1e12" --set "Scene/Time step=1e12"
#   --set "Scene/Output interval=1e12"
#   --set "Field/Diffusion/Time scheme=implicit Euler"
"""Runs a scene that must complete in a known number of steps: exit status
0, summary.json "completed" with that many steps (and field steps, when
given) and the simulated time equal to Scene/End time; statistics.csv has
one row per output. A deterministic count, never a wall time.

usage: expect_steps.py --steps N [--field-steps M] [--outputs K]
                       --output DIR -- CMD...
"""
import argparse
import os
import shutil
import subprocess
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
import testing  # noqa: E402

parser = argparse.ArgumentParser()
parser.add_argument("--steps", type=int, required=True)
parser.add_argument("--field-steps", type=int)
parser.add_argument("--outputs", type=int)
parser.add_argument("--output", required=True)
parser.add_argument("command", nargs=argparse.REMAINDER)
args = parser.parse_args()
command = (args.command[1:] if args.command[:1] == ["--"] else args.command) + \
    ["--output", args.output, "--quiet"]
shutil.rmtree(args.output, ignore_errors=True)
result = subprocess.run(command, capture_output=True, text=True, errors="replace")
problems = []
if result.returncode != 0:
    problems.append(f"exit status {result.returncode}: {result.stderr.strip()}")
else:
    summary = testing.read_summary(args.output)
    end_time = None
    for line in open(os.path.join(args.output, "parameters.prm")):
        words = line.split("=", 1)
        if words[0].split() == ["set", "End", "time"]:
            end_time = float(words[1].split("#")[0])
            break
    if summary["status"] != "completed":
        problems.append(f"status {summary['status']!r}")
    if summary["steps"] != args.steps:
        problems.append(f"{summary['steps']} steps, expected {args.steps}")
    if end_time is None or summary["simulated time"] != end_time:
        problems.append(f"simulated time {summary['simulated time']}, End time {end_time}")
    if args.field_steps is not None and summary["work"]["field steps"] != args.field_steps:
        problems.append(f"{summary['work']['field steps']} field steps, "
                        f"expected {args.field_steps}")
    if args.outputs is not None:
        rows = testing.read_statistics(args.output)
        if len(rows) != args.outputs:
            problems.append(f"{len(rows)} outputs, expected {args.outputs}")
print("summary:", {k: summary[k] for k in ("status", "steps", "simulated time", "work")}
      if result.returncode == 0 else result.stderr.strip())
if problems:
    sys.exit("FAILED: " + "; ".join(problems))
