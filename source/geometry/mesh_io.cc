#include <cello/base/exceptions.h>
#include <cello/geometry/mesh_io.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/IO/polygon_soup_io.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Simple_cartesian.h>
#include <CGAL/Surface_mesh.h>

#include <cerrno>
#include <cstring>
#include <fstream>

namespace cello
{
  SurfaceMesh
  read_surface_mesh (const std::string &filename)
  {
    {
      std::ifstream probe (filename);
      if (!probe)
        throw InputError ("cannot open mesh file '" + filename +
                          "': " + std::strerror (errno));
    }
    using Point = CGAL::Simple_cartesian<double>::Point_3;
    std::vector<Point>                    points;
    std::vector<std::vector<std::size_t>> polygons;
    bool                                  ok = false;
    try
      {
        ok = CGAL::IO::read_polygon_soup (filename,
                                          points,
                                          polygons,
                                          CGAL::parameters::verbose (false));
      }
    catch (const std::exception &e)
      {
        throw InputError (filename + ": cannot read mesh (" + e.what () + ")");
      }
    if (!ok)
      throw InputError (filename +
                        ": cannot read mesh (not a valid OFF, OBJ, PLY or STL "
                        "file, or an unknown extension)");

    SurfaceMesh mesh;
    mesh.vertices.reserve (points.size ());
    for (const auto &p : points)
      {
        if (!std::isfinite (p.x ()) || !std::isfinite (p.y ()) ||
            !std::isfinite (p.z ()))
          throw InputError (filename + ": node " +
                            std::to_string (mesh.vertices.size ()) +
                            " has a non-finite coordinate");
        mesh.vertices.emplace_back (p.x (), p.y (), p.z ());
      }
    for (std::size_t i = 0; i < polygons.size (); ++i)
      {
        if (polygons[i].size () != 3)
          throw InputError (filename + ": facet " + std::to_string (i) +
                            " has " + std::to_string (polygons[i].size ()) +
                            " nodes; cell surfaces must be triangulated");
        Facet f;
        for (unsigned int k = 0; k < 3; ++k)
          {
            if (polygons[i][k] >= points.size ())
              throw InputError (filename + ": facet " + std::to_string (i) +
                                " refers to node " +
                                std::to_string (polygons[i][k]) + " of " +
                                std::to_string (points.size ()));
            f[k] = static_cast<unsigned int> (polygons[i][k]);
          }
        mesh.facets.push_back (f);
      }
    mesh.validate (filename);

    // Facets that cross each other, which the topological checks cannot
    // see; CGAL's exact predicates decide.
    using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
    CGAL::Surface_mesh<Kernel::Point_3> surface;
    std::vector<Kernel::Point_3>        exact_points;
    for (const auto &v : mesh.vertices)
      exact_points.emplace_back (v[0], v[1], v[2]);
    CGAL::Polygon_mesh_processing::polygon_soup_to_polygon_mesh (exact_points,
                                                                 polygons,
                                                                 surface);
    std::vector<std::pair<CGAL::Surface_mesh<Kernel::Point_3>::Face_index,
                          CGAL::Surface_mesh<Kernel::Point_3>::Face_index>>
      crossing;
    CGAL::Polygon_mesh_processing::self_intersections (surface,
                                                       std::back_inserter (
                                                         crossing));
    if (!crossing.empty ())
      throw InputError (
        filename + ": self-intersecting surface (facets " +
        std::to_string (crossing.front ().first.idx ()) + " and " +
        std::to_string (crossing.front ().second.idx ()) + " cross; " +
        std::to_string (crossing.size ()) + " crossing pairs in all)");
    return mesh;
  }
} // namespace cello
