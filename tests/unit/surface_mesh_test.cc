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
  EXPECT_NE (read_error (garbage).find (
               "garbage.off:3: 'zero' is not a finite coordinate"),
             std::string::npos);
}

// What the mesh fuzzer found (tests/fuzz/regressions/mesh), and the other
// shapes of broken file: each a located one-line InputError, never a crash.
TEST (MeshIo, BrokenFilesOfEveryFormatGiveALocatedError)
{
  const std::string dir = testing::TempDir ();
  const auto error_of = [&] (const std::string &name, const std::string &text) {
    std::ofstream (dir + name, std::ios::binary) << text;
    return read_error (dir + name);
  };
  const std::string tetra_ply_tail =
    "element face 4\nproperty list uchar int vertex_indices\nend_header\n"
    "0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 1 2 3\n3 0 3 2\n";
  const std::pair<std::string, std::string> cases[][2] = {
    {{"real_index.off",
      "OFF\n4 1 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 1 6.7e25\n"},
     {"real_index.off:7: '6.7e25' is not a whole number", ""}},
    {{"huge_count.off", "OFF\n999999999999 1 0\n"},
     {"huge_count.off:2: expected 'vertices facets [edges]'", ""}},
    {{"truncated.off", "OFF\n4 4 0\n0 0 0\n1 0 0\n"},
     {"truncated.off:4: the file ends after 2 of 4 vertices", ""}},
    {{"empty.off", ""}, {"empty.off:0: not an OFF file", ""}},
    {{"binary.obj", std::string ("v 0 0 0\n\0\x01\x02", 11)},
     {"binary.obj:2: not a text file", ""}},
    {{"far_index.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n"},
     {"far_index.obj:4: vertex index 4 is not among the 3 vertices", ""}},
    {{"property_first.ply",
      "ply\nformat ascii 1.0lement face 3\nproperty list uchar int "
      "vertex_indices\nend_header\n"},
     {"property_first.ply:3: a property before any element", ""}},
    {{"integer_z.ply",
      "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty "
      "float y\nproperty uchar z\n" +
        tetra_ply_tail},
     {"integer_z.ply:6: vertex property 'uchar z'", ""}},
    {{"short_vertex.ply",
      "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty "
      "float y\nproperty float z\nelement face 4\nproperty list uchar int "
      "vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1\n"},
     {"short_vertex.ply:12: vertex 2 has 2 values", ""}},
    {{"far_face.ply",
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty "
      "float y\nproperty float z\nelement face 1\nproperty list uchar int "
      "vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n"},
     {"far_face.ply:13: face 0 refers to node 7 of 3", ""}},
    {{"short_vertex.stl",
      "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0\n"},
     {"short_vertex.stl:5: a vertex needs three coordinates", ""}},
    {{"unclosed.stl",
      "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\n"
      "vertex 0 1 0\nendloop\n"},
     {"unclosed.stl:7: expected 'endfacet'", ""}}};
  for (const auto &c : cases)
    EXPECT_NE (error_of (c[0].first, c[0].second).find (c[1].first),
               std::string::npos)
      << c[0].first << ": " << error_of (c[0].first, c[0].second);
  // The good forms still read: OBJ with relative (negative) indices and
  // i/t/n triplets, PLY with the header cello accepts.
  std::ofstream (dir + "tetra.obj")
    << "# a tetrahedron\nv 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\n"
       "f 1/1/1 3/1/1 2/1/1\nf -4 -3 -1\nf 2//1 3//1 4//1\nf 1 4 3\n";
  EXPECT_NEAR (read_surface_mesh (dir + "tetra.obj").volume (), 1.0 / 6, 1e-15);
  std::ofstream (dir + "tetra.ply")
    << "ply\nformat ascii 1.0\ncomment cello\nelement vertex 4\nproperty "
       "float x\nproperty float y\nproperty float z\n"
    << tetra_ply_tail;
  EXPECT_NEAR (read_surface_mesh (dir + "tetra.ply").volume (), 1.0 / 6, 1e-15);
}

// One surface written as OFF, text STL (each facet with its own copies of
// its vertices) and text PLY (of doubles) reads back as
// the same mesh: the same nodes in the same order, the same facets.
TEST (MeshIo, EveryTextFormatReadsTheSameSurface)
{
  const std::string dir   = testing::TempDir ();
  const SurfaceMesh shape = make_icosphere (1, 2.0);
  const std::string off   = write_off (shape, "shape.off");
  std::ofstream     stl (dir + "shape.stl");
  stl.precision (17);
  stl << "solid shape\n";
  for (const Facet &f : shape.facets)
    {
      stl << "  facet normal 0 0 0\n    outer loop\n";
      for (const unsigned int v : f)
        stl << "      vertex " << shape.vertices[v][0] << " "
            << shape.vertices[v][1] << " " << shape.vertices[v][2] << "\n";
      stl << "    endloop\n  endfacet\n";
    }
  stl << "endsolid shape\n";
  stl.close ();
  std::ofstream ply (dir + "shape.ply");
  ply.precision (17);
  ply << "ply\nformat ascii 1.0\nelement vertex " << shape.vertices.size ()
      << "\nproperty double x\nproperty double y\nproperty double z\n"
         "element face "
      << shape.facets.size ()
      << "\nproperty list uchar int vertex_indices\nend_header\n";
  for (const Vec3 &x : shape.vertices)
    ply << x[0] << " " << x[1] << " " << x[2] << "\n";
  for (const Facet &f : shape.facets)
    ply << "3 " << f[0] << " " << f[1] << " " << f[2] << "\n";
  ply.close ();
  const SurfaceMesh from_off = read_surface_mesh (off);
  for (const std::string name : {"shape.stl", "shape.ply"})
    {
      const SurfaceMesh m = read_surface_mesh (dir + name);
      ASSERT_EQ (m.vertices.size (), from_off.vertices.size ()) << name;
      ASSERT_EQ (m.facets.size (), from_off.facets.size ()) << name;
      EXPECT_NEAR (m.volume (), from_off.volume (), 1e-12) << name;
      // STL's vertices come in the order the facets first name them.
      if (std::string (name) == "shape.ply")
        for (std::size_t i = 0; i < m.vertices.size (); ++i)
          EXPECT_EQ (m.vertices[i], from_off.vertices[i]) << name;
    }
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
