#!/usr/bin/python3
"""Runs a scene test and compares summary.json with expected values.

The expected file maps a '/'-separated key of summary.json to either an
exact value or {"value": v, "rel": r} / {"value": v, "abs": a}; each
tolerance says how far the result may be from the value, and the value
comes from an analytic solution or a property, written in "why".

usage: check_scene.py --cello EXE --prm SCENE --expected JSON --output DIR
"""
import argparse
import json
import shutil
import subprocess
import sys

parser = argparse.ArgumentParser()
parser.add_argument("--cello", required=True)
parser.add_argument("--prm", required=True)
parser.add_argument("--expected", required=True)
parser.add_argument("--output", required=True)
args = parser.parse_args()

shutil.rmtree(args.output, ignore_errors=True)
run = subprocess.run([args.cello, args.prm, "--output", args.output, "--quiet"],
                     capture_output=True, text=True)
if run.returncode != 0:
    print(run.stdout, run.stderr)
    sys.exit(f"cello exited with {run.returncode}")
summary = json.load(open(f"{args.output}/summary.json"))
expected = json.load(open(args.expected))

failures = []
for key, want in expected.items():
    if key == "why":
        continue
    got = summary
    for part in key.split("/"):
        got = got[part]
    if isinstance(want, dict):
        value = want["value"]
        tolerance = want.get("abs", abs(value) * want.get("rel", 0))
        ok = abs(got - value) <= tolerance
        print(f"{key}: {got!r} vs {value!r} ± {tolerance:g}: {'ok' if ok else 'FAIL'}")
    else:
        ok = got == want
        print(f"{key}: {got!r} vs {want!r}: {'ok' if ok else 'FAIL'}")
    if not ok:
        failures.append(key)
if failures:
    sys.exit("FAILED: " + ", ".join(failures))
