// A Gershgorin bound on the stiffness −∂F/∂x of a local force law, for the
// explicit stability limit: the largest row sum of |∂F/∂x| at a state, by
// central differences of the forces. A force that reaches r mesh hops
// (node i feels the nodes within r edges of it) lets all nodes more than
// 2r hops apart be perturbed at once: no row then sees two of them. So a
// greedy colouring of the mesh at distance 2r turns the n perturbations of
// plain differences into one per colour (20–70 on a cell mesh, whatever
// its size), 6 force evaluations each.
#ifndef CELLO_CELLS_STIFFNESS_BOUND_H
#define CELLO_CELLS_STIFFNESS_BOUND_H

#include <cello/geometry/node_rings.h>
#include <cello/geometry/vec.h>

#include <functional>
#include <vector>

namespace cello
{
  /// forces(x, f): f = the forces at positions x (f has x's size).
  using ForceFunction =
    std::function<void (const std::vector<Vec3> &, std::vector<Vec3> &)>;

  /// max_i Σ_j |∂F_i/∂x_j| (over the coordinates of row i) at @p x, for a
  /// force that reaches @p reach hops of @p rings.
  double
  stiffness_row_sum_bound (const std::vector<Vec3> &x,
                           const NodeRings         &rings,
                           unsigned int             reach,
                           const ForceFunction     &forces);
} // namespace cello

#endif
