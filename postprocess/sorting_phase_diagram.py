#!/usr/bin/python3
"""Where sorting happens: a map of the final permutation z-score of an
aggregation scene over (motility force ÷ the force scale of a homotypic
link) and (heterotypic ÷ homotypic link stiffness), several seeds a point,
with the time to sort (the first output at which z ≥ 3) and the shipped
scenes marked.

usage: sorting_phase_diagram.py [STUDY.prm] [--quick] [--check] [--reuse]
                                [--output DIR] [--cello EXE]

STUDY.prm (default prms/studies/sorting/phase-diagram.prm) has a
subsection 'Sorting study': Base scene (relative to the study file),
Settings (';'-separated --set overrides), Motility forces (pN), Table
template (Adhesion/Stiffness table with {} for the A/B stiffness, given as
a ratio of the A/A one), Heterotypic ratios, Seeds, Shipped scenes (prms/
names whose point is marked), and a Quick subsection with fewer values.

The force scale of a homotypic link is Bell's F_b = n k ℓ_b (n = 6 node
pairs, k the A/A stiffness of the table, ℓ_b = Adhesion/Bell length).

Writes DIR/phase.csv (one row per run), DIR/phase.json (per point: median
and spread of z, the fraction of seeds with z ≥ 3 and ≥ 2, the median
time to sort, the mean distance to the clump) and DIR/phase_diagram.png;
--reuse redraws from an existing DIR/phase.csv without running.
--check asserts what differential adhesion implies: with no heterotypic
links and the shipped motility the median z is at least 3, and with
heterotypic links as strong as homotypic ones it is below 2 (nothing to
sort by).
"""
import argparse
import csv
import os
import re
import statistics
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from output_files import save_figure, write_json, write_text  # noqa: E402
from scene_runs import (default_cello, first_time_above, run_all,  # noqa: E402
                        run_scene)

import matplotlib  # noqa: E402

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
PRMS = os.path.join(HERE, "..", "prms")
LINK_PAIRS = 6  # node pairs of a link between two facets


def read_study(path, quick):
    """{entry: value} of the Sorting study subsection (Quick entries over
    the others with quick)."""
    values, quick_values, stack = {}, {}, []
    for line in open(path):
        line = line.split("#")[0].strip()
        if line.startswith("subsection "):
            stack.append(line[len("subsection "):].strip())
        elif line == "end":
            stack.pop()
        elif line.startswith("set ") and "=" in line:
            key, value = line[4:].split("=", 1)
            target = quick_values if stack[-1:] == ["Quick"] else values
            target[key.strip()] = value.strip()
    if quick:
        values.update(quick_values)
    return values


def scene_parameter(prm_text, entry):
    """The value of 'set ENTRY = …' in a parameters.prm text."""
    match = re.search(r"^\s*set " + re.escape(entry) + r"\s*=\s*([^#\n]*)",
                      prm_text, re.M)
    return match.group(1).strip() if match else None


def homotypic_stiffness(table):
    for entry in table.split(";"):
        words = entry.split()
        if len(words) == 3 and words[0] == words[1] and words[0] != "clump":
            return float(words[2])
    raise ValueError(f"no homotypic entry in the table '{table}'")


def shipped_point(name, cello, output):
    """(motility ÷ link force, heterotypic ratio) of a shipped scene, from
    its resolved parameters (a --check run writes nothing, so a 0-s run)."""
    out = os.path.join(output, "shipped-" + name.replace(".prm", ""))
    run_scene(cello, os.path.join(PRMS, name), out, ["Scene/End time=0"])
    text = open(os.path.join(out, "parameters.prm")).read()
    table = scene_parameter(text, "Stiffness table")
    k = homotypic_stiffness(table)
    hetero = 0.0
    for entry in table.split(";"):
        words = entry.split()
        if len(words) == 3 and {words[0], words[1]} == {"A", "B"}:
            hetero = float(words[2])
    force = float(scene_parameter(text, "Force").split(",")[0])
    bell = float(scene_parameter(text, "Bell length"))
    return force / (LINK_PAIRS * k * bell), hetero / k


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("study", nargs="?", default=os.path.join(
        PRMS, "studies", "sorting", "phase-diagram.prm"))
    parser.add_argument("--quick", action="store_true")
    parser.add_argument("--check", action="store_true")
    parser.add_argument("--reuse", action="store_true")
    parser.add_argument("--output", default="output/sorting-phase")
    parser.add_argument("--cello", default=default_cello())
    args = parser.parse_args()
    study = read_study(args.study, args.quick)
    base = os.path.join(os.path.dirname(os.path.abspath(args.study)), study["Base scene"])
    settings = [s.strip() for s in study.get("Settings", "").split(";") if s.strip()]
    forces = [float(v) for v in study["Motility forces"].split("|")]
    ratios = [float(v) for v in study["Heterotypic ratios"].split("|")]
    seeds = [int(v) for v in study["Seeds"].split("|")]
    template = study["Table template"]
    k = homotypic_stiffness(template.replace("{}", "0"))
    os.makedirs(args.output, exist_ok=True)

    def job(force, ratio, seed):
        out = os.path.join(args.output, f"f{force:g}-r{ratio:g}-seed{seed}")
        sets = settings + [f"Random motility/Force={force:g}",
                           f"Adhesion/Stiffness table={template.format(f'{ratio * k:g}')}",
                           f"Scene/Random seed={seed}"]
        summary, rows = run_scene(args.cello, base, out, sets)
        text = open(os.path.join(out, "parameters.prm")).read()
        o = summary["observables"]
        return {"force": force, "ratio": ratio, "seed": seed,
                "link force": LINK_PAIRS * k * float(scene_parameter(text, "Bell length")),
                "z": o["segregation_z"], "index": o["segregation_index"],
                "time to sort": first_time_above(rows, "segregation_z", 3),
                "distance": o["mean_distance_to_clump"],
                "penetration": o.get("contact_max_penetration", 0.0),
                "wall time": summary["wall time"]}

    csv_path = os.path.join(args.output, "phase.csv")
    if args.reuse and os.path.exists(csv_path):
        results = {}
        for row in csv.DictReader(open(csv_path)):
            key = (float(row["force"]), float(row["ratio"]), int(row["seed"]))
            results[key] = {
                "force": key[0], "ratio": key[1], "seed": key[2],
                "link force": key[0] / float(row["motility_over_link_force"]),
                "z": float(row["z"]), "index": float(row["index"]),
                "time to sort": float(row["time_to_sort"]) if row["time_to_sort"] else None,
                "distance": float(row["distance"]), "penetration": float(row["penetration"]),
                "wall time": float(row["wall_time"])}
    else:
        results = run_all([((f, r, s), lambda f=f, r=r, s=s: job(f, r, s))
                           for f in forces for r in ratios for s in seeds])
    rows = [results[(f, r, s)] for f in forces for r in ratios for s in seeds]
    link_force = rows[0]["link force"]
    lines = ["force,ratio,seed,motility_over_link_force,z,index,time_to_sort,distance,penetration,wall_time"]
    for row in rows:
        lines.append(",".join(str(x) for x in (
            row["force"], row["ratio"], row["seed"], row["force"] / link_force, row["z"],
            row["index"], "" if row["time to sort"] is None else row["time to sort"],
            row["distance"], row["penetration"], row["wall time"])))
    write_text(os.path.join(args.output, "phase.csv"), "\n".join(lines) + "\n")

    points = []
    for f in forces:
        for r in ratios:
            runs = [results[(f, r, s)] for s in seeds]
            z = [x["z"] for x in runs]
            times = [x["time to sort"] for x in runs if x["time to sort"] is not None]
            points.append({
                "motility force": f, "motility over link force": f / link_force,
                "heterotypic ratio": r, "z": z, "median z": statistics.median(z),
                "seeds with z >= 3": sum(v >= 3 for v in z) / len(z),
                "seeds with z >= 2": sum(v >= 2 for v in z) / len(z),
                "median time to sort": statistics.median(times) if len(times) * 2 > len(z) else None,
                "mean distance to the clump": statistics.mean(x["distance"] for x in runs)})
    shipped = {}
    for name in [s.strip() for s in study.get("Shipped scenes", "").split("|") if s.strip()]:
        shipped[name] = shipped_point(name, args.cello, args.output)
    write_json(os.path.join(args.output, "phase.json"),
               {"study": os.path.abspath(args.study), "link force": link_force,
                "seeds": seeds, "points": points,
                "shipped": {n: {"motility over link force": p[0], "heterotypic ratio": p[1]}
                            for n, p in shipped.items()}})

    # The map: median z per point (colour), the fraction of seeds with
    # z ≥ 3 (number), the time to sort in the second panel.
    x = [f / link_force for f in forces]
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.4))
    grid = [[next(p for p in points if p["motility force"] == f and p["heterotypic ratio"] == r)
             for f in forces] for r in ratios]
    image = axes[0].pcolormesh(range(len(forces) + 1), range(len(ratios) + 1),
                               [[p["median z"] for p in row] for row in grid],
                               cmap="viridis", vmin=-1, vmax=6, shading="flat")
    fig.colorbar(image, ax=axes[0], label=f"median permutation z ({len(seeds)} seeds)")
    for j, row in enumerate(grid):
        for i, p in enumerate(row):
            colour = "w" if p["median z"] < 3 else "k"
            axes[0].text(i + 0.5, j + 0.5, f"{p['median z']:.1f}\n{p['seeds with z >= 3']:.0%}",
                         ha="center", va="center", fontsize=7, color=colour)
            if p["mean distance to the clump"] > 28.7:
                axes[0].add_patch(plt.Rectangle((i, j), 1, 1, fill=False, hatch="//",
                                                edgecolor="0.8", linewidth=0))
    times = [[p["median time to sort"] if p["median time to sort"] is not None else float("nan")
              for p in row] for row in grid]
    image = axes[1].pcolormesh(range(len(forces) + 1), range(len(ratios) + 1), times,
                               cmap="magma_r", shading="flat")
    fig.colorbar(image, ax=axes[1], label="median time to z ≥ 3 [s] (blank: most seeds never)")
    for j, row in enumerate(times):
        for i, t in enumerate(row):
            if t == t:
                axes[1].text(i + 0.5, j + 0.5, f"{t:.0f} s", ha="center", va="center",
                             fontsize=7, color="w" if t > 850 else "k")
    for ax in axes:
        ax.set_xticks([i + 0.5 for i in range(len(forces))])
        ax.set_xticklabels([f"{v:.2f}\n({f:g} pN)" for v, f in zip(x, forces)], fontsize=7)
        ax.set_yticks([j + 0.5 for j in range(len(ratios))])
        ax.set_yticklabels([f"{r:g}" for r in ratios])
        ax.set_xlabel(f"motility force ÷ homotypic link force F_b = {link_force:g} pN")
        ax.set_ylabel("heterotypic ÷ homotypic link stiffness")
        for name, (px, py) in shipped.items():
            near = [i for i, v in enumerate(x) if abs(v - px) < 1e-9]
            if near and py in ratios:
                ax.plot(near[0] + 0.85, ratios.index(py) + 0.8, marker="*",
                        markersize=11, color="r")
    axes[0].set_title("final z (number: share of seeds with z ≥ 3;\n"
                      "hatched: aggregation incomplete)", fontsize=9)
    axes[1].set_title("median time to sort (z first ≥ 3); red star: the shipped scenes",
                      fontsize=9)
    fig.tight_layout()
    save_figure(fig, os.path.join(args.output, "phase_diagram.png"))
    for p in points:
        print(f"motility {p['motility force']:g} pN ({p['motility over link force']:.2f} F_b), "
              f"heterotypic {p['heterotypic ratio']:g}: median z {p['median z']:.2f} "
              f"(z: {', '.join(f'{v:.1f}' for v in p['z'])}), time to sort "
              f"{p['median time to sort']}, distance {p['mean distance to the clump']:.1f} µm")

    if args.check:
        problems = []
        for p in points:
            if p["heterotypic ratio"] == 0 and any(
                    abs(p["motility force"] - s[0] * link_force) < 1e-9 for s in shipped.values()):
                if p["median z"] < 3:
                    problems.append(f"no heterotypic links, shipped motility: median z "
                                    f"{p['median z']:.2f} < 3")
            if p["heterotypic ratio"] == 1 and p["median z"] >= 2:
                problems.append(f"heterotypic links as strong as homotypic ones, motility "
                                f"{p['motility force']:g} pN: median z {p['median z']:.2f} >= 2 "
                                f"(nothing to sort by)")
        if problems:
            sys.exit("FAILED:\n  " + "\n  ".join(problems))
        print("ok")


if __name__ == "__main__":
    main()
