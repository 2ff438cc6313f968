#include <cello/base/exceptions.h>
#include <cello/geometry/mesh_io.h>
#include <cello/scenes/population_builder.h>

#include <cmath>
#include <cstdlib>

namespace cello
{
  void
  declare_population_parameters (SectionSpec &section)
  {
    section.declare ("Mesh",
                     "icosahedron",
                     Pattern::text (),
                     "",
                     "Surface of every cell: 'icosahedron' (12 nodes, 20 "
                     "facets), 'icosphere N' (the icosahedron subdivided N "
                     "times, 10·4^N + 2 nodes), or a triangle mesh file "
                     "(.off, .obj, .ply, .stl) relative to the directory of "
                     "the parameter file that names it.");
    section.declare ("Radius",
                     "5",
                     Pattern::real (0),
                     "µm",
                     "Circumradius of generated meshes (ignored for mesh "
                     "files, whose coordinates are used as they are).");
    section.declare ("Number of cells",
                     "1",
                     Pattern::integer (0, 10000000),
                     "",
                     "How many cells, placed on a square lattice in the "
                     "plane z = Height, centred on the origin.");
    section.declare ("Spacing",
                     "15",
                     Pattern::real (0),
                     "µm",
                     "Distance between neighbouring lattice positions.");
    section.declare ("Height",
                     "5",
                     Pattern::real (),
                     "µm",
                     "Vertical offset added to every cell's nodes.");
    section.declare ("Node mass",
                     "1e-7",
                     Pattern::real (0),
                     "pN·s²/µm",
                     "Mass of each node (1 pN·s²/µm = 1 mg; a 1 ng cell of "
                     "12 nodes has about 1e-7 per node).");
  }


  namespace
  {
    SurfaceMesh
    make_shape (const ParameterValues &section)
    {
      const std::string spec   = section.get ("Mesh");
      const double      radius = section.get_double ("Radius");
      if (spec == "icosahedron" || spec.rfind ("icosphere", 0) == 0)
        {
          if (!(radius > 0))
            section.fail ("Radius", "must be positive for a generated mesh");
          if (spec == "icosahedron")
            return make_icosahedron (radius);
          const std::string level_text = spec.substr (9);
          char             *end        = nullptr;
          const long        level = std::strtol (level_text.c_str (), &end, 10);
          if (level_text.empty () || *end != '\0' || level < 0 || level > 7)
            section.fail ("Mesh",
                          "expected 'icosphere N' with N from 0 to 7 "
                          "(10·4^N + 2 nodes)");
          return make_icosphere (static_cast<unsigned int> (level), radius);
        }
      const std::string path = section.get_path ("Mesh");
      try
        {
          return read_surface_mesh (path);
        }
      catch (const InputError &e)
        {
          section.fail ("Mesh", e.what ());
        }
    }
  } // namespace


  Population
  build_population (const ParameterValues &section)
  {
    Population population;
    const auto shape = population.add_shape (make_shape (section));

    const double node_mass = section.get_double ("Node mass");
    if (!(node_mass > 0))
      section.fail ("Node mass", "must be positive");

    const long   n       = section.get_integer ("Number of cells");
    const double spacing = section.get_double ("Spacing");
    const double height  = section.get_double ("Height");
    const long columns = static_cast<long> (std::ceil (std::sqrt (double (n))));
    const double start = -0.5 * spacing * static_cast<double> (columns - 1);
    population.type_names = {"A"};
    for (long i = 0; i < n; ++i)
      {
        const Vec3 offset (start + spacing * static_cast<double> (i % columns),
                           start + spacing * static_cast<double> (i / columns),
                           height);
        population.add_cell (shape, offset, 0, node_mass);
      }
    return population;
  }
} // namespace cello
