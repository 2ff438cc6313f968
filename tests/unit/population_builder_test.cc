// The population builder's blocks (CellBlock): each rank of a distributed
// run builds one block of the cells by id. The blocks of any number of
// parts must be the whole build cut into pieces, and a block must refuse
// what the whole build refuses.
#include <cello/base/exceptions.h>
#include <cello/cells/length_scale.h>
#include <cello/scenes/population_builder.h>
#include <cello/scenes/scene.h>

#include <gtest/gtest.h>

#include "test_files.h"

using namespace cello;
using cello::testing_support::input_error_of;

namespace
{
  Population
  build (const Scene &scene, const CellBlock &block)
  {
    const ParameterValues cells = scene.values.section ("Cells");
    return build_population (cells,
                             make_cell_shape (cells),
                             scene.settings.random_seed,
                             to_vec (scene.values.section ("Field").get_point (
                               "Clump centre")),
                             block);
  }

  // Blocks of 1 to 5 parts against the whole build: the same cells, ids,
  // types, shapes, nodes and masses, in order, and the same length scale.
  void
  expect_blocks_make_the_whole (const std::string              &prm,
                                const std::vector<std::string> &overrides)
  {
    std::vector<std::string> notes;
    const Scene              scene = Scene::load (prm, overrides, notes);
    const Population         whole = build (scene, {});
    ASSERT_GT (whole.n_cells (), 5u);
    for (unsigned long parts = 1; parts <= 5; ++parts)
      {
        unsigned int cell = 0;
        for (unsigned long part = 0; part < parts; ++part)
          {
            const Population block = build (scene, {part, parts});
            EXPECT_EQ (block.largest_cell_size, whole.largest_cell_size);
            EXPECT_EQ (largest_cell_size (block), largest_cell_size (whole));
            EXPECT_EQ (block.type_names, whole.type_names);
            EXPECT_EQ (block.type_group, whole.type_group);
            for (unsigned int c = 0; c < block.n_cells (); ++c, ++cell)
              {
                ASSERT_LT (cell, whole.n_cells ());
                EXPECT_EQ (block.id[c], whole.id[cell]);
                EXPECT_EQ (block.type[c], whole.type[cell]);
                EXPECT_EQ (block.shape[c], whole.shape[cell]);
                const unsigned int n =
                  block.first_node[c + 1] - block.first_node[c];
                ASSERT_EQ (n,
                           whole.first_node[cell + 1] - whole.first_node[cell]);
                for (unsigned int i = 0; i < n; ++i)
                  {
                    EXPECT_EQ (block.positions[block.first_node[c] + i],
                               whole.positions[whole.first_node[cell] + i]);
                    EXPECT_EQ (block.masses[block.first_node[c] + i],
                               whole.masses[whole.first_node[cell] + i]);
                  }
              }
          }
        EXPECT_EQ (cell, whole.n_cells ()) << parts << " parts";
      }
    // The whole build's scale is the largest box diagonal of its cells.
    Population unmeasured        = whole;
    unmeasured.largest_cell_size = 0;
    EXPECT_EQ (largest_cell_size (unmeasured), whole.largest_cell_size);
  }
} // namespace

TEST (PopulationBuilder, BlocksOfAnyNumberOfPartsMakeTheWholeScatteredScene)
{
  // Scattered placement around a clump: the clump first, then the others.
  expect_blocks_make_the_whole (CELLO_TEST_DATA
                                "/../../prms/aggregation-fixed.prm",
                                {});
}

TEST (PopulationBuilder, BlocksOfAnyNumberOfPartsMakeTheWholeLattice)
{
  expect_blocks_make_the_whole (CELLO_TEST_DATA "/packed_lattice.prm",
                                {"Cells/Number of cells=23"});
}

TEST (PopulationBuilder, ABlockRefusesAnOverlapBetweenCellsItDoesNotHold)
{
  // At a spacing of 3 µm neighbouring cells of the lattice overlap. Every
  // block of three (cells 0–2, 3–5, 6–8), also those that hold neither
  // cell named, must refuse as the whole build does, with its message.
  std::vector<std::string> notes;
  Scene scene = Scene::load (CELLO_TEST_DATA "/packed_lattice.prm",
                             {"Cells/Number of cells=9"},
                             notes);
  scene.values.set ("Cells/Spacing", "3", {"--set", 0, ""});
  const std::string whole = input_error_of ([&] { build (scene, {}); });
  EXPECT_NE (whole.find ("overlap at t = 0"), std::string::npos) << whole;
  for (unsigned long part = 0; part < 3; ++part)
    EXPECT_EQ (input_error_of ([&] { build (scene, {part, 3}); }), whole);
  scene.values.set ("Cells/Spacing", "8.8", {"--set", 0, ""});
  EXPECT_EQ (input_error_of ([&] { build (scene, {2, 3}); }), "(no error)");
}
