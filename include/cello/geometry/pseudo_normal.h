// Inside or outside a closed, oriented, 2-manifold triangle surface, from
// the point's closest point on it: the sign of (x − q) · N, with N the
// angle-weighted pseudo-normal of the feature that holds q (the facet's
// normal inside a facet, the sum of the two facets' normals on an edge,
// Σ angle × normal over the incident facets at a vertex). Bærentzen &
// Aanæs (IEEE TVCG 11, 2005) prove the sign exact for the true closest
// point, at any edge angle, so it agrees with the winding number
// (geometry/winding_number.h) and costs a few cross products instead of a
// solid angle per facet.
#ifndef CELLO_GEOMETRY_PSEUDO_NORMAL_H
#define CELLO_GEOMETRY_PSEUDO_NORMAL_H

#include <cello/geometry/surface_mesh.h>
#include <cello/geometry/vec.h>

#include <array>
#include <cmath>
#include <vector>

namespace cello
{
  /// Which facets meet at each vertex and across each facet edge.
  struct FacetAdjacency
  {
    /// Facets around vertex v: incident[offset[v]] … incident[offset[v+1]-1].
    std::vector<unsigned int> offset, incident;
    /// across[f][v]: the facet on the other side of f's edge opposite
    /// its corner v.
    std::vector<std::array<unsigned int, 3>> across;
  };

  /// For a mesh that passed SurfaceMesh::validate().
  FacetAdjacency
  compute_facet_adjacency (const SurfaceMesh &mesh);

  /**
   * True if @p x is inside the surface of @p facets (nodes from @p base),
   * given its closest point on facet @p f with barycentric @p weights.
   */
  inline bool
  is_inside_by_pseudo_normal (const Vec3               &x,
                              const Vec3               &closest,
                              const double              weights[3],
                              const unsigned int        f,
                              const std::vector<Vec3>  &nodes,
                              const unsigned int        base,
                              const std::vector<Facet> &facets,
                              const FacetAdjacency     &adjacency)
  {
    const auto normal = [&] (const unsigned int g) {
      const Facet &t = facets[g];
      const Vec3  &A = nodes[base + t[0]], &B = nodes[base + t[1]],
                 &C = nodes[base + t[2]];
      return Vec3 ((B - A).cross (C - A).normalized ());
    };
    Vec3 N      = Vec3::Zero ();
    int  vertex = -1, zeros = 0, opposite = -1;
    for (int v = 0; v < 3; ++v)
      {
        if (weights[v] == 1)
          vertex = v;
        if (weights[v] == 0)
          {
            ++zeros;
            opposite = v;
          }
      }
    if (vertex >= 0)
      {
        const unsigned int node = facets[f][vertex];
        for (unsigned int k = adjacency.offset[node];
             k < adjacency.offset[node + 1];
             ++k)
          {
            const unsigned int g      = adjacency.incident[k];
            const Facet       &t      = facets[g];
            const int          corner = t[0] == node ? 0 : t[1] == node ? 1 : 2;
            const Vec3        &P      = nodes[base + node];
            const Vec3         u      = nodes[base + t[(corner + 1) % 3]] - P;
            const Vec3         w      = nodes[base + t[(corner + 2) % 3]] - P;
            const double angle = std::atan2 (u.cross (w).norm (), u.dot (w));
            N += angle * normal (g);
          }
      }
    else if (zeros == 1)
      N = normal (f) + normal (adjacency.across[f][opposite]);
    else
      N = normal (f);
    return (x - closest).dot (N) < 0;
  }
} // namespace cello

#endif
