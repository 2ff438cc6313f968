// The sorting measure (analysis/sorting_statistics.h) and the contact graph
// it is measured on (cells/contact_graph.h), against cases whose answer is
// known: segregated and random labellings, invariance under renaming the
// groups, a graph whose clusters can be counted by hand, the permutation
// test's null distribution, and the contact graph against all pairs.
#include <cello/analysis/sorting_statistics.h>
#include <cello/base/counter_random.h>
#include <cello/cells/contact_graph.h>
#include <cello/geometry/closest_point.h>
#include <cello/geometry/surface_mesh.h>
#include <cello/scenes/scene.h>
#include <cello/scenes/simulator.h>

#include <gtest/gtest.h>

#include "test_files.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <random>

using namespace cello;
using cello::testing_support::input_error_of;
using cello::testing_support::write_temporary;

namespace
{
  using Edges = std::vector<std::pair<unsigned int, unsigned int>>;

  // A square lattice of n × n cells with its 4-neighbour contacts.
  Edges
  lattice_edges (const unsigned int n)
  {
    Edges edges;
    for (unsigned int i = 0; i < n; ++i)
      for (unsigned int j = 0; j < n; ++j)
        {
          const unsigned int c = i * n + j;
          if (j + 1 < n)
            edges.emplace_back (c, c + 1);
          if (i + 1 < n)
            edges.emplace_back (c, c + n);
        }
    return edges;
  }


  TEST (SortingStatistics, TwoHalvesOfALatticeAreSignificantlySorted)
  {
    // Left half A, right half B: only the n contacts across the middle
    // column are heterotypic.
    const unsigned int n = 8;
    std::vector<int>   group (n * n);
    for (unsigned int c = 0; c < n * n; ++c)
      group[c] = (c % n) < n / 2 ? 0 : 1;
    const Edges edges = lattice_edges (n);
    const auto  s     = sorting_statistics (group, 2, edges, 2000, 7);
    EXPECT_EQ (s.aggregated_cells, n * n);
    EXPECT_EQ (s.contacts, edges.size ());
    EXPECT_DOUBLE_EQ (s.index, 1.0 - double (n) / edges.size ());
    // Under relabelling, about half the contacts are homotypic.
    EXPECT_NEAR (s.random_mean, 0.5 * (n * n - 2) / (n * n - 1), 0.01);
    EXPECT_GT (s.z, 8);
    // No relabelling of 2000 reaches it: p is its smallest value.
    EXPECT_DOUBLE_EQ (s.p, 1.0 / 2001);
    EXPECT_EQ (s.clusters, 2u);
    EXPECT_DOUBLE_EQ (s.largest_cluster_fraction[0], 1.0);
    EXPECT_DOUBLE_EQ (s.largest_cluster_fraction[1], 1.0);
  }


  TEST (SortingStatistics, ACheckerboardIsBelowRandom)
  {
    const unsigned int n = 8;
    std::vector<int>   group (n * n);
    for (unsigned int c = 0; c < n * n; ++c)
      group[c] = int ((c / n + c % n) % 2);
    const auto s = sorting_statistics (group, 2, lattice_edges (n), 1000, 3);
    EXPECT_DOUBLE_EQ (s.index, 0.0);
    EXPECT_LT (s.z, -8);
    EXPECT_DOUBLE_EQ (s.p, 1.0);
    EXPECT_EQ (s.clusters, n * n); // every cell its own cluster
  }


  TEST (SortingStatistics, RenamingTheGroupsChangesNothing)
  {
    std::mt19937     random (5);
    const Edges      edges = lattice_edges (7);
    std::vector<int> group (49), renamed (49);
    for (unsigned int c = 0; c < 49; ++c)
      {
        group[c]   = int (random () % 3);
        renamed[c] = (group[c] + 1) % 3;
      }
    const auto a = sorting_statistics (group, 3, edges, 500, 11);
    const auto b = sorting_statistics (renamed, 3, edges, 500, 11);
    EXPECT_DOUBLE_EQ (a.index, b.index);
    EXPECT_DOUBLE_EQ (a.random_mean, b.random_mean);
    EXPECT_DOUBLE_EQ (a.z, b.z);
    EXPECT_EQ (a.clusters, b.clusters);
    for (int g = 0; g < 3; ++g)
      EXPECT_DOUBLE_EQ (a.largest_cluster_fraction[g],
                        b.largest_cluster_fraction[(g + 1) % 3]);
  }


  TEST (SortingStatistics, CountsClustersAndLeavesOutUngroupedCells)
  {
    // A chain 0-1-2-3-4-5 with groups A A B A A B, and cell 6 (a clump
    // cell, group −1) touching everything: the clump does not count.
    std::vector<int> group = {0, 0, 1, 0, 0, 1, -1};
    Edges            edges = {{0, 1}, {1, 2}, {2, 3}, {3, 4}, {4, 5}};
    for (unsigned int c = 0; c < 6; ++c)
      edges.emplace_back (c, 6);
    const auto s = sorting_statistics (group, 2, edges, 0, 1);
    EXPECT_EQ (s.aggregated_cells, 6u);
    EXPECT_EQ (s.contacts, 5u);
    EXPECT_DOUBLE_EQ (s.index, 2.0 / 5); // 0-1 and 3-4
    // Clusters: {0,1}, {2}, {3,4}, {5}.
    EXPECT_EQ (s.clusters, 4u);
    EXPECT_DOUBLE_EQ (s.largest_cluster_fraction[0], 0.5);
    EXPECT_DOUBLE_EQ (s.largest_cluster_fraction[1], 0.5);
  }


  // Labels drawn at random: the permutation test's p-values are uniform
  // and the z-scores centred, whatever the graph (here random lattices
  // with missing contacts).
  TEST (SortingStatistics, RandomLabelsGiveUniformPValues)
  {
    const int    trials     = 400;
    int          below_5    = 0;
    int          below_half = 0;
    double       z_sum      = 0;
    std::mt19937 random (17);
    for (int t = 0; t < trials; ++t)
      {
        Edges edges;
        for (const auto &e : lattice_edges (6))
          if (random () % 4 != 0)
            edges.push_back (e);
        std::vector<int> group (36);
        for (auto &g : group)
          g = int (random () % 2);
        const auto s = sorting_statistics (group, 2, edges, 400, t);
        below_5 += s.p <= 0.05;
        below_half += s.p <= 0.5;
        z_sum += s.z;
      }
    // Binomial(400, 0.05): mean 20, sd 4.4; (400, ~0.5) sd 10. The index
    // takes few values, so ties make p a little conservative.
    EXPECT_GE (below_5, 5);
    EXPECT_LE (below_5, 34);
    EXPECT_GE (below_half, 160);
    EXPECT_LE (below_half, 240);
    EXPECT_LT (std::abs (z_sum / trials), 0.2);
  }


  TEST (SortingStatistics, TheSameSeedGivesTheSameTest)
  {
    std::vector<int> group (49);
    for (unsigned int c = 0; c < 49; ++c)
      group[c] = int (c % 3 == 0);
    const auto a = sorting_statistics (group, 2, lattice_edges (7), 300, 42);
    const auto b = sorting_statistics (group, 2, lattice_edges (7), 300, 42);
    const auto c = sorting_statistics (group, 2, lattice_edges (7), 300, 43);
    EXPECT_EQ (a.random_mean, b.random_mean);
    EXPECT_EQ (a.p, b.p);
    EXPECT_NE (a.random_mean, c.random_mean);
  }


  TEST (CounterRandom, IsUniformAndDependsOnEveryCoordinate)
  {
    double       sum = 0, sum2 = 0;
    const int    n   = 100000;
    unsigned int low = 0;
    for (int i = 0; i < n; ++i)
      {
        const double u = counter_uniform (9, i, 3, 4);
        ASSERT_GE (u, 0);
        ASSERT_LT (u, 1);
        sum += u;
        sum2 += u * u;
        low += u < 0.1;
      }
    EXPECT_NEAR (sum / n, 0.5, 0.005);
    EXPECT_NEAR (sum2 / n - (sum / n) * (sum / n), 1.0 / 12, 0.002);
    EXPECT_NEAR (low, 0.1 * n, 5 * std::sqrt (0.09 * n));
    EXPECT_NE (counter_uniform (1, 2, 3, 4), counter_uniform (1, 2, 4, 3));
    EXPECT_NE (counter_uniform (1, 2, 3, 4), counter_uniform (2, 2, 3, 4));
    EXPECT_EQ (counter_uniform (1, 2, 3, 4), counter_uniform (1, 2, 3, 4));
  }


  // All pairs, all nodes, all facets: the definition of the contact graph.
  Edges
  contacts_by_all_pairs (const Population &p, const double gap)
  {
    Edges edges;
    for (unsigned int a = 0; a < p.n_cells (); ++a)
      for (unsigned int b = a + 1; b < p.n_cells (); ++b)
        {
          bool touch = false;
          for (const auto &[from, to] : {std::pair (a, b), std::pair (b, a)})
            for (unsigned int i = p.first_node[from];
                 !touch && i < p.first_node[from + 1];
                 ++i)
              for (const Facet &t : p.facets_of (to))
                {
                  const unsigned int base = p.first_node[to];
                  const auto         q =
                    closest_point_on_triangle (p.positions[i],
                                               p.positions[base + t[0]],
                                               p.positions[base + t[1]],
                                               p.positions[base + t[2]]);
                  if ((p.positions[i] - q.point).norm () <= gap)
                    touch = true;
                }
          if (touch)
            edges.emplace_back (a, b);
        }
    return edges;
  }


  TEST (ContactGraph, EqualsTheAllPairsDefinition)
  {
    for (const unsigned int seed : {1u, 2u, 3u})
      {
        Population p;
        p.type_names       = {"A"};
        const auto   shape = p.add_shape (make_icosphere (1, 5));
        std::mt19937 random (seed);
        std::uniform_real_distribution<double> u (-25, 25);
        // Cells crowded into a box, some overlapping, some touching.
        for (int c = 0; c < 60; ++c)
          p.add_cell (shape,
                      Vec3 (u (random), u (random), 0.2 * u (random)),
                      0,
                      1);
        ContactGraph                    graph;
        std::vector<ContactGraph::Edge> edges;
        graph.find (p, 1.0, {}, edges);
        EXPECT_EQ (edges, contacts_by_all_pairs (p, 1.0)) << "seed " << seed;
        EXPECT_GT (edges.size (), 20u);
        // Excluded cells take no part.
        std::vector<char> included (p.n_cells (), 1);
        included[0] = 0;
        graph.find (p, 1.0, included, edges);
        for (const auto &[a, b] : edges)
          EXPECT_TRUE (a != 0 && b != 0);
      }
  }


  // A 2:1 scene: twins A and A2 sort as one group, named A, against B.
  std::string
  two_to_one_scene (const std::string &groups)
  {
    return "subsection Scene\n"
           "  set Name = two-to-one\n"
           "  set End time = 0.2\n"
           "  set Time step = 0.02\n"
           "  set Output interval = 0.1\n"
           "  set Effects = adhesion\n"
           "  set Integrator = overdamped\n"
           "end\n"
           "subsection Medium\n  set Drag coefficient = 1\nend\n"
           "subsection Cells\n"
           "  set Mesh = icosahedron\n"
           "  set Radius = 5\n"
           "  set Types = A, A2, B\n"
           "  set Type groups = " +
           groups +
           "\n"
           "  set Number of cells = 9\n"
           "  set Placement = lattice\n"
           "  set Spacing = 9.5\n"
           "end\n"
           "subsection Adhesion\n"
           "  set Stiffness table = A A 1; B B 1; A B 0\n"
           "  set Link distance = 5\n"
           "  set Break length = 8\n"
           "end\n"
           "subsection Sorting\n  set Statistics = true\nend\n"
           "subsection Output\n  set VTK = false\nend\n";
  }


  TEST (SortingStatistics, TwinTypesSortAsOneGroup)
  {
    std::vector<std::string> notes;
    Scene             scene = Scene::load (write_temporary ("two-to-one.prm",
                                                two_to_one_scene ("A A2")),
                               {},
                               notes);
    const Population &p     = scene.population;
    ASSERT_EQ (p.group_names, (std::vector<std::string>{"A", "B"}));
    for (unsigned int c = 0; c < p.n_cells (); ++c)
      EXPECT_EQ (p.group_of_cell (c), p.type[c] == 2 ? 1 : 0);
    RunOptions options;
    options.output_directory = testing::TempDir () + "two-to-one-output";
    Simulator simulator (scene, options);
    simulator.run ();
    std::map<std::string, double> o;
    for (const auto &[name, value] : simulator.observe ())
      o[name] = value;
    EXPECT_EQ (o.count ("largest_cluster_fraction_A"), 1u);
    EXPECT_EQ (o.count ("largest_cluster_fraction_B"), 1u);
    EXPECT_EQ (o.count ("largest_cluster_fraction_A2"), 0u);
    // A lattice of 3 × 3 touching cells: 12 contacts, all aggregated.
    EXPECT_EQ (o["sorting_aggregated_cells"], 9);
    EXPECT_EQ (o["sorting_contacts"], 12);
    // A–A2 neighbours link (one group), A–B and A2–B do not.
    EXPECT_GT (o["links"], 0);
    EXPECT_EQ (o["homotypic_link_fraction"], 1);
  }


  TEST (SortingStatistics, AGroupOfAnUnknownTypeIsRefused)
  {
    const std::string message = input_error_of ([] {
      std::vector<std::string> notes;
      Scene::load (write_temporary ("bad-groups.prm", two_to_one_scene ("A C")),
                   {},
                   notes);
    });
    EXPECT_NE (message.find ("Cells/Type groups"), std::string::npos)
      << message;
    EXPECT_NE (message.find ("'C'"), std::string::npos) << message;
  }
} // namespace
