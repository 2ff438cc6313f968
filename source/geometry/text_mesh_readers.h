// cello's own readers of the two text mesh formats, OFF and OBJ, strict
// about what they accept: CGAL's scanners turn a real number given as a
// facet index into an unsigned integer (undefined behaviour, found by
// tests/fuzz/fuzz_mesh). PLY and STL still go through CGAL.
#ifndef CELLO_GEOMETRY_TEXT_MESH_READERS_H
#define CELLO_GEOMETRY_TEXT_MESH_READERS_H

#include <cello/geometry/vec.h>

#include <cstddef>
#include <string>
#include <vector>

namespace cello
{
  struct PolygonSoup
  {
    std::vector<Vec3>                     points;
    std::vector<std::vector<std::size_t>> polygons; ///< 0-based
  };

  /// Throws InputError naming the file, the line and the defect.
  PolygonSoup
  read_off (const std::string &filename);

  /// Throws InputError naming the file, the line and the defect.
  PolygonSoup
  read_obj (const std::string &filename);
} // namespace cello

#endif
