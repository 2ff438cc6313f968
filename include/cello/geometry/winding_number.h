// Whether a point is inside a closed, outward-oriented triangle mesh: the
// winding number Σ Ω_f / 4π over the facets' solid angles (Van Oosterom &
// Strackee 1983) is 1 inside and 0 outside, whatever the shape — unlike
// the sign against the closest facet's normal, which is wrong near edges
// sharper than 90° (a flattened cell's rim). Contact uses it for the few
// nodes that come within the contact distance of another cell.
#ifndef CELLO_GEOMETRY_WINDING_NUMBER_H
#define CELLO_GEOMETRY_WINDING_NUMBER_H

#include <cello/geometry/surface_mesh.h>
#include <cello/geometry/vec.h>

#include <cmath>
#include <vector>

namespace cello
{
  /// Σ over @p facets (indices into @p nodes from @p base) of Ω_f / 4π.
  inline double
  winding_number (const Vec3               &p,
                  const std::vector<Vec3>  &nodes,
                  const unsigned int        base,
                  const std::vector<Facet> &facets)
  {
    double total = 0;
    for (const auto &f : facets)
      {
        const Vec3 a = nodes[base + f[0]] - p, b = nodes[base + f[1]] - p,
                   c    = nodes[base + f[2]] - p;
        const double la = a.norm (), lb = b.norm (), lc = c.norm ();
        const double numerator = a.dot (b.cross (c));
        const double denominator =
          la * lb * lc + a.dot (b) * lc + b.dot (c) * la + c.dot (a) * lb;
        total += 2 * std::atan2 (numerator, denominator);
      }
    return total / (4 * M_PI);
  }

  inline bool
  is_inside (const Vec3               &p,
             const std::vector<Vec3>  &nodes,
             const unsigned int        base,
             const std::vector<Facet> &facets)
  {
    return winding_number (p, nodes, base, facets) > 0.5;
  }
} // namespace cello

#endif
