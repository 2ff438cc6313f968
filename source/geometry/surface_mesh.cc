#include <cello/base/exceptions.h>
#include <cello/geometry/surface_mesh.h>

#include <cmath>
#include <map>
#include <utility>

namespace cello
{
  double
  SurfaceMesh::volume () const
  {
    double six_volume = 0;
    for (const auto &f : facets)
      six_volume += vertices[f[0]].dot (vertices[f[1]].cross (vertices[f[2]]));
    return six_volume / 6.0;
  }


  double
  SurfaceMesh::area () const
  {
    double a = 0;
    for (const auto &f : facets)
      a += 0.5 * (vertices[f[1]] - vertices[f[0]])
                   .cross (vertices[f[2]] - vertices[f[0]])
                   .norm ();
    return a;
  }


  Vec3
  SurfaceMesh::centroid () const
  {
    Vec3 c = Vec3::Zero ();
    for (const auto &v : vertices)
      c += v;
    return vertices.empty () ? c : Vec3 (c / vertices.size ());
  }


  void
  SurfaceMesh::validate (const std::string &source) const
  {
    const auto fail = [&] (const std::string &defect) {
      throw InputError (source + ": " + defect);
    };
    if (facets.empty ())
      fail ("no facets");

    std::vector<bool> used (vertices.size (), false);
    // Directed edge -> number of facets traversing it in that direction.
    std::map<std::pair<unsigned int, unsigned int>, unsigned int> directed;
    double                                                        scale = 0;
    for (const auto &v : vertices)
      scale = std::max (scale, v.norm ());
    for (std::size_t i = 0; i < facets.size (); ++i)
      {
        const auto &f = facets[i];
        for (const unsigned int n : f)
          {
            if (n >= vertices.size ())
              fail ("facet " + std::to_string (i) + " refers to node " +
                    std::to_string (n) + " of " +
                    std::to_string (vertices.size ()));
            used[n] = true;
          }
        if (f[0] == f[1] || f[1] == f[2] || f[0] == f[2])
          fail ("degenerate facet " + std::to_string (i) + " (repeats a node)");
        const double area2 = (vertices[f[1]] - vertices[f[0]])
                               .cross (vertices[f[2]] - vertices[f[0]])
                               .norm ();
        if (!(area2 > 1e-12 * scale * scale))
          fail ("degenerate facet " + std::to_string (i) + " (zero area)");
        for (unsigned int k = 0; k < 3; ++k)
          if (++directed[{f[k], f[(k + 1) % 3]}] > 1)
            fail ("non-manifold or inconsistently oriented at edge " +
                  std::to_string (f[k]) + "-" +
                  std::to_string (f[(k + 1) % 3]) +
                  " (two facets traverse it in the same direction)");
      }
    for (const auto &[edge, count] : directed)
      if (directed.count ({edge.second, edge.first}) == 0)
        fail ("open surface: edge " + std::to_string (edge.first) + "-" +
              std::to_string (edge.second) + " belongs to one facet only");
    for (std::size_t n = 0; n < used.size (); ++n)
      if (!used[n])
        fail ("node " + std::to_string (n) + " belongs to no facet");
    // One cell is one surface: every node reachable from node 0.
    std::vector<std::vector<unsigned int>> neighbours (vertices.size ());
    for (const auto &[edge, count] : directed)
      neighbours[edge.first].push_back (edge.second);
    std::vector<bool>         reached (vertices.size (), false);
    std::vector<unsigned int> stack = {0};
    reached[0]                      = true;
    std::size_t n_reached           = 1;
    while (!stack.empty ())
      {
        const unsigned int n = stack.back ();
        stack.pop_back ();
        for (const unsigned int m : neighbours[n])
          if (!reached[m])
            {
              reached[m] = true;
              ++n_reached;
              stack.push_back (m);
            }
      }
    if (n_reached != vertices.size ())
      fail ("more than one connected surface (" +
            std::to_string (vertices.size () - n_reached) +
            " nodes are not connected to node 0); a cell is one closed "
            "surface");
    if (!(volume () > 0))
      fail ("inward-oriented surface (enclosed volume " +
            short_number (volume ()) +
            " <= 0); facets must be counter-clockwise seen from outside");
  }


  SurfaceMesh
  make_icosahedron (const double radius)
  {
    const double phi = (1.0 + std::sqrt (5.0)) / 2.0;
    SurfaceMesh  mesh;
    mesh.vertices = {{-1, phi, 0},
                     {1, phi, 0},
                     {-1, -phi, 0},
                     {1, -phi, 0},
                     {0, -1, phi},
                     {0, 1, phi},
                     {0, -1, -phi},
                     {0, 1, -phi},
                     {phi, 0, -1},
                     {phi, 0, 1},
                     {-phi, 0, -1},
                     {-phi, 0, 1}};
    for (auto &v : mesh.vertices)
      v *= radius / v.norm ();
    mesh.facets = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                   {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                   {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                   {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
    return mesh;
  }


  SurfaceMesh
  make_red_cell (const unsigned int level, const double radius)
  {
    SurfaceMesh  mesh = make_icosphere (level, 1.0);
    const double D    = 2 * radius;
    for (Vec3 &v : mesh.vertices)
      {
        // On the unit sphere √(1 − x² − y²) = |z|, and r²/D² = (x² + y²)/4.
        const double s = 0.25 * (v[0] * v[0] + v[1] * v[1]);
        v              = Vec3 (radius * v[0],
                  radius * v[1],
                  D * v[2] * (0.0518 + 2.0026 * s - 4.491 * s * s));
      }
    return mesh;
  }


  SurfaceMesh
  make_icosphere (const unsigned int level, const double radius)
  {
    SurfaceMesh mesh = make_icosahedron (radius);
    for (unsigned int l = 0; l < level; ++l)
      {
        std::map<std::pair<unsigned int, unsigned int>, unsigned int> midpoint;
        const auto middle = [&] (unsigned int a, unsigned int b) {
          const auto key = std::make_pair (std::min (a, b), std::max (a, b));
          const auto it  = midpoint.find (key);
          if (it != midpoint.end ())
            return it->second;
          const Vec3 m = 0.5 * (mesh.vertices[a] + mesh.vertices[b]);
          mesh.vertices.push_back (m * (radius / m.norm ()));
          const auto index =
            static_cast<unsigned int> (mesh.vertices.size () - 1);
          midpoint.emplace (key, index);
          return index;
        };
        std::vector<Facet> finer;
        finer.reserve (4 * mesh.facets.size ());
        for (const auto &f : mesh.facets)
          {
            const unsigned int a = middle (f[0], f[1]);
            const unsigned int b = middle (f[1], f[2]);
            const unsigned int c = middle (f[2], f[0]);
            finer.push_back ({f[0], a, c});
            finer.push_back ({f[1], b, a});
            finer.push_back ({f[2], c, b});
            finer.push_back ({a, b, c});
          }
        mesh.facets = std::move (finer);
      }
    return mesh;
  }
} // namespace cello
