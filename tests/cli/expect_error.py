#!/usr/bin/python3
"""Runs a command that must fail on bad input: checks its exit status, that
stderr contains a message fragment on one line, and that no output
directory was created (the command gets --output DIR when it runs a scene).

usage: expect_error.py --status N --fragment TEXT --output DIR
                       [--no-output-option] -- CMD...

--no-output-option: the command names its own --output (the case under
test); DIR must still not be created.
"""
import argparse
import os
import shutil
import subprocess
import sys

parser = argparse.ArgumentParser()
parser.add_argument("--status", type=int, required=True)
parser.add_argument("--fragment", required=True)
parser.add_argument("--output", required=True)
parser.add_argument("--no-output-option", action="store_true")
parser.add_argument("command", nargs=argparse.REMAINDER)
args = parser.parse_args()
command = args.command[1:] if args.command[:1] == ["--"] else args.command

shutil.rmtree(args.output, ignore_errors=True)
if "--print-parameters" not in command and not args.no_output_option:
    command = command + ["--output", args.output]
result = subprocess.run(command, capture_output=True, text=True, errors="replace")
problems = []
if result.returncode != args.status:
    problems.append(f"exit status {result.returncode}, expected {args.status}")
if args.fragment not in result.stderr:
    problems.append(f"stderr lacks: {args.fragment!r}")
error_lines = [l for l in result.stderr.splitlines() if l.startswith("cello: error:")]
if len(error_lines) != 1:
    problems.append(f"expected exactly one 'cello: error:' line, got {len(error_lines)}")
if os.path.exists(args.output):
    problems.append(f"output directory {args.output} was created")
if result.stdout.strip() and "--print-parameters" not in command:
    problems.append(f"unexpected stdout: {result.stdout!r}")
print("command:", " ".join(command))
print("stderr:", result.stderr.strip())
if problems:
    print("FAILED:", "; ".join(problems))
    sys.exit(1)
print("ok")
