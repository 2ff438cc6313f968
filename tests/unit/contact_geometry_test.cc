// The geometric pieces of cell contact against independent answers: the
// closest point on a triangle against CGAL's squared_distance, the side of
// a point (winding number against half-spaces, the pseudo-normal against
// the winding number on a non-convex surface), and the hashed-grid broad
// phase against the all-pairs bounding-box test, also when the list is
// kept over steps (a Verlet list with a skin).
#include <cello/cells/cell_pair_list.h>
#include <cello/cells/cell_pairs.h>
#include <cello/geometry/closest_point.h>
#include <cello/geometry/pseudo_normal.h>
#include <cello/geometry/surface_mesh.h>
#include <cello/geometry/winding_number.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <random>

namespace
{
  using K = CGAL::Exact_predicates_inexact_constructions_kernel;

  TEST (ClosestPoint, DistanceMatchesCGAL)
  {
    std::mt19937                           random (3);
    std::uniform_real_distribution<double> u (-2, 2);
    for (int trial = 0; trial < 20000; ++trial)
      {
        const cello::Vec3 a (u (random), u (random), u (random)),
          b (u (random), u (random), u (random)),
          c (u (random), u (random), u (random)),
          p (u (random), u (random), u (random));
        const auto   q = cello::closest_point_on_triangle (p, a, b, c);
        const double d = (p - q.point).squaredNorm ();
        const double e = CGAL::to_double (CGAL::squared_distance (
          K::Point_3 (p[0], p[1], p[2]),
          K::Triangle_3 (K::Point_3 (a[0], a[1], a[2]),
                         K::Point_3 (b[0], b[1], b[2]),
                         K::Point_3 (c[0], c[1], c[2]))));
        ASSERT_NEAR (d, e, 1e-10 * (1 + e)) << "trial " << trial;
        // The weights reproduce the point and sum to one.
        const cello::Vec3 r =
          q.weights[0] * a + q.weights[1] * b + q.weights[2] * c;
        ASSERT_LT ((r - q.point).norm (), 1e-10);
        ASSERT_NEAR (q.weights[0] + q.weights[1] + q.weights[2], 1, 1e-12);
      }
  }

  // On a convex mesh, inside means behind every facet's plane: the winding
  // number must agree, also next to the rim of a flattened cell, whose
  // edges are sharper than 90° (where the closest facet's normal can lie).
  TEST (WindingNumber, AgreesWithTheHalfSpacesOfAConvexCell)
  {
    auto mesh = cello::make_icosphere (1, 5);
    for (auto &v : mesh.vertices)
      v[2] *= 0.25; // flattened: a sharp rim
    std::mt19937                           random (11);
    std::uniform_real_distribution<double> u (-6, 6);
    int                                    inside = 0;
    for (int trial = 0; trial < 20000; ++trial)
      {
        const cello::Vec3 p (u (random), u (random), 0.3 * u (random));
        bool              behind_all = true;
        for (const auto &f : mesh.facets)
          {
            const cello::Vec3 &a = mesh.vertices[f[0]],
                              &b = mesh.vertices[f[1]],
                              &c = mesh.vertices[f[2]];
            behind_all = behind_all && (p - a).dot ((b - a).cross (c - a)) < 0;
          }
        const double w =
          cello::winding_number (p, mesh.vertices, 0, mesh.facets);
        ASSERT_NEAR (w, behind_all ? 1.0 : 0.0, 1e-9) << "trial " << trial;
        inside += behind_all;
      }
    EXPECT_GT (inside, 1000); // both sides sampled
  }

  // The side from the closest point's pseudo-normal (what contact uses)
  // against the winding number, on a flattened cell with a dent (sharp
  // rim, concave and convex edges), for points on both sides and near
  // edges and vertices, where the closest facet's own normal can lie.
  TEST (PseudoNormal, GivesTheSideTheWindingNumberGives)
  {
    auto mesh = cello::make_icosphere (2, 5);
    for (auto &v : mesh.vertices)
      {
        v[2] *= 0.3;
        if (v[0] > 2)
          v[0] = 2 + 0.3 * (v[0] - 2); // a dent on the +x side
      }
    mesh.validate ("dented cell");
    const auto   adjacency = cello::compute_facet_adjacency (mesh);
    std::mt19937 random (13);
    std::uniform_real_distribution<double> u (-6, 6);
    int                                    inside = 0, on_edge_or_vertex = 0;
    for (int trial = 0; trial < 20000; ++trial)
      {
        const cello::Vec3   p (u (random), u (random), 0.4 * u (random));
        double              best = 1e300;
        cello::ClosestPoint closest{cello::Vec3::Zero (), {0, 0, 0}};
        unsigned int        facet = 0;
        for (unsigned int f = 0; f < mesh.facets.size (); ++f)
          {
            const auto &t = mesh.facets[f];
            const auto  q =
              cello::closest_point_on_triangle (p,
                                                mesh.vertices[t[0]],
                                                mesh.vertices[t[1]],
                                                mesh.vertices[t[2]]);
            if ((p - q.point).squaredNorm () < best)
              {
                best    = (p - q.point).squaredNorm ();
                closest = q;
                facet   = f;
              }
          }
        if (best < 1e-12)
          continue; // on the surface: either side is right
        const bool by_winding =
          cello::is_inside (p, mesh.vertices, 0, mesh.facets);
        const bool by_pseudo_normal =
          cello::is_inside_by_pseudo_normal (p,
                                             closest.point,
                                             closest.weights,
                                             facet,
                                             mesh.vertices,
                                             0,
                                             mesh.facets,
                                             adjacency);
        ASSERT_EQ (by_pseudo_normal, by_winding) << "trial " << trial;
        inside += by_winding;
        on_edge_or_vertex += closest.weights[0] == 0 ||
                             closest.weights[1] == 0 || closest.weights[2] == 0;
      }
    EXPECT_GT (inside, 1000);
    EXPECT_GT (on_edge_or_vertex, 2000);
  }

  TEST (CellPairFinder, FindsExactlyTheOverlappingBoxes)
  {
    cello::Population p;
    const auto        shape = p.add_shape (cello::make_icosahedron (5));
    p.type_names            = {"A"};
    std::mt19937                           random (5);
    std::uniform_real_distribution<double> u (-60, 60);
    for (int c = 0; c < 300; ++c)
      p.add_cell (shape,
                  cello::Vec3 (u (random), u (random), 0.1 * u (random)),
                  0,
                  1);
    cello::CellPairFinder                    finder;
    std::vector<cello::CellPairFinder::Pair> pairs;
    const double                             margin = 1.5;
    finder.find (p, margin, pairs);
    std::vector<cello::CellPairFinder::Pair> brute;
    for (unsigned int a = 0; a < p.n_cells (); ++a)
      for (unsigned int b = a + 1; b < p.n_cells (); ++b)
        if ((finder.lower[a].array () <= finder.upper[b].array () + margin)
              .all () &&
            (finder.lower[b].array () <= finder.upper[a].array () + margin)
              .all ())
          brute.emplace_back (a, b);
    std::sort (pairs.begin (), pairs.end ());
    EXPECT_GT (brute.size (), 50u);
    EXPECT_EQ (pairs, brute);
  }

  // The kept list answers exactly what a fresh search does, at every step
  // of cells that move and deform, for two margins asked in turn (as
  // contact and adhesion do), and runs the broad phase only when a box
  // has moved far enough: the skin changes the cost, not the pairs.
  TEST (CellPairList, EqualsAFreshSearchAtEveryStep)
  {
    cello::Population p;
    const auto        shape = p.add_shape (cello::make_icosahedron (5));
    p.type_names            = {"A"};
    std::mt19937                           random (7);
    std::uniform_real_distribution<double> u (-60, 60), jitter (-1, 1);
    for (int c = 0; c < 300; ++c)
      p.add_cell (shape,
                  cello::Vec3 (u (random), u (random), 0.1 * u (random)),
                  0,
                  1);
    std::vector<cello::Vec3> drift (p.n_cells ());
    for (auto &v : drift)
      v = cello::Vec3 (jitter (random), jitter (random), 0) * 0.05;
    cello::CellPairList                      list;
    cello::CellPairFinder                    finder;
    std::vector<cello::CellPairFinder::Pair> fresh;
    std::size_t                              compared = 0;
    const unsigned int                       steps    = 400;
    for (unsigned int step = 0; step < steps; ++step)
      {
        // Cells drift, and each node jitters (the boxes change shape).
        for (unsigned int c = 0; c < p.n_cells (); ++c)
          for (unsigned int i = p.first_node[c]; i < p.first_node[c + 1]; ++i)
            p.positions[i] += drift[c] + 0.01 * cello::Vec3 (jitter (random),
                                                             jitter (random),
                                                             jitter (random));
        list.update (p);
        for (const double margin : {0.5, 1.5})
          {
            const auto answer = list.within (p, margin);
            finder.find (p, margin, fresh);
            std::sort (fresh.begin (), fresh.end ());
            ASSERT_EQ (answer, fresh)
              << "step " << step << ", margin " << margin;
            compared += fresh.size ();
          }
      }
    EXPECT_GT (compared, 20000u);
    // Cells drift up to 0.07 µm a step against a skin of 0.75 µm: the
    // broad phase runs a few dozen times, not at every one of the 400
    // steps (and at least twice: the second margin rebuilds it).
    EXPECT_GE (list.n_builds (), 2u);
    EXPECT_LT (list.n_builds (), steps / 4);
  }
} // namespace
