#!/usr/bin/python3
"""The compression study of the three 66-node prototypes (Promayon et al.
2003, §3.1): runs compression-cell0/1/2, draws Figs. 2 and 3 for all three
side by side, and sweeps the load Fc (held, never released) to give the
equilibrium height of the apical node against Fc per prototype — the
insert of the paper's Fig. 2.

usage: compression_study.py [--cello EXE] [--prms DIR] [--output DIR]

Writes OUTPUT/fig2_shapes.png, OUTPUT/fig3_z_top.png,
OUTPUT/equilibrium_height.png and OUTPUT/summary.json (per prototype: the
heights, and the compliance dz/dFc of the linear part, Fc <= 4 pN).
Defaults: build/cello, prms/, output/compression-study.
"""
import argparse
import csv
import os
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from output_files import save_figure, write_json  # noqa: E402

import matplotlib  # noqa: E402

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
LOADS = [0, 1, 2, 3, 4, 5, 6, 7, 8]
CELLS = ["cell0", "cell1", "cell2"]


def slope(x, y):
    mx, my = sum(x) / len(x), sum(y) / len(y)
    return sum((a - mx) * (b - my) for a, b in zip(x, y)) / sum((a - mx) ** 2 for a in x)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--cello", default=os.environ.get("CELLO", os.path.join(ROOT, "build", "cello")))
    parser.add_argument("--prms", default=os.path.join(ROOT, "prms"))
    parser.add_argument("--output", default=os.path.join(ROOT, "output", "compression-study"))
    args = parser.parse_args()
    os.makedirs(args.output, exist_ok=True)

    runs = []
    for cell in CELLS:
        out = os.path.join(args.output, cell)
        subprocess.run([args.cello, os.path.join(args.prms, f"compression-{cell}.prm"),
                        "--quiet", "--output", out], check=True)
        runs.append(out)
    subprocess.run(["/usr/bin/python3", os.path.join(HERE, "compression_figures.py"), *runs,
                    "--png-dir", args.output], check=True)

    summary = {}
    fig, ax = plt.subplots(figsize=(5.2, 3.8))
    for cell in CELLS:
        sweep = os.path.join(args.output, f"sweep-{cell}")
        subprocess.run(["/usr/bin/python3", os.path.join(HERE, "sweep.py"), "--cello", args.cello,
                        "--prm", os.path.join(args.prms, f"compression-{cell}.prm"),
                        "--entry", "Load/Force", "--template", "0,0,-{}",
                        "--values", *[str(f) for f in LOADS],
                        "--observables", "apical_node_z", "max_relative_volume_error",
                        "--set", "Load/Release time=1e30", "--set", "Scene/End time=0.5",
                        "--set", "Output/VTK=false", "--set", "Output/Postprocess=",
                        "--output", sweep], check=True, stdout=subprocess.DEVNULL)
        rows = list(csv.DictReader(open(os.path.join(sweep, "sweep.csv"))))
        F = [float(r["value"]) for r in rows]
        z = [float(r["apical_node_z"]) for r in rows]
        linear = [(f, h) for f, h in zip(F, z) if f <= 4]
        summary[cell] = {
            "Fc [pN]": F, "apical node z [µm]": z,
            "compliance dz/dFc, Fc <= 4 pN [µm/pN]": slope(*zip(*linear)),
        }
        ax.plot(F, z, "o-", label=cell)
    ax.set_xlabel("Fc [pN]")
    ax.set_ylabel("equilibrium z of the apical node [µm]")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    png = os.path.join(args.output, "equilibrium_height.png")
    save_figure(fig, png)
    path = os.path.join(args.output, "summary.json")
    write_json(path, summary)
    for cell in CELLS:
        print(f"{cell}: compliance {summary[cell]['compliance dz/dFc, Fc <= 4 pN [µm/pN]']:.4f} µm/pN")
    print(png)


if __name__ == "__main__":
    main()
