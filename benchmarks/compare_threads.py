#!/usr/bin/python3
"""Do two threads pay? Paired runs of bench_threads_under_load: for each
scene size and layout, the 1-thread and the 2-thread step are run one
after the other, ROUNDS times, idle and beside a CPU-bound process; each
round gives the ratio t(2 threads) / t(1 thread), and the table gives the
median and the range of the ratios. On a shared VM whose speed drifts by
tens of percent between minutes, pairs measured a few seconds apart are
what can be compared (doc/performance.md).

usage: compare_threads.py BENCH_EXE [--rounds 5] [--min-time 1]
"""
import argparse
import re
import statistics
import subprocess

parser = argparse.ArgumentParser()
parser.add_argument("bench")
parser.add_argument("--rounds", type=int, default=5)
parser.add_argument("--min-time", default="1")
args = parser.parse_args()


def time_of(cells, layout, threads, load):
    name = f"step_under_load/{cells}/{layout}/{threads}/{load}/"
    out = subprocess.run([args.bench, f"--benchmark_filter=^{name}",
                          f"--benchmark_min_time={args.min_time}"],
                         capture_output=True, text=True, check=True).stdout
    for line in out.splitlines():
        if line.startswith(name):
            value, unit = re.split(r"\s+", line)[1:3]
            return float(value) * {"ms": 1e-3, "us": 1e-6, "s": 1}[unit]
    raise SystemExit(f"no result for {name}:\n{out}")


print("| cells | layout | machine | 1 thread (median) | 2 threads (median) "
      "| t2 / t1: median [range] over rounds |")
print("|---|---|---|---|---|---|")
for load in (0, 1):
    for layout, layout_name in ((0, "scattered"), (2, "packed")):
        for cells in (100, 1000, 10000):
            ones, twos, ratios = [], [], []
            for _ in range(args.rounds):
                one = time_of(cells, layout, 1, load)
                two = time_of(cells, layout, 2, load)
                ones.append(one)
                twos.append(two)
                ratios.append(two / one)
            print(f"| {cells:,} | {layout_name} | {'beside a CPU-bound process' if load else 'idle'} "
                  f"| {statistics.median(ones) * 1e3:.3g} ms | {statistics.median(twos) * 1e3:.3g} ms "
                  f"| {statistics.median(ratios):.2f} [{min(ratios):.2f}, {max(ratios):.2f}] |",
                  flush=True)
