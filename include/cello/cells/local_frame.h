// The local frame of a node built from its ordered ring of neighbours
// alone (Promayon et al. 2003, Fig. 1): the isobarycentre G of the ring,
// an approximate normal n, a tangent t towards the first neighbour and
// b = n × t. A node's position relative to G in this frame is its local
// shape; because the frame moves with the neighbours, it is unchanged by
// rigid motions.
#ifndef CELLO_CELLS_LOCAL_FRAME_H
#define CELLO_CELLS_LOCAL_FRAME_H

#include <cello/geometry/vec.h>

namespace cello
{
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
   * The frame of a node whose ring is x[ring[0]], ..., x[ring[k-1]],
   * counter-clockwise seen from outside: n is the normalised sum of
   * (N_j − G) × (N_{j+1} − G), t the normalised projection of N_0 − G on
   * the plane ⊥ n.
   */
  inline LocalFrame
  local_frame (const Vec3 *x, const unsigned int *ring, const unsigned int k)
  {
    LocalFrame frame;
    frame.origin = Vec3::Zero ();
    for (unsigned int j = 0; j < k; ++j)
      frame.origin += x[ring[j]];
    frame.origin /= static_cast<double> (k);
    Vec3 normal = Vec3::Zero ();
    for (unsigned int j = 0; j < k; ++j)
      normal +=
        (x[ring[j]] - frame.origin).cross (x[ring[(j + 1) % k]] - frame.origin);
    frame.n             = normal.normalized ();
    const Vec3 to_first = x[ring[0]] - frame.origin;
    frame.t = (to_first - to_first.dot (frame.n) * frame.n).normalized ();
    frame.b = frame.n.cross (frame.t);
    return frame;
  }

  /**
   * The adjoint of the target T = frame(x).point(c) with respect to the
   * ring positions: adds (∂T/∂N_j)^T u to gradient[ring[j]] for every
   * neighbour j. With u = k (P − T) this is the gradient, with respect to
   * the neighbours, of the shape memory energy ½ k |P − T|². Derived by
   * reverse differentiation of local_frame() and LocalFrame::point();
   * checked against finite differences in the tests.
   */
  inline void
  add_target_adjoint (const Vec3         *x,
                      const unsigned int *ring,
                      const unsigned int  k,
                      const LocalFrame   &frame,
                      const Vec3         &c,
                      const Vec3         &u,
                      Vec3               *gradient)
  {
    const Vec3 &n = frame.n, &t = frame.t;
    // T = G + c_t t + c_b b + c_n n, b = n × t.
    Vec3       G_bar = u;
    Vec3       t_bar = c[0] * u;
    const Vec3 b_bar = c[1] * u;
    Vec3       n_bar = c[2] * u;
    n_bar += t.cross (b_bar);
    t_bar += b_bar.cross (n);
    // t = s / |s|, s = a − (a·n) n, a = N_0 − G.
    const Vec3 a     = x[ring[0]] - frame.origin;
    const Vec3 s     = a - a.dot (n) * n;
    const Vec3 s_bar = (t_bar - t_bar.dot (t) * t) / s.norm ();
    const Vec3 a_bar = s_bar - s_bar.dot (n) * n;
    n_bar -= s_bar.dot (n) * a + a.dot (n) * s_bar;
    gradient[ring[0]] += a_bar;
    G_bar -= a_bar;
    // n = m / |m|, m = Σ d_j × d_{j+1}, d_j = N_j − G; Σ_j d̄_j = 0, so
    // the G-dependence of m drops out.
    Vec3 m = Vec3::Zero ();
    for (unsigned int j = 0; j < k; ++j)
      m +=
        (x[ring[j]] - frame.origin).cross (x[ring[(j + 1) % k]] - frame.origin);
    const Vec3 m_bar = (n_bar - n_bar.dot (n) * n) / m.norm ();
    for (unsigned int j = 0; j < k; ++j)
      {
        const Vec3 next     = x[ring[(j + 1) % k]] - frame.origin;
        const Vec3 previous = x[ring[(j + k - 1) % k]] - frame.origin;
        gradient[ring[j]] += next.cross (m_bar) + m_bar.cross (previous);
      }
    // G = (1/k) Σ N_j.
    const Vec3 share = G_bar / static_cast<double> (k);
    for (unsigned int j = 0; j < k; ++j)
      gradient[ring[j]] += share;
  }
} // namespace cello

#endif
