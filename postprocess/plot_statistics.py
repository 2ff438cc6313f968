#!/usr/bin/python3
"""Plots the time series of a cello run's statistics.csv as a PNG.

usage: plot_statistics.py OUTPUT_DIR [--columns a,b,...] [--png FILE]

One panel per column against time (all columns but time and step by
default); the PNG goes to OUTPUT_DIR/statistics.png unless --png is given.
Uses Debian's python3-matplotlib; call it as /usr/bin/python3.
"""
import argparse
import csv
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from output_files import save_figure  # noqa: E402

import matplotlib  # noqa: E402

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("output_dir")
    parser.add_argument("--columns", help="comma-separated column names")
    parser.add_argument("--png", help="where to write the figure")
    args = parser.parse_args()

    path = os.path.join(args.output_dir, "statistics.csv")
    if not os.path.isfile(path):
        sys.exit(f"plot_statistics.py: no statistics.csv in {args.output_dir}")
    with open(path) as f:
        rows = list(csv.DictReader(f))
    if not rows:
        sys.exit(f"plot_statistics.py: {path} has no rows")
    names = [c for c in rows[0] if c not in ("time", "step")]
    if args.columns:
        wanted = [c.strip() for c in args.columns.split(",")]
        unknown = [c for c in wanted if c not in rows[0]]
        if unknown:
            sys.exit(f"plot_statistics.py: unknown columns {unknown}; "
                     f"{path} has {list(rows[0])}")
        names = wanted

    time = [float(r["time"]) for r in rows]
    n = len(names)
    ncols = min(3, n)
    nrows = math.ceil(n / ncols)
    fig, axes = plt.subplots(nrows, ncols, figsize=(4.2 * ncols, 2.8 * nrows),
                             squeeze=False, sharex=True)
    for ax, name in zip(axes.flat, names):
        ax.plot(time, [float(r[name]) for r in rows], marker=".", lw=1)
        ax.set_title(name.replace("_", " "), fontsize=10)
        ax.grid(alpha=0.3)
    for ax in list(axes.flat)[n:]:
        ax.set_visible(False)
    for ax in axes[-1]:
        ax.set_xlabel("time [s]")
    fig.tight_layout()
    png = args.png or os.path.join(args.output_dir, "statistics.png")
    save_figure(fig, png, dpi=110)
    print(png)


if __name__ == "__main__":
    main()
