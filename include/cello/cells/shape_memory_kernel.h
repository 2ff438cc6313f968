// The shape memory force of W cells of the same shape at once: the same
// node of W cells shares its ring structure, so the frames of W nodes are
// computed lane by lane — W square roots and divisions in one instruction
// where the machine has SIMD — instead of one latency-bound chain per
// node. W = 1 is the plain scalar kernel. The arithmetic is that of
// local_frame.h (frame, target, and the adjoint that gives the energy
// form's reaction on the ring); a test checks that both agree.
#ifndef CELLO_CELLS_SHAPE_MEMORY_KERNEL_H
#define CELLO_CELLS_SHAPE_MEMORY_KERNEL_H

#include <cello/cells/lanes.h>
#include <cello/cells/local_frame.h>
#include <cello/geometry/node_rings.h>
#include <cello/geometry/vec.h>

#include <cmath>

namespace cello
{
  enum class ShapeMemoryForm
  {
    paper,
    reaction,
    energy
  };


  /**
   * Adds the shape memory forces of W cells with the same rings and rest
   * coordinates: x[l] and f[l] point at the first node of cell l, k[l] is
   * its stiffness.
   */
  template <int W>
  // Inlined into its caller, so that a caller compiled for wider SIMD
  // (a target clone) gets this loop compiled for it too.
  __attribute__ ((always_inline)) inline void
  add_shape_memory_forces (const Vec3 *const    *x,
                           Vec3 *const          *f,
                           const double         *k,
                           const NodeRings      &rings,
                           const Vec3           *rest,
                           const unsigned int    n,
                           const ShapeMemoryForm form)
  {
    using namespace lanes;
    L<W> stiffness;
    for (int l = 0; l < W; ++l)
      stiffness[l] = k[l];
    V<W> N[max_ring_size];
    for (unsigned int i = 0; i < n; ++i)
      {
        const unsigned int *ring = &rings.neighbours[rings.offset[i]];
        const unsigned int  size = rings.size (i);
        V<W>                sum{splat<W> (0), splat<W> (0), splat<W> (0)};
        for (unsigned int j = 0; j < size; ++j)
          {
            N[j] = load<W> (x, ring[j]);
            sum  = sum + N[j];
          }
        const V<W> G = splat<W> (1.0 / size) * sum;
        // m = Σ d_j × d_{j+1}, d_j = N_j − G.
        V<W> m = cross (N[size - 1] - G, N[0] - G);
        for (unsigned int j = 0; j + 1 < size; ++j)
          m = m + cross (N[j] - G, N[j + 1] - G);
        const L<W>  inverse_m = inverse_sqrt<W> (dot (m, m));
        const V<W>  nrm       = inverse_m * m;
        const V<W>  a         = N[0] - G;
        const L<W>  a_n       = dot (a, nrm);
        const V<W>  s         = a - a_n * nrm;
        const L<W>  inverse_s = inverse_sqrt<W> (dot (s, s));
        const V<W>  t         = inverse_s * s;
        const V<W>  b         = cross (nrm, t);
        const Vec3 &c         = rest[i];
        const V<W>  target =
          G + splat<W> (c[0]) * t + splat<W> (c[1]) * b + splat<W> (c[2]) * nrm;
        const V<W> force = stiffness * (target - load<W> (x, i));
        add_to<W> (f, i, force);
        if (form == ShapeMemoryForm::reaction)
          {
            const V<W> share = splat<W> (-1.0 / size) * force;
            for (unsigned int j = 0; j < size; ++j)
              add_to<W> (f, ring[j], share);
          }
        else if (form == ShapeMemoryForm::energy)
          {
            // −(∂T/∂N_j)^T F, the adjoint of the frame (local_frame.h).
            const V<W> u     = splat<W> (-1.0) * force;
            V<W>       G_bar = u;
            const V<W> b_bar = splat<W> (c[1]) * u;
            const V<W> t_bar = splat<W> (c[0]) * u + cross (b_bar, nrm);
            V<W>       n_bar = splat<W> (c[2]) * u + cross (t, b_bar);
            const V<W> s_bar = inverse_s * (t_bar - dot (t_bar, t) * t);
            const L<W> s_n   = dot (s_bar, nrm);
            const V<W> a_bar = s_bar - s_n * nrm;
            n_bar            = n_bar - (s_n * a + a_n * s_bar);
            G_bar            = G_bar - a_bar;
            const V<W> m_bar = inverse_m * (n_bar - dot (n_bar, nrm) * nrm);
            const V<W> share = splat<W> (1.0 / size) * G_bar;
            add_to<W> (f,
                       ring[0],
                       a_bar + share + cross (N[1] - N[size - 1], m_bar));
            for (unsigned int j = 1; j + 1 < size; ++j)
              add_to<W> (f,
                         ring[j],
                         share + cross (N[j + 1] - N[j - 1], m_bar));
            add_to<W> (f,
                       ring[size - 1],
                       share + cross (N[0] - N[size - 2], m_bar));
          }
      }
  }
} // namespace cello

#endif
