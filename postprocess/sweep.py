#!/usr/bin/python3
"""Sweeps one entry of a scene and records final observables.

usage: sweep.py --cello EXE --prm SCENE --entry "Section/Entry"
                --template "{},0,0" --values 0 5 10 ...
                --observables a b ... --output DIR
                [--set "Section/Entry=value" ...] [--png FILE --x-label X
                --y-label Y --plot OBSERVABLE]

Each run is `cello SCENE --set "ENTRY=TEMPLATE(value)" --output DIR/run_NN`.
Writes DIR/sweep.csv (value, observables...), DIR/summary.json (the
sweep, the runs' wall times) and, with --png, a plot of one observable
against the swept value. Files are written under temporary names and
renamed. Uses Debian's python3-matplotlib; call it as /usr/bin/python3.
"""
import argparse
import json
import os
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from output_files import save_figure, write_json, write_text  # noqa: E402


def run_sweep(args):
    os.makedirs(args.output, exist_ok=True)
    rows, runs = [], []
    for i, value in enumerate(args.values):
        out = os.path.join(args.output, f"run_{i:02d}")
        command = [args.cello, args.prm, "--quiet", "--output", out,
                   "--set", f"{args.entry}={args.template.format(value)}"]
        for extra in args.set or []:
            command += ["--set", extra]
        result = subprocess.run(command, capture_output=True, text=True)
        if result.returncode != 0:
            sys.exit(f"sweep.py: run {i} ({args.entry} = {value}) failed:\n{result.stderr}")
        summary = json.load(open(os.path.join(out, "summary.json")))
        row = {"value": float(value)}
        for name in args.observables:
            if name not in summary["observables"]:
                sys.exit(f"sweep.py: observable '{name}' not in {out}/summary.json; "
                         f"it has {sorted(summary['observables'])}")
            row[name] = summary["observables"][name]
        rows.append(row)
        runs.append({"value": float(value), "output": out,
                     "wall time": summary["wall time"]})
        print(f"{args.entry} = {value}: " +
              ", ".join(f"{n} = {row[n]:.6g}" for n in args.observables))
    return rows, runs


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--cello", required=True)
    parser.add_argument("--prm", required=True)
    parser.add_argument("--entry", required=True)
    parser.add_argument("--template", default="{}")
    parser.add_argument("--values", nargs="+", required=True)
    parser.add_argument("--observables", nargs="+", required=True)
    parser.add_argument("--output", required=True)
    parser.add_argument("--set", action="append")
    parser.add_argument("--png")
    parser.add_argument("--plot")
    parser.add_argument("--x-label", default=None)
    parser.add_argument("--y-label", default=None)
    args = parser.parse_args()

    rows, runs = run_sweep(args)
    columns = ["value"] + args.observables
    lines = [",".join(columns)] + [",".join(repr(r[c]) for c in columns) for r in rows]
    write_text(os.path.join(args.output, "sweep.csv"), "\n".join(lines) + "\n")
    write_json(os.path.join(args.output, "summary.json"), {
        "scene": args.prm, "entry": args.entry, "template": args.template,
        "extra settings": args.set or [], "rows": rows, "runs": runs})
    if args.png:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        name = args.plot or args.observables[0]
        fig, ax = plt.subplots(figsize=(5, 3.6))
        ax.plot([r["value"] for r in rows], [r[name] for r in rows], "o-")
        ax.set_xlabel(args.x_label or args.entry)
        ax.set_ylabel(args.y_label or name)
        ax.grid(alpha=0.3)
        fig.tight_layout()
        save_figure(fig, args.png)


if __name__ == "__main__":
    main()
