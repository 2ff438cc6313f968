// Orders of accuracy and stability limits of the integrators on one node
// tied by a spring to the origin: m ẍ = −k x − γ ẋ (or γ ẋ = −k x).
#include <cello/integrators/interface.h>

#include <gtest/gtest.h>

#include <cmath>

using namespace cello;

namespace
{
  std::unique_ptr<Integrator>
  make (const std::string &name)
  {
    return IntegratorRegistry::instance ().get (name, "").create (
      ParameterValues ());
  }

  Population
  one_node (const double mass)
  {
    Population p;
    p.positions  = {Vec3 (1, 0, 0)};
    p.velocities = {Vec3::Zero ()};
    p.forces     = {Vec3::Zero ()};
    p.masses     = {mass};
    return p;
  }

  // Runs to time T; returns x(T), and the largest |x| on the way.
  std::pair<double, double>
  run (const std::string &name,
       const double       k,
       const double       m,
       const double       drag,
       const double       dt,
       const double       T)
  {
    auto       integrator = make (name);
    Population p          = one_node (m);
    double     largest    = 0;
    const auto steps      = static_cast<long> (std::lround (T / dt));
    for (long s = 0; s < steps; ++s)
      {
        p.forces[0] = -k * p.positions[0];
        integrator->advance (p, dt, drag);
        largest = std::max (largest, p.positions[0].norm ());
      }
    return {p.positions[0][0], largest};
  }

  // Exact x(t) of the underdamped oscillator from x = 1, v = 0.
  double
  damped_oscillator (const double k,
                     const double m,
                     const double drag,
                     const double t)
  {
    const double beta = drag / (2 * m), omega = std::sqrt (k / m - beta * beta);
    return std::exp (-beta * t) *
           (std::cos (omega * t) + beta / omega * std::sin (omega * t));
  }

  double
  observed_order (const std::string &name,
                  const double       k,
                  const double       m,
                  const double       drag,
                  const double       T,
                  double (*exact) (double, double, double, double))
  {
    const double e1 = std::abs (run (name, k, m, drag, T / 400, T).first -
                                exact (k, m, drag, T));
    const double e2 = std::abs (run (name, k, m, drag, T / 800, T).first -
                                exact (k, m, drag, T));
    return std::log2 (e1 / e2);
  }

  double
  relaxation (const double k, const double, const double drag, const double t)
  {
    return std::exp (-k / drag * t);
  }
} // namespace

TEST (Integrators, VelocityVerletIsSecondOrderSemiImplicitEulerFirst)
{
  const double k = 4, m = 1, drag = 0.3, T = 5;
  EXPECT_NEAR (
    observed_order ("velocity Verlet", k, m, drag, T, damped_oscillator),
    2.0,
    0.15);
  EXPECT_NEAR (
    observed_order ("semi-implicit Euler", k, m, drag, T, damped_oscillator),
    1.0,
    0.15);
}

TEST (Integrators, OverdampedIsFirstOrderInTheRelaxation)
{
  EXPECT_NEAR (observed_order ("overdamped", 3, 1, 2, 2, relaxation), 1.0, 0.1);
}

TEST (Integrators, VerletKeepsTheUndampedEnergyBounded)
{
  const auto [x, largest] = run ("velocity Verlet", 4, 1, 0, 0.05, 1000);
  EXPECT_LT (largest, 1.01);
  EXPECT_GT (largest, 0.99);
  (void)x;
}

TEST (Integrators, StabilityLimitsSeparateBoundedFromGrowingRuns)
{
  const double k = 4, m = 1e-2;
  for (const char *name :
       {"velocity Verlet", "semi-implicit Euler", "overdamped"})
    for (const double drag : {0.0, 0.05})
      {
        if (make (name)->needs_drag () && drag == 0)
          continue;
        const double limit = make (name)->stable_time_step (k, m, drag);
        ASSERT_TRUE (std::isfinite (limit)) << name;
        EXPECT_LT (run (name, k, m, drag, 0.98 * limit, 3000 * limit).second,
                   60.0)
          << name << ", drag " << drag;
        // Verlet's drag-free limit is conservative when there is drag.
        if (std::string (name) == "velocity Verlet" && drag > 0)
          continue;
        EXPECT_GT (run (name, k, m, drag, 1.02 * limit, 3000 * limit).second,
                   1e3)
          << name << ", drag " << drag;
      }
}
