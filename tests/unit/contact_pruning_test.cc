// Contact's narrow phase (source/effects/contact.cc) prunes the facets a
// node is measured against by bounding spheres, and keeps those spheres
// while the nodes stay near where they were computed. Neither may change
// the forces: they must be those of the plain search over every facet of
// the other cell (closest facet, first in facet order among ties). Ties
// are the hard case: a node facing a vertex is equally close to the five
// facets about it, whose normals differ, so a pruning that drops the first
// of them changes the force's direction by tens of degrees.
//
// Cells: randomly turned icosahedra on a square grid, their centres a little
// closer than a vertex's reach to the face of the next (circumradius plus
// inradius), so that nodes come within the contact distance at vertices,
// edges and faces and now and then inside the next cell (the reference
// tells the side by the winding number). Each step every cell turns a
// little further about its centre, sways to and fro, and its nodes
// jitter, so that the kept spheres are used, grown, and computed again.
#include <cello/cells/population.h>
#include <cello/effects/interface.h>
#include <cello/geometry/closest_point.h>
#include <cello/geometry/surface_mesh.h>
#include <cello/geometry/winding_number.h>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "test_files.h"

#include <cmath>
#include <limits>
#include <random>

using namespace cello;
using cello::testing_support::make_effect;

namespace
{
  constexpr double k = 50, delta = 0.5, R = 5, jitter = 0.02;

  // Whether cells a and b are too far apart to touch: each node is within
  // R + 2 jitter of its cell's centroid.
  bool
  out_of_reach (const Population &p, const unsigned int a, const unsigned int b)
  {
    const auto centroid = [&] (const unsigned int c) {
      Vec3 sum = Vec3::Zero ();
      for (unsigned int i = p.first_node[c]; i < p.first_node[c + 1]; ++i)
        sum += p.positions[i];
      return Vec3 (sum / double (p.first_node[c + 1] - p.first_node[c]));
    };
    return (centroid (a) - centroid (b)).norm () > 2 * (R + 2 * jitter) + delta;
  }

  // The plain narrow phase: every node of every cell against every facet of
  // every other cell, the side by the winding number.
  std::vector<Vec3>
  plain_contact_forces (const Population &p)
  {
    std::vector<Vec3> f (p.n_nodes (), Vec3::Zero ());
    for (unsigned int a = 0; a < p.n_cells (); ++a)
      for (unsigned int b = 0; b < p.n_cells (); ++b)
        {
          if (a == b || out_of_reach (p, a, b))
            continue;
          const auto        &facets = p.facets_of (b);
          const unsigned int base   = p.first_node[b];
          for (unsigned int i = p.first_node[a]; i < p.first_node[a + 1]; ++i)
            {
              const Vec3  &x    = p.positions[i];
              double       best = std::numeric_limits<double>::max ();
              ClosestPoint closest{Vec3::Zero (), {0, 0, 0}};
              unsigned int best_facet = 0;
              for (unsigned int g = 0; g < facets.size (); ++g)
                {
                  const auto        &t = facets[g];
                  const ClosestPoint q =
                    closest_point_on_triangle (x,
                                               p.positions[base + t[0]],
                                               p.positions[base + t[1]],
                                               p.positions[base + t[2]]);
                  const double d = (x - q.point).squaredNorm ();
                  if (d < best)
                    {
                      best       = d;
                      closest    = q;
                      best_facet = g;
                    }
                }
              const double distance = std::sqrt (best);
              const double s =
                is_inside (x, p.positions, base, facets) ? -distance : distance;
              if (s >= delta)
                continue;
              const auto &t    = facets[best_facet];
              const Vec3 &A    = p.positions[base + t[0]],
                         &B    = p.positions[base + t[1]],
                         &C    = p.positions[base + t[2]];
              const Vec3 n     = (B - A).cross (C - A).normalized ();
              const Vec3 force = k * (delta - s) * n;
              f[i] += force;
              for (int v = 0; v < 3; ++v)
                f[base + t[v]] -= closest.weights[v] * force;
            }
        }
    return f;
  }

  TEST (ContactPruning, GivesThePlainSearchForcesAsCellsTurnAndJitter)
  {
    const SurfaceMesh mesh = make_icosahedron (R);
    Population        p;
    p.type_names                                = {"A"};
    const unsigned int                     s    = p.add_shape (mesh);
    const unsigned int                     side = 6, n = side * side;
    std::mt19937                           random (11);
    std::uniform_real_distribution<double> unit (-1, 1);
    std::vector<Eigen::Quaterniond>        turn, spin;
    std::vector<Vec3>                      centre, sway;
    // The inradius of an icosahedron: R √(3 (7 + 3√5)) / (2 √(10 + 2√5)).
    const double inradius = R * std::sqrt (3 * (7 + 3 * std::sqrt (5.0))) /
                            (2 * std::sqrt (10 + 2 * std::sqrt (5.0)));
    const double pitch = R + inradius - 0.4;
    for (unsigned int c = 0; c < n; ++c)
      {
        p.add_cell (s, Vec3::Zero (), 0, 1);
        centre.push_back (Vec3 (pitch * (c % side) + 0.3 * unit (random),
                                pitch * (c / side) + 0.3 * unit (random),
                                0.3 * unit (random)));
        sway.push_back (0.25 *
                        Vec3 (unit (random), unit (random), unit (random)));
        turn.push_back (Eigen::Quaterniond::UnitRandom ());
        // 0.03 rad a step about a random axis (0.15 µm at the vertices).
        spin.push_back (Eigen::Quaterniond (Eigen::AngleAxisd (
          0.03,
          Vec3 (unit (random), unit (random), unit (random)).normalized ())));
      }
    auto contact = make_effect ("contact",
                                {{"Stiffness", std::to_string (k)},
                                 {"Distance", std::to_string (delta)}});
    contact->initialize (p);
    StepContext        context;
    const unsigned int steps        = 1000;
    unsigned int       pushed_steps = 0, inside = 0;
    for (unsigned int step = 0; step < steps; ++step)
      {
        for (unsigned int c = 0; c < n; ++c)
          {
            turn[c] = spin[c] * turn[c];
            for (unsigned int v = 0; v < mesh.vertices.size (); ++v)
              p.positions[p.first_node[c] + v] =
                centre[c] + std::sin (0.3 * step + c) * sway[c] +
                turn[c] * mesh.vertices[v] +
                jitter / std::sqrt (3.0) *
                  Vec3 (unit (random), unit (random), unit (random));
          }
        std::fill (p.forces.begin (), p.forces.end (), Vec3::Zero ());
        context.step = step;
        contact->add_forces (p, context);
        const std::vector<Vec3> expected = plain_contact_forces (p);
        bool                    any      = false;
        for (unsigned int i = 0; i < p.n_nodes (); ++i)
          {
            any = any || expected[i].norm () > 0;
            // The same terms in the same order but for the pairs' order:
            // round-off of the forces (k δ = 25 pN) only.
            ASSERT_LT ((p.forces[i] - expected[i]).norm (), 1e-11)
              << "node " << i << " at step " << step << ": "
              << p.forces[i].transpose () << " against "
              << expected[i].transpose ();
          }
        pushed_steps += any;
        for (unsigned int a = 0; a < n; ++a)
          for (unsigned int b = 0; b < n; ++b)
            for (unsigned int i = p.first_node[a];
                 a != b && !out_of_reach (p, a, b) && i < p.first_node[a + 1];
                 ++i)
              inside += is_inside (p.positions[i],
                                   p.positions,
                                   p.first_node[b],
                                   p.facets_of (b));
      }
    // The case is not empty: nodes came within δ at every step, and some
    // were inside another cell.
    EXPECT_EQ (pushed_steps, steps);
    EXPECT_GT (inside, 0u);
  }
} // namespace
