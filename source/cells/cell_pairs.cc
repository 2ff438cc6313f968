#include <cello/base/threads.h>
#include <cello/cells/cell_pairs.h>

#include <algorithm>
#include <cmath>

namespace cello
{
  namespace
  {
    std::size_t
    bucket (const long x, const long y, const long z, const std::size_t mask)
    {
      // Large primes spread neighbouring grid cells over the table.
      const unsigned long h = static_cast<unsigned long> (x) * 73856093UL ^
                              static_cast<unsigned long> (y) * 19349663UL ^
                              static_cast<unsigned long> (z) * 83492791UL;
      return h & mask;
    }
  } // namespace


  void
  compute_cell_boxes (const Population  &p,
                      std::vector<Vec3> &lower,
                      std::vector<Vec3> &upper)
  {
    const unsigned int n = p.n_cells ();
    lower.resize (n);
    upper.resize (n);
    // ~0.8 ns a node on one thread: in parallel from some 100,000 cells.
    parallel_for (n, 0.8 * p.n_nodes (), [&] (const long c) {
      Vec3 lo = p.positions[p.first_node[c]], hi = lo;
      for (unsigned int i = p.first_node[c] + 1; i < p.first_node[c + 1]; ++i)
        {
          lo = lo.cwiseMin (p.positions[i]);
          hi = hi.cwiseMax (p.positions[i]);
        }
      lower[c] = lo;
      upper[c] = hi;
    });
  }


  void
  CellPairFinder::find (const Population  &p,
                        const double       margin,
                        std::vector<Pair> &pairs)
  {
    compute_cell_boxes (p, lower, upper);
    find (lower, upper, margin, pairs);
  }


  void
  CellPairFinder::find (const std::vector<Vec3> &lower,
                        const std::vector<Vec3> &upper,
                        const double             margin,
                        std::vector<Pair>       &pairs)
  {
    pairs.clear ();
    const unsigned int n     = unsigned (lower.size ());
    double             pitch = 0;
    for (unsigned int c = 0; c < n; ++c)
      pitch = std::max (pitch, (upper[c] - lower[c]).maxCoeff ());
    if (n < 2)
      return;
    pitch += margin;
    std::size_t size = 1;
    while (size < 2 * std::size_t (n))
      size <<= 1;
    head.assign (size, -1);
    next.resize (n);
    key_x.resize (n);
    key_y.resize (n);
    key_z.resize (n);
    const std::size_t mask = size - 1;
    for (unsigned int c = 0; c < n; ++c)
      {
        // Keys clamped to ±2^40 (a cast of a larger or non-finite value
        // is undefined); the population builder keeps nodes far inside.
        const Vec3 centre = (0.5 * (lower[c] + upper[c]) / pitch)
                              .cwiseMax (-0x1p40)
                              .cwiseMin (0x1p40);
        key_x[c]     = long (std::floor (centre[0]));
        key_y[c]     = long (std::floor (centre[1]));
        key_z[c]     = long (std::floor (centre[2]));
        const auto b = bucket (key_x[c], key_y[c], key_z[c], mask);
        next[c]      = head[b];
        head[b]      = int (c);
      }
    for (unsigned int c = 0; c < n; ++c)
      for (long dx = -1; dx <= 1; ++dx)
        for (long dy = -1; dy <= 1; ++dy)
          for (long dz = -1; dz <= 1; ++dz)
            {
              const long x = key_x[c] + dx, y = key_y[c] + dy,
                         z = key_z[c] + dz;
              for (int d = head[bucket (x, y, z, mask)]; d >= 0; d = next[d])
                {
                  // Each pair once, from its lower index; other grid cells
                  // that hash into this bucket are filtered by their keys.
                  if (unsigned (d) <= c || key_x[d] != x || key_y[d] != y ||
                      key_z[d] != z)
                    continue;
                  const bool overlap =
                    (lower[c].array () <= upper[d].array () + margin).all () &&
                    (lower[d].array () <= upper[c].array () + margin).all ();
                  if (overlap)
                    pairs.emplace_back (c, unsigned (d));
                }
            }
  }
} // namespace cello
