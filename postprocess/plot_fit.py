#!/usr/bin/python3
"""Plots a `cello fit` result: the data and the fitted simulated curve.

usage: plot_fit.py FIT_DIR    (reads fit.csv and fit.json, writes fit.png)
"""
import csv
import json
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from output_files import save_figure  # noqa: E402

import matplotlib  # noqa: E402

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

directory = sys.argv[1] if len(sys.argv) > 1 else sys.exit(__doc__)
rows = list(csv.DictReader(open(os.path.join(directory, "fit.csv"))))
fit = json.load(open(os.path.join(directory, "fit.json")))
x = [float(r["load"]) for r in rows]
fig, ax = plt.subplots(figsize=(5.2, 3.8))
ax.plot(x, [float(r["measured"]) for r in rows], "o", label="data")
ax.plot(x, [float(r["simulated"]) for r in rows], "-",
        label=f"cello, {fit['parameter']} = {fit['fitted value']:.4g}")
ax.set_xlabel("load")
ax.set_ylabel(fit["observable"])
ax.set_title(f"rms residual {fit['rms residual']:.3g}", fontsize=9)
ax.grid(alpha=0.3)
ax.legend(fontsize=8)
fig.tight_layout()
png = os.path.join(directory, "fit.png")
save_figure(fig, png)
print(png)
