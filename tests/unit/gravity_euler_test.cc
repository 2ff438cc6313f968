// Gravity with the semi-implicit Euler integrator against exact solutions.
#include <cello/effects/interface.h>
#include <cello/integrators/interface.h>

#include <gtest/gtest.h>

#include <cmath>

using namespace cello;

namespace
{
  std::unique_ptr<Effect>
  gravity (const std::string &g)
  {
    ParameterValues values;
    values.set ("Acceleration", g, {});
    return EffectRegistry::instance ().get ("gravity", "").create (values);
  }

  std::unique_ptr<Integrator>
  euler ()
  {
    return IntegratorRegistry::instance ()
      .get ("semi-implicit Euler", "")
      .create (ParameterValues ());
  }

  Population
  one_cell ()
  {
    Population p;
    p.add_cell (p.add_shape (make_icosahedron (1.0)), Vec3 (0, 0, 10), 0, 2e-7);
    return p;
  }

  // Falls for time T with step dt; returns the error in z against the
  // continuous solution z0 + v*(t − (1 − e^{−bt})/b).
  double
  fall_error (const double dt, const double T)
  {
    Population   p          = one_cell ();
    auto         g          = gravity ("0, 0, -10");
    auto         integrator = euler ();
    const double drag = 1e-6, b = drag / 2e-7, v_terminal = -10 / b;
    const double z0 = p.positions[0][2];
    StepContext  context;
    context.dt   = dt;
    const auto n = static_cast<unsigned int> (std::lround (T / dt));
    for (unsigned int s = 0; s < n; ++s)
      {
        for (auto &f : p.forces)
          f.setZero ();
        g->add_forces (p, context);
        integrator->advance (p, dt, drag);
      }
    const double exact = z0 + v_terminal * (T - (1 - std::exp (-b * T)) / b);
    return std::abs (p.positions[0][2] - exact);
  }
} // namespace

TEST (Gravity, AddsMassTimesAccelerationToEveryNode)
{
  Population p = one_cell ();
  p.masses[3]  = 5e-7;
  gravity ("1, -2, 3")->add_forces (p, StepContext ());
  for (unsigned int i = 0; i < p.n_nodes (); ++i)
    EXPECT_EQ (p.forces[i], p.masses[i] * Vec3 (1, -2, 3));
  EXPECT_EQ (gravity ("0, 0, 1")->stiffness (p), 0.0);
}

TEST (SemiImplicitEuler, TerminalVelocityIsAnExactFixedPoint)
{
  Population   p          = one_cell ();
  auto         g          = gravity ("0, 0, -9.81e6");
  auto         integrator = euler ();
  const double drag = 0.01, v_terminal = -2e-7 * 9.81e6 / drag;
  for (auto &v : p.velocities)
    v = Vec3 (0, 0, v_terminal);
  const Vec3 shape_before = p.positions[5] - p.positions[0];
  for (int s = 0; s < 100; ++s)
    {
      for (auto &f : p.forces)
        f.setZero ();
      g->add_forces (p, StepContext ());
      integrator->advance (p, 1e-5, drag);
    }
  for (const auto &v : p.velocities)
    EXPECT_NEAR (v[2], v_terminal, 1e-12 * std::abs (v_terminal));
  // A uniform field moves the cell rigidly.
  EXPECT_LT ((p.positions[5] - p.positions[0] - shape_before).norm (), 1e-12);
}

TEST (SemiImplicitEuler, ConvergesAtFirstOrderToTheContinuousFall)
{
  const double T        = 1.0;
  double       previous = fall_error (T / 50, T);
  for (const double dt : {T / 100, T / 200, T / 400})
    {
      const double error = fall_error (dt, T);
      const double order = std::log2 (previous / error);
      EXPECT_NEAR (order, 1.0, 0.1) << "dt = " << dt;
      previous = error;
    }
}

TEST (SemiImplicitEuler, StabilityLimitSeparatesBoundedFromGrowingSprings)
{
  // One node on a spring of stiffness k to the origin: m ẍ = −k x − γ ẋ.
  const double k = 4.0, m = 1e-2;
  auto         integrator = euler ();
  for (const double drag : {0.0, 0.05})
    {
      const double limit = integrator->stable_time_step (k, m, drag);
      if (drag == 0)
        {
          EXPECT_NEAR (limit, 2 * std::sqrt (m / k), 1e-15);
        }
      const auto amplitude_after = [&] (const double dt) {
        Population p;
        p.positions    = {Vec3 (1, 0, 0)};
        p.velocities   = {Vec3::Zero ()};
        p.forces       = {Vec3::Zero ()};
        p.masses       = {m};
        double largest = 0;
        for (int s = 0; s < 2000; ++s)
          {
            p.forces[0] = -k * p.positions[0];
            integrator->advance (p, dt, drag);
            largest = std::max (largest, p.positions[0].norm ());
          }
        return largest;
      };
      EXPECT_LT (amplitude_after (0.98 * limit), 50.0) << "drag " << drag;
      EXPECT_GT (amplitude_after (1.02 * limit), 1e3) << "drag " << drag;
    }
}
