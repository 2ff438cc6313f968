#!/usr/bin/python3
"""The optical tweezers experiment (Promayon et al. 2003, Fig. 4): sweeps
the pulling force Fs over 0-56 pN, records the equilibrium diameter D
across the pulling axis, fits the linear regime (Fs <= 10 pN, where Hénon
et al. 1999 found their cells linear) and draws D(Fs).

usage: tweezers_study.py OUTPUT_DIR [--prm SCENE] [--cello EXE]
       [--set "Section/Entry=value" ...]

OUTPUT_DIR is a run of the scene (its parameters.prm is the scene swept,
unless --prm is given). Writes OUTPUT_DIR/sweep/ (one run per force,
sweep.csv), OUTPUT_DIR/tweezers.json (D0, the compliance dD/dF of the
linear regime with its fit residual, the points) and
OUTPUT_DIR/D_of_F.png. cello is $CELLO, or build/cello of this checkout.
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

FORCES = [0, 2, 4, 6, 8, 10, 14, 20, 28, 36, 46, 56]
LINEAR_LIMIT = 10.0  # pN


def equivalent_shear_modulus(compliance):
    """Shear modulus [pN/µm = µN/m] of an area-incompressible flat disc of
    two membrane layers whose transverse diameter shrinks by |compliance|
    per pN of diametral pull: dD/dF = -1/(2 pi mu). Derivation and source
    (Michell's disc under diametral loads, Timoshenko & Goodier §41) in
    doc/validation.md, section 3."""
    return -1.0 / (2.0 * 3.141592653589793 * compliance)


def linear_fit(x, y):
    n = len(x)
    mx, my = sum(x) / n, sum(y) / n
    sxx = sum((a - mx) ** 2 for a in x)
    slope = sum((a - mx) * (b - my) for a, b in zip(x, y)) / sxx
    intercept = my - slope * mx
    residual = max(abs(b - (intercept + slope * a)) for a, b in zip(x, y))
    return slope, intercept, residual


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("output_dir")
    parser.add_argument("--prm")
    parser.add_argument("--cello")
    parser.add_argument("--set", action="append", default=[])
    args = parser.parse_args()
    here = os.path.dirname(os.path.abspath(__file__))
    cello = args.cello or os.environ.get("CELLO") or os.path.join(here, "..", "build", "cello")
    prm = args.prm or os.path.join(args.output_dir, "parameters.prm")
    sweep_dir = os.path.join(args.output_dir, "sweep")
    command = ["/usr/bin/python3", os.path.join(here, "sweep.py"), "--cello", cello,
               "--prm", prm, "--entry", "Load/Force", "--template", "{},0,0",
               "--values", *[str(f) for f in FORCES],
               "--observables", "transverse_diameter", "pulled_length",
               "--output", sweep_dir]
    for s in args.set:
        command += ["--set", s]
    subprocess.run(command, check=True)
    rows = list(csv.DictReader(open(os.path.join(sweep_dir, "sweep.csv"))))
    F = [float(r["value"]) for r in rows]
    D = [float(r["transverse_diameter"]) for r in rows]
    linear = [(f, d) for f, d in zip(F, D) if f <= LINEAR_LIMIT]
    slope, intercept, residual = linear_fit([f for f, _ in linear], [d for _, d in linear])
    result = {
        "D0 [µm]": D[0],
        "linear regime [pN]": [0, LINEAR_LIMIT],
        "compliance dD/dF [µm/pN]": slope,
        "linear fit intercept [µm]": intercept,
        "largest linear-fit residual [µm]": residual,
        "equivalent shear modulus, flat two-layer disc [µN/m]": equivalent_shear_modulus(slope),
        "points": [{"Fs [pN]": f, "D [µm]": d} for f, d in zip(F, D)],
    }
    path = os.path.join(args.output_dir, "tweezers.json")
    write_json(path, result)

    fig, ax = plt.subplots(figsize=(5.2, 3.8))
    ax.plot(F, D, "o", label="cello, equilibrium D")
    xs = [0, max(F)]
    ax.plot(xs, [intercept + slope * x for x in xs], "--", lw=1,
            label=f"linear fit Fs ≤ {LINEAR_LIMIT:g} pN: {slope * 1e3:.2f} nm/pN")
    ax.axvspan(0, LINEAR_LIMIT, color="gray", alpha=0.1)
    ax.set_xlabel("Fs [pN]")
    ax.set_ylabel("D across the pulling axis [µm]")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    png = os.path.join(args.output_dir, "D_of_F.png")
    save_figure(fig, png)
    print(f"compliance {slope:.5g} µm/pN (max residual {residual:.2g} µm), "
          f"equivalent mu {equivalent_shear_modulus(slope):.3g} µN/m; {png}")


if __name__ == "__main__":
    main()
