#include <cello/geometry/pseudo_normal.h>

#include <map>
#include <utility>

namespace cello
{
  FacetAdjacency
  compute_facet_adjacency (const SurfaceMesh &mesh)
  {
    FacetAdjacency     adjacency;
    const unsigned int n = unsigned (mesh.vertices.size ());
    adjacency.offset.assign (n + 1, 0);
    for (const Facet &t : mesh.facets)
      for (int v = 0; v < 3; ++v)
        ++adjacency.offset[t[v] + 1];
    for (unsigned int v = 0; v < n; ++v)
      adjacency.offset[v + 1] += adjacency.offset[v];
    adjacency.incident.resize (adjacency.offset[n]);
    std::vector<unsigned int> fill (adjacency.offset.begin (),
                                    adjacency.offset.end () - 1);
    // Each directed edge (a, b) of a facet; its twin (b, a) is in the
    // facet across (the mesh is closed, 2-manifold and oriented).
    std::map<std::pair<unsigned int, unsigned int>, unsigned int> facet_of;
    for (unsigned int f = 0; f < mesh.facets.size (); ++f)
      {
        const Facet &t = mesh.facets[f];
        for (int v = 0; v < 3; ++v)
          {
            adjacency.incident[fill[t[v]]++]           = f;
            facet_of[{t[(v + 1) % 3], t[(v + 2) % 3]}] = f;
          }
      }
    adjacency.across.resize (mesh.facets.size ());
    for (unsigned int f = 0; f < mesh.facets.size (); ++f)
      {
        const Facet &t = mesh.facets[f];
        for (int v = 0; v < 3; ++v)
          adjacency.across[f][v] =
            facet_of.at ({t[(v + 2) % 3], t[(v + 1) % 3]});
      }
    return adjacency;
  }
} // namespace cello
