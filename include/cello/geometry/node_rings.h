// The one-ring of every node of a closed, oriented surface, in order:
// counter-clockwise seen from outside, the order that makes the summed
// cross products of the ring point outward.
#ifndef CELLO_GEOMETRY_NODE_RINGS_H
#define CELLO_GEOMETRY_NODE_RINGS_H

#include <cello/geometry/surface_mesh.h>

#include <vector>

namespace cello
{
  /// Compressed rows: node i's neighbours are
  /// neighbours[offset[i]] ... neighbours[offset[i+1] - 1].
  struct NodeRings
  {
    std::vector<unsigned int> offset;
    std::vector<unsigned int> neighbours;

    unsigned int
    size (const unsigned int node) const
    {
      return offset[node + 1] - offset[node];
    }
  };

  /// Rings of a mesh that passed SurfaceMesh::validate().
  NodeRings
  compute_node_rings (const SurfaceMesh &mesh);
} // namespace cello

#endif
