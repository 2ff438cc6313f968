#!/usr/bin/python3
"""The shipped aggregation scenes over seeds: the sorting statistics at the
end time (permutation z-score and p-value, segregation index against its
random mean, same-type clusters), the time to sort (first output with
z ≥ 3), whether aggregation is complete and cells stay apart, per seed and
field type.

usage: sorting_seeds.py [--seeds 1 … 10] [--prms aggregation-diffusion.prm
                        aggregation-fixed.prm] [--output output/sorting-seeds]

Writes OUTPUT/seeds.json and OUTPUT/seeds.md (the table of
doc/validation.md §5).
"""
import argparse
import os
import statistics
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from output_files import write_json, write_text  # noqa: E402
from scene_runs import default_cello, first_time_above, run_all, run_scene  # noqa: E402

PRMS = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "prms")


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, nargs="+", default=list(range(1, 11)))
    parser.add_argument("--prms", nargs="+",
                        default=["aggregation-diffusion.prm", "aggregation-fixed.prm"])
    parser.add_argument("--output", default="output/sorting-seeds")
    parser.add_argument("--cello", default=default_cello())
    args = parser.parse_args()
    os.makedirs(args.output, exist_ok=True)

    def job(prm, seed):
        out = os.path.join(args.output, f"{prm.replace('.prm', '')}-seed{seed}")
        summary, rows = run_scene(args.cello, os.path.join(PRMS, prm), out,
                                  [f"Scene/Random seed={seed}"])
        o = summary["observables"]
        return {"seed": seed, "z": o["segregation_z"], "p": o["segregation_p"],
                "index": o["segregation_index"], "random": o["segregation_random_mean"],
                "clusters": o["same_type_clusters"],
                "time to sort": first_time_above(rows, "segregation_z", 3),
                "distance": o["mean_distance_to_clump"],
                "penetration": o["contact_max_penetration"],
                "end time": summary["simulated time"], "wall time": summary["wall time"]}

    results = run_all([((prm, seed), lambda prm=prm, seed=seed: job(prm, seed))
                       for prm in args.prms for seed in args.seeds])
    report, lines = {}, []
    for prm in args.prms:
        runs = [results[(prm, seed)] for seed in args.seeds]
        z = [r["z"] for r in runs]
        report[prm] = {"runs": runs, "median z": statistics.median(z), "smallest z": min(z)}
        lines += [f"{prm} (t = {runs[0]['end time']:g} s): median z "
                  f"{statistics.median(z):.2f}, smallest {min(z):.2f}", "",
                  "| seed | z | p | index (random) | same-type clusters | z ≥ 3 from | "
                  "mean distance [µm] | penetration [µm] | wall [s] |",
                  "|---|---|---|---|---|---|---|---|---|"]
        for r in runs:
            sorted_at = "—" if r["time to sort"] is None else f"{r['time to sort']:g} s"
            lines.append(f"| {r['seed']} | {r['z']:.2f} | {r['p']:.4f} | {r['index']:.3f} "
                         f"({r['random']:.3f}) | {r['clusters']:.0f} | {sorted_at} | "
                         f"{r['distance']:.1f} | {r['penetration']:.2f} | {r['wall time']:.1f} |")
        lines.append("")
    write_json(os.path.join(args.output, "seeds.json"), report)
    write_text(os.path.join(args.output, "seeds.md"), "\n".join(lines))
    print("\n".join(lines))


if __name__ == "__main__":
    main()
