#!/usr/bin/python3
"""The aggregation scenes (Promayon et al. 2003, §4.2): the paper's Fig. 5
(top views of the cells at the start, the middle and the end, coloured by
type, the clump grey) and the time series of the aggregation statistics.

usage: aggregation_figures.py OUTPUT_DIR [--compare OTHER_OUTPUT_DIR]

Writes OUTPUT_DIR/fig5_top_views.png and OUTPUT_DIR/aggregation_series.png;
with --compare (say a fixed-central run beside a diffusion run of the same
seed), also OUTPUT_DIR/comparison.png with both runs' series side by side.
"""
import argparse
import csv
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from output_files import save_figure  # noqa: E402
from vtk_surface import closest_output, read_pvd, read_vtp  # noqa: E402

import matplotlib  # noqa: E402

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.collections import PolyCollection  # noqa: E402

COLOURS = ["tab:red", "tab:blue", "tab:green", "tab:orange"]
SERIES = [("mean_distance_to_clump", "mean distance to the clump [µm]"),
          ("largest_aggregate", "largest aggregate [cells]"),
          ("aggregates", "aggregates"),
          ("segregation_index", "segregation index")]


def has_clump(directory):
    """Cells/Clump cells > 0 in the run's parameters: the clump is then the
    last cell type."""
    for line in open(os.path.join(directory, "parameters.prm")):
        words = line.split("=")
        if words[0].strip() == "set Clump cells":
            return int(words[1].split("#")[0]) > 0
    return False


def top_view(ax, vtp, title, clump_type):
    points, triangles, data = read_vtp(vtp)
    types = [int(t) for t in data["type"]]
    polygons, colours = [], []
    # Draw from the bottom up, so that the top facets show.
    order = sorted(range(len(triangles)),
                   key=lambda f: sum(points[v][2] for v in triangles[f]))
    for f in order:
        polygons.append([(points[v][0], points[v][1]) for v in triangles[f]])
        t = types[f]
        colours.append("0.6" if t == clump_type else COLOURS[t % len(COLOURS)])
    ax.add_collection(PolyCollection(polygons, facecolors=colours, edgecolors="k",
                                     linewidths=0.1))
    ax.set_xlim(-160, 160)
    ax.set_ylim(-160, 160)
    ax.set_aspect("equal")
    ax.set_title(title, fontsize=9)
    ax.set_xlabel("x [µm]")


def read_series(directory):
    rows = list(csv.DictReader(open(os.path.join(directory, "statistics.csv"))))
    return {key: [float(r[key]) for r in rows] for key in rows[0]}


def plot_series(axes, series, label, style="-"):
    for ax, (key, name) in zip(axes, SERIES):
        ax.plot(series["time"], series[key], style, label=label)
        ax.set_ylabel(name, fontsize=8)
        ax.grid(alpha=0.3)
    axes[-1].plot(series["time"], series["segregation_random"], ":", color="0.4",
                  label=f"{label}: random relabelling")


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("output_dir")
    parser.add_argument("--compare")
    args = parser.parse_args()
    out = args.output_dir
    name = os.path.basename(os.path.normpath(out))

    outputs = read_pvd(os.path.join(out, "cells.pvd"))
    end = outputs[-1][0]
    _, _, first = read_vtp(outputs[0][1])
    clump_type = int(max(first["type"])) if has_clump(out) else -1
    fig, axes = plt.subplots(1, 3, figsize=(11, 3.9), sharey=True)
    for ax, (label, t) in zip(axes, [("a", 0), ("b", end / 2), ("c", end)]):
        time, vtp = closest_output(outputs, t)
        top_view(ax, vtp, f"({label}) t = {time:g} s", clump_type)
    axes[0].set_ylabel("y [µm]")
    fig.suptitle(f"{name}: type A red, type B blue, clump grey", fontsize=10)
    fig.tight_layout()
    save_figure(fig, os.path.join(out, "fig5_top_views.png"))

    series = read_series(out)
    fig, axes = plt.subplots(len(SERIES), 1, figsize=(6, 8), sharex=True)
    plot_series(axes, series, name)
    axes[-1].set_xlabel("t [s]")
    axes[-1].legend(fontsize=7)
    fig.tight_layout()
    save_figure(fig, os.path.join(out, "aggregation_series.png"))

    if args.compare:
        other = read_series(args.compare)
        other_name = os.path.basename(os.path.normpath(args.compare))
        fig, axes = plt.subplots(len(SERIES), 1, figsize=(6, 8), sharex=True)
        plot_series(axes, series, name)
        plot_series(axes, other, other_name, "--")
        axes[-1].set_xlabel("t [s]")
        axes[-1].legend(fontsize=7)
        fig.tight_layout()
        save_figure(fig, os.path.join(out, "comparison.png"))
    print(f"figures in {out}")


if __name__ == "__main__":
    main()
