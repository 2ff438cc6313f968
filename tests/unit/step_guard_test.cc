// The step guard's per-step check (scenes/step_guard.h) finds a collapsed
// facet and a cell turned inside out in whichever cell they are, the first
// of a block of four, inside one or in the short block at the end, and
// names that cell; a sound population passes.
#include <cello/geometry/surface_mesh.h>
#include <cello/scenes/step_guard.h>

#include <gtest/gtest.h>

#include <string>

namespace
{
  using cello::Population;
  using cello::Vec3;

  Population
  population_of (const unsigned int n_cells)
  {
    Population p;
    p.type_names     = {"A"};
    const auto shape = p.add_shape (cello::make_icosphere (1, 4.0));
    for (unsigned int c = 0; c < n_cells; ++c)
      p.add_cell (shape, Vec3 (20.0 * c, 0, 0), 0, 1e-7);
    return p;
  }

  TEST (StepGuard, PassesASoundPopulation)
  {
    for (const unsigned int n : {1u, 4u, 6u, 9u})
      {
        const Population       p = population_of (n);
        const cello::StepGuard guard (p);
        EXPECT_EQ (guard.check (p, {}), "") << n << " cells";
      }
  }

  TEST (StepGuard, FindsACollapsedFacetInAnyCell)
  {
    const unsigned int n = 6; // a block of four and one of two
    for (unsigned int bad = 0; bad < n; ++bad)
      {
        Population             p = population_of (n);
        const cello::StepGuard guard (p);
        // Facet 0 of cell `bad` flattened onto one of its edges.
        const auto        &f     = p.facets_of (bad)[0];
        const unsigned int first = p.first_node[bad];
        p.positions[first + f[2]] =
          0.5 * (p.positions[first + f[0]] + p.positions[first + f[1]]);
        const std::string message = guard.check (p, {});
        EXPECT_NE (message.find ("of cell " + std::to_string (bad) +
                                 " has collapsed"),
                   std::string::npos)
          << "cell " << bad << ": '" << message << "'";
      }
  }

  TEST (StepGuard, FindsACellTurnedInsideOut)
  {
    const unsigned int n = 5; // a block of four and one of one
    for (unsigned int bad = 0; bad < n; ++bad)
      {
        Population             p = population_of (n);
        const cello::StepGuard guard (p);
        // Mirrored through its centre: the facets keep their areas, the
        // volume changes sign.
        const Vec3 centre = p.centroid (bad);
        for (unsigned int i = p.first_node[bad]; i < p.first_node[bad + 1]; ++i)
          p.positions[i] = centre - (p.positions[i] - centre);
        const std::string message = guard.check (p, {});
        EXPECT_NE (message.find ("cell " + std::to_string (bad) +
                                 " has turned inside out"),
                   std::string::npos)
          << "cell " << bad << ": '" << message << "'";
      }
  }
} // namespace
