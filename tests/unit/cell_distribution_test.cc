// CellDistribution (scenes/cell_distribution.h) on one MPI rank: a rebuild
// packs every cell's record (nodes, extras, every effect's per-cell state
// and adhesion's links), exchanges and reads them back into a new
// population. For the cells that stay on their rank that must change
// nothing: the population, every effect's checkpointed state and the
// steps that follow are the same bits as without the rebuild.
#include <cello/field/interface.h>
#include <cello/scenes/cell_distribution.h>
#include <cello/scenes/simulator.h>

#include <gtest/gtest.h>

#include <string>
#include <vector>

using namespace cello;

namespace
{
  // 49 packed cells that touch, and link as soon as they come within
  // 3 µm (a dozen links after 20 s).
  Scene
  packed_cells ()
  {
    std::vector<std::string> notes;
    return Scene::load (CELLO_TEST_DATA "/packed_lattice.prm",
                        {"Cells/Number of cells=49",
                         "Adhesion/Binding time=0",
                         "Adhesion/Link distance=3"},
                        notes);
  }

  // The scene stepped @p steps steps, writing nothing.
  void
  run_steps (Scene &scene, const unsigned long steps)
  {
    RunOptions options;
    options.write_files = false;
    options.max_steps   = steps;
    Simulator simulator (scene, options);
    simulator.run ();
  }

  // Everything the effects keep, as a checkpoint would hold it.
  StateArchive
  effects_state (const Scene &scene)
  {
    StateArchive a;
    for (const auto &effect : scene.effects)
      effect->save_state ("effects/" + effect->name + "/", a);
    return a;
  }

  void
  expect_same_population (const Population &a, const Population &b)
  {
    EXPECT_EQ (a.positions, b.positions);
    EXPECT_EQ (a.velocities, b.velocities);
    EXPECT_EQ (a.forces, b.forces);
    EXPECT_EQ (a.masses, b.masses);
    EXPECT_EQ (a.mobility, b.mobility);
    EXPECT_EQ (a.first_node, b.first_node);
    EXPECT_EQ (a.id, b.id);
    EXPECT_EQ (a.type, b.type);
    EXPECT_EQ (a.shape, b.shape);
    EXPECT_EQ (a.aggregate, b.aggregate);
    EXPECT_EQ (a.owned, b.owned);
    EXPECT_EQ (a.node_owned, b.node_owned);
  }
} // namespace


TEST (CellDistribution, ARebuildOnOneRankChangesNothing)
{
  start_mpi ();
  Scene rebuilt = packed_cells (), untouched = packed_cells ();
  run_steps (rebuilt, 1000);
  run_steps (untouched, 1000);

  const StateArchive before = effects_state (rebuilt);
  // The links are what a rebuild has most to carry: there must be some.
  const auto &links = before.get_reals ("effects/adhesion/links/stiffness "
                                        "and birth");
  ASSERT_GE (links.size () / 2, 10u);

  std::vector<unsigned int> apical (rebuilt.population.n_cells ());
  for (unsigned int c = 0; c < apical.size (); ++c)
    apical[c] = rebuilt.population.first_node[c] + c % 3;
  const std::vector<unsigned int> apical_before = apical;
  FieldSample                     sample;
  for (const Vec3 &x : rebuilt.population.positions)
    {
      sample.values.push_back (x[0] * x[1]);
      sample.gradients.push_back (x.cross (Vec3 (1, 2, 3)));
    }
  const FieldSample sample_before = sample;

  CellDistribution distribution (rebuilt.population,
                                 rebuilt.effects,
                                 rebuilt.why_cells_replicated ());
  distribution.rebuild_on_one_rank ({&sample, &apical});

  expect_same_population (rebuilt.population, untouched.population);
  EXPECT_EQ (apical, apical_before);
  EXPECT_EQ (sample.values, sample_before.values);
  EXPECT_EQ (sample.gradients, sample_before.gradients);
  const StateArchive after = effects_state (rebuilt);
  EXPECT_EQ (after.reals, before.reals);
  EXPECT_EQ (after.integers, before.integers);
  EXPECT_EQ (after.texts, before.texts);

  // And the run goes on as it would have.
  run_steps (rebuilt, 500);
  run_steps (untouched, 500);
  expect_same_population (rebuilt.population, untouched.population);
  const StateArchive a = effects_state (rebuilt), b = effects_state (untouched);
  EXPECT_EQ (a.reals, b.reals);
  EXPECT_EQ (a.integers, b.integers);
}
