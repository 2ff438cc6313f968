#include <cello/cells/stiffness_bound.h>

#include <algorithm>
#include <cmath>

namespace cello
{
  namespace
  {
    // The nodes within @p hops edges of @p start (start included).
    void
    ball (const NodeRings           &rings,
          const unsigned int         start,
          const unsigned int         hops,
          std::vector<unsigned int> &nodes,
          std::vector<unsigned int> &mark,
          const unsigned int         stamp)
    {
      nodes.assign (1, start);
      mark[start]       = stamp;
      std::size_t layer = 0;
      for (unsigned int h = 0; h < hops; ++h)
        {
          const std::size_t end = nodes.size ();
          for (std::size_t k = layer; k < end; ++k)
            for (unsigned int j = rings.offset[nodes[k]];
                 j < rings.offset[nodes[k] + 1];
                 ++j)
              if (mark[rings.neighbours[j]] != stamp)
                {
                  mark[rings.neighbours[j]] = stamp;
                  nodes.push_back (rings.neighbours[j]);
                }
          layer = end;
        }
    }
  } // namespace


  double
  stiffness_row_sum_bound (const std::vector<Vec3> &x,
                           const NodeRings         &rings,
                           const unsigned int       reach,
                           const ForceFunction     &forces)
  {
    const unsigned int n = static_cast<unsigned int> (x.size ());
    if (n == 0)
      return 0;
    // Greedy colouring at distance 2 × reach.
    std::vector<int>          colour (n, -1);
    std::vector<unsigned int> near, mark (n, 0);
    std::vector<char>         taken;
    int                       n_colours = 0;
    for (unsigned int i = 0; i < n; ++i)
      {
        ball (rings, i, 2 * reach, near, mark, i + 1);
        taken.assign (n_colours + 1, 0);
        for (const unsigned int j : near)
          if (colour[j] >= 0)
            taken[colour[j]] = 1;
        int c = 0;
        while (taken[c])
          ++c;
        colour[i] = c;
        n_colours = std::max (n_colours, c + 1);
      }

    double size = 0;
    for (const Vec3 &p : x)
      size = std::max (size, (p - x[0]).norm ());
    const double eps = 1e-6 * std::max (size, 1e-300);

    std::vector<Vec3> shifted = x, plus (n), minus (n);
    std::vector<Vec3> row_sum (n, Vec3::Zero ());
    for (int c = 0; c < n_colours; ++c)
      for (unsigned int d = 0; d < 3; ++d)
        {
          for (unsigned int j = 0; j < n; ++j)
            if (colour[j] == c)
              shifted[j][d] = x[j][d] + eps;
          plus.assign (n, Vec3::Zero ());
          forces (shifted, plus);
          for (unsigned int j = 0; j < n; ++j)
            if (colour[j] == c)
              shifted[j][d] = x[j][d] - eps;
          minus.assign (n, Vec3::Zero ());
          forces (shifted, minus);
          for (unsigned int j = 0; j < n; ++j)
            if (colour[j] == c)
              shifted[j][d] = x[j][d];
          for (unsigned int i = 0; i < n; ++i)
            row_sum[i] += ((plus[i] - minus[i]) / (2 * eps)).cwiseAbs ();
        }
    double bound = 0;
    for (const Vec3 &s : row_sum)
      bound = std::max (bound, s.maxCoeff ());
    return bound;
  }
} // namespace cello
