#!/usr/bin/python3
"""The aggregation scene (fixed central field, so that each run takes a few
seconds) against the behaviour §4.2 of the paper describes, over several
seeds (placements and random motility both change with Scene/Random seed):

- strong central attraction: aggregation is nearly complete at the end,
  in the paper's (spatial) sense: the cells have gathered around the clump
  as closely as they can pack. 43 cells of footprint radius about 5 µm,
  packed hexagonally (density 0.907), fill a disc of radius
  R = 5 √(43/0.907) = 34.4 µm, in which the mean distance from the centre
  is 2R/3 = 22.9 µm; the mean distance to the clump must end below
  1.25 × that (28.7 µm), from about 105 µm at the start. (The link graph
  need not be one piece: A/B pairs never link, so the aggregate is made of
  same-type clumps held together by contact, as the paper describes.)
  Over the seeds, the mean segregation index is above the mean of its
  expectation under a random relabelling of the types;
- sorting, given time to rearrange (random motility 3 pN instead of 1, to
  2,700 s instead of 900): the segregation index is above its random
  expectation for every seed, and on average by at least 10 %;
- weak attraction with random motion (chemotaxis 100 times weaker): only
  small aggregates (the largest below a third of the cells);
- the same seed gives a bit-identical statistics.csv;
- volumes stay exact (relative error below 1e-10) and cells do not
  interpenetrate beyond the contact tolerance: no node ever gets deeper
  into another cell than the contact distance δ (the repulsion's range);

usage: aggregation_properties.py --cello EXE --prm SCENE --output DIR
"""
import argparse
import filecmp
import json
import os
import subprocess
import sys

parser = argparse.ArgumentParser()
parser.add_argument("--cello", required=True)
parser.add_argument("--prm", required=True)
parser.add_argument("--output", required=True)
args = parser.parse_args()


def run(name, settings):
    out = os.path.join(args.output, name)
    command = [args.cello, args.prm, "--quiet", "--output", out,
               "--set", "Output/VTK=false", "--set", "Output/Postprocess="]
    for s in settings:
        command += ["--set", s]
    subprocess.run(command, check=True)
    return out, json.load(open(os.path.join(out, "summary.json")))


problems = []
seeds = [1, 2, 3]
index, random = 0, 0
for seed in seeds:
    out, summary = run(f"strong-{seed}", [f"Scene/Random seed={seed}"])
    o = summary["observables"]
    cells = summary["cells"]
    print(f"seed {seed}: largest aggregate {o['largest_aggregate']:.0f}/{cells}, "
          f"segregation {o['segregation_index']:.3f} (random {o['segregation_random']:.3f}), "
          f"penetration {o['contact_max_penetration']:.2f} µm, "
          f"volume error {o['max_relative_volume_error']:.1e}")
    index += o["segregation_index"] / len(seeds)
    random += o["segregation_random"] / len(seeds)
    packed = 2 / 3 * 5 * (cells / 0.907) ** 0.5
    print(f"  mean distance to the clump {o['mean_distance_to_clump']:.1f} µm "
          f"(close packing: {packed:.1f} µm), {o['aggregates']:.0f} linked clumps")
    if o["mean_distance_to_clump"] > 1.25 * packed:
        problems.append(f"seed {seed}: mean distance to the clump {o['mean_distance_to_clump']:.1f} µm "
                        f"> 1.25 × the close-packed {packed:.1f} µm")
    if o["max_relative_volume_error"] > 1e-10:
        problems.append(f"seed {seed}: volume error {o['max_relative_volume_error']}")
    if o["contact_max_penetration"] > o["contact_distance"]:
        problems.append(f"seed {seed}: a node went {o['contact_max_penetration']} µm into "
                        f"another cell, deeper than the contact distance "
                        f"{o['contact_distance']} µm")
print(f"mean segregation index {index:.3f}, random relabelling {random:.3f}")
if not index > random:
    problems.append(f"segregation index {index:.3f} not above its random expectation {random:.3f}")

sorted_index, sorted_random = [], []
for seed in seeds:
    _, summary = run(f"sorting-{seed}", [f"Scene/Random seed={seed}",
                                         "Random motility/Force=3",
                                         "Scene/End time=2700",
                                         "Scene/Output interval=300"])
    o = summary["observables"]
    sorted_index.append(o["segregation_index"])
    sorted_random.append(o["segregation_random"])
    print(f"sorting, seed {seed}: segregation {o['segregation_index']:.3f} "
          f"(random {o['segregation_random']:.3f})")
    if not o["segregation_index"] > o["segregation_random"]:
        problems.append(f"sorting, seed {seed}: segregation index {o['segregation_index']:.3f} "
                        f"not above its random expectation {o['segregation_random']:.3f}")
mean_index = sum(sorted_index) / len(seeds)
mean_random = sum(sorted_random) / len(seeds)
print(f"sorting: mean segregation index {mean_index:.3f}, random {mean_random:.3f}")
if mean_index < 1.1 * mean_random:
    problems.append(f"sorting: mean segregation index {mean_index:.3f} is not 10 % above "
                    f"its random expectation {mean_random:.3f}")

out_a, _ = run("repeat-a", ["Scene/Random seed=5", "Scene/End time=120"])
out_b, _ = run("repeat-b", ["Scene/Random seed=5", "Scene/End time=120"])
if not filecmp.cmp(os.path.join(out_a, "statistics.csv"),
                   os.path.join(out_b, "statistics.csv"), shallow=False):
    problems.append("the same seed gave different statistics.csv")

for seed in seeds[:2]:
    _, summary = run(f"weak-{seed}", [f"Scene/Random seed={seed}",
                                      "Chemotaxis/Stiffness=0.0002"])
    o = summary["observables"]
    print(f"weak, seed {seed}: largest aggregate {o['largest_aggregate']:.0f}, "
          f"aggregates {o['aggregates']:.0f}, mean distance {o['mean_distance_to_clump']:.0f} µm")
    if o["largest_aggregate"] >= summary["cells"] / 3:
        problems.append(f"weak attraction, seed {seed}: an aggregate of "
                        f"{o['largest_aggregate']} cells formed")
if problems:
    sys.exit("FAILED:\n  " + "\n  ".join(problems))
print("ok")
