#include <cello/geometry/node_rings.h>

#include <stdexcept>
#include <string>

namespace cello
{
  NodeRings
  compute_node_rings (const SurfaceMesh &mesh)
  {
    const auto n = static_cast<unsigned int> (mesh.vertices.size ());
    // For node i, each facet (i, a, b) in cyclic order says: around i,
    // b follows a.
    std::vector<std::vector<std::pair<unsigned int, unsigned int>>> next (n);
    for (const auto &f : mesh.facets)
      for (unsigned int k = 0; k < 3; ++k)
        next[f[k]].emplace_back (f[(k + 1) % 3], f[(k + 2) % 3]);

    NodeRings rings;
    rings.offset.reserve (n + 1);
    rings.offset.push_back (0);
    for (unsigned int i = 0; i < n; ++i)
      {
        const auto  &pairs   = next[i];
        unsigned int current = pairs.front ().first;
        for (std::size_t k = 0; k < pairs.size (); ++k)
          {
            rings.neighbours.push_back (current);
            bool found = false;
            for (const auto &[a, b] : pairs)
              if (a == current)
                {
                  current = b;
                  found   = true;
                  break;
                }
            if (!found)
              throw std::logic_error ("the ring of node " + std::to_string (i) +
                                      " is open: validate the mesh first");
          }
        if (current != pairs.front ().first)
          throw std::logic_error ("the ring of node " + std::to_string (i) +
                                  " is not a single cycle");
        rings.offset.push_back (
          static_cast<unsigned int> (rings.neighbours.size ()));
      }
    return rings;
  }
} // namespace cello
