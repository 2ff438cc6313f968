// The local frame of a node built from its ordered ring of neighbours
// alone (Promayon et al. 2003, Fig. 1): the isobarycentre G of the ring,
// an approximate normal n, a tangent t towards the first neighbour and
// b = n × t. A node's position relative to G in this frame is its local
// shape; because the frame moves with the neighbours, it is unchanged by
// rigid motions.
//
// These functions sit in the innermost loop of the shape memory force, so
// they keep the ring's relative positions in a small local buffer and
// avoid divisions and modulo arithmetic where they can.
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


  /// A LocalFrame with what its adjoint needs from the forward pass.
  struct RingFrame : LocalFrame
  {
    double inverse_normal_length  = 0; ///< 1 / |Σ d_j × d_{j+1}|
    double inverse_tangent_length = 0; ///< 1 / |d_0 − (d_0·n) n|
  };


  /**
   * The frame of a node whose ring is x[ring[0]], ..., x[ring[k-1]]
   * (k ≤ max_ring_size), counter-clockwise seen from outside: n is the
   * normalised sum of (N_j − G) × (N_{j+1} − G), t the normalised
   * projection of N_0 − G on the plane ⊥ n.
   */
  inline void
  compute_ring_frame (const Vec3         *x,
                      const unsigned int *ring,
                      const unsigned int  k,
                      RingFrame          &f)
  {
    Vec3 sum = Vec3::Zero ();
    for (unsigned int j = 0; j < k; ++j)
      sum += x[ring[j]];
    f.origin = sum * (1.0 / k);
    Vec3 d[max_ring_size]; // N_j − G
    for (unsigned int j = 0; j < k; ++j)
      d[j] = x[ring[j]] - f.origin;
    Vec3 m = d[k - 1].cross (d[0]);
    for (unsigned int j = 0; j + 1 < k; ++j)
      m += d[j].cross (d[j + 1]);
    f.inverse_normal_length  = 1.0 / m.norm ();
    f.n                      = m * f.inverse_normal_length;
    const Vec3 s             = d[0] - d[0].dot (f.n) * f.n;
    f.inverse_tangent_length = 1.0 / s.norm ();
    f.t                      = s * f.inverse_tangent_length;
    f.b                      = f.n.cross (f.t);
  }


  inline LocalFrame
  local_frame (const Vec3 *x, const unsigned int *ring, const unsigned int k)
  {
    RingFrame f;
    compute_ring_frame (x, ring, k, f);
    return f;
  }


  /**
   * The adjoint of the target T = f.point(c) with respect to the ring
   * positions x[ring[j]]: adds (∂T/∂N_j)^T u to gradient[ring[j]] for
   * every neighbour j. With u = k (P − T) this is the gradient, with
   * respect to the neighbours, of the shape memory energy ½ k |P − T|².
   * Derived by reverse differentiation of compute_ring_frame() and point();
   * checked against finite differences in the tests. Only f's origin, n,
   * t and inverse lengths are used.
   */
  inline void
  add_target_adjoint (const Vec3         *x,
                      const unsigned int *ring,
                      const unsigned int  k,
                      const RingFrame    &f,
                      const Vec3         &c,
                      const Vec3         &u,
                      Vec3               *gradient)
  {
    const Vec3 &n = f.n, &t = f.t, &G = f.origin;
    // T = G + c_t t + c_b b + c_n n, b = n × t.
    Vec3       G_bar = u;
    const Vec3 b_bar = c[1] * u;
    const Vec3 t_bar = c[0] * u + b_bar.cross (n);
    Vec3       n_bar = c[2] * u + t.cross (b_bar);
    // t = s / |s|, s = a − (a·n) n, a = N_0 − G.
    const Vec3   a     = x[ring[0]] - G;
    const Vec3   s_bar = (t_bar - t_bar.dot (t) * t) * f.inverse_tangent_length;
    const double s_n   = s_bar.dot (n);
    const double a_n   = a.dot (n);
    const Vec3   a_bar = s_bar - s_n * n;
    n_bar -= s_n * a + a_n * s_bar;
    G_bar -= a_bar;
    // n = m / |m|, m = Σ d_j × d_{j+1}, d_j = N_j − G; Σ_j d̄_j = 0, so
    // the G-dependence of m drops out. d̄_j = d_{j+1} × m̄ + m̄ × d_{j−1}
    // = (d_{j+1} − d_{j−1}) × m̄.
    const Vec3 m_bar = (n_bar - n_bar.dot (n) * n) * f.inverse_normal_length;
    // G = (1/k) Σ N_j.
    const Vec3 share = G_bar * (1.0 / k);
    gradient[ring[0]] +=
      a_bar + share + (x[ring[1]] - x[ring[k - 1]]).cross (m_bar);
    for (unsigned int j = 1; j + 1 < k; ++j)
      gradient[ring[j]] +=
        share + (x[ring[j + 1]] - x[ring[j - 1]]).cross (m_bar);
    gradient[ring[k - 1]] +=
      share + (x[ring[0]] - x[ring[k - 2]]).cross (m_bar);
  }
} // namespace cello

#endif
