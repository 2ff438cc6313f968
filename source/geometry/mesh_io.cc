#include <cello/base/exceptions.h>
#include <cello/base/input_file.h>
#include <cello/geometry/mesh_io.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/IO/polygon_soup_io.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Simple_cartesian.h>
#include <CGAL/Surface_mesh.h>

#include "text_mesh_readers.h"

#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>

namespace cello
{
  namespace
  {
    bool
    ends_with (const std::string &text, const std::string &tail)
    {
      return text.size () >= tail.size () &&
             text.compare (text.size () - tail.size (), tail.size (), tail) ==
               0;
    }

    // CGAL's PLY reader trusts the header: a property before any element,
    // or x, y, z of an integer type, make it dereference null pointers
    // (found by tests/fuzz/fuzz_mesh). So cello reads the PLY that cell
    // surfaces need, checked here first: 'ply', a format line, an element
    // 'vertex' with float or double x, y, z only, an element 'face' with
    // one list property vertex_indices (or vertex_index), 'end_header'.
    void
    check_ply_header (const std::string &filename)
    {
      std::ifstream in (filename, std::ios::binary);
      std::string   line;
      if (!std::getline (in, line) || line.rfind ("ply", 0) != 0)
        throw InputError (filename + ": not a PLY file (no 'ply' line)");
      const auto fail = [&] (const unsigned int number,
                             const std::string &why) {
        throw InputError (filename + ":" + std::to_string (number) + ": " +
                          why +
                          " (cello reads PLY with an element vertex of float "
                          "or double x, y, z and an element face of "
                          "vertex_indices lists)");
      };
      std::string  element;
      unsigned int number = 1, coordinates = 0, lists = 0;
      bool         format = false;
      while (std::getline (in, line) && number < 10000)
        {
          ++number;
          std::istringstream words (line);
          std::string        keyword, a, b, c, d;
          words >> keyword >> a >> b >> c >> d;
          if (keyword == "end_header")
            {
              if (!format || coordinates != 3 || lists != 1)
                fail (number, "incomplete header");
              return;
            }
          if (keyword == "comment" || keyword == "obj_info" || keyword.empty ())
            continue;
          if (keyword == "format")
            format = (a == "ascii" || a == "binary_little_endian" ||
                      a == "binary_big_endian");
          else if (keyword == "element")
            {
              if (a != "vertex" && a != "face")
                fail (number, "element '" + a + "'");
              element = a;
            }
          else if (keyword != "property")
            fail (number, "unknown header line '" + keyword + "'");
          else if (element == "vertex")
            {
              const bool real = a == "float" || a == "float32" ||
                                a == "double" || a == "float64";
              if (!real || (b != "x" && b != "y" && b != "z"))
                fail (number, "vertex property '" + a + " " + b + "'");
              ++coordinates;
            }
          else if (element == "face")
            {
              const bool integer =
                c == "int" || c == "int32" || c == "uint" || c == "uint32";
              if (a != "list" ||
                  (b != "uchar" && b != "uint8" && b != "int" && b != "int32" &&
                   b != "uint" && b != "uint32") ||
                  !integer || (d != "vertex_indices" && d != "vertex_index"))
                fail (number, "face property '" + line + "'");
              ++lists;
            }
          else
            fail (number, "a property before any element");
        }
      throw InputError (filename + ": PLY header without 'end_header'");
    }
  } // namespace


  SurfaceMesh
  read_surface_mesh (const std::string &filename)
  {
    // 1 GiB: some millions of facets, far beyond a cell's surface.
    check_input_file (filename, "mesh", std::uintmax_t (1) << 30);
    PolygonSoup soup;
    const bool  ply = ends_with (filename, ".ply");
    if (ply)
      check_ply_header (filename);
    if (ends_with (filename, ".off"))
      soup = read_off (filename);
    else if (ends_with (filename, ".obj"))
      soup = read_obj (filename);
    else if (ends_with (filename, ".stl") && is_text_stl (filename))
      soup = read_text_stl (filename);
    else if (ply && is_text_ply (filename))
      soup = read_text_ply (filename);
    else
      {
        // Binary PLY and STL (and what has no extension cello knows).
        using Point = CGAL::Simple_cartesian<double>::Point_3;
        std::vector<Point> points;
        bool               ok = false;
        try
          {
            ok =
              CGAL::IO::read_polygon_soup (filename,
                                           points,
                                           soup.polygons,
                                           CGAL::parameters::verbose (false));
          }
        catch (const std::exception &e)
          {
            throw InputError (filename + ": cannot read mesh (" + e.what () +
                              ")");
          }
        if (!ok)
          throw InputError (filename +
                            ": cannot read mesh (not a valid OFF, OBJ, PLY or "
                            "STL file, or an unknown extension)");
        for (const auto &p : points)
          soup.points.emplace_back (p.x (), p.y (), p.z ());
      }
    const std::vector<Vec3>                     &points   = soup.points;
    const std::vector<std::vector<std::size_t>> &polygons = soup.polygons;

    SurfaceMesh mesh;
    mesh.vertices.reserve (points.size ());
    for (const auto &p : points)
      {
        if (!p.allFinite ())
          throw InputError (filename + ": node " +
                            std::to_string (mesh.vertices.size ()) +
                            " has a non-finite coordinate");
        mesh.vertices.push_back (p);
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
