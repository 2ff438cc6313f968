#include <cello/cells/surface_gradients.h>

namespace cello
{
  void
  volume_gradient (const Vec3               *x,
                   const std::vector<Facet> &facets,
                   const unsigned int        n,
                   Vec3                     *g)
  {
    const Vec3 o = x[0];
    for (unsigned int i = 0; i < n; ++i)
      g[i].setZero ();
    for (const auto &f : facets)
      {
        const Vec3 a = x[f[0]] - o, b = x[f[1]] - o, d = x[f[2]] - o;
        g[f[0]] += b.cross (d);
        g[f[1]] += d.cross (a);
        g[f[2]] += a.cross (b);
      }
    for (unsigned int i = 0; i < n; ++i)
      g[i] /= 6.0;
  }


  double
  surface_area (const Vec3 *x, const std::vector<Facet> &facets)
  {
    double area = 0;
    for (const Facet &f : facets)
      area += 0.5 * (x[f[1]] - x[f[0]]).cross (x[f[2]] - x[f[0]]).norm ();
    return area;
  }


  double
  surface_area_and_gradient (const Vec3               *x,
                             const std::vector<Facet> &facets,
                             const unsigned int        n,
                             Vec3                     *g)
  {
    for (unsigned int i = 0; i < n; ++i)
      g[i].setZero ();
    double area = 0;
    for (const Facet &f : facets)
      {
        const Vec3   N     = (x[f[1]] - x[f[0]]).cross (x[f[2]] - x[f[0]]);
        const double twice = N.norm ();
        area += 0.5 * twice;
        const Vec3 unit = N / twice;
        for (int k = 0; k < 3; ++k)
          g[f[k]] += 0.5 * unit.cross (x[f[(k + 2) % 3]] - x[f[(k + 1) % 3]]);
      }
    return area;
  }
} // namespace cello
