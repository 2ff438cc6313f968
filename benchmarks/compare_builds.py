#!/usr/bin/python3
"""Is a change faster? Paired runs of one Google Benchmark binary from two
builds (the code before a change, built beside the tree, and after it):
each round runs both, one right after the other, the order swapped from
round to round so that neither always runs first; each benchmark of the
filter gives a ratio t(new) / t(old) per round. On a shared VM whose speed
drifts by tens of percent between minutes, pairs measured seconds apart
are what can be compared (doc/performance.md).

The table gives, per benchmark, the medians of both, the median and range
of the ratios and a two-sided sign-flip permutation test of "no change":
under it each log-ratio is as likely negative as positive, so the p-value
is the share of the 2^rounds sign flips whose mean log-ratio is at least
as far from 0 as the one measured (exact enumeration; with 8 rounds the
smallest p is 2/256 = 0.008).

usage: compare_builds.py OLD_BENCH NEW_BENCH --filter REGEX
                         [--rounds 8] [--min-time 0.5]
"""
import argparse
import itertools
import math
import re
import statistics
import subprocess

parser = argparse.ArgumentParser()
parser.add_argument("old", help="the benchmark binary of the code before")
parser.add_argument("new", help="the same benchmark built from the change")
parser.add_argument("--filter", required=True,
                    help="--benchmark_filter for both (a regex)")
parser.add_argument("--rounds", type=int, default=8)
parser.add_argument("--min-time", default="0.5")
args = parser.parse_args()
if not 2 <= args.rounds <= 16:
    raise SystemExit("--rounds: from 2 to 16 (the test enumerates 2^rounds flips)")

UNITS = {"ns": 1e-9, "us": 1e-6, "ms": 1e-3, "s": 1.0}


def times_of(binary):
    """Wall (real) time per iteration of each benchmark the filter selects."""
    out = subprocess.run([binary, f"--benchmark_filter={args.filter}",
                          f"--benchmark_min_time={args.min_time}"],
                         capture_output=True, text=True, check=True).stdout
    times = {}
    for line in out.splitlines():
        fields = re.split(r"\s+", line.strip())
        if len(fields) >= 3 and fields[2] in UNITS and "/" in fields[0]:
            try:
                times[fields[0]] = float(fields[1]) * UNITS[fields[2]]
            except ValueError:
                continue
    if not times:
        raise SystemExit(f"{binary}: no benchmark matches '{args.filter}':\n{out}")
    return times


def sign_flip_p(log_ratios):
    """Two-sided exact sign-flip test of a mean log-ratio of 0."""
    observed = abs(sum(log_ratios))
    at_least = 0
    flips = list(itertools.product((1, -1), repeat=len(log_ratios)))
    for signs in flips:
        if abs(sum(s * r for s, r in zip(signs, log_ratios))) >= observed - 1e-15:
            at_least += 1
    return at_least / len(flips)


old_runs, new_runs = [], []
for r in range(args.rounds):
    if r % 2 == 0:
        old_runs.append(times_of(args.old))
        new_runs.append(times_of(args.new))
    else:
        new_runs.append(times_of(args.new))
        old_runs.append(times_of(args.old))

print(f"{args.rounds} paired rounds, `--benchmark_min_time={args.min_time}`")
print()
print("| benchmark | old (median) | new (median) "
      "| new / old: median [range] | p (no change) |")
print("|---|---|---|---|---|")
for name in old_runs[0]:
    if not all(name in run for run in old_runs + new_runs):
        continue
    old = [run[name] for run in old_runs]
    new = [run[name] for run in new_runs]
    ratios = [n / o for n, o in zip(new, old)]
    p = sign_flip_p([math.log(q) for q in ratios])
    print(f"| {name} | {statistics.median(old) * 1e3:.3g} ms "
          f"| {statistics.median(new) * 1e3:.3g} ms "
          f"| {statistics.median(ratios):.3f} [{min(ratios):.3f}, {max(ratios):.3f}] "
          f"| {p:.3f} |", flush=True)
