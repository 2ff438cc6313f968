#!/usr/bin/python3
"""The red cell stretched by two beads (prms/rbc-stretching.prm): the axial
extent and the transverse diameter at equilibrium against the force, from
0 to 200 pN, for the membrane model and for shape memory on the same cell.

Each model has one stiffness, calibrated on the linear regime only
(F <= 10 pN): the one whose transverse compliance dD/dF over 0-10 pN is
Hénon et al. (1999)'s, -1/(2 pi mu) with mu = 2.5 µN/m (the flat-disc
relation of doc/validation.md section 3; -63.7 nm/pN). The compliance
scales as 1/stiffness in the linear regime, so the calibration is a
fixed-point iteration stiffness *= compliance / target, stopped at 1 %.
Then every force is run with that stiffness, nothing retuned: what the
models predict at large force is a prediction.

usage: rbc_stretching.py OUTPUT_DIR [--cello EXE] [--quick] [--workers N]
                         [--replot]

Writes OUTPUT_DIR/rbc_stretching.json (the calibrated stiffnesses, the
table, whether each run reached equilibrium) and
OUTPUT_DIR/rbc_stretching.png. --quick: forces 0, 10, 50 only.
"""
import argparse
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from output_files import save_figure, write_json  # noqa: E402
from scene_runs import default_cello, run_all, run_scene  # noqa: E402

import matplotlib  # noqa: E402

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

HENON_MU = 2.5  # µN/m = pN/µm
TARGET = -1.0 / (2 * 3.141592653589793 * HENON_MU)  # µm/pN
FORCES = [0, 5, 10, 25, 50, 75, 100, 150, 200]
CALIBRATION_FORCES = [0, 5, 10]
HERE = os.path.dirname(os.path.abspath(__file__))
PRM = os.path.join(HERE, "..", "prms", "rbc-stretching.prm")

# Each model: how to set its stiffness, the starting value, the overrides.
MODELS = {
    "membrane": {
        "entry": "Membrane shear/Shear modulus", "start": HENON_MU, "sets": []},
    "shape memory": {
        "entry": "Shape memory/Stiffness", "start": 10.0,
        "sets": ["Scene/Effects=shape memory, incompressibility, load",
                 "Shape memory/Form=paper"]},
}


def equilibrium(cello, output, model, stiffness, force):
    """(axial extent, transverse diameter, drift of the extent over the
    last second [µm]) at the end of a run at @p force."""
    sets = MODELS[model]["sets"] + [
        f"{MODELS[model]['entry']}={stiffness:.6g}", f"Load/Force={force:g}, 0, 0"]
    _, rows = run_scene(cello, PRM, output, sets)
    last = rows[-1]
    before = [r for r in rows if r["time"] <= last["time"] - 1.0 + 1e-9][-1]
    return (last["axial_extent"], last["transverse_diameter"],
            abs(last["axial_extent"] - before["axial_extent"]))


def sweep(cello, root, model, stiffness, forces, workers):
    jobs = [(f, (lambda f=f: equilibrium(
        cello, os.path.join(root, f"{model.replace(' ', '-')}-{stiffness:.4g}-F{f:g}"),
        model, stiffness, f))) for f in forces]
    return run_all(jobs, workers)


def compliance(points):
    """Least-squares slope of D(F) over the calibration forces, µm/pN."""
    xs = sorted(points)
    ys = [points[f][1] for f in xs]
    mx, my = sum(xs) / len(xs), sum(ys) / len(ys)
    return (sum((x - mx) * (y - my) for x, y in zip(xs, ys)) /
            sum((x - mx) ** 2 for x in xs))


def calibrate(cello, root, model, workers):
    stiffness, history = MODELS[model]["start"], []
    for _ in range(6):
        points = sweep(cello, root, model, stiffness, CALIBRATION_FORCES, workers)
        c = compliance(points)
        history.append({"stiffness": stiffness, "compliance nm/pN": 1e3 * c})
        print(f"{model}: stiffness {stiffness:.4g}: dD/dF = {1e3 * c:.2f} nm/pN "
              f"(target {1e3 * TARGET:.2f})", flush=True)
        if abs(c / TARGET - 1) < 0.01:
            return stiffness, history
        stiffness *= c / TARGET
    return stiffness, history


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("output_dir")
    parser.add_argument("--cello", default=default_cello())
    parser.add_argument("--quick", action="store_true")
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--replot", action="store_true",
                        help="redraw the figure from rbc_stretching.json")
    args = parser.parse_args()
    if args.replot:
        import json
        result = json.load(open(os.path.join(args.output_dir, "rbc_stretching.json")))
        plot(result, os.path.join(args.output_dir, "rbc_stretching.png"))
        return
    forces = [0, 10, 50] if args.quick else FORCES
    root = os.path.join(args.output_dir, "runs")
    os.makedirs(root, exist_ok=True)
    result = {"target compliance nm/pN": 1e3 * TARGET, "Hénon mu µN/m": HENON_MU,
              "models": {}}
    for model in MODELS:
        stiffness, history = calibrate(args.cello, root, model, args.workers)
        points = sweep(args.cello, root, model, stiffness, forces, args.workers)
        table = [{"force pN": f, "axial extent µm": points[f][0],
                  "transverse diameter µm": points[f][1],
                  "drift over the last second µm": points[f][2]} for f in forces]
        result["models"][model] = {"entry": MODELS[model]["entry"],
                                   "calibrated stiffness": stiffness,
                                   "calibration": history, "table": table}
        for row in table:
            print(f"{model}: F = {row['force pN']:5.0f} pN: axial "
                  f"{row['axial extent µm']:.2f} µm, transverse "
                  f"{row['transverse diameter µm']:.2f} µm (drift "
                  f"{row['drift over the last second µm']:.1e})", flush=True)
    write_json(os.path.join(args.output_dir, "rbc_stretching.json"), result)

    plot(result, os.path.join(args.output_dir, "rbc_stretching.png"))


def plot(result, path):
    """Left: both models (log scale; open markers: not at rest, the extent
    still growing by more than 0.01 µm/s). Right: the membrane alone."""
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.4))
    styles = {"membrane": "-", "shape memory": "--"}
    for panel, ax in enumerate(axes):
        for model, data in result["models"].items():
            if panel == 1 and model != "membrane":
                continue
            table = data["table"]
            label = (f"{model} ({data['entry'].split('/')[1].lower()} "
                     f"{data['calibrated stiffness']:.3g})")
            for column, colour, marker in (("axial extent µm", "tab:red", "o"),
                                           ("transverse diameter µm", "tab:blue", "s")):
                f = [r["force pN"] for r in table]
                ax.plot(f, [r[column] for r in table], styles[model], color=colour,
                        label=f"{column.split()[0]}, {label}")
                for r in table:
                    rest = r["drift over the last second µm"] <= 1e-2
                    ax.plot(r["force pN"], r[column], marker, color=colour,
                            markerfacecolor=colour if rest else "white")
        ax.set_xlabel("force on each bead [pN]")
        ax.set_ylabel("diameter [µm]")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    axes[0].set_yscale("log")
    axes[0].set_title("both models (open: not at rest)", fontsize=10)
    axes[1].set_title("the membrane", fontsize=10)
    fig.suptitle("Red cell stretched by two beads; stiffness from F ≤ 10 pN only")
    save_figure(fig, path)


if __name__ == "__main__":
    main()
