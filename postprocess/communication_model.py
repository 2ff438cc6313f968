#!/usr/bin/python3
"""What distributing the cells over MPI ranks would cost in communication,
from the geometry of a frame: the ghost cells each rank would need, and a
model of strong and weak scaling built on them.

The cells of an HDF5 trajectory frame (Output/Format = hdf5 or both) are
split into P parts by recursive coordinate bisection of their centroids
(equal counts, cuts across the longer side of each part's box, P a power
of two: the balanced spatial partition of a scene without a field). A
cell is a ghost of part k if it is not in k and its bounding box comes
within the interaction range (the largest margin of the pair list: the
link distance, plus its skin) of k's region. Per step a rank receives its
ghosts' node positions and sends back the forces its contacts and links
put on them: 2 × (nodes × 24 B + 8 B) a ghost cell.

The model, per step on P ranks: T(P) = T1 / P + neighbours × α + bytes /
β, with T1 the measured step on one core and α, β the latency and
bandwidth of the network (defaults: 2 µs and 5 GB/s, a shared-memory node
or a fast interconnect). These are computed, not measured: cello does not
distribute the cells yet (doc/performance.md says so).

usage: communication_model.py CELLS.h5 --step-ms T1 [--range 2.25]
           [--ranks 2 4 8 16 32 64] [--latency 2e-6] [--bandwidth 5e9]
"""
import argparse
import sys

import h5py
import numpy as np

parser = argparse.ArgumentParser()
parser.add_argument("trajectory")
parser.add_argument("--frame", default="last", help="frame name, or 'last'")
parser.add_argument("--step-ms", type=float, required=True,
                    help="one step on one core, ms (bench_population_step)")
parser.add_argument("--range", type=float, default=2.25,
                    help="interaction range, µm (link distance 1.5 + skin 0.75)")
parser.add_argument("--ranks", type=int, nargs="+", default=[2, 4, 8, 16, 32, 64])
parser.add_argument("--latency", type=float, default=2e-6)
parser.add_argument("--bandwidth", type=float, default=5e9)
args = parser.parse_args()

with h5py.File(args.trajectory, "r") as f:
    frames = sorted(f["frames"].keys())
    name = frames[-1] if args.frame == "last" else args.frame
    x = np.asarray(f["frames"][name]["positions"])
    topology = np.asarray(f["topology"])
    facet_cell = np.asarray(f["cell_id"])
n_nodes = len(x)
node_cell = np.empty(n_nodes, dtype=np.int64)
node_cell[topology.ravel()] = np.repeat(facet_cell, 3)
n_cells = int(node_cell.max()) + 1
lo = np.full((n_cells, 2), np.inf)
hi = np.full((n_cells, 2), -np.inf)
np.minimum.at(lo, node_cell, x[:, :2])
np.maximum.at(hi, node_cell, x[:, :2])
centre = 0.5 * (lo + hi)
nodes_per_cell = n_nodes / n_cells
bytes_per_ghost = 2 * (nodes_per_cell * 24 + 8)


def bisect(index, region, parts):
    """[(cells, region)] for `parts` parts of the cells `index`."""
    if parts == 1:
        return [(index, region)]
    (x0, y0), (x1, y1) = region
    axis = 0 if x1 - x0 >= y1 - y0 else 1
    order = index[np.argsort(centre[index, axis], kind="stable")]
    half = len(order) // 2
    cut = 0.5 * (centre[order[half - 1], axis] + centre[order[half], axis])
    left, right = [list(region[0]), list(region[1])], [list(region[0]), list(region[1])]
    left[1][axis] = cut
    right[0][axis] = cut
    return (bisect(order[:half], tuple(map(tuple, left)), parts // 2)
            + bisect(order[half:], tuple(map(tuple, right)), parts // 2))


world = (tuple(centre.min(axis=0) - 1), tuple(centre.max(axis=0) + 1))
print(f"{name}: {n_cells} cells, {n_nodes} nodes ({nodes_per_cell:.0f} a cell), "
      f"range {args.range} µm, {bytes_per_ghost:.0f} B per ghost cell and step")
print("| ranks | cells a rank | ghost cells a rank (mean, largest) | neighbours (largest) "
      "| bytes a step (largest rank) | modelled step | speed-up | efficiency |")
print("|---|---|---|---|---|---|---|---|")
t1 = args.step_ms * 1e-3
for P in args.ranks:
    if P & (P - 1):
        sys.exit(f"--ranks: {P} is not a power of two")
    parts = bisect(np.arange(n_cells), world, P)
    owner = np.empty(n_cells, dtype=np.int64)
    for k, (cells, _) in enumerate(parts):
        owner[cells] = k
    ghosts, neighbours = [], []
    for k, (cells, ((x0, y0), (x1, y1))) in enumerate(parts):
        near = ((hi[:, 0] >= x0 - args.range) & (lo[:, 0] <= x1 + args.range) &
                (hi[:, 1] >= y0 - args.range) & (lo[:, 1] <= y1 + args.range) &
                (owner != k))
        ghosts.append(int(near.sum()))
        neighbours.append(len(np.unique(owner[near])))
    largest = max(ghosts)
    busiest = max(len(c) for c, _ in parts)
    t = t1 * busiest / n_cells + max(neighbours) * 2 * args.latency + \
        largest * bytes_per_ghost / args.bandwidth
    print(f"| {P} | {n_cells / P:,.0f} | {np.mean(ghosts):,.0f}, {largest:,} | {max(neighbours)} "
          f"| {largest * bytes_per_ghost:,.0f} | {t * 1e3:.2f} ms | {t1 / t:.1f} | {t1 / t / P:.0%} |")
# Weak scaling: the same cells a rank, P times the population: the ghosts of
# an inner part of a 2-D partition grow with its perimeter only, so the
# communication a rank stays that of the 4-rank partition's busiest part.
