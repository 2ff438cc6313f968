// The local frame of a node built from its ordered ring of neighbours
// alone (Promayon et al. 2003, Fig. 1): the isobarycentre G of the ring,
// an approximate normal n, a tangent t towards the first neighbour and
// b = n × t. A node's position relative to G in this frame is its local
// shape; because the frame moves with the neighbours, it is unchanged by
// rigid motions.

#ifndef CELLO_CELLS_LOCAL_FRAME_H
#define CELLO_CELLS_LOCAL_FRAME_H

#include <cello/geometry/vec.h>

#include <cmath>

namespace cello
{
  /// Rings longer than this are refused when a shape is set up.
  constexpr unsigned int max_ring_size = 32;

  struct LocalFrame
  {
    Vec3 origin; ///< G, the isobarycentre of the neighbours
    Vec3 t, b, n;

    /// Coordinates of @p p in the frame.
    Vec3
    coordinates (const Vec3 &p) const
    {
      const Vec3 d = p - origin;
      return Vec3 (d.dot (t), d.dot (b), d.dot (n));
    }

    /// The point with coordinates @p c in the frame.
    Vec3
    point (const Vec3 &c) const
    {
      return origin + c[0] * t + c[1] * b + c[2] * n;
    }
  };


  /**
   * The frame of a node whose ring is x[ring[0]], ..., x[ring[k-1]]
   * (k ≤ max_ring_size), counter-clockwise seen from outside: n is the
   * normalised sum of (N_j − G) × (N_{j+1} − G), t the normalised
   * projection of N_0 − G on the plane ⊥ n. The force kernel
   * (shape_memory_kernel.h) computes the same frame lane by lane.
   */
  inline LocalFrame
  local_frame (const Vec3 *x, const unsigned int *ring, const unsigned int k)
  {
    LocalFrame f;
    Vec3       sum = Vec3::Zero ();
    for (unsigned int j = 0; j < k; ++j)
      sum += x[ring[j]];
    f.origin = sum * (1.0 / k);
    Vec3 m   = (x[ring[k - 1]] - f.origin).cross (x[ring[0]] - f.origin);
    for (unsigned int j = 0; j + 1 < k; ++j)
      m += (x[ring[j]] - f.origin).cross (x[ring[j + 1]] - f.origin);
    f.n          = m.normalized ();
    const Vec3 a = x[ring[0]] - f.origin;
    f.t          = (a - a.dot (f.n) * f.n).normalized ();
    f.b          = f.n.cross (f.t);
    return f;
  }
} // namespace cello

#endif
