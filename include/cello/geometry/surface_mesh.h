// A closed, oriented triangle surface: the geometry of one cell object.
#ifndef CELLO_GEOMETRY_SURFACE_MESH_H
#define CELLO_GEOMETRY_SURFACE_MESH_H

#include <cello/geometry/vec.h>

#include <string>
#include <vector>

namespace cello
{
  /**
   * @brief Nodes and triangular facets of a cell surface.
   *
   * Invariant once validate() has passed: every edge is shared by exactly
   * two facets that traverse it in opposite directions (closed, 2-manifold,
   * consistently oriented), the enclosed volume is positive (outward
   * normals) and no facet is degenerate.
   */
  struct SurfaceMesh
  {
    std::vector<Vec3>  vertices;
    std::vector<Facet> facets;

    /// Enclosed volume, (1/6) Σ x_a · (x_b × x_c).
    double
    volume () const;
    double
    area () const;
    /// Mean of the vertices.
    Vec3
    centroid () const;

    /**
     * Throws InputError("<source>: <defect>") if the mesh is open,
     * non-manifold, inconsistently or inward oriented, or has a
     * degenerate facet or an unused node.
     */
    void
    validate (const std::string &source) const;
  };

  /// The regular icosahedron (12 nodes, 20 facets) of circumradius @p radius.
  SurfaceMesh
  make_icosahedron (double radius);

  /**
   * The icosahedron subdivided @p level times (each facet into four, new
   * nodes pushed onto the sphere): 10·4^level + 2 nodes.
   */
  SurfaceMesh
  make_icosphere (unsigned int level, double radius);

  /**
   * The biconcave red cell of Evans & Fung (1972), diameter D = 2 @p radius
   * (7.82 µm for the average cell): the icosphere of @p level mapped to
   * z = ±D √(1 − 4r²/D²) (0.0518 + 2.0026 r²/D² − 4.491 r⁴/D⁴), the
   * sphere's (x, y) scaled by D/2. At D = 7.82 µm the area is about
   * 135 µm² and the volume 94 µm³.
   */
  SurfaceMesh
  make_red_cell (unsigned int level, double radius);
} // namespace cello

#endif
