#include <cello/base/exceptions.h>
#include <cello/geometry/mesh_io.h>

#include <CGAL/IO/polygon_soup_io.h>
#include <CGAL/Simple_cartesian.h>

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
    return mesh;
  }
} // namespace cello
