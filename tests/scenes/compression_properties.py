#!/usr/bin/python3
# ctest: scene.compression_properties --cello @CELLO@ --prms @SOURCE@/prms
#   --output @BINARY@/scene-output/compression
# labels: scene
"""The compression scenes of cell0, cell1 and cell2 against the properties
the model implies (not against earlier output):

- under the same held load, the links make the cell stiffer: the apical
  node sits lowest for cell0 (envelope only), higher for cell1 (horizontal
  links), highest for cell2 (apical-basal links), and below its rest height;
- after the load is removed the apical node comes back to its rest height
  within 1 %;
- the volume of the cell is exact (relative error <= 1e-12) at every output.

usage: compression_properties.py --cello EXE --prms DIR --output DIR
"""
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
import testing  # noqa: E402

args = testing.arguments("cello", "prms", "output")

loaded, final, rest = {}, {}, {}
problems = testing.problems
for cell in ["cell0", "cell1", "cell2"]:
    out = os.path.join(args.output, cell)
    testing.run([args.cello, os.path.join(args.prms, f"compression-{cell}.prm"),
                 "--output", out, "--quiet"])
    rows = testing.read_statistics(out)
    release = None
    for line in open(os.path.join(out, "parameters.prm")):
        if line.strip().startswith("set Release time"):
            release = float(line.split("=")[1].split("#")[0])
    before = [r for r in rows if float(r["time"]) <= release]
    rest[cell] = float(rows[0]["apical_node_z"])
    loaded[cell] = float(before[-1]["apical_node_z"])
    final[cell] = float(rows[-1]["apical_node_z"])
    worst_volume = max(float(r["max_relative_volume_error"]) for r in rows)
    print(f"{cell}: rest {rest[cell]:.4f}, loaded {loaded[cell]:.4f}, "
          f"final {final[cell]:.4f} µm; worst volume error {worst_volume:.2e}")
    if worst_volume > 1e-12:
        problems.append(f"{cell}: volume error {worst_volume:.2e} > 1e-12")
    if abs(final[cell] - rest[cell]) > 0.01 * rest[cell]:
        problems.append(f"{cell}: apical node {final[cell]:.4f} not within 1 % of {rest[cell]:.4f}")
    if not loaded[cell] < rest[cell]:
        problems.append(f"{cell}: the load did not lower the apical node")
if not loaded["cell0"] < loaded["cell1"] < loaded["cell2"]:
    problems.append(f"stiffness order broken: {loaded}")
testing.finish()
