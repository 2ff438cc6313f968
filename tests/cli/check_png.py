#!/usr/bin/python3
"""Runs a plotting command and checks that it wrote a non-trivial PNG.

usage: check_png.py FILE.png -- CMD...
"""
import os
import subprocess
import sys

png, command = sys.argv[1], sys.argv[3:]
if os.path.exists(png):
    os.remove(png)
result = subprocess.run(command, capture_output=True, text=True)
if result.returncode != 0:
    sys.exit(f"plot command failed ({result.returncode}): {result.stderr}")
with open(png, "rb") as f:
    data = f.read()
if not data.startswith(b"\x89PNG\r\n\x1a\n") or len(data) < 5000:
    sys.exit(f"{png} is not a plausible PNG ({len(data)} bytes)")
print(f"ok: {png}, {len(data)} bytes")
