#!/usr/bin/python3
"""Runs a scene that must complete in a known number of steps: exit status
0, summary.json "completed" with that many steps (and field steps, when
given) and the simulated time equal to Scene/End time; statistics.csv has
one row per output. A deterministic count, never a wall time.

usage: expect_steps.py --steps N [--field-steps M] [--outputs K]
                       --output DIR -- CMD...
"""
import argparse
import csv
import json
import os
import shutil
import subprocess
import sys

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
    summary = json.load(open(os.path.join(args.output, "summary.json")))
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
        rows = list(csv.DictReader(open(os.path.join(args.output, "statistics.csv"))))
        if len(rows) != args.outputs:
            problems.append(f"{len(rows)} outputs, expected {args.outputs}")
print("summary:", {k: summary[k] for k in ("status", "steps", "simulated time", "work")}
      if result.returncode == 0 else result.stderr.strip())
if problems:
    sys.exit("FAILED: " + "; ".join(problems))
