#include "substrate_domain.h"

#include <cello/base/exceptions.h>
#include <cello/base/input_file.h>

#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/grid_in.h>
#include <deal.II/grid/grid_tools.h>

#include <cmath>
#include <fstream>

namespace cello
{
  namespace
  {
    // deal.II's exception text spans many lines; the reader needs only
    // what follows "Additional information:".
    std::string
    essence (const std::string &what)
    {
      const std::string key = "Additional information:";
      auto              at  = what.find (key);
      std::string       s =
        at == std::string::npos ? what : what.substr (at + key.size ());
      std::string out;
      bool        space = false;
      for (const char c : s)
        {
          if (c == '\n' || c == ' ' || c == '\t')
            space = !out.empty ();
          else
            {
              if (space)
                out += ' ';
              out += c;
              space = false;
            }
          if (out.size () > 200)
            break;
        }
      const auto stack = out.find ("Stacktrace:");
      return stack == std::string::npos ? out : out.substr (0, stack);
    }
  } // namespace


  void
  SubstrateDomain::declare_parameters (SectionSpec &section)
  {
    section.declare ("Domain",
                     "square",
                     Pattern::selection ({"square", "disc", "mesh file"}),
                     "",
                     "The substrate: the square [−L, L]² or the disc r < L "
                     "around the clump centre (L = Half width), or a 2D gmsh "
                     "mesh (Mesh file) in substrate coordinates.");
    section.declare ("Half width",
                     "500",
                     Pattern::real (0),
                     "µm",
                     "L: half the side of the square, or the disc's radius.");
    section.declare ("Mesh file",
                     "",
                     Pattern::text (),
                     "",
                     "A gmsh .msh file (format 2 or 4, quadrilaterals) for "
                     "Domain = mesh file, relative to the prm that sets it; "
                     "boundary ids are gmsh's physical ids.");
    section.declare ("Refinement",
                     "6",
                     Pattern::integer (0, 14),
                     "",
                     "Global refinements: the square becomes 4^N cells, the "
                     "disc 5·4^N, a mesh file 4^N times its cells.");
    section.declare ("Source refinement",
                     "0",
                     Pattern::integer (0, 8),
                     "",
                     "Further refinements of the cells within Source "
                     "refinement radius of the clump, halving h there each "
                     "time (hanging nodes are constrained).");
    section.declare ("Source refinement radius",
                     "0",
                     Pattern::real (0),
                     "µm",
                     "Radius of the locally refined region; 0 means twice "
                     "Field/Source radius.");
  }


  SubstrateDomain::SubstrateDomain (const ParameterValues &s)
    : half_width (s.get_double ("Half width"))
    , refinement (static_cast<unsigned int> (s.get_integer ("Refinement")))
    , source_refinement (
        static_cast<unsigned int> (s.get_integer ("Source refinement")))
    , source_refinement_radius (s.get_double ("Source refinement radius"))
    , section (s)
  {
    const std::string name = s.get ("Domain");
    shape                  = name == "square" ? Shape::square
                             : name == "disc" ? Shape::disc
                                              : Shape::mesh_file;
    if (!(half_width > 0))
      s.fail ("Half width", "must be positive");
    if (shape == Shape::mesh_file)
      {
        if (s.get ("Mesh file").empty ())
          s.fail ("Mesh file",
                  "is empty; Domain = mesh file needs a .msh file");
        mesh_file = s.get_path ("Mesh file");
        try
          {
            check_input_file (mesh_file,
                              "substrate mesh",
                              std::uintmax_t (1) << 30);
          }
        catch (const InputError &e)
          {
            s.fail ("Mesh file", e.what ());
          }
      }
  }


  void
  SubstrateDomain::read_mesh_file (dealii::Triangulation<2> &serial) const
  {
    dealii::GridIn<2> in (serial);
    std::ifstream     file (mesh_file);
    try
      {
        in.read_msh (file);
      }
    catch (const std::exception &e)
      {
        section.fail ("Mesh file",
                      "is not a readable 2D gmsh mesh of quadrilaterals (" +
                        mesh_file + "): " + essence (e.what ()));
      }
  }


  double
  SubstrateDomain::estimated_cells (const double source_radius) const
  {
    using namespace dealii;
    double coarse = 1, area = 4 * half_width * half_width;
    if (shape == Shape::disc)
      {
        coarse = 5;
        area   = M_PI * half_width * half_width;
      }
    else if (shape == Shape::mesh_file)
      {
        Triangulation<2> serial;
        read_mesh_file (serial);
        coarse = serial.n_active_cells ();
        area   = GridTools::volume (serial);
      }
    const double cells  = coarse * std::pow (4.0, refinement);
    const double radius = source_refinement_radius > 0
                            ? source_refinement_radius
                            : 2 * source_radius;
    const double share =
      std::min (1.0, M_PI * radius * radius / std::max (area, 1e-300));
    return cells * (1 + share * (std::pow (4.0, source_refinement) - 1));
  }


  void
  SubstrateDomain::build (dealii::parallel::distributed::Triangulation<2> &tria,
                          const Vec3  &centre,
                          const double source_radius) const
  {
    using namespace dealii;
    switch (shape)
      {
        case Shape::square:
          GridGenerator::hyper_cube (tria, -half_width, half_width, false);
          break;
        case Shape::disc:
          // Five cells (a square and four around it) with the circle as
          // the manifold of the outer edges and a transfinite interior.
          GridGenerator::hyper_ball_balanced (tria, Point<2> (), half_width);
          break;
        case Shape::mesh_file:
          {
            // GridIn cannot fill a distributed triangulation directly: read
            // into a serial one and copy the coarse mesh.
            Triangulation<2> serial;
            read_mesh_file (serial);
            GridTools::shift (Point<2> (-centre[0], -centre[1]), serial);
            tria.copy_triangulation (serial);
          }
          break;
      }
    tria.refine_global (refinement);
    const double radius = source_refinement_radius > 0
                            ? source_refinement_radius
                            : 2 * source_radius;
    for (unsigned int level = 0; level < source_refinement; ++level)
      {
        for (const auto &cell : tria.active_cell_iterators ())
          if (cell->is_locally_owned () &&
              cell->center ().norm () < radius + 0.5 * cell->diameter ())
            cell->set_refine_flag ();
        tria.execute_coarsening_and_refinement ();
      }
  }
} // namespace cello
