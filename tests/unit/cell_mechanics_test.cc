// Properties of the cell object: shape memory, incompressibility,
// substrate and fixed nodes (issue: the physical cell object).
#include <cello/cells/local_frame.h>
#include <cello/effects/interface.h>
#include <cello/geometry/node_rings.h>
#include <cello/geometry/node_sets.h>
#include <cello/scenes/scene.h>
#include <cello/scenes/simulator.h>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "test_files.h"

#include <cmath>
#include <fstream>
#include <random>

using namespace cello;
using cello::testing_support::make_effect;
using cello::testing_support::write_temporary;

namespace
{
  // An irregular closed surface: an icosphere with random radial bumps,
  // so that no symmetry hides an error.
  SurfaceMesh
  bumpy_sphere (const unsigned int level,
                const double       radius,
                const unsigned int seed)
  {
    SurfaceMesh  mesh = make_icosphere (level, radius);
    std::mt19937 random (seed);
    std::uniform_real_distribution<double> bump (0.85, 1.15);
    for (auto &v : mesh.vertices)
      v *= bump (random);
    mesh.validate ("bumpy sphere");
    return mesh;
  }

  Population
  population_of (const SurfaceMesh &mesh, const unsigned int n_cells = 1)
  {
    Population p;
    p.type_names     = {"A"};
    const auto shape = p.add_shape (mesh);
    for (unsigned int c = 0; c < n_cells; ++c)
      p.add_cell (shape, Vec3 (30.0 * c, 0, 0), 0, 1e-7);
    return p;
  }

  void
  perturb (Population &p, const double amplitude, const unsigned int seed)
  {
    std::mt19937                           random (seed);
    std::uniform_real_distribution<double> u (-amplitude, amplitude);
    for (auto &x : p.positions)
      x += Vec3 (u (random), u (random), u (random));
  }

  std::vector<Vec3>
  forces_of (Effect &effect, Population &p)
  {
    for (auto &f : p.forces)
      f.setZero ();
    effect.add_forces (p, StepContext ());
    return p.forces;
  }

  Eigen::Matrix3d
  random_rotation (const unsigned int seed)
  {
    std::mt19937                     random (seed);
    std::normal_distribution<double> n;
    Eigen::Quaterniond q (n (random), n (random), n (random), n (random));
    return q.normalized ().toRotationMatrix ();
  }

} // namespace

TEST (NodeRings, RingsAreClosedOrderedAndOutward)
{
  const SurfaceMesh mesh  = bumpy_sphere (2, 5.0, 1);
  const NodeRings   rings = compute_node_rings (mesh);
  const NodeRings   ico   = compute_node_rings (make_icosahedron (1.0));
  for (unsigned int i = 0; i < 12; ++i)
    EXPECT_EQ (ico.size (i), 5u);
  for (unsigned int i = 0; i < mesh.vertices.size (); ++i)
    {
      const LocalFrame frame = local_frame (mesh.vertices.data (),
                                            &rings.neighbours[rings.offset[i]],
                                            rings.size (i));
      // The ring normal points away from the centre of a star-shaped body.
      EXPECT_GT (frame.n.dot (mesh.vertices[i]), 0) << "node " << i;
      EXPECT_NEAR (frame.t.dot (frame.n), 0, 1e-14);
      EXPECT_NEAR (frame.b.norm (), 1, 1e-14);
    }
}

TEST (ShapeMemory, ForceIsZeroAtTheRestShape)
{
  for (const char *form : {"paper", "reaction to neighbours", "energy"})
    {
      Population p = population_of (bumpy_sphere (2, 5.0, 2), 2);
      auto       effect =
        make_effect ("shape memory", {{"Stiffness", "7"}, {"Form", form}});
      effect->initialize (p);
      for (const auto &f : forces_of (*effect, p))
        EXPECT_LT (f.norm (), 1e-12 * 7 * 5) << form;
    }
}

TEST (ShapeMemory, ForcesAreInvariantUnderRigidMotions)
{
  for (const char *form : {"paper", "reaction to neighbours", "energy"})
    {
      Population p      = population_of (bumpy_sphere (2, 5.0, 3));
      auto       effect = make_effect ("shape memory", {{"Form", form}});
      effect->initialize (p);
      perturb (p, 0.8, 4);
      const auto before = forces_of (*effect, p);
      double     scale  = 0;
      for (const auto &f : before)
        scale = std::max (scale, f.norm ());
      ASSERT_GT (scale, 1.0);
      for (unsigned int trial = 0; trial < 5; ++trial)
        {
          Population            moved = p;
          const Eigen::Matrix3d Q     = random_rotation (10 + trial);
          const Vec3            shift (100.0 * trial, -37.5, 12.25);
          for (auto &x : moved.positions)
            x = Q * x + shift;
          const auto after = forces_of (*effect, moved);
          for (std::size_t i = 0; i < after.size (); ++i)
            EXPECT_LT ((after[i] - Q * before[i]).norm (), 1e-12 * scale)
              << form << ", node " << i;
        }
    }
}

TEST (ShapeMemory, NetForceAndTorqueVanishExactlyWhereTheFormSaysSo)
{
  struct Expected
  {
    const char *form;
    bool        zero_force, zero_torque;
  };
  for (const Expected e : {Expected{"paper", false, false},
                           Expected{"reaction to neighbours", true, false},
                           Expected{"energy", true, true}})
    {
      Population p      = population_of (bumpy_sphere (2, 5.0, 5));
      auto       effect = make_effect ("shape memory", {{"Form", e.form}});
      effect->initialize (p);
      perturb (p, 1.0, 6);
      const auto f      = forces_of (*effect, p);
      const Vec3 centre = p.centroid (0);
      Vec3       force = Vec3::Zero (), torque = Vec3::Zero ();
      double     sum = 0, moment = 0;
      for (std::size_t i = 0; i < f.size (); ++i)
        {
          force += f[i];
          torque += (p.positions[i] - centre).cross (f[i]);
          sum += f[i].norm ();
          moment += (p.positions[i] - centre).norm () * f[i].norm ();
        }
      if (e.zero_force)
        {
          EXPECT_LT (force.norm (), 1e-13 * sum) << e.form;
        }
      else
        {
          EXPECT_GT (force.norm (), 1e-3 * sum) << e.form;
        }
      if (e.zero_torque)
        {
          EXPECT_LT (torque.norm (), 1e-13 * moment) << e.form;
        }
      else
        {
          EXPECT_GT (torque.norm (), 1e-4 * moment) << e.form;
        }
      const Observables o = report_of (*effect, p);
      EXPECT_NEAR (o.at (0).second, force.norm (), 1e-9 * sum);
      EXPECT_NEAR (o.at (1).second, torque.norm (), 1e-9 * moment);
    }
}

TEST (ShapeMemory, EnergyFormIsTheGradientOfTheShapeMemoryEnergy)
{
  const double k = 3.0;
  Population   p = population_of (bumpy_sphere (1, 5.0, 11));
  auto         effect =
    make_effect ("shape memory", {{"Form", "energy"}, {"Stiffness", "3"}});
  effect->initialize (p);
  const NodeRings   rings = compute_node_rings (p.shapes[0]);
  std::vector<Vec3> rest (p.n_nodes ());
  for (unsigned int i = 0; i < p.n_nodes (); ++i)
    rest[i] = local_frame (p.shapes[0].vertices.data (),
                           &rings.neighbours[rings.offset[i]],
                           rings.size (i))
                .coordinates (p.shapes[0].vertices[i]);
  perturb (p, 0.7, 12);
  const auto energy = [&] (const std::vector<Vec3> &x) {
    double e = 0;
    for (unsigned int i = 0; i < x.size (); ++i)
      e += 0.5 * k *
           (x[i] - local_frame (x.data (),
                                &rings.neighbours[rings.offset[i]],
                                rings.size (i))
                     .point (rest[i]))
             .squaredNorm ();
    return e;
  };
  const auto   f     = forces_of (*effect, p);
  const double h     = 1e-6;
  double       worst = 0, scale = 0;
  for (unsigned int j = 0; j < p.n_nodes (); ++j)
    for (unsigned int d = 0; d < 3; ++d)
      {
        auto plus = p.positions, minus = p.positions;
        plus[j][d] += h;
        minus[j][d] -= h;
        const double derivative = (energy (plus) - energy (minus)) / (2 * h);
        worst = std::max (worst, std::abs (f[j][d] + derivative));
        scale = std::max (scale, std::abs (derivative));
      }
  EXPECT_LT (worst, 1e-6 * scale);
}

TEST (Incompressibility,
      ProjectionRestoresTheVolumeToRoundOffAndKeepsTheCentroid)
{
  Population p      = population_of (bumpy_sphere (2, 5.0, 7));
  auto       effect = make_effect ("incompressibility", {});
  effect->initialize (p);
  const double V0 = p.volume (0);
  const Vec3   c0 = p.centroid (0);
  perturb (p, 0.5, 8);
  for (auto &x : p.positions)
    x *= 1.05; // 16 % too large
  const Vec3 c_before = p.centroid (0);
  EXPECT_GT (effect->impose (p, StepContext ()), 0.1);
  EXPECT_LT (std::abs (p.volume (0) - V0) / V0, 1e-14);
  // Σ_i ∇_i V = 0 and equal masses: the projection does not move the centroid.
  EXPECT_LT ((p.centroid (0) - c_before).norm (), 1e-12 * 5);
  EXPECT_LT (effect->impose (p, StepContext ()), 1e-14);
  (void)c0;
}

TEST (Incompressibility, FixedNodesDoNotMoveInTheProjection)
{
  Population p = population_of (bumpy_sphere (1, 5.0, 9));
  auto fixed  = make_effect ("fixed nodes", {{"Node set", "lowest 5 along z"}});
  auto volume = make_effect ("incompressibility", {});
  fixed->initialize (p);
  volume->initialize (p);
  const auto basal = select_nodes (p.positions, "lowest 5 along z");
  const auto held  = p.positions;
  for (auto &x : p.positions)
    x *= 0.9;
  for (const unsigned int i : basal)
    p.positions[i] = held[i];
  volume->impose (p, StepContext ());
  for (const unsigned int i : basal)
    EXPECT_EQ (p.positions[i], held[i]);
}

TEST (CellObject, VolumeStaysExactUnderLoadOver10000Steps)
{
  const auto path =
    write_temporary ("loaded.prm",
                     "subsection Scene\n"
                     "  set Effects = shape memory, incompressibility, "
                     "substrate, fixed nodes, gravity\n"
                     "  set Time step = 2e-5\n"
                     "  set End time = 0.2\n"
                     "end\n"
                     "subsection Cells\n"
                     "  set Mesh = icosphere 2\n"
                     "  set Height = 5\n"
                     "end\n"
                     "subsection Gravity\n"
                     "  set Acceleration = 0, 0, -1e8\n"
                     "end\n"
                     "subsection Medium\n"
                     "  set Drag coefficient = 0.002\n"
                     "end\n");
  std::vector<std::string> notes;
  Scene                    scene = Scene::load (path, {}, notes);
  RunOptions               options;
  options.output_directory = testing::TempDir () + "loaded-output";
  Simulator    simulator (scene, options);
  const double V0    = scene.population.volume (0);
  const double z0    = scene.population.centroid (0)[2];
  double       worst = 0;
  StepContext  context;
  context.dt = scene.settings.time.time_step;
  for (context.step = 1; context.step <= 10000; ++context.step)
    {
      simulator.step_cells (context);
      worst =
        std::max (worst, std::abs (scene.population.volume (0) - V0) / V0);
      context.time += context.dt;
    }
  EXPECT_LT (worst, 1e-12);
  // The load did squash the cell: the centroid came down.
  EXPECT_LT (scene.population.centroid (0)[2], z0 - 0.05);
  for (const auto &x : scene.population.positions)
    EXPECT_GE (x[2], -1e-12);
}

TEST (CellObject, AFreeCellReturnsToItsRestShapeWithoutDrifting)
{
  const auto path =
    write_temporary ("release.prm",
                     "subsection Scene\n"
                     "  set Effects = shape memory, incompressibility\n"
                     "  set Time step = 2e-5\n"
                     "  set End time = 1\n"
                     "end\n"
                     "subsection Cells\n"
                     "  set Mesh = icosphere 2\n"
                     "  set Height = 20\n"
                     "end\n"
                     "subsection Medium\n"
                     "  set Drag coefficient = 0.002\n"
                     "end\n");
  std::vector<std::string> notes;
  Scene                    scene = Scene::load (path, {}, notes);
  RunOptions               options;
  options.output_directory = testing::TempDir () + "release-output";
  Simulator   simulator (scene, options);
  Population &p    = scene.population;
  const auto  rest = p.positions;
  const Vec3  c0   = p.centroid (0);
  // Squash by 25 % along z and widen to keep the volume roughly.
  for (auto &x : p.positions)
    {
      const Vec3 d = x - c0;
      x            = c0 + Vec3 (d[0] * 1.15, d[1] * 1.15, d[2] * 0.75);
    }
  double initial = 0;
  for (std::size_t i = 0; i < rest.size (); ++i)
    initial = std::max (initial, (p.positions[i] - rest[i]).norm ());
  ASSERT_GT (initial, 1.0);
  StepContext context;
  context.dt = scene.settings.time.time_step;
  for (context.step = 1; context.step <= 20000; ++context.step)
    simulator.step_cells (context);
  double error = 0;
  for (std::size_t i = 0; i < rest.size (); ++i)
    error = std::max (error, (p.positions[i] - rest[i]).norm ());
  EXPECT_LT (error, 0.01 * 10.0) << "largest node distance from rest, µm";
  EXPECT_LT ((p.centroid (0) - c0).norm (), 1e-9);
}

TEST (ShapeMemory, FourCellKernelAgreesWithTheOneCellKernel)
{
  // Six cells: one block of four through the SIMD kernel, two alone.
  const SurfaceMesh mesh = bumpy_sphere (2, 5.0, 21);
  for (const char *form : {"paper", "reaction to neighbours", "energy"})
    {
      Population p      = population_of (mesh, 6);
      auto       effect = make_effect ("shape memory", {{"Form", form}});
      effect->initialize (p);
      perturb (p, 0.6, 22);
      const auto together = forces_of (*effect, p);
      for (unsigned int c = 0; c < 6; ++c)
        {
          Population alone = population_of (mesh, 1);
          auto       one   = make_effect ("shape memory", {{"Form", form}});
          one->initialize (alone);
          for (unsigned int i = 0; i < alone.n_nodes (); ++i)
            alone.positions[i] = p.positions[p.first_node[c] + i];
          const auto separate = forces_of (*one, alone);
          double     scale    = 0;
          for (const auto &v : separate)
            scale = std::max (scale, v.norm ());
          for (unsigned int i = 0; i < alone.n_nodes (); ++i)
            EXPECT_LT ((together[p.first_node[c] + i] - separate[i]).norm (),
                       1e-12 * scale)
              << form << ", cell " << c << ", node " << i;
        }
    }
}
