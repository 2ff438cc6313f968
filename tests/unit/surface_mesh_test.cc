#include <cello/base/exceptions.h>
#include <cello/geometry/mesh_io.h>
#include <cello/geometry/surface_mesh.h>

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

using namespace cello;

namespace
{
  std::string
  defect_of (const SurfaceMesh &mesh)
  {
    try
      {
        mesh.validate ("test mesh");
      }
    catch (const InputError &e)
      {
        return e.what ();
      }
    return "(valid)";
  }
} // namespace

TEST (SurfaceMesh, IcosahedronHasTheRegularIcosahedronsVolumeAndArea)
{
  const double      R    = 2.0;
  const SurfaceMesh mesh = make_icosahedron (R);
  EXPECT_EQ (mesh.vertices.size (), 12u);
  EXPECT_EQ (mesh.facets.size (), 20u);
  EXPECT_EQ (defect_of (mesh), "(valid)");
  // Edge a = R / sin(2π/5); V = 5(3 + √5) a³ / 12, A = 5 √3 a².
  const double a = R / std::sin (2 * M_PI / 5);
  EXPECT_NEAR (mesh.volume (),
               5 * (3 + std::sqrt (5.0)) * a * a * a / 12,
               1e-12);
  EXPECT_NEAR (mesh.area (), 5 * std::sqrt (3.0) * a * a, 1e-12);
  for (const auto &v : mesh.vertices)
    EXPECT_NEAR (v.norm (), R, 1e-14);
}

TEST (SurfaceMesh, IcospheresConvergeToTheSphereAtSecondOrder)
{
  double previous_error = 0;
  for (unsigned int level = 0; level <= 4; ++level)
    {
      const SurfaceMesh mesh = make_icosphere (level, 1.0);
      EXPECT_EQ (mesh.vertices.size (), 10u * (1u << (2 * level)) + 2);
      EXPECT_EQ (defect_of (mesh), "(valid)");
      const double error = 4 * M_PI / 3 - mesh.volume ();
      EXPECT_GT (error, 0); // inscribed
      if (level > 1)
        {
          EXPECT_NEAR (previous_error / error, 4.0, 0.3); // h halves: O(h²)
        }
      previous_error = error;
    }
}

TEST (SurfaceMesh, ValidateRefusesEachDefectByName)
{
  SurfaceMesh tetra;
  tetra.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  tetra.facets   = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  EXPECT_EQ (defect_of (tetra), "(valid)");

  SurfaceMesh open = tetra;
  open.facets.pop_back ();
  open.facets.push_back ({0, 2, 1});
  EXPECT_NE (defect_of (open).find ("non-manifold or inconsistently oriented"),
             std::string::npos);

  SurfaceMesh inward = tetra;
  for (auto &f : inward.facets)
    std::swap (f[1], f[2]);
  EXPECT_NE (defect_of (inward).find ("inward-oriented"), std::string::npos);

  SurfaceMesh flipped_one = tetra;
  std::swap (flipped_one.facets[3][1], flipped_one.facets[3][2]);
  EXPECT_NE (defect_of (flipped_one).find ("inconsistently oriented"),
             std::string::npos);

  SurfaceMesh degenerate = tetra;
  degenerate.vertices[3] = {0.5, 0.5, 0};
  EXPECT_NE (defect_of (degenerate).find ("degenerate facet 3 (zero area)"),
             std::string::npos);

  SurfaceMesh repeated = tetra;
  repeated.facets[0]   = {0, 0, 1};
  EXPECT_NE (defect_of (repeated).find ("repeats a node"), std::string::npos);

  SurfaceMesh unused = tetra;
  unused.vertices.push_back ({5, 5, 5});
  EXPECT_NE (defect_of (unused).find ("node 4 belongs to no facet"),
             std::string::npos);

  SurfaceMesh out_of_range = tetra;
  out_of_range.facets[0]   = {0, 2, 9};
  EXPECT_NE (defect_of (out_of_range).find ("refers to node 9"),
             std::string::npos);
}

namespace
{
  std::string
  write_off (const SurfaceMesh &mesh, const std::string &name)
  {
    const std::string path = testing::TempDir () + name;
    std::ofstream     out (path);
    out.precision (17);
    out << "OFF\n"
        << mesh.vertices.size () << ' ' << mesh.facets.size () << " 0\n";
    for (const auto &v : mesh.vertices)
      out << v[0] << ' ' << v[1] << ' ' << v[2] << '\n';
    for (const auto &f : mesh.facets)
      out << "3 " << f[0] << ' ' << f[1] << ' ' << f[2] << '\n';
    return path;
  }

  std::string
  read_error (const std::string &path)
  {
    try
      {
        read_surface_mesh (path);
      }
    catch (const InputError &e)
      {
        return e.what ();
      }
    return "(read)";
  }
} // namespace

TEST (MeshIo, ReadsAnOffFileAndRefusesBrokenOnes)
{
  const SurfaceMesh mesh =
    read_surface_mesh (std::string (CELLO_TEST_DATA) + "/tetrahedron.off");
  EXPECT_EQ (mesh.vertices.size (), 4u);
  EXPECT_NEAR (mesh.volume (), 1.0 / 6.0, 1e-15);

  EXPECT_NE (read_error (std::string (CELLO_TEST_DATA) +
                         "/open_tetrahedron.off")
               .find ("open surface"),
             std::string::npos);
  EXPECT_NE (read_error ("/nonexistent.off").find ("cannot open mesh file"),
             std::string::npos);
  const std::string garbage = testing::TempDir () + "garbage.off";
  std::ofstream (garbage) << "OFF\n4 4 0\n0 0 zero\n";
  EXPECT_NE (read_error (garbage).find ("cannot read mesh"), std::string::npos);
}

TEST (MeshIo, RefusesSelfIntersectingAndDisconnectedSurfaces)
{
  // Push the north pole of a sphere through the south side: a closed,
  // manifold, positively oriented surface whose facets cross.
  SurfaceMesh spike = make_icosphere (1, 1.0);
  std::size_t north = 0;
  for (std::size_t i = 0; i < spike.vertices.size (); ++i)
    if (spike.vertices[i][2] > spike.vertices[north][2])
      north = i;
  spike.vertices[north] = Vec3 (0, 0, -1.6);
  EXPECT_NE (read_error (write_off (spike, "spike.off"))
               .find ("self-intersecting surface"),
             std::string::npos)
    << read_error (write_off (spike, "spike.off"));

  // Two separate spheres in one file.
  SurfaceMesh two = make_icosahedron (1.0);
  const auto  n   = static_cast<unsigned int> (two.vertices.size ());
  for (const auto &v : make_icosahedron (1.0).vertices)
    two.vertices.push_back (v + Vec3 (5, 0, 0));
  for (const auto &f : make_icosahedron (1.0).facets)
    two.facets.push_back ({f[0] + n, f[1] + n, f[2] + n});
  EXPECT_NE (read_error (write_off (two, "two.off"))
               .find ("more than one connected surface"),
             std::string::npos);

  EXPECT_EQ (read_error (write_off (make_icosphere (2, 3.0), "good.off")),
             "(read)");
}
