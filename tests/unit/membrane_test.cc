// The membrane effects against exact results: forces as the gradient of
// the energy, rigid-motion invariance, the small-strain moduli of a flat
// patch, the inflation curve of a pressurised sphere, the bending energy of
// a sphere (8πκ) and of a cylinder, and the exact surface-area constraint.
#include <cello/cells/membrane_bending_kernel.h>
#include <cello/cells/membrane_shear_kernel.h>
#include <cello/effects/interface.h>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <memory>
#include <random>

using namespace cello;

namespace
{
  SurfaceMesh
  ellipsoid (const unsigned int level, const Vec3 &axes)
  {
    SurfaceMesh m = make_icosphere (level, 1.0);
    for (Vec3 &v : m.vertices)
      v = v.cwiseProduct (axes);
    return m;
  }

  std::vector<Vec3>
  jiggled (std::vector<Vec3> x, const double amplitude, const unsigned seed)
  {
    std::mt19937                           rng (seed);
    std::uniform_real_distribution<double> u (-amplitude, amplitude);
    for (Vec3 &p : x)
      p += Vec3 (u (rng), u (rng), u (rng));
    return x;
  }

  // Energy and forces of one law on positions x.
  using EnergyAndForces =
    std::function<double (const std::vector<Vec3> &, std::vector<Vec3> &)>;

  // Forces against central differences of the energy, at every coordinate.
  double
  largest_gradient_error (const std::vector<Vec3> &x,
                          const EnergyAndForces   &law)
  {
    std::vector<Vec3> f (x.size (), Vec3::Zero ()), scratch (x.size ());
    law (x, f);
    double largest_force = 0;
    for (const Vec3 &v : f)
      largest_force = std::max (largest_force, v.norm ());
    double            worst = 0;
    std::vector<Vec3> y     = x;
    const double      h     = 1e-6;
    for (std::size_t i = 0; i < x.size (); ++i)
      for (int d = 0; d < 3; ++d)
        {
          y[i][d] = x[i][d] + h;
          scratch.assign (x.size (), Vec3::Zero ());
          const double up = law (y, scratch);
          y[i][d]         = x[i][d] - h;
          scratch.assign (x.size (), Vec3::Zero ());
          const double down = law (y, scratch);
          y[i][d]           = x[i][d];
          worst = std::max (worst, std::abs (-(up - down) / (2 * h) - f[i][d]));
        }
    return worst / largest_force;
  }

  EnergyAndForces
  shear (const SurfaceMesh &rest, const MembraneShearLaw &law)
  {
    auto triangles =
      std::make_shared<RestTriangles> (make_rest_triangles (rest));
    return [&rest, law, triangles] (const std::vector<Vec3> &x,
                                    std::vector<Vec3>       &f) {
      return add_membrane_shear_forces (x.data (),
                                        rest.facets,
                                        *triangles,
                                        law,
                                        f.data ());
    };
  }

  EnergyAndForces
  bending (const SurfaceMesh &mesh, const double kappa, std::vector<double> c0)
  {
    auto hinges = std::make_shared<BendingHinges> (make_bending_hinges (mesh));
    auto state  = std::make_shared<CurvatureState> ();
    return [&mesh, kappa, c0, hinges, state] (const std::vector<Vec3> &x,
                                              std::vector<Vec3>       &f) {
      return add_membrane_bending_forces (x.data (),
                                          unsigned (x.size ()),
                                          mesh.facets,
                                          *hinges,
                                          kappa,
                                          c0,
                                          *state,
                                          f.data ());
    };
  }

  const MembraneShearLaw skalak{MembraneLaw::skalak, 2.5, 3.0};
  const MembraneShearLaw neo_hookean{MembraneLaw::neo_hookean, 2.5, 0};

  // A flat square [0, L]² cut into n × n squares, each into two facets.
  SurfaceMesh
  flat_patch (const unsigned int n, const double L)
  {
    SurfaceMesh m;
    for (unsigned int j = 0; j <= n; ++j)
      for (unsigned int i = 0; i <= n; ++i)
        m.vertices.emplace_back (L * i / n, L * j / n, 0);
    const auto at = [n] (unsigned i, unsigned j) {
      return j * (n + 1) + i;
    };
    for (unsigned int j = 0; j < n; ++j)
      for (unsigned int i = 0; i < n; ++i)
        {
          m.facets.push_back ({at (i, j), at (i + 1, j), at (i + 1, j + 1)});
          m.facets.push_back ({at (i, j), at (i + 1, j + 1), at (i, j + 1)});
        }
    return m;
  }

  // An open cylinder of radius R and length L along z, n_around × n_along
  // quadrilaterals, each cut into two facets, outward normals.
  SurfaceMesh
  cylinder (const unsigned int n_around,
            const unsigned int n_along,
            const double       R,
            const double       L)
  {
    SurfaceMesh m;
    for (unsigned int j = 0; j <= n_along; ++j)
      for (unsigned int i = 0; i < n_around; ++i)
        {
          // Every other ring turned by half a step: near-equilateral facets.
          const double phi = 2 * M_PI * (i + 0.5 * (j % 2)) / n_around;
          m.vertices.emplace_back (R * std::cos (phi),
                                   R * std::sin (phi),
                                   L * j / n_along);
        }
    const auto at = [n_around] (unsigned i, unsigned j) {
      return j * n_around + i % n_around;
    };
    for (unsigned int j = 0; j < n_along; ++j)
      for (unsigned int i = 0; i < n_around; ++i)
        {
          m.facets.push_back ({at (i, j), at (i + 1, j), at (i + 1, j + 1)});
          m.facets.push_back ({at (i, j), at (i + 1, j + 1), at (i, j + 1)});
        }
    return m;
  }
} // namespace


TEST (MembraneShear, ForcesAreTheGradientOfTheEnergy)
{
  const SurfaceMesh rest = ellipsoid (2, Vec3 (4, 3, 2));
  // A large deformation: stretched along x by 60 %, and jiggled.
  std::vector<Vec3> x = rest.vertices;
  for (Vec3 &p : x)
    p[0] *= 1.6;
  x = jiggled (x, 0.2, 1);
  EXPECT_LT (largest_gradient_error (x, shear (rest, skalak)), 1e-6);
  EXPECT_LT (largest_gradient_error (x, shear (rest, neo_hookean)), 1e-6);
}

TEST (MembraneShear, RigidMotionsCostNothingAndForcesHaveNoNetForceOrTorque)
{
  const SurfaceMesh     rest = ellipsoid (2, Vec3 (4, 3, 2));
  const Eigen::Matrix3d R =
    Eigen::AngleAxisd (0.7, Vec3 (1, 2, 3).normalized ()).toRotationMatrix ();
  std::vector<Vec3> moved    = rest.vertices,
                    deformed = jiggled (rest.vertices, 0.3, 2);
  for (Vec3 &p : moved)
    p = R * p + Vec3 (5, -2, 7);
  for (const auto &law : {skalak, neo_hookean})
    {
      std::vector<Vec3> f (rest.vertices.size (), Vec3::Zero ());
      EXPECT_LT (std::abs (shear (rest, law) (moved, f)), 1e-12);
      for (const Vec3 &v : f)
        EXPECT_LT (v.norm (), 1e-11);
      f.assign (f.size (), Vec3::Zero ());
      shear (rest, law) (deformed, f);
      Vec3   net = Vec3::Zero (), torque = Vec3::Zero ();
      double scale = 0;
      for (std::size_t i = 0; i < f.size (); ++i)
        {
          net += f[i];
          torque += deformed[i].cross (f[i]);
          scale += f[i].norm () * deformed[i].norm ();
        }
      EXPECT_LT (net.norm (), 1e-12 * scale);
      EXPECT_LT (torque.norm (), 1e-12 * scale);
    }
}

TEST (MembraneShear, FlatPatchHasTheShearAndAreaModuliOfItsLaw)
{
  // Affine deformations by ε = 1e-3 of flat patches at three refinements:
  // pure shear stores 2 μ ε² per area, equibiaxial stretch 2 K ε².
  const double eps = 1e-3;
  for (const auto &law : {skalak, neo_hookean})
    for (const unsigned int n : {2u, 8u, 32u})
      {
        const SurfaceMesh patch   = flat_patch (n, 10.0);
        const double      area    = 100;
        std::vector<Vec3> sheared = patch.vertices, stretched = patch.vertices;
        for (Vec3 &p : sheared)
          p = Vec3 (p[0] * (1 + eps), p[1] / (1 + eps), 0);
        for (Vec3 &p : stretched)
          p *= 1 + eps;
        std::vector<Vec3> f (patch.vertices.size (), Vec3::Zero ());
        const double      mu =
          shear (patch, law) (sheared, f) / (2 * eps * eps * area);
        const double K =
          shear (patch, law) (stretched, f) / (2 * eps * eps * area);
        EXPECT_NEAR (mu / law.shear_modulus, 1, 0.01) << n;
        EXPECT_NEAR (K / law.area_modulus (), 1, 0.01) << n;
      }
}

TEST (MembraneShear, PressurisedSphereFollowsTheInflationCurveOfItsLaw)
{
  // A sphere of radius R0 under pressure p stretches equibiaxially by λ
  // with p = W'(λ) / (R0 λ²) (the derivative of A0 W(λ) − p V(λ)). The
  // pressure of the analytic curve at λ is applied (forces p ∇V) to an
  // icosphere, relaxed to equilibrium, and its mean radius compared.
  const double      R0   = 3;
  const SurfaceMesh rest = make_icosphere (3, R0);
  const auto run = [&] (const MembraneShearLaw &law, const double lambda) {
    const double I1 = 2 * lambda * lambda - 2, I2 = std::pow (lambda, 4) - 1;
    double       W, W1, W2;
    law.evaluate (I1, I2, W, W1, W2);
    const double      dW = 4 * lambda * W1 + 4 * std::pow (lambda, 3) * W2;
    const double      p  = dW / (R0 * lambda * lambda);
    auto              E  = shear (rest, law);
    std::vector<Vec3> x  = rest.vertices, f (x.size ());
    // Gradient flow x += h f from the rest shape: h well inside the
    // stability limit of the strain-hardened state.
    const double h =
      0.02 / (law.shear_modulus * (1 + law.area_ratio) * std::pow (lambda, 4));
    double residual = 0;
    for (int it = 0; it < 40000; ++it)
      {
        f.assign (x.size (), Vec3::Zero ());
        E (x, f);
        for (const Facet &t : rest.facets)
          {
            const Vec3 a = x[t[0]], b = x[t[1]], c = x[t[2]];
            f[t[0]] += p / 6 * b.cross (c);
            f[t[1]] += p / 6 * c.cross (a);
            f[t[2]] += p / 6 * a.cross (b);
          }
        residual = 0;
        for (std::size_t i = 0; i < x.size (); ++i)
          {
            residual = std::max (residual, f[i].norm ());
            x[i] += h * f[i];
          }
        if (residual < 1e-9 * p * R0 * R0)
          break;
      }
    double radius = 0;
    for (const Vec3 &v : x)
      radius += v.norm () / x.size ();
    return radius / R0;
  };
  for (const double lambda : {1.1, 1.3})
    EXPECT_NEAR (run (neo_hookean, lambda) / lambda, 1, 0.01) << lambda;
  for (const double lambda : {1.1, 1.5, 2.0})
    EXPECT_NEAR (run (skalak, lambda) / lambda, 1, 0.01) << lambda;
}

TEST (MembraneBending, ForcesAreTheGradientOfTheEnergy)
{
  const SurfaceMesh mesh = ellipsoid (2, Vec3 (4, 3, 2));
  const auto        x    = jiggled (mesh.vertices, 0.15, 3);
  EXPECT_LT (largest_gradient_error (x, bending (mesh, 0.2, {})), 1e-6);
  const BendingHinges h = make_bending_hinges (mesh);
  EXPECT_LT (
    largest_gradient_error (x, bending (mesh, 0.2, total_curvature (mesh, h))),
    1e-6);
  // With a boundary (an open cylinder): interior nodes only.
  const SurfaceMesh tube = cylinder (12, 6, 2, 6);
  EXPECT_LT (largest_gradient_error (jiggled (tube.vertices, 0.1, 4),
                                     bending (tube, 0.2, {})),
             1e-6);
}

TEST (MembraneBending, RigidMotionsCostNothingAndRestShapeIsAtRest)
{
  const SurfaceMesh     mesh = ellipsoid (3, Vec3 (4, 3, 2));
  const BendingHinges   h    = make_bending_hinges (mesh);
  const Eigen::Matrix3d R =
    Eigen::AngleAxisd (1.1, Vec3 (-1, 2, 0.5).normalized ())
      .toRotationMatrix ();
  std::vector<Vec3> moved = mesh.vertices;
  for (Vec3 &p : moved)
    p = R * p + Vec3 (-3, 8, 1);
  std::vector<Vec3> f (moved.size (), Vec3::Zero ());
  const double      at_rest = bending (mesh, 0.2, {}) (mesh.vertices, f);
  f.assign (f.size (), Vec3::Zero ());
  EXPECT_NEAR (bending (mesh, 0.2, {}) (moved, f), at_rest, 1e-12 * at_rest);
  Vec3   net = Vec3::Zero (), torque = Vec3::Zero ();
  double scale = 0;
  for (std::size_t i = 0; i < f.size (); ++i)
    {
      net += f[i];
      torque += moved[i].cross (f[i]);
      scale += f[i].norm () * moved[i].norm ();
    }
  EXPECT_LT (net.norm (), 1e-12 * scale);
  EXPECT_LT (torque.norm (), 1e-12 * scale);
  // c0 from the rest shape: no energy and no force there.
  f.assign (f.size (), Vec3::Zero ());
  EXPECT_LT (bending (mesh, 0.2, total_curvature (mesh, h)) (mesh.vertices, f),
             1e-24);
  for (const Vec3 &v : f)
    EXPECT_LT (v.norm (), 1e-12);
}

TEST (MembraneBending, SphereEnergyConvergesTo8PiKappa)
{
  // Any radius: the energy is scale-free. Error against 8πκ on icospheres
  // of levels 1-5; the observed order in the node spacing h ∝ 2^−level.
  const double        kappa = 0.2, exact = 8 * M_PI * kappa;
  std::vector<double> error;
  for (unsigned int level = 1; level <= 5; ++level)
    {
      const SurfaceMesh mesh = make_icosphere (level, 3.7);
      std::vector<Vec3> f (mesh.vertices.size (), Vec3::Zero ());
      error.push_back (
        std::abs (bending (mesh, kappa, {}) (mesh.vertices, f) - exact) /
        exact);
    }
  for (unsigned int l = 1; l < error.size (); ++l)
    {
      const double order = std::log2 (error[l - 1] / error[l]);
      std::printf ("level %u: relative error %.3e, observed order %.2f\n",
                   l + 1,
                   error[l],
                   order);
      EXPECT_GT (order, 1.8) << "level " << l + 1;
    }
  EXPECT_LT (error.back (), 1e-3);
}

TEST (MembraneBending, CylinderEnergyDensityIsKappaOver2RSquared)
{
  // 2H = 1/R on a cylinder: κ/(2R²) per area, at the interior nodes.
  const double R = 2, kappa = 0.2, exact = kappa / (2 * R * R);
  double       previous = 1;
  for (const unsigned int n : {12u, 24u, 48u})
    {
      const SurfaceMesh   tube = cylinder (n, n, R, 2 * M_PI * R);
      const BendingHinges h    = make_bending_hinges (tube);
      CurvatureState      s;
      std::vector<Vec3>   f (tube.vertices.size (), Vec3::Zero ());
      const double        E = bending (tube, kappa, {}) (tube.vertices, f);
      compute_curvature (tube.vertices.data (),
                         unsigned (tube.vertices.size ()),
                         tube.facets,
                         h,
                         s);
      double interior_area = 0;
      for (std::size_t i = 0; i < tube.vertices.size (); ++i)
        if (!h.boundary[i])
          interior_area += s.node_area[i];
      const double error = std::abs (E / interior_area - exact) / exact;
      std::printf ("cylinder %u × %u: relative error %.3e\n", n, n, error);
      EXPECT_LT (error, previous / 3) << n;
      previous = error;
    }
  EXPECT_LT (previous, 2e-3);
}

TEST (MembraneEnergy, OverdampedRelaxationNeverIncreasesTheEnergy)
{
  // Shear and bending together from a squashed, jiggled start, x += h F.
  const SurfaceMesh rest = make_icosphere (3, 3);
  auto              E1   = shear (rest, skalak);
  auto              E2   = bending (rest, 0.2, {});
  std::vector<Vec3> x    = rest.vertices;
  for (Vec3 &p : x)
    p[2] *= 0.6;
  x = jiggled (x, 0.05, 5);
  std::vector<Vec3> f (x.size ());
  double            previous = INFINITY;
  for (int it = 0; it < 2000; ++it)
    {
      f.assign (x.size (), Vec3::Zero ());
      const double energy = E1 (x, f) + E2 (x, f);
      ASSERT_LE (energy, previous * (1 + 1e-12)) << "iteration " << it;
      previous = energy;
      for (std::size_t i = 0; i < x.size (); ++i)
        x[i] += 2e-3 * f[i];
    }
}

TEST (SurfaceArea, ConstraintMakesTheAreaExactAndPenaltyIsAGradient)
{
  Population p;
  p.add_cell (p.add_shape (ellipsoid (2, Vec3 (4, 3, 2))),
              Vec3 (1, 2, 3),
              0,
              1e-8);
  const double    A0 = p.shapes[0].area ();
  ParameterValues values;
  values.set ("Form", "constraint", {});
  values.set ("Modulus", "500", {});
  values.set ("Tolerance", "1e-14", {});
  const auto area = [&] {
    SurfaceMesh m = p.shapes[0];
    m.vertices    = p.positions;
    return m.area ();
  };
  const auto volume = [&] {
    SurfaceMesh m = p.shapes[0];
    m.vertices    = p.positions;
    return m.volume ();
  };
  const std::vector<Vec3> start = p.positions;
  StepContext             context;
  // The volume changed by the correction, plain and volume-neutral.
  double volume_change[2];
  for (const bool neutral : {false, true})
    {
      values.set ("Volume neutral", neutral ? "true" : "false", {});
      auto constraint =
        EffectRegistry::instance ().get ("surface area", "").create (values);
      p.positions = start;
      constraint->initialize (p);
      // 2 % too large and rough, far more than a step leaves.
      p.positions = jiggled (p.positions, 0.05, 6);
      for (Vec3 &x : p.positions)
        x = 1.01 * (x - Vec3 (1, 2, 3)) + Vec3 (1, 2, 3);
      EXPECT_GT (std::abs (area () - A0) / A0, 0.01);
      const double V = volume ();
      // Passes as the time loop makes them, until one finds the area met.
      int passes = 1;
      while (constraint->impose (p, context) > 1e-14 && passes < 10)
        ++passes;
      EXPECT_LE (passes, neutral ? 5 : 2) << neutral;
      EXPECT_LT (std::abs (area () - A0) / A0, 1e-14) << neutral;
      volume_change[neutral] = std::abs (volume () - V) / V;
    }
  // Plain: the volume follows the area (≈ 1.5 × its 2 %); neutral: only
  // at second order.
  EXPECT_GT (volume_change[0], 1e-2);
  EXPECT_LT (volume_change[1], 0.1 * volume_change[0]);

  // The penalty's forces against differences of K/2 (A − A0)²/A0.
  values.set ("Form", "penalty", {});
  values.set ("Volume neutral", "false", {});
  auto penalty =
    EffectRegistry::instance ().get ("surface area", "").create (values);
  p.positions = p.shapes[0].vertices;
  penalty->initialize (p);
  const std::vector<Vec3> stretched = jiggled (p.positions, 0.2, 7);
  const auto energy = [&] (const std::vector<Vec3> &x, std::vector<Vec3> &f) {
    p.positions = x;
    p.forces.assign (x.size (), Vec3::Zero ());
    penalty->add_forces (p, context);
    f              = p.forces;
    const double A = area ();
    return 0.5 * 500 * (A - A0) * (A - A0) / A0;
  };
  EXPECT_LT (largest_gradient_error (stretched, energy), 1e-6);
}

TEST (RedCell, EvansFungShapeHasTheAreaAndVolumeOfTheAverageCell)
{
  // D = 7.82 µm: about 135 µm² and 94 µm³ (Evans & Fung 1972); the
  // discrete values converge to them from below as the mesh is refined.
  double previous_area = 0, previous_volume = 0;
  for (unsigned int level = 3; level <= 5; ++level)
    {
      const SurfaceMesh cell = make_red_cell (level, 3.91);
      cell.validate ("red cell");
      EXPECT_GT (cell.area (), previous_area);
      EXPECT_GT (cell.volume (), previous_volume);
      previous_area    = cell.area ();
      previous_volume  = cell.volume ();
      double thickness = 0, diameter = 0;
      for (const Vec3 &v : cell.vertices)
        {
          thickness = std::max (thickness, 2 * v[2]);
          diameter  = std::max (diameter, 2 * std::hypot (v[0], v[1]));
        }
      EXPECT_NEAR (diameter, 7.82, 1e-9);
      EXPECT_NEAR (thickness, 2.57, 0.01); // the rim, Evans & Fung's 2.6
    }
  EXPECT_NEAR (previous_area / 135, 1, 0.015);
  EXPECT_NEAR (previous_volume / 94, 1, 0.015);
}
