#!/usr/bin/python3
"""Figures of compression scenes (Promayon et al. 2003, Figs. 2 and 3).

usage: compression_figures.py OUTPUT_DIR [OUTPUT_DIR ...] [--png-dir DIR]

For each run: its shape at rest and under the load (just before the
release), rendered from the VTK output, in one row of fig2_shapes.png
(first row rest, second row loaded, one column per run); and the apical
node height z_top(t) of all runs in fig3_z_top.png. The PNGs go to the
first OUTPUT_DIR unless --png-dir is given.
"""
import argparse
import csv
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from mpl_toolkits.mplot3d.art3d import Poly3DCollection  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from output_files import save_figure  # noqa: E402
from vtk_surface import closest_output, read_pvd, read_vtp  # noqa: E402


def release_time(directory):
    for line in open(os.path.join(directory, "parameters.prm")):
        if line.strip().startswith("set Release time"):
            return float(line.split("=")[1].split("#")[0])
    return None


def bounds_of(paths):
    """Common axis limits (µm) of several surfaces, so that shapes compare."""
    xs, ys, zs = [], [], []
    for path in paths:
        points, _, _ = read_vtp(path)
        for x, y, z in points:
            xs.append(x)
            ys.append(y)
            zs.append(z)
    return ((min(xs), max(xs)), (min(ys), max(ys)), (min(zs), max(zs)))


def draw_surface(ax, path, title, bounds):
    points, triangles, _ = read_vtp(path)
    polygons = [[points[i] for i in t] for t in triangles]
    ax.add_collection3d(Poly3DCollection(polygons, facecolor="#9ecae1",
                                         edgecolor="#3182bd", linewidth=0.4))
    (x0, x1), (y0, y1), (z0, z1) = bounds
    ax.set_xlim(x0, x1)
    ax.set_ylim(y0, y1)
    ax.set_zlim(z0, z1)
    ax.view_init(elev=8, azim=-60)
    ax.set_box_aspect((x1 - x0, y1 - y0, z1 - z0))
    ax.set_title(title, fontsize=9)
    ax.set_xticks([])
    ax.set_yticks([])
    ax.tick_params(labelsize=7)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("outputs", nargs="+")
    parser.add_argument("--png-dir")
    args = parser.parse_args()
    png_dir = args.png_dir or args.outputs[0]
    os.makedirs(png_dir, exist_ok=True)

    runs = []
    for d in args.outputs:
        summary = json.load(open(os.path.join(d, "summary.json")))
        rows = list(csv.DictReader(open(os.path.join(d, "statistics.csv"))))
        runs.append((d, summary["scene"], rows, release_time(d)))

    shapes = []
    for d, name, rows, release in runs:
        series = read_pvd(os.path.join(d, "cells.pvd"))
        loaded_time = max(t for t, _ in series if release is None or t < release)
        shapes.append((name, series[0][1], closest_output(series, loaded_time)[1],
                       loaded_time))
    bounds = bounds_of([p for _, rest, loaded, _ in shapes for p in (rest, loaded)])
    fig = plt.figure(figsize=(3.4 * len(runs), 5.0))
    for k, (name, rest, loaded, loaded_time) in enumerate(shapes):
        draw_surface(fig.add_subplot(2, len(runs), k + 1, projection="3d"),
                     rest, f"{name}: at rest", bounds)
        draw_surface(fig.add_subplot(2, len(runs), len(runs) + k + 1, projection="3d"),
                     loaded, f"{name}: loaded (t = {loaded_time:.3g} s)", bounds)
    fig.tight_layout()
    png = os.path.join(png_dir, "fig2_shapes.png")
    save_figure(fig, png, dpi=110)
    print(png)

    fig, ax = plt.subplots(figsize=(5.5, 3.6))
    for d, name, rows, release in runs:
        ax.plot([float(r["time"]) for r in rows],
                [float(r["apical_node_z"]) for r in rows], label=name)
    if runs[0][3] is not None:
        ax.axvline(runs[0][3], color="gray", ls=":", lw=1)
        ax.text(runs[0][3], ax.get_ylim()[0], " load removed", fontsize=8,
                va="bottom", color="gray")
    ax.set_xlabel("time [s]")
    ax.set_ylabel("z of the apical node [µm]")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    png = os.path.join(png_dir, "fig3_z_top.png")
    save_figure(fig, png)
    print(png)


if __name__ == "__main__":
    main()
