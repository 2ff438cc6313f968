#!/usr/bin/python3
"""Is a change faster on a whole scene? Paired runs of one scene through
two cello builds (the code before a change, built beside the tree, and
after it): each round runs both, one right after the other, the order
swapped from round to round; each round gives the ratio of summary.json's
"wall time" t(new) / t(old). The same table as compare_builds.py: the
medians, the median and range of the ratios and a two-sided sign-flip
permutation test of "no change" (exact; with 8 rounds the smallest p is
2/256 = 0.008).

usage: compare_scene_builds.py OLD_CELLO NEW_CELLO SCENE.prm
                               [--rounds 8] [--set ENTRY=VALUE ...]
"""
import argparse
import itertools
import json
import math
import statistics
import subprocess
import tempfile

parser = argparse.ArgumentParser()
parser.add_argument("old", help="cello built from the code before")
parser.add_argument("new", help="cello built from the change")
parser.add_argument("scene")
parser.add_argument("--rounds", type=int, default=8)
parser.add_argument("--set", action="append", default=[])
args = parser.parse_args()
if not 2 <= args.rounds <= 16:
    raise SystemExit("--rounds: from 2 to 16 (the test enumerates 2^rounds flips)")
sets = [a for entry in args.set for a in ("--set", entry)]


def wall_time(cello, folder):
    subprocess.run([cello, args.scene, "--quiet", "--output", folder] + sets,
                   check=True)
    with open(folder + "/summary.json") as summary:
        return json.load(summary)["wall time"]


with tempfile.TemporaryDirectory() as work:
    times = {"old": [], "new": []}
    for r in range(args.rounds):
        order = ("old", "new") if r % 2 == 0 else ("new", "old")
        for which in order:
            cello = args.old if which == "old" else args.new
            times[which].append(wall_time(cello, f"{work}/{which}"))
ratios = [n / o for n, o in zip(times["new"], times["old"])]
logs = [math.log(x) for x in ratios]
measured = abs(sum(logs)) / len(logs)
as_far = sum(abs(sum(s * x for s, x in zip(signs, logs))) / len(logs) >= measured - 1e-15
             for signs in itertools.product((1, -1), repeat=len(logs)))
p = as_far / 2 ** len(logs)
print(f"{args.rounds} paired rounds of {args.scene}\n")
print("| scene | old (median) | new (median) | new / old: median [range] | p (no change) |")
print("|---|---|---|---|---|")
print(f"| {args.scene} | {statistics.median(times['old']):.3f} s "
      f"| {statistics.median(times['new']):.3f} s "
      f"| {statistics.median(ratios):.3f} [{min(ratios):.3f}, {max(ratios):.3f}] | {p:.3f} |")
