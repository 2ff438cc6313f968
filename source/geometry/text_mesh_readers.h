// cello's own readers of the text mesh formats (OFF, OBJ, and PLY and STL
// written as text), strict about what they accept and naming the line of
// a defect: CGAL's scanners turn a real number given as a facet index into
// an unsigned integer (undefined behaviour, found by tests/fuzz/fuzz_mesh)
// and say nothing of where a file is broken. Binary PLY and STL still go
// through CGAL.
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

  /// Whether @p filename is an STL written as text ('solid', then 'facet'
  /// or 'endsolid'; a binary STL may also begin with 'solid').
  bool
  is_text_stl (const std::string &filename);

  /// An STL written as text, its equal vertices merged (as CGAL does).
  /// Throws InputError naming the file, the line and the defect.
  PolygonSoup
  read_text_stl (const std::string &filename);

  /// Whether @p filename is a PLY of 'format ascii'.
  bool
  is_text_ply (const std::string &filename);

  /// A PLY of 'format ascii' (whose header check_ply_header accepted).
  /// Throws InputError naming the file, the line and the defect.
  PolygonSoup
  read_text_ply (const std::string &filename);
} // namespace cello

#endif
