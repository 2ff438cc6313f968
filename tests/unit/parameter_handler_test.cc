#include <cello/base/exceptions.h>
#include <cello/base/parameter_handler.h>

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

using namespace cello;

namespace
{
  SectionSpec
  schema ()
  {
    SectionSpec  s;
    SectionSpec &scene = s.enter ("Scene");
    scene.declare ("End time", "1", Pattern::real (0), "s", "When to stop.");
    scene.declare ("Steps", "10", Pattern::integer (1, 100), "", "How many.");
    scene.declare ("Mode",
                   "fast",
                   Pattern::selection ({"fast", "exact"}),
                   "",
                   "Which.");
    scene.declare ("Point",
                   "0, 0, 1",
                   Pattern::real_list (3, 3),
                   "µm",
                   "Where.");
    s.enter ("Output").declare ("VTK",
                                "true",
                                Pattern::boolean (),
                                "",
                                "Write.");
    return s;
  }

  Assignment
  at (const std::string &text, unsigned int line)
  {
    Assignment a = parse_override (text);
    a.origin     = {"scene.prm", line};
    return a;
  }

  std::string
  error_of (
    const std::vector<Assignment> &assignments,
    const IgnoredSection          &ignored = [] (const std::string &) {
      return std::string ();
    })
  {
    std::vector<std::string> notes;
    try
      {
        resolve_parameters (schema (), assignments, ignored, notes);
      }
    catch (const InputError &e)
      {
        return e.what ();
      }
    return "(no error)";
  }
} // namespace

TEST (ParameterHandler, DefaultsAndAssignedValuesWithTheirOrigin)
{
  std::vector<std::string> notes;
  const auto               values = resolve_parameters (
    schema (),
    {at ("Scene/End time=2.5", 3), at ("Scene/Mode=exact", 4)},
    [] (const std::string &) { return std::string (); },
    notes);
  EXPECT_DOUBLE_EQ (values.get_double ("Scene/End time"), 2.5);
  EXPECT_EQ (values.get_integer ("Scene/Steps"), 10);
  EXPECT_EQ (values.get ("Scene/Mode"), "exact");
  EXPECT_TRUE (values.get_bool ("Output/VTK"));
  const auto point = values.section ("Scene").get_point ("Point");
  EXPECT_EQ (point[2], 1.0);
  EXPECT_EQ (values.origin ("Scene/End time").describe (), "scene.prm:3");
  EXPECT_EQ (values.origin ("Scene/Steps").describe (), "default");
  EXPECT_TRUE (notes.empty ());
}

TEST (ParameterHandler, UnknownEntryNamesLineAndSuggests)
{
  const std::string e = error_of ({at ("Scene/End tim=1", 7)});
  EXPECT_EQ (e.find ("scene.prm:7: unknown entry 'End tim' in section 'Scene' "
                     "(did you mean 'End time'?); known entries: 'End time', "
                     "'Steps'"),
             0u)
    << e;
}

TEST (ParameterHandler, UnknownSectionNamesLineAndSuggests)
{
  const std::string e = error_of ({at ("Sene/End time=1", 2)});
  EXPECT_NE (e.find ("scene.prm:2: unknown section 'Sene' (did you mean "
                     "'Scene'?)"),
             std::string::npos)
    << e;
}

TEST (ParameterHandler, ValuesOutsideTheirPatternAreRefused)
{
  EXPECT_NE (error_of ({at ("Scene/End time=-1", 5)})
               .find ("scene.prm:5: entry 'Scene/End time' = '-1' is not "
                      "allowed: expected a real number in [0, inf)"),
             std::string::npos);
  EXPECT_NE (
    error_of ({at ("Scene/Steps=101", 5)}).find ("an integer in [1, 100]"),
    std::string::npos);
  EXPECT_NE (error_of ({at ("Scene/Steps=2.5", 5)}).find ("is not allowed"),
             std::string::npos);
  EXPECT_NE (error_of ({at ("Scene/Point=1, 2", 5)})
               .find ("3 comma-separated real numbers"),
             std::string::npos);
  const std::string selection = error_of ({at ("Scene/Mode=exakt", 5)});
  EXPECT_NE (selection.find ("one of 'fast', 'exact'; 'exakt' is not one of "
                             "them (did you mean 'exact'?)"),
             std::string::npos)
    << selection;
  EXPECT_NE (
    error_of ({at ("Output/VTK=yes please", 1)}).find ("true or false"),
    std::string::npos);
}

TEST (ParameterHandler, IgnoredSectionsAreSkippedWithANote)
{
  std::vector<std::string> notes;
  const auto               ignore = [] (const std::string &path) {
    return path == "Gravity" ? std::string ("effect 'gravity' is not named")
                                           : std::string ();
  };
  const auto values = resolve_parameters (schema (),
                                          {at ("Gravity/Acceleration=1", 9),
                                           at ("Gravity/X=2", 10)},
                                          ignore,
                                          notes);
  ASSERT_EQ (notes.size (), 1u);
  EXPECT_EQ (notes[0],
             "scene.prm:9: section 'Gravity' is not used: effect 'gravity' is "
             "not named");
  EXPECT_FALSE (values.has ("Gravity/Acceleration"));
}

TEST (ParameterHandler, FailNamesOriginEntryAndValue)
{
  std::vector<std::string> notes;
  const auto               values = resolve_parameters (
    schema (),
    {at ("Scene/End time=0", 4)},
    [] (const std::string &) { return std::string (); },
    notes);
  try
    {
      values.section ("Scene").fail ("End time", "must be positive");
      FAIL ();
    }
  catch (const InputError &e)
    {
      EXPECT_EQ (std::string (e.what ()),
                 "scene.prm:4: entry 'Scene/End time' = '0': must be positive");
    }
}

TEST (ParameterHandler, PrintedPrmReadsBackToTheSameValues)
{
  std::vector<std::string> notes;
  const auto               none = [] (const std::string &) {
    return std::string ();
  };
  const auto         values = resolve_parameters (schema (),
                                          {at ("Scene/End time=3.25", 1),
                                                   at ("Scene/Point=1, 2, 3", 2),
                                                   at ("Output/VTK=false", 3)},
                                          none,
                                          notes);
  std::ostringstream out;
  print_parameters (schema (), &values, ParameterFormat::prm, out);
  const std::string path = testing::TempDir () + "roundtrip.prm";
  std::ofstream (path) << out.str ();
  const auto again =
    resolve_parameters (schema (), read_prm_file (path), none, notes);
  for (const auto &[key, value] : values.all ())
    EXPECT_EQ (again.get (key), value) << key;
}

TEST (ParameterHandler, MarkdownListsEveryEntryWithUnitAndAllowedValues)
{
  std::ostringstream out;
  print_parameters (schema (), nullptr, ParameterFormat::markdown, out);
  const std::string md = out.str ();
  EXPECT_NE (md.find ("## Scene"), std::string::npos);
  EXPECT_NE (md.find ("| End time | `1` | a real number in [0, inf) | s | When "
                      "to stop. |"),
             std::string::npos);
  EXPECT_NE (md.find ("| Mode | `fast` | one of 'fast', 'exact' | – |"),
             std::string::npos);
  EXPECT_NE (md.find ("## Output"), std::string::npos);
}

TEST (ParameterHandler, JsonListsEveryEntry)
{
  std::ostringstream out;
  print_parameters (schema (), nullptr, ParameterFormat::json, out);
  EXPECT_NE (out.str ().find ("When to stop. [s]"), std::string::npos);
}
