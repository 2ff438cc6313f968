#!/usr/bin/python3
"""What holds an aggregate still: the aggregation scene started as a packed,
unsorted aggregate (36 cells on a square lattice, types in stripes, no
clump), each property of the model switched off or changed in turn, from
the first version's settings (full weight, 1 pN motility, links made at
once and broken only by stretch) to the shipped ones (buoyant weight, 4 pN
motility, links that bind within a second and break by force). For each,
over the seeds: how fast the aggregate rearranges after t = 300 s
(contacts made or lost per cell and minute; speed of a cell relative to
its neighbours), and whether it sorts (the permutation z-score at the
end). A second table runs the full scene (scattered start, the clump) in
the first version's settings and the shipped ones.

usage: sorting_mechanism.py [--prm prms/aggregation-fixed.prm] [--seeds 1 2 3]
                            [--output output/sorting-mechanism] [--reuse]

Writes OUTPUT/mechanism.json and OUTPUT/mechanism.md (the tables of
doc/validation.md §5); --reuse rewrites the tables from an existing
OUTPUT/mechanism.json without running.
"""
import argparse
import json
import os
import statistics
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from output_files import write_json, write_text  # noqa: E402
from scene_runs import default_cello, run_all, run_scene  # noqa: E402

EFFECTS = ["shape memory", "gravity", "random motility", "chemotaxis",
           "contact", "adhesion", "substrate", "incompressibility"]
PACKED = ["Cells/Clump cells=0", "Cells/Placement=lattice", "Cells/Spacing=10.5",
          "Scene/End time=900", "Scene/Output interval=60",
          "Adhesion/Stiffness table=A A 1; B B 1; A B 0"]
FIRST = ["Gravity/Acceleration=0, 0, -9.81e6", "Random motility/Force=1",
         "Adhesion/Binding time=0", "Adhesion/Bell rate=0"]
FIRST_SCENE = FIRST + ["Scene/End time=900",
                       "Adhesion/Stiffness table=A A 1; B B 1; A clump 1; B clump 1; A B 0"]

# (name, overrides, effects left out)
PACKED_VARIANTS = [
    ("first version", FIRST, []),
    ("  without adhesion", FIRST, ["adhesion"]),
    ("  without chemotaxis", FIRST, ["chemotaxis"]),
    ("  without gravity", FIRST, ["gravity"]),
    ("  buoyant weight (0.26 pN a cell)", FIRST + ["Gravity/Acceleration=0, 0, -2.2e5"], []),
    ("  motility 3 pN", FIRST + ["Random motility/Force=3"], []),
    ("  links re-anchored every step", FIRST + ["Adhesion/Re-anchor=true"], []),
    ("  links bind in 1 s, break by force", FIRST + ["Adhesion/Binding time=1",
                                                     "Adhesion/Bell rate=0.002"], []),
    ("shipped", [], []),
    ("  without adhesion", [], ["adhesion"]),
    ("  without chemotaxis", [], ["chemotaxis"]),
]
SCENE_VARIANTS = [("first version", FIRST_SCENE), ("shipped", [])]


def late_mean(rows, column, after):
    values = [r[column] for r in rows if r["time"] >= after]
    return sum(values) / len(values)


def measure(summary, rows, after):
    o = summary["observables"]
    return {"contact changes per cell and minute":
            late_mean(rows, "contact_changes_per_cell_minute", after),
            "relative speed [µm/min]": late_mean(rows, "rearrangement_speed", after),
            "z at the end": o["segregation_z"],
            "mean link lifetime [s]": o.get("mean_link_lifetime", 0.0),
            "mean link age [s]": o.get("mean_link_age", 0.0),
            "links broken": o.get("links_broken", 0.0),
            "mean distance to the clump [µm]": o["mean_distance_to_clump"]}


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--prm", default=os.path.join(
        os.path.dirname(os.path.abspath(__file__)), "..", "prms", "aggregation-fixed.prm"))
    parser.add_argument("--seeds", type=int, nargs="+", default=[1, 2, 3])
    parser.add_argument("--output", default="output/sorting-mechanism")
    parser.add_argument("--cello", default=default_cello())
    parser.add_argument("--reuse", action="store_true")
    args = parser.parse_args()
    os.makedirs(args.output, exist_ok=True)
    if args.reuse:
        saved = json.load(open(os.path.join(args.output, "mechanism.json")))
        args.seeds = saved["seeds"]
        results = {}
        for i, entry in enumerate(saved["packed"]):
            for seed, run in zip(args.seeds, entry["runs"]):
                results[("packed", i, seed)] = run
        for i, entry in enumerate(saved["scene"]):
            for seed, run in zip(args.seeds, entry["runs"]):
                results[("scene", i, seed)] = run
        write_tables(args, results)
        return

    jobs = []
    for i, (name, sets, without) in enumerate(PACKED_VARIANTS):
        effects = ", ".join(e for e in EFFECTS if e not in without)
        for seed in args.seeds:
            out = os.path.join(args.output, f"packed-{i:02d}-seed{seed}")
            s = PACKED + sets + [f"Scene/Effects={effects}", f"Scene/Random seed={seed}"]
            jobs.append((("packed", i, seed),
                         lambda out=out, s=s: measure(*run_scene(args.cello, args.prm, out, s), 300)))
    for i, (name, sets) in enumerate(SCENE_VARIANTS):
        for seed in args.seeds:
            out = os.path.join(args.output, f"scene-{i:02d}-seed{seed}")
            s = sets + [f"Scene/Random seed={seed}"]
            jobs.append((("scene", i, seed),
                         lambda out=out, s=s: measure(*run_scene(args.cello, args.prm, out, s), 600)))
    write_tables(args, run_all(jobs))


def lifetime(runs):
    """The mean lifetime of the links broken, or — where none broke."""
    if not any(r["links broken"] > 0 for r in runs):
        return "—"
    return f"{statistics.mean(r['mean link lifetime [s]'] for r in runs):.0f}"


def write_tables(args, results):
    columns = ["contact changes per cell and minute", "relative speed [µm/min]",
               "z at the end", "mean link lifetime [s]"]
    report = {"seeds": args.seeds, "packed": [], "scene": []}
    lines = ["Packed start (36 cells on a lattice, no clump, 900 s; rates averaged "
             f"over t ≥ 300 s; mean over seeds {args.seeds}, z per seed):", "",
             "| variant | " + " | ".join(columns) + " |",
             "|---" * (len(columns) + 1) + "|"]
    for i, (name, sets, without) in enumerate(PACKED_VARIANTS):
        runs = [results[("packed", i, seed)] for seed in args.seeds]
        report["packed"].append({"variant": name.strip(), "overrides": sets,
                                 "without": without, "runs": runs})
        cells = [f"{statistics.mean(r[c] for r in runs):.2f}" for c in columns[:2]]
        cells.append(", ".join(f"{r['z at the end']:.1f}" for r in runs))
        cells.append(lifetime(runs))
        lines.append(f"| {name.strip() if not name.startswith(' ') else '… ' + name.strip()} | "
                     + " | ".join(cells) + " |")
    scene_columns = ["mean distance to the clump [µm]"] + columns + ["mean link age [s]"]
    lines += ["", "The full scene (scattered start, the clump; rates over t ≥ 600 s):", "",
              "| settings | " + " | ".join(scene_columns) + " |",
              "|---" * (len(scene_columns) + 1) + "|"]
    for i, (name, sets) in enumerate(SCENE_VARIANTS):
        runs = [results[("scene", i, seed)] for seed in args.seeds]
        report["scene"].append({"settings": name, "overrides": sets, "runs": runs})
        cells = [f"{statistics.mean(r[c] for r in runs):.1f}" for c in scene_columns[:1]]
        cells += [f"{statistics.mean(r[c] for r in runs):.2f}" for c in columns[:2]]
        cells.append(", ".join(f"{r['z at the end']:.1f}" for r in runs))
        cells.append(lifetime(runs))
        cells.append(f"{statistics.mean(r['mean link age [s]'] for r in runs):.0f}")
        lines.append(f"| {name} | " + " | ".join(cells) + " |")
    write_json(os.path.join(args.output, "mechanism.json"), report)
    write_text(os.path.join(args.output, "mechanism.md"), "\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
