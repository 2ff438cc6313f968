// Loading scenes: only what a scene names is built; the time loop.
#include <cello/base/exceptions.h>
#include <cello/scenes/scene.h>
#include <cello/scenes/simulator.h>

#include <gtest/gtest.h>

#include "test_files.h"

#include <filesystem>
#include <fstream>

using namespace cello;
using cello::testing_support::input_error_of;
using cello::testing_support::write_temporary;

TEST (Scene, BuildsOnlyTheNamedEffectsAndNotesUnusedSections)
{
  const auto               path = write_temporary ("named.prm",
                                     "subsection Scene\n"
                                                   "  set Effects = \n"
                                                   "end\n"
                                                   "subsection Gravity\n"
                                                   "  set Acceleration = 0, 0, -1\n"
                                                   "end\n");
  std::vector<std::string> notes;
  const Scene              scene = Scene::load (path, {}, notes);
  EXPECT_TRUE (scene.effects.empty ());
  EXPECT_EQ (scene.schema.find_section ("Gravity"), nullptr);
  ASSERT_EQ (notes.size (), 1u);
  EXPECT_NE (notes[0].find (
               "section 'Gravity' is not used: effect 'gravity' is "
               "not in Scene/Effects"),
             std::string::npos);

  notes.clear ();
  const Scene with = Scene::load (path, {"Scene/Effects=gravity"}, notes);
  ASSERT_EQ (with.effects.size (), 1u);
  EXPECT_EQ (with.effects[0]->name, "gravity");
  EXPECT_TRUE (notes.empty ());
  EXPECT_EQ (with.values.get ("Gravity/Acceleration"), "0, 0, -1");
}

TEST (Scene, FullSchemaDeclaresEveryPluginSection)
{
  const SectionSpec schema = Scene::full_schema ();
  EXPECT_NE (schema.find_section ("Gravity"), nullptr);
  for (const char *core : {"Scene", "Cells", "Medium", "Field", "Output"})
    EXPECT_NE (schema.find_section (core), nullptr) << core;
}

TEST (Scene, AnUnknownEffectIsRefusedWithEveryKnownName)
{
  const auto               path = write_temporary ("unknown.prm",
                                     "subsection Scene\n"
                                                   "  set Effects = gravity, gravit\n"
                                                   "end\n");
  std::vector<std::string> notes;
  const std::string        message =
    input_error_of ([&] { Scene::load (path, {}, notes); });
  EXPECT_NE (message.find ("unknown effect 'gravit' (did you mean "
                           "'gravity'?); known effects: " +
                           quoted_list (EffectRegistry::instance ().names ())),
             std::string::npos)
    << message;
}

TEST (Scene, NamingAnEffectTwiceIsRefused)
{
  const auto               path = write_temporary ("twice.prm",
                                     "subsection Scene\n"
                                                   "  set Effects = gravity, gravity\n"
                                                   "end\n");
  std::vector<std::string> notes;
  const std::string        message =
    input_error_of ([&] { Scene::load (path, {}, notes); });
  EXPECT_NE (message.find (":2: entry 'Scene/Effects': 'gravity' is named "
                           "twice"),
             std::string::npos)
    << message;
}

TEST (Simulator, WritesOneStatisticsRowPerOutputTimeAndStopsOnTheEndTime)
{
  const auto               path = write_temporary ("loop.prm",
                                     "subsection Scene\n"
                                                   "  set End time = 1.05e-3\n"
                                                   "  set Time step = 1e-4\n"
                                                   "  set Output interval = 5e-4\n"
                                                   "  set Effects = gravity\n"
                                                   "end\n"
                                                   "subsection Output\n"
                                                   "  set VTK = false\n"
                                                   "end\n");
  std::vector<std::string> notes;
  Scene                    scene = Scene::load (path, {}, notes);
  RunOptions               options;
  options.output_directory = testing::TempDir () + "loop-output";
  Simulator simulator (scene, options);
  simulator.run ();
  std::ifstream       csv (options.output_directory + "/statistics.csv");
  std::string         line;
  std::vector<double> times;
  std::getline (csv, line);
  EXPECT_EQ (line.rfind ("time,step,", 0), 0u);
  while (std::getline (csv, line))
    times.push_back (std::stod (line.substr (0, line.find (','))));
  // t = 0, 5e-4, 1e-3 and the end time 1.05e-3 (a short last step).
  ASSERT_EQ (times.size (), 4u);
  EXPECT_DOUBLE_EQ (times[1], 5e-4);
  EXPECT_DOUBLE_EQ (times[2], 1e-3);
  EXPECT_DOUBLE_EQ (times[3], 1.05e-3);
  EXPECT_FALSE (
    std::filesystem::exists (options.output_directory + "/cells.pvd"));
}

TEST (Simulator, NonFiniteStateStopsTheRunNamingStepCellAndNode)
{
  const auto               path = write_temporary ("nan.prm",
                                     "subsection Scene\n"
                                                   "  set Effects = gravity\n"
                                                   "  set End time = 1e-2\n"
                                                   "end\n"
                                                   "subsection Cells\n"
                                                   "  set Number of cells = 2\n"
                                                   "end\n");
  std::vector<std::string> notes;
  Scene                    scene = Scene::load (path, {}, notes);
  scene.population.positions[scene.population.first_node[1] + 3][0] =
    std::nan ("");
  RunOptions options;
  options.output_directory = testing::TempDir () + "nan-output";
  Simulator simulator (scene, options);
  try
    {
      simulator.run ();
      FAIL ();
    }
  catch (const RunError &e)
    {
      // Found in the first frame (t = 0), before any step moves by it.
      EXPECT_NE (std::string (e.what ()).find (
                   "step 0 (t = 0 s): node 3 of cell 1 "
                   "has a non-finite position"),
                 std::string::npos)
        << e.what ();
    }
  std::ifstream summary (options.output_directory + "/summary.json");
  std::string   text ((std::istreambuf_iterator<char> (summary)), {});
  EXPECT_NE (text.find ("\"status\": \"failed\""), std::string::npos);
}
