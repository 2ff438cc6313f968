#!/usr/bin/python3
"""Runs one libFuzzer harness for a bounded number of inputs from its seed
corpus and its regressions (every crash found so far), in a fresh working
corpus, and fails on any crash, leak, sanitizer report or timeout.

usage: run_fuzzer.py EXE SEEDS REGRESSIONS WORKDIR [RUNS]
"""
import os
import shutil
import subprocess
import sys

exe, seeds, regressions, work = sys.argv[1:5]
runs = sys.argv[5] if len(sys.argv) > 5 else "20000"
shutil.rmtree(work, ignore_errors=True)
corpus = os.path.join(work, "corpus")
os.makedirs(corpus)
inputs = [d for d in (seeds, regressions) if os.path.isdir(d)]
command = [exe, f"-runs={runs}", "-seed=1", "-max_len=4096", "-timeout=10",
           "-rss_limit_mb=2048", f"-artifact_prefix={work}/", corpus] + inputs
print(" ".join(command), flush=True)
result = subprocess.run(command, cwd=work, capture_output=True, text=True, errors="replace")
log = result.stderr.splitlines()
print("\n".join(line for line in log if line.startswith(("Done", "INFO: seed",
                                                          "SUMMARY", "==")) or "ERROR" in line))
artifacts = [f for f in os.listdir(work) if f.startswith(("crash-", "leak-", "timeout-", "oom-"))]
if result.returncode != 0 or artifacts:
    print("\n".join(log[-40:]))
    sys.exit(f"fuzzer failed (exit {result.returncode}); inputs kept in {work}: {artifacts}; "
             "add each to tests/fuzz/regressions/ once fixed")
print(f"{os.path.basename(exe)}: {runs} inputs, no crash")
