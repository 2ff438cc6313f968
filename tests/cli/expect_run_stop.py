#!/usr/bin/python3
# A run that must stop: a node stepping farther than the contact distance
# in one step.
# ctest: run_stop.node_step_beyond_contact_distance
#   --fragment "more than Contact/Distance"
#   --output @BINARY@/run-stop-output/node-step
#   -- @CELLO@ @SOURCE@/prms/aggregation-fixed.prm
#   --set "Random motility/Force=2000" --set "Scene/End time=1"
# labels: unit
"""Runs a scene that must stop during the run: exit status 2, the message
fragment on stderr, and a summary.json in the output directory whose
status is "failed" and whose error holds the fragment (the last good
output stays).

usage: expect_run_stop.py --fragment TEXT --output DIR -- CMD...
"""
import argparse
import os
import shutil
import subprocess
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
import testing  # noqa: E402

parser = argparse.ArgumentParser()
parser.add_argument("--fragment", required=True)
parser.add_argument("--output", required=True)
parser.add_argument("command", nargs=argparse.REMAINDER)
args = parser.parse_args()
command = (args.command[1:] if args.command[:1] == ["--"] else args.command) + \
    ["--output", args.output, "--quiet"]
shutil.rmtree(args.output, ignore_errors=True)
result = subprocess.run(command, capture_output=True, text=True, errors="replace")
problems = []
if result.returncode != 2:
    problems.append(f"exit status {result.returncode}, expected 2")
if args.fragment not in result.stderr:
    problems.append(f"stderr lacks: {args.fragment!r}")
summary_path = os.path.join(args.output, "summary.json")
if not os.path.exists(summary_path):
    problems.append("no summary.json")
else:
    summary = testing.read_summary(args.output)
    if summary.get("status") != "failed" or args.fragment not in summary.get("error", ""):
        problems.append(f"summary.json status {summary.get('status')!r}, "
                        f"error {summary.get('error')!r}")
print("stderr:", result.stderr.strip())
if problems:
    sys.exit("FAILED: " + "; ".join(problems))
print("ok")
