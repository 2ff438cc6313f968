// How links live and die (source/effects/adhesion.cc) against the laws
// they are meant to follow: breaking by force at Bell's rate, binding at the
// rate 1/τ_on, breaking by age, the table over type groups, and links that
// move to the currently closest facets. Cells are held still (after_step
// alone, no integration), so a link's tension is known and constant.
#include <cello/cells/population.h>
#include <cello/effects/interface.h>
#include <cello/geometry/surface_mesh.h>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "test_files.h"

#include <cmath>
#include <limits>
#include <map>

using namespace cello;
using cello::testing_support::make_effect;

namespace
{
  // An icosahedron turned so that facet 0 faces +x; being centrally
  // symmetric, it has a facet facing −x.
  SurfaceMesh
  facing_icosahedron ()
  {
    SurfaceMesh  mesh = make_icosahedron (5);
    const Facet &f    = mesh.facets[0];
    const Vec3   n    = (mesh.vertices[f[1]] - mesh.vertices[f[0]])
                     .cross (mesh.vertices[f[2]] - mesh.vertices[f[0]])
                     .normalized ();
    const Eigen::Quaterniond turn =
      Eigen::Quaterniond::FromTwoVectors (n, Vec3::UnitX ());
    for (auto &v : mesh.vertices)
      v = turn * v;
    return mesh;
  }

  // Pairs of cells side by side along x, facing facets @p gap apart, the
  // pairs 40 µm apart along y; pair i has the types @p types[i].
  Population
  pairs_of_cells (
    const std::vector<std::pair<unsigned int, unsigned int>> &types,
    const double                                              gap)
  {
    Population p;
    p.type_names           = {"A", "B", "C"};
    p.random_seed          = 3;
    const SurfaceMesh mesh = facing_icosahedron ();
    const Facet      &f    = mesh.facets[0];
    const double      inradius =
      (mesh.vertices[f[0]] + mesh.vertices[f[1]] + mesh.vertices[f[2]])[0] / 3;
    const auto shape = p.add_shape (mesh);
    for (unsigned int i = 0; i < types.size (); ++i)
      {
        p.add_cell (shape, Vec3 (0, 40.0 * i, 0), types[i].first, 1);
        p.add_cell (shape,
                    Vec3 (2 * inradius + gap, 40.0 * i, 0),
                    types[i].second,
                    1);
      }
    return p;
  }

  Population
  pairs_of_cells (const unsigned int n, const double gap)
  {
    return pairs_of_cells (
      std::vector<std::pair<unsigned int, unsigned int>> (n, {0, 0}),
      gap);
  }

  std::map<std::string, double>
  observed (const Effect &effect, const Population &p)
  {
    const Observables o = report_of (effect, p);
    return {o.begin (), o.end ()};
  }

  void
  run_steps (Effect &effect, Population &p, const unsigned int n, double dt)
  {
    for (unsigned int s = 1; s <= n; ++s)
      {
        StepContext context;
        context.step = s;
        context.time = (s - 1) * dt;
        context.dt   = dt;
        effect.after_step (p, context);
      }
  }

  // The tension of the link between cells 0 and 1, computed here from its
  // definition: the two facets with the closest centroids, each node of
  // either facet tied to the nearest node of the other, k × the distances.
  double
  tension_by_definition (const Population &p, const double k)
  {
    const auto centroid = [&] (unsigned int c, const Facet &t) {
      const unsigned int b = p.first_node[c];
      return Vec3 ((p.positions[b + t[0]] + p.positions[b + t[1]] +
                    p.positions[b + t[2]]) /
                   3);
    };
    double best = std::numeric_limits<double>::max ();
    Facet  fa{}, fb{};
    for (const Facet &s : p.facets_of (0))
      for (const Facet &t : p.facets_of (1))
        if ((centroid (0, s) - centroid (1, t)).norm () < best)
          {
            best = (centroid (0, s) - centroid (1, t)).norm ();
            fa   = s;
            fb   = t;
          }
    const auto nearest = [&] (const Vec3 &x, unsigned int c, const Facet &t) {
      double d = std::numeric_limits<double>::max ();
      for (int v = 0; v < 3; ++v)
        d = std::min (d, (x - p.positions[p.first_node[c] + t[v]]).norm ());
      return d;
    };
    double tension = 0;
    for (int v = 0; v < 3; ++v)
      {
        tension += k * nearest (p.positions[p.first_node[0] + fa[v]], 1, fb);
        tension += k * nearest (p.positions[p.first_node[1] + fb[v]], 0, fa);
      }
    return tension;
  }


  TEST (Adhesion, LinksBreakAtBellsRate)
  {
    const unsigned int n_pairs = 200, n_steps = 300;
    const double       dt = 0.1, k = 1, k0 = 0.02, bell_length = 2;
    Population         p      = pairs_of_cells (n_pairs, 0.5);
    auto               effect = make_effect ("adhesion",
                               {{"Stiffness table", "A A 1"},
                                              {"Link distance", "1.5"},
                                              {"Break length", "20"},
                                              {"Bell rate", std::to_string (k0)},
                                              {"Bell length", std::to_string (bell_length)}});
    effect->initialize (p);
    run_steps (*effect, p, 1, dt);
    auto o = observed (*effect, p);
    ASSERT_EQ (o["links"], n_pairs);
    const double tension = tension_by_definition (p, k);
    EXPECT_NEAR (o["mean_link_tension"], tension, 1e-12 * tension);
    // Links made at step 1 are tried at steps 2 … n, and one that breaks
    // is made again at once (Binding time 0): n_pairs (n − 1) trials.
    run_steps (*effect, p, n_steps, dt);
    o                   = observed (*effect, p);
    const double rate   = k0 * std::exp (tension / (6 * k * bell_length));
    const double q      = -std::expm1 (-rate * dt);
    const double trials = double (n_pairs) * (n_steps - 1);
    const double mean = trials * q, sd = std::sqrt (trials * q * (1 - q));
    EXPECT_GT (rate, 1.5 * k0); // the force matters
    EXPECT_NEAR (o["links_broken_by_force"], mean, 4 * sd)
      << "rate " << rate << " /s";
    EXPECT_EQ (o["links_broken_by_stretch"], 0);
    EXPECT_EQ (o["links"], n_pairs);
  }


  TEST (Adhesion, CloseCellsBindAtTheRateOneOverTheBindingTime)
  {
    const unsigned int n_pairs = 400, n_steps = 20;
    const double       dt = 0.1, tau = 2;
    Population         p      = pairs_of_cells (n_pairs, 0.5);
    auto               effect = make_effect ("adhesion",
                               {{"Stiffness table", "A A 1"},
                                              {"Link distance", "1.5"},
                                              {"Break length", "4"},
                                              {"Binding time", std::to_string (tau)}});
    effect->initialize (p);
    run_steps (*effect, p, n_steps, dt);
    const double linked = -std::expm1 (-double (n_steps) * dt / tau);
    const double sd     = std::sqrt (n_pairs * linked * (1 - linked));
    EXPECT_NEAR (observed (*effect, p)["links"], n_pairs * linked, 4 * sd);
  }


  TEST (Adhesion, LinksOlderThanTheMaximumAgeBreak)
  {
    const unsigned int n_pairs = 10;
    Population         p       = pairs_of_cells (n_pairs, 0.5);
    auto               effect  = make_effect ("adhesion",
                               {{"Stiffness table", "A A 1"},
                                               {"Link distance", "1.5"},
                                               {"Break length", "4"},
                                               {"Maximum age", "0.55"}});
    effect->initialize (p);
    // Made at t = 0.1 s, broken (and made again) at 0.7, 1.3 and 1.9 s.
    run_steps (*effect, p, 20, 0.1);
    auto o = observed (*effect, p);
    EXPECT_EQ (o["links_broken_by_age"], 3 * n_pairs);
    EXPECT_NEAR (o["mean_link_lifetime"], 0.6, 1e-9);
    EXPECT_NEAR (o["mean_link_age"], 0.1, 1e-9);
    EXPECT_EQ (o["links"], n_pairs);
  }


  TEST (Adhesion, AGroupNameInTheTableStandsForAllItsTypes)
  {
    // Pairs A–A2, A2–B and B–B, with A and A2 twins of one group.
    Population p  = pairs_of_cells ({{0, 1}, {1, 2}, {2, 2}}, 0.5);
    p.type_names  = {"A", "A2", "B"};
    p.type_group  = {0, 0, 1};
    p.group_names = {"A", "B"};
    auto effect   = make_effect ("adhesion",
                               {{"Stiffness table", "A A 1; B B 1; A B 0"},
                                  {"Link distance", "1.5"},
                                  {"Break length", "4"}});
    effect->initialize (p);
    run_steps (*effect, p, 1, 0.1);
    auto o = observed (*effect, p);
    EXPECT_EQ (o["links"], 2); // A–A2 and B–B; A2–B not
    // Homotypic by group: A–A2 are twins.
    EXPECT_EQ (o["homotypic_link_fraction"], 1.0);
  }


  TEST (Adhesion, ReAnchoredLinksFollowTheClosestFacets)
  {
    std::map<bool, std::map<std::string, double>> after;
    for (const bool re_anchor : {false, true})
      {
        Population p = pairs_of_cells (1, 0.5);
        auto       effect =
          make_effect ("adhesion",
                       {{"Stiffness table", "A A 1"},
                        {"Link distance", "1.5"},
                        {"Break length", "8"},
                        {"Re-anchor", re_anchor ? "true" : "false"}});
        effect->initialize (p);
        run_steps (*effect, p, 1, 0.1);
        // Roll cell 1 by 40° about z through its centre: another of its
        // facets now faces cell 0.
        const Vec3              centre = p.centroid (1);
        const Eigen::AngleAxisd roll (40 * M_PI / 180, Vec3::UnitZ ());
        for (unsigned int i = p.first_node[1]; i < p.first_node[2]; ++i)
          p.positions[i] = centre + roll * (p.positions[i] - centre);
        run_steps (*effect, p, 1, 0.1);
        after[re_anchor] = observed (*effect, p);
        if (re_anchor)
          {
            EXPECT_NEAR (after[re_anchor]["mean_link_tension"],
                         tension_by_definition (p, 1),
                         1e-12);
          }
      }
    EXPECT_EQ (after[false]["links_re_anchored"], 0);
    EXPECT_EQ (after[true]["links_re_anchored"], 1);
    EXPECT_LT (after[true]["mean_link_tension"],
               0.8 * after[false]["mean_link_tension"]);
  }


  TEST (Adhesion, BellLengthMustBePositiveWithABellRate)
  {
    const std::string message = testing_support::input_error_of ([] {
      make_effect ("adhesion", {{"Bell rate", "0.1"}, {"Bell length", "0"}});
    });
    EXPECT_NE (message.find ("Bell length"), std::string::npos) << message;
  }
} // namespace
