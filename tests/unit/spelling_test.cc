#include <cello/base/spelling.h>

#include <gtest/gtest.h>

using namespace cello;

TEST (Spelling, EditDistanceCountsInsertionsDeletionsAndSubstitutions)
{
  EXPECT_EQ (edit_distance ("End time", "End time"), 0u);
  EXPECT_EQ (edit_distance ("End tme", "End time"), 1u);
  EXPECT_EQ (edit_distance ("gravty", "gravity"), 1u);
  EXPECT_EQ (edit_distance ("GRAVITY", "gravity"), 0u);
  EXPECT_EQ (edit_distance ("", "abc"), 3u);
  EXPECT_EQ (edit_distance ("kitten", "sitting"), 3u);
}

TEST (Spelling, SuggestsOnlyCloseCandidates)
{
  const std::vector<std::string> entries = {"End time", "Time step", "Name"};
  EXPECT_EQ (closest_match ("End tme", entries), "End time");
  EXPECT_EQ (closest_match ("Time stop", entries), "Time step");
  EXPECT_EQ (closest_match ("Completely different", entries), "");
  EXPECT_EQ (did_you_mean ("Nme", entries), " (did you mean 'Name'?)");
  EXPECT_EQ (did_you_mean ("xyzzy", entries), "");
}
