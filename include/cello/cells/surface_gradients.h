// The area and enclosed volume of a cell's closed surface and their
// gradients with respect to its node positions: what the volume and area
// constraints project along. x holds the cell's n nodes, facets index
// into it.
#ifndef CELLO_CELLS_SURFACE_GRADIENTS_H
#define CELLO_CELLS_SURFACE_GRADIENTS_H

#include <cello/geometry/vec.h>

#include <vector>

namespace cello
{
  /// ∇_i V = (1/6) Σ over the facets (i, j, k) around i of
  /// (x_j − o) × (x_k − o), for any fixed point o (Σ_i ∇_i V = 0); o is
  /// x[0], against cancellation far from the origin. g (size n) is
  /// overwritten.
  void
  volume_gradient (const Vec3               *x,
                   const std::vector<Facet> &facets,
                   unsigned int              n,
                   Vec3                     *g);

  /// The area Σ_t A_t.
  double
  surface_area (const Vec3 *x, const std::vector<Facet> &facets);

  /// The area, and its gradient ∇_i A = Σ_t ½ n̂_t × (x_k − x_j) over the
  /// facets (i, j, k) around i into g (size n, overwritten).
  double
  surface_area_and_gradient (const Vec3               *x,
                             const std::vector<Facet> &facets,
                             unsigned int              n,
                             Vec3                     *g);
} // namespace cello

#endif
