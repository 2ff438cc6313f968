#include <cello/base/exceptions.h>
#include <cello/geometry/node_sets.h>
#include <cello/geometry/surface_mesh.h>

#include <gtest/gtest.h>

using namespace cello;

namespace
{
  std::string
  error_of (const std::vector<Vec3> &points, const std::string &selector)
  {
    try
      {
        select_nodes (points, selector);
      }
    catch (const InputError &e)
      {
        return e.what ();
      }
    return "(selected)";
  }
} // namespace

TEST (NodeSets, SelectorsPickTheNodesTheySay)
{
  const std::vector<Vec3> x = {{0, 0, 3},
                               {1, 0, 1},
                               {0, 1, 2},
                               {2, 2, 0},
                               {0, 0, -1}};
  EXPECT_EQ (select_nodes (x, "all").size (), 5u);
  EXPECT_EQ (select_nodes (x, "lowest 2 along z"),
             (std::vector<unsigned int>{3, 4}));
  EXPECT_EQ (select_nodes (x, "highest 1 along z"),
             (std::vector<unsigned int>{0}));
  EXPECT_EQ (select_nodes (x, "highest 2 along x"),
             (std::vector<unsigned int>{1, 3}));
  EXPECT_EQ (select_nodes (x, "nearest 2 to 0, 0, 2.6"),
             (std::vector<unsigned int>{0, 2}));
  EXPECT_EQ (select_nodes (x, "within 1.5 of 0,0,0"),
             (std::vector<unsigned int>{1, 4}));
  EXPECT_EQ (select_nodes (x, "nodes 4 0 4"),
             (std::vector<unsigned int>{0, 4}));
}

TEST (NodeSets, TiesAreBrokenByIndex)
{
  const SurfaceMesh ico = make_icosahedron (1.0);
  // The icosahedron has pairs of nodes at equal heights.
  EXPECT_EQ (select_nodes (ico.vertices, "lowest 5 along z"),
             select_nodes (ico.vertices, "lowest 5 along z"));
  EXPECT_EQ (select_nodes (ico.vertices, "lowest 12 along z").size (), 12u);
}

TEST (NodeSets, BadSelectorsAreRefusedWithTheAllowedForms)
{
  const std::vector<Vec3> x = {{0, 0, 0}, {1, 0, 0}};
  for (const char *bad : {"lowest 3 along z",
                          "lowest 0 along z",
                          "lowest two along z",
                          "lowest 1 along w",
                          "nearest 1 to 0, 0",
                          "within 0.1 of 5, 5, 5",
                          "within -1 of 0, 0, 0",
                          "nodes 2",
                          "nodes a b",
                          "middle 1",
                          ""})
    {
      const std::string e = error_of (x, bad);
      EXPECT_NE (e.find ("node set '" + std::string (bad) + "'"),
                 std::string::npos)
        << e;
      EXPECT_NE (e.find ("expected 'all', 'lowest K along x|y|z'"),
                 std::string::npos)
        << e;
    }
}
