#!/usr/bin/python3
"""The aggregation scenes (Promayon et al. 2003, §4.2): the paper's Fig. 5
(top views of the cells at the start, the middle and the end, coloured by
type, the clump grey, each panel fitted to its cells) and the time series
of the aggregation and sorting statistics.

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
from matplotlib.patches import Patch  # noqa: E402

SERIES = [("mean_distance_to_clump", "mean distance\nto the clump [µm]"),
          ("largest_aggregate", "largest\naggregate [cells]"),
          ("links", "links"),
          ("segregation_index", "segregation index\n(same-type contacts)"),
          ("segregation_z", "permutation\nz-score")]


def run_parameters(directory):
    """{entry: value} of the run's parameters.prm (last word of the path)."""
    values = {}
    for line in open(os.path.join(directory, "parameters.prm")):
        words = line.split("#")[0].split("=", 1)
        if len(words) == 2 and words[0].strip().startswith("set "):
            values[words[0].strip()[4:].strip()] = words[1].strip()
    return values


def type_names(directory):
    """The cell types in index order, 'clump' last when the scene has one."""
    values = run_parameters(directory)
    names = [t.strip() for t in values.get("Types", "A").split(",")]
    if int(values.get("Clump cells", "0")) > 0:
        names.append("clump")
    return names


def colours_for(names):
    """One colour per type for any number of types; the clump grey."""
    cmap = plt.get_cmap("tab10" if len(names) <= 10 else "tab20")
    palette = [cmap(i % cmap.N) for i in (3, 0, 2, 1, 4, 5, 6, 8, 9, 7)] \
        if len(names) <= 10 else [cmap(i % cmap.N) for i in range(len(names))]
    colours, k = {}, 0
    for t, name in enumerate(names):
        if name == "clump":
            colours[t] = "0.6"
        else:
            colours[t] = palette[k % len(palette)]
            k += 1
    return colours


def top_view(ax, vtp, title, colours):
    points, triangles, data = read_vtp(vtp)
    types = [int(t) for t in data["type"]]
    polygons, facecolours = [], []
    # Draw from the bottom up, so that the top facets show.
    order = sorted(range(len(triangles)),
                   key=lambda f: sum(points[v][2] for v in triangles[f]))
    for f in order:
        polygons.append([(points[v][0], points[v][1]) for v in triangles[f]])
        facecolours.append(colours.get(types[f], "k"))
    ax.add_collection(PolyCollection(polygons, facecolors=facecolours,
                                     edgecolors="k", linewidths=0.1))
    # Fitted to the cells, square, with a margin of 5 %.
    xs = [p[0] for p in points]
    ys = [p[1] for p in points]
    cx, cy = 0.5 * (min(xs) + max(xs)), 0.5 * (min(ys) + max(ys))
    half = 0.55 * max(max(xs) - min(xs), max(ys) - min(ys), 1e-9)
    ax.set_xlim(cx - half, cx + half)
    ax.set_ylim(cy - half, cy + half)
    ax.set_aspect("equal")
    ax.set_title(title, fontsize=9)
    ax.set_xlabel("x [µm]")
    ax.set_ylabel("y [µm]")


def read_series(directory):
    """The statistics columns; the sorting columns are NaN (not drawn)
    where no two cells touched yet."""
    rows = list(csv.DictReader(open(os.path.join(directory, "statistics.csv"))))
    series = {key: [float(r[key]) for r in rows] for key in rows[0]}
    if "sorting_contacts" in series:
        for key in ("segregation_index", "segregation_z", "segregation_random_mean",
                    "segregation_random_sd"):
            series[key] = [v if n > 0 else float("nan")
                           for v, n in zip(series[key], series["sorting_contacts"])]
    return series


def plot_series(axes, series, label, style="-"):
    for ax, (key, name) in zip(axes, SERIES):
        if key not in series:
            continue
        line, = ax.plot(series["time"], series[key], style, label=label)
        ax.set_ylabel(name, fontsize=8)
        ax.grid(alpha=0.3)
        if key == "segregation_index" and "segregation_random_mean" in series:
            mean = series["segregation_random_mean"]
            sd = series["segregation_random_sd"]
            ax.fill_between(series["time"], [m - 2 * s for m, s in zip(mean, sd)],
                            [m + 2 * s for m, s in zip(mean, sd)],
                            color=line.get_color(), alpha=0.15, linewidth=0,
                            label=f"{label}: random relabelling ± 2 sd")
        if key == "segregation_z":
            ax.axhline(3, color="0.4", linestyle=":", linewidth=0.8)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("output_dir")
    parser.add_argument("--compare")
    args = parser.parse_args()
    out = args.output_dir
    name = os.path.basename(os.path.normpath(out))

    names = type_names(out)
    colours = colours_for(names)
    outputs = read_pvd(os.path.join(out, "cells.pvd"))
    end = outputs[-1][0]
    series = read_series(out)
    fig, axes = plt.subplots(1, 3, figsize=(11.5, 4.2))
    for ax, (label, t) in zip(axes, [("a", 0), ("b", end / 2), ("c", end)]):
        time, vtp = closest_output(outputs, t)
        title = f"({label}) t = {time:g} s"
        if "segregation_z" in series and time > 0:
            k = min(range(len(series["time"])),
                    key=lambda i: abs(series["time"][i] - time))
            title += f", z = {series['segregation_z'][k]:.1f}"
        top_view(ax, vtp, title, colours)
    fig.legend(handles=[Patch(facecolor=colours[t], edgecolor="k", label=n)
                        for t, n in enumerate(names)],
               loc="upper right", fontsize=8, ncol=min(len(names), 6))
    fig.suptitle(f"{name}: top views, coloured by cell type", fontsize=10,
                 x=0.02, ha="left")
    fig.tight_layout(rect=(0, 0, 1, 0.93))
    save_figure(fig, os.path.join(out, "fig5_top_views.png"))

    fig, axes = plt.subplots(len(SERIES), 1, figsize=(6, 9), sharex=True)
    plot_series(axes, series, name)
    axes[-1].set_xlabel("t [s]")
    axes[-2].legend(fontsize=7)
    fig.tight_layout()
    save_figure(fig, os.path.join(out, "aggregation_series.png"))

    if args.compare:
        other = read_series(args.compare)
        other_name = os.path.basename(os.path.normpath(args.compare))
        fig, axes = plt.subplots(len(SERIES), 1, figsize=(6, 9), sharex=True)
        plot_series(axes, series, name)
        plot_series(axes, other, other_name, "--")
        axes[-1].set_xlabel("t [s]")
        axes[-2].legend(fontsize=7)
        fig.tight_layout()
        save_figure(fig, os.path.join(out, "comparison.png"))
    print(f"figures in {out}")


if __name__ == "__main__":
    main()
