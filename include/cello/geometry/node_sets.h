// Selecting nodes of a cell by a short phrase, in a scene or a mesh file.
#ifndef CELLO_GEOMETRY_NODE_SETS_H
#define CELLO_GEOMETRY_NODE_SETS_H

#include <cello/geometry/vec.h>

#include <string>
#include <vector>

namespace cello
{
  /**
   * The indices (ascending) of the @p points a selector names:
   * - "all"
   * - "lowest K along x|y|z", "highest K along x|y|z"
   * - "nearest K to X, Y, Z"
   * - "within R of X, Y, Z"
   * - "nodes I J K ..."
   * Ties are broken by index, so a selection is reproducible. Throws
   * InputError with the allowed forms on anything else, or when the set
   * would be empty or asks for more nodes than there are.
   */
  std::vector<unsigned int>
  select_nodes (const std::vector<Vec3> &points, const std::string &selector);
} // namespace cello

#endif
