// Reading cell surfaces from files (OFF, OBJ, PLY, STL) through CGAL.
#ifndef CELLO_GEOMETRY_MESH_IO_H
#define CELLO_GEOMETRY_MESH_IO_H

#include <cello/geometry/surface_mesh.h>

#include <string>

namespace cello
{
  /**
   * Reads and validates a triangle surface. Throws InputError naming the
   * file and the defect when it cannot be read, is not made of triangles,
   * or fails SurfaceMesh::validate().
   */
  SurfaceMesh
  read_surface_mesh (const std::string &filename);
} // namespace cello

#endif
