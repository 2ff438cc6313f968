// The deal.II diffusion field through the Field interface: batched
// gradients against the slow per-point reference and against the exact
// steady state.
#include <cello/field/interface.h>

#include <gtest/gtest.h>

#include "test_files.h"

#include <cmath>
#include <random>

using namespace cello;

namespace
{
  using Settings = std::vector<std::pair<std::string, std::string>>;

  // The diffusion field of a clump at (40, −30), initialised, at t = 0.
  std::unique_ptr<Field>
  diffusion_field (const unsigned int degree,
                   const unsigned int refinement,
                   const Settings    &settings = {})
  {
    ParameterValues values;
    SectionSpec     spec;
    const auto     &plugin = FieldRegistry::instance ().get ("diffusion", "");
    plugin.declare_parameters (spec);
    for (const auto &e : spec.entries ())
      values.set (e.name, e.default_value, {});
    values.set ("Degree", std::to_string (degree), {});
    values.set ("Refinement", std::to_string (refinement), {});
    values.set ("Time scheme", "implicit Euler", {});
    for (const auto &[entry, value] : settings)
      values.set (entry, value, {});
    auto            field = plugin.create (values);
    Chemoattractant c;
    c.centre        = Vec3 (40, -30, 0);
    c.source_radius = 30;
    field->initialize (Population (), c);
    return field;
  }

  std::unique_ptr<Field>
  steady_diffusion_field (const unsigned int degree,
                          const unsigned int refinement,
                          const Settings    &settings = {})
  {
    auto field = diffusion_field (degree, refinement, settings);
    // Implicit Euler with a huge step is the steady state in one solve.
    field->advance (0, 1e8);
    return field;
  }

  std::vector<Vec3>
  random_points (const unsigned int n, const unsigned int seed)
  {
    std::mt19937                           random (seed);
    std::uniform_real_distribution<double> u (-450, 450);
    std::vector<Vec3>                      points;
    while (points.size () < n)
      {
        const Vec3   p (40 + u (random), -30 + u (random), u (random));
        const double r = std::hypot (p[0] - 40, p[1] + 30);
        if (r > 60 && r < 350)
          points.push_back (p);
      }
    return points;
  }
} // namespace

// Every evaluation path: the direct lookup of the uniform square (Q1's
// hand-written bilinear form and Q2's generic one), the cell search with a
// hint on the locally refined square, FEPointEvaluation on the disc's
// curved cells.
TEST (DiffusionField, BatchedEvaluationEqualsTheSlowReference)
{
  const std::vector<std::pair<std::string, std::string>> square,
    refined = {{"Source refinement", "1"}},
    disc    = {{"Domain", "disc"}, {"Error annulus", "60, 300"}};
  for (const unsigned int degree : {1u, 2u})
    for (const auto &settings : {square, refined, disc})
      {
        const bool is_disc = settings == disc;
        SCOPED_TRACE ("degree " + std::to_string (degree) +
                      (settings.empty () ? ", square"
                       : is_disc         ? ", disc"
                                         : ", refined square"));
        auto field = steady_diffusion_field (degree, is_disc ? 4 : 6, settings);
        const auto          points = random_points (200, 1);
        std::vector<double> c, c_ref;
        std::vector<Vec3>   g, g_ref;
        field->values_and_gradients (points, c, g);
        field->reference_values_and_gradients (points, c_ref, g_ref);
        double scale_c = 0, scale_g = 0;
        for (std::size_t i = 0; i < points.size (); ++i)
          {
            scale_c = std::max (scale_c, std::abs (c_ref[i]));
            scale_g = std::max (scale_g, g_ref[i].norm ());
          }
        for (std::size_t i = 0; i < points.size (); ++i)
          {
            EXPECT_NEAR (c[i], c_ref[i], 1e-12 * scale_c) << i;
            EXPECT_LT ((g[i] - g_ref[i]).norm (), 1e-12 * scale_g) << i;
          }
        // A point off the substrate is outside: zero, and counted.
        std::vector<Vec3> far = {Vec3 (2000, 0, 0)};
        field->values_and_gradients (far, c, g);
        EXPECT_EQ (c[0], 0);
        EXPECT_EQ (g[0].norm (), 0);
      }
}

TEST (DiffusionField, GradientsApproachTheExactSteadyGradientUnderRefinement)
{
  // Away from the source the steady field is radial about the clump (the
  // images of the walls tilt it by less than 1e-4 inside r < 350 µm), so
  // the FE gradient must point to the clump, up to the discretisation:
  // a Q1 gradient's direction error is of order h/r, and halves with h.
  const auto points        = random_points (400, 2);
  double     previous_mean = 0;
  for (const unsigned int refinement : {6u, 7u})
    {
      auto                field = steady_diffusion_field (1, refinement);
      std::vector<double> c;
      std::vector<Vec3>   g;
      field->values_and_gradients (points, c, g);
      double worst = 0, mean = 0;
      for (std::size_t i = 0; i < points.size (); ++i)
        {
          const Vec3   towards (40 - points[i][0], -30 - points[i][1], 0);
          const double angle = std::acos (
            std::min (1.0,
                      g[i].dot (towards) / (g[i].norm () * towards.norm ())));
          worst = std::max (worst, angle);
          mean += angle / points.size ();
        }
      EXPECT_LT (worst, 0.1) << "refinement " << refinement;
      if (previous_mean > 0)
        {
          EXPECT_GT (previous_mean / mean, 1.6)
            << "mean direction error " << mean << " after " << previous_mean;
        }
      previous_mean = mean;
    }
}

// save_state() then load_state() into a field built from the same scene
// continues the run exactly: BDF2 needs the previous solution and the
// step count too.
TEST (DiffusionField, SavedStateContinuesTheRunExactly)
{
  for (const char *scheme : {"BDF2", "Crank-Nicolson"})
    {
      SCOPED_TRACE (scheme);
      const Settings settings = {{"Time scheme", scheme}};
      auto           run      = diffusion_field (2, 6, settings);
      for (int s = 0; s < 4; ++s)
        run->advance (s * 2.0, 2.0);
      StateArchive saved;
      run->save_state (saved);
      auto resumed = diffusion_field (2, 6, settings);
      resumed->load_state (saved);
      for (int s = 4; s < 8; ++s)
        {
          run->advance (s * 2.0, 2.0);
          resumed->advance (s * 2.0, 2.0);
        }
      const auto          points = random_points (100, 3);
      std::vector<double> c, c_resumed;
      std::vector<Vec3>   g, g_resumed;
      run->values_and_gradients (points, c, g);
      resumed->values_and_gradients (points, c_resumed, g_resumed);
      for (std::size_t i = 0; i < points.size (); ++i)
        {
          EXPECT_EQ (c[i], c_resumed[i]) << i;
          EXPECT_EQ (g[i], g_resumed[i]) << i;
        }
      // Into another mesh, or from what is not a field's state: refused,
      // saying why.
      auto finer = diffusion_field (2, 7, settings);
      EXPECT_NE (cello::testing_support::input_error_of ([&] {
                   finer->load_state (saved);
                 }).find ("load it into the scene that saved it"),
                 std::string::npos);
      StateArchive other;
      other.put ("field/state", std::string ("something else\n"));
      EXPECT_NE (cello::testing_support::input_error_of ([&] {
                   finer->load_state (other);
                 }).find ("not a saved diffusion field"),
                 std::string::npos);
    }
}
