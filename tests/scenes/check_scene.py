#!/usr/bin/python3
"""Runs a scene test and compares summary.json with expected values.

The expected file maps a '/'-separated key of summary.json to either an
exact value or {"value": v, "rel": r} / {"value": v, "abs": a}; each
tolerance says how far the result may be from the value, and the value
comes from an analytic solution or a property, written in "why".

usage: check_scene.py --cello EXE --prm SCENE --expected JSON --output DIR
"""
import json
import os
import shutil
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
import testing  # noqa: E402

parser = testing.parser("cello", "prm", "output")
parser.add_argument("--expected", required=True)
args = parser.parse_args()

shutil.rmtree(args.output, ignore_errors=True)
testing.run([args.cello, args.prm, "--output", args.output, "--quiet"])
summary = testing.read_summary(args.output)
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
