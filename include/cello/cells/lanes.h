// W cells of one shape at once: GCC vector types whose lanes hold the same
// quantity of W cells (the same node of each, say), so that a kernel over
// a shape's nodes and facets computes W cells in one instruction stream
// where the machine has SIMD. Each lane's arithmetic is its own: a cell's
// result does not depend on the cells it shares a block with.
#ifndef CELLO_CELLS_LANES_H
#define CELLO_CELLS_LANES_H

#include <cello/geometry/vec.h>

#include <cmath>
#include <vector>

namespace cello
{
  namespace lanes
  {
    // GCC vector types: arithmetic on them is SIMD arithmetic (split into
    // narrower instructions where the target has no 256-bit registers).
    typedef double lanes_of_1 __attribute__ ((vector_size (8)));
    typedef double lanes_of_4 __attribute__ ((vector_size (32)));
    template <int W>
    struct LaneType;
    template <>
    struct LaneType<1>
    {
      using type = lanes_of_1;
    };
    template <>
    struct LaneType<4>
    {
      using type = lanes_of_4;
    };
    template <int W>
    using L = typename LaneType<W>::type;

    template <int W>
    inline L<W>
    splat (const double a)
    {
      return L<W>{} + a;
    }

    template <int W>
    inline L<W>
    sqrt (const L<W> &a)
    {
      L<W> r;
      for (int l = 0; l < W; ++l)
        r[l] = std::sqrt (a[l]);
      return r;
    }

    template <int W>
    inline L<W>
    inverse_sqrt (const L<W> &a)
    {
      return 1.0 / sqrt<W> (a);
    }

    // Aligned as an AVX2 clone expects its lanes of four to be: built
    // without AVX, GCC aligns a 32-byte vector type to 16 only, and an
    // array of them from the baseline code would fault in the clone.
    template <int W>
    struct alignas (W == 4 ? 32 : alignof (L<W>)) V
    {
      L<W> x, y, z;
    };

    template <int W>
    inline V<W>
    operator+ (const V<W> &a, const V<W> &b)
    {
      return {a.x + b.x, a.y + b.y, a.z + b.z};
    }
    template <int W>
    inline V<W>
    operator- (const V<W> &a, const V<W> &b)
    {
      return {a.x - b.x, a.y - b.y, a.z - b.z};
    }
    template <int W>
    inline V<W>
    operator* (const L<W> &s, const V<W> &a)
    {
      return {s * a.x, s * a.y, s * a.z};
    }
    template <int W>
    inline L<W>
    dot (const V<W> &a, const V<W> &b)
    {
      return a.x * b.x + a.y * b.y + a.z * b.z;
    }
    template <int W>
    inline V<W>
    cross (const V<W> &a, const V<W> &b)
    {
      return {a.y * b.z - a.z * b.y,
              a.z * b.x - a.x * b.z,
              a.x * b.y - a.y * b.x};
    }

    template <int W>
    inline V<W>
    load (const Vec3 *const *x, const unsigned int i)
    {
      V<W> r;
      for (int l = 0; l < W; ++l)
        {
          r.x[l] = x[l][i][0];
          r.y[l] = x[l][i][1];
          r.z[l] = x[l][i][2];
        }
      return r;
    }

    template <int W>
    inline void
    add_to (Vec3 *const *f, const unsigned int i, const V<W> &a)
    {
      for (int l = 0; l < W; ++l)
        {
          f[l][i][0] += a.x[l];
          f[l][i][1] += a.y[l];
          f[l][i][2] += a.z[l];
        }
    }

    /// Blocks of up to four consecutive cells of one shape (@p shape per
    /// cell): block b is cells first[b] … first[b + 1] − 1.
    inline void
    blocks_of_four (const std::vector<unsigned int> &shape,
                    std::vector<unsigned int>       &first)
    {
      first.clear ();
      const unsigned int n = unsigned (shape.size ());
      for (unsigned int c = 0; c < n;)
        {
          first.push_back (c);
          unsigned int w = 1;
          while (w < 4 && c + w < n && shape[c + w] == shape[c])
            ++w;
          c += w;
        }
      first.push_back (n);
    }
  } // namespace lanes
} // namespace cello

#endif
