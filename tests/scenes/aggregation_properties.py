#!/usr/bin/python3
# labels: scene
# The shipped aggregation scenes sort (seeds 1-3 of the fixed field, 1-2 of
# the diffusion field; doc/validation.md has seeds 1-10 of both).
# ctest: scene.aggregation_properties --cello @CELLO@ --prm @SOURCE@/prms/aggregation-fixed.prm
#   --output @BINARY@/scene-output/aggregation_properties --seeds 1 2 3 --weak --repeat
# ctest: scene.aggregation_diffusion_properties --cello @CELLO@
#   --prm @SOURCE@/prms/aggregation-diffusion.prm
#   --output @BINARY@/scene-output/aggregation_diffusion_properties --seeds 1 2
"""An aggregation scene against what §4.2 of the paper describes, over a few
seeds (placements, random motility and the links' random binding and
breaking all change with Scene/Random seed), at the scene's own end time:

- the cells sort: the permutation z-score of the segregation index (the
  fraction of contacts between cells of one type, against 1,000 random
  relabellings of the types among the same aggregated cells) is at least
  2 for every seed and its median over the seeds at least 3;
- aggregation is complete, in the paper's (spatial) sense: the mean
  distance to the clump ends below 1.25 × that of the cells close-packed
  in a disc around it (43 cells of footprint radius 5 µm at density
  0.907: 2R/3 with R = 5 √(43/0.907), 22.9 µm; so 28.7 µm), from about
  105 µm at the start;
- cells do not interpenetrate beyond the contact tolerance: no node ever
  gets deeper into another cell than the contact distance δ; volumes stay
  exact (relative error below 1e-10);
- with chemotaxis 100 times weaker (--weak), only small aggregates form
  (the largest below a third of the cells) and the cells stay out;
- the same seed gives a bit-identical statistics.csv (--repeat).

usage: aggregation_properties.py --cello EXE --prm SCENE --output DIR
                                 [--seeds 1 2 3] [--weak] [--repeat]
"""
import filecmp
import os
import statistics
import subprocess
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
import testing  # noqa: E402

parser = testing.parser("cello", "prm", "output")
parser.add_argument("--seeds", type=int, nargs="+", default=[1, 2, 3])
parser.add_argument("--weak", action="store_true")
parser.add_argument("--repeat", action="store_true")
args = parser.parse_args()


def run(name, settings):
    out = os.path.join(args.output, name)
    command = [args.cello, args.prm, "--quiet", "--output", out,
               "--set", "Output/VTK=false", "--set", "Output/Postprocess=",
               *testing.sets(settings)]
    subprocess.run(command, check=True)
    return out, testing.read_summary(out)


problems = testing.problems
z = []
for seed in args.seeds:
    out, summary = run(f"seed-{seed}", [f"Scene/Random seed={seed}"])
    o = summary["observables"]
    cells = summary["cells"]
    packed = 2 / 3 * 5 * (cells / 0.907) ** 0.5
    z.append(o["segregation_z"])
    print(f"seed {seed}, t = {summary['simulated time']:g} s: z {o['segregation_z']:.2f} "
          f"(index {o['segregation_index']:.3f}, random {o['segregation_random_mean']:.3f} "
          f"± {o['segregation_random_sd']:.3f}, p {o['segregation_p']:.4f}), "
          f"mean distance {o['mean_distance_to_clump']:.1f} µm (close packing {packed:.1f}), "
          f"penetration {o['contact_max_penetration']:.2f} µm, "
          f"volume error {o['max_relative_volume_error']:.1e}")
    if o["segregation_z"] < 2:
        problems.append(f"seed {seed}: z = {o['segregation_z']:.2f} < 2: not sorted")
    if o["mean_distance_to_clump"] > 1.25 * packed:
        problems.append(f"seed {seed}: mean distance to the clump {o['mean_distance_to_clump']:.1f} µm "
                        f"> 1.25 × the close-packed {packed:.1f} µm")
    if o["max_relative_volume_error"] > 1e-10:
        problems.append(f"seed {seed}: volume error {o['max_relative_volume_error']}")
    if o["contact_max_penetration"] > o["contact_distance"]:
        problems.append(f"seed {seed}: a node went {o['contact_max_penetration']} µm into "
                        f"another cell, deeper than the contact distance "
                        f"{o['contact_distance']} µm")
median = statistics.median(z)
print(f"median z over seeds {args.seeds}: {median:.2f}")
if median < 3:
    problems.append(f"median z {median:.2f} < 3 over seeds {args.seeds}")

if args.weak:
    for seed in args.seeds[:2]:
        _, summary = run(f"weak-{seed}", [f"Scene/Random seed={seed}",
                                          "Chemotaxis/Stiffness=0.0002"])
        o = summary["observables"]
        print(f"weak, seed {seed}: largest aggregate {o['largest_aggregate']:.0f}, "
              f"aggregates {o['aggregates']:.0f}, mean distance {o['mean_distance_to_clump']:.0f} µm")
        if o["largest_aggregate"] >= summary["cells"] / 3:
            problems.append(f"weak attraction, seed {seed}: an aggregate of "
                            f"{o['largest_aggregate']} cells formed")

if args.repeat:
    out_a, _ = run("repeat-a", ["Scene/Random seed=5", "Scene/End time=200"])
    out_b, _ = run("repeat-b", ["Scene/Random seed=5", "Scene/End time=200"])
    if not filecmp.cmp(os.path.join(out_a, "statistics.csv"),
                       os.path.join(out_b, "statistics.csv"), shallow=False):
        problems.append("the same seed gave different statistics.csv")

testing.finish()
