#include <cello/base/exceptions.h>
#include <cello/base/prm_reader.h>

#include <gtest/gtest.h>

#include "test_files.h"

#include <cstdio>
#include <fstream>

using namespace cello;
using cello::testing_support::input_error_of;
using cello::testing_support::write_temporary;


TEST (PrmReader, ReadsSectionsEntriesCommentsAndContinuations)
{
  const auto path = write_temporary ("reader.prm",
                                     "# a comment\n"
                                     "set Top = 1   # trailing comment\n"
                                     "subsection A\n"
                                     "  subsection B C\n"
                                     "    set Long entry = 1, \\\n"
                                     "                     2\n"
                                     "  end\n"
                                     "  set X=y\n"
                                     "end\n");
  const auto a    = read_prm_file (path);
  ASSERT_EQ (a.size (), 3u);
  EXPECT_EQ (a[0].path (), "Top");
  EXPECT_EQ (a[0].value, "1");
  EXPECT_EQ (a[0].origin.line, 2u);
  EXPECT_EQ (a[1].path (), "A/B C/Long entry");
  EXPECT_EQ (a[1].value, "1, 2");
  EXPECT_EQ (a[1].origin.line, 5u);
  EXPECT_EQ (a[2].path (), "A/X");
  EXPECT_EQ (a[2].value, "y");
  EXPECT_EQ (a[2].origin.line, 8u);
}

TEST (PrmReader, IncludeIsRelativeToTheIncludingFile)
{
  write_temporary ("included.prm", "subsection S\n set E = 2\nend\n");
  const auto path =
    write_temporary ("including.prm", "include included.prm\nset F = 3\n");
  const auto a = read_prm_file (path);
  ASSERT_EQ (a.size (), 2u);
  EXPECT_EQ (a[0].path (), "S/E");
  EXPECT_NE (a[0].origin.file.find ("included.prm"), std::string::npos);
  EXPECT_EQ (a[1].path (), "F");
}

TEST (PrmReader, SyntaxErrorsNameFileAndLine)
{
  const auto unbalanced =
    write_temporary ("unbalanced.prm", "set A = 1\nend\n");
  EXPECT_EQ (input_error_of ([&] { read_prm_file (unbalanced); }),
             unbalanced + ":2: 'end' without a matching 'subsection'");

  const auto garbage = write_temporary ("garbage.prm", "\n\nsett A = 1\n");
  EXPECT_NE (input_error_of ([&] {
               read_prm_file (garbage);
             }).find (garbage + ":3: cannot read 'sett A = 1'"),
             std::string::npos);

  const auto no_equal = write_temporary ("noequal.prm", "set A 1\n");
  EXPECT_NE (input_error_of ([&] {
               read_prm_file (no_equal);
             }).find (no_equal + ":1: expected 'set <entry> = <value>'"),
             std::string::npos);

  const auto open = write_temporary ("open.prm", "subsection X\nset A = 1\n");
  EXPECT_EQ (input_error_of ([&] { read_prm_file (open); }),
             open + ":1: 'subsection X' is never closed with 'end'");

  EXPECT_NE (input_error_of ([] {
               read_prm_file ("/nonexistent/x.prm");
             }).find ("cannot open parameter file '/nonexistent/x.prm'"),
             std::string::npos);
}

TEST (PrmReader, EmptyFileHasNoAssignments)
{
  EXPECT_TRUE (read_prm_file (write_temporary ("empty.prm", "")).empty ());
}

TEST (PrmReader, OverridesSplitPathAndValue)
{
  const auto a = parse_override ("Scene/Sub section/End time = 2.5");
  EXPECT_EQ (a.path (), "Scene/Sub section/End time");
  EXPECT_EQ (a.value, "2.5");
  EXPECT_EQ (parse_override ("Top=").value, "");
  EXPECT_EQ (parse_override ("A/B=x=y").value, "x=y");
  for (const char *bad : {"Scene/End time", "=1", "Scene//E=1", "Scene/=1"})
    EXPECT_NE (input_error_of ([&] {
                 parse_override (bad);
               }).find ("expected \"Section/Subsection/Entry=value\""),
               std::string::npos)
      << bad;
}

TEST (PrmReader, LastAssignmentWins)
{
  std::vector<Assignment> a = {parse_override ("S/E=1"),
                               parse_override ("S/E=2")};
  EXPECT_EQ (last_value (a, "S/E", "0"), "2");
  EXPECT_EQ (last_value (a, "S/F", "0"), "0");
}
