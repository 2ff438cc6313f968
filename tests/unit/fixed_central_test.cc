// The analytic chemoattractant fields against the equation they solve.
#include <cello/field/disc_source.h>
#include <cello/field/interface.h>

#include <gtest/gtest.h>

#include <cmath>

using namespace cello;

namespace
{
  // D = 1000 µm²/s, λ = 0.1 /s: ℓ = 100 µm; a disc of 10 µm, Q = 3.
  const DiscSourceSteadyState steady{10, 3, 1000, 0.1};

  double
  source_density (const double r)
  {
    return r < steady.radius
             ? steady.rate / (M_PI * steady.radius * steady.radius)
             : 0;
  }

  std::unique_ptr<Field>
  fixed_central (const std::string &profile)
  {
    ParameterValues values;
    values.set ("Profile", profile, {});
    auto field =
      FieldRegistry::instance ().get ("fixed central", "").create (values);
    Chemoattractant c;
    c.centre        = Vec3 (20, -5, 0);
    c.source_radius = steady.radius;
    c.source_rate   = steady.rate;
    c.diffusion     = steady.diffusion;
    c.decay         = steady.decay;
    field->initialize (Population (), c);
    return field;
  }
} // namespace

TEST (DiscSource, ValueAndFluxAreContinuousAtTheDiscEdge)
{
  const double a = steady.radius, e = 1e-9 * a;
  EXPECT_NEAR (steady.value (a - e),
               steady.value (a + e),
               1e-9 * steady.value (a));
  EXPECT_NEAR (steady.radial_derivative (a - e),
               steady.radial_derivative (a + e),
               1e-7 * std::abs (steady.radial_derivative (a)));
}

TEST (DiscSource, DerivativeIsThatOfTheValue)
{
  for (const double r : {1.0, 5.0, 9.0, 11.0, 50.0, 300.0})
    {
      const double h  = 1e-4 * r;
      const double fd = (steady.value (r + h) - steady.value (r - h)) / (2 * h);
      EXPECT_NEAR (steady.radial_derivative (r), fd, 1e-7 * std::abs (fd)) << r;
    }
}

TEST (DiscSource, SolvesTheSteadyReactionDiffusionEquation)
{
  // D (c'' + c'/r) − λ c + s = 0, by central differences.
  for (const double r : {2.0, 7.0, 15.0, 40.0, 120.0, 400.0})
    {
      const double h = 2e-4 * r; // truncation and round-off both below 1e-7
      const double second =
        (steady.value (r + h) - 2 * steady.value (r) + steady.value (r - h)) /
        (h * h);
      const double lhs =
        steady.diffusion * (second + steady.radial_derivative (r) / r);
      const double scale = steady.decay * steady.value (r) + source_density (r);
      const double residual =
        lhs - steady.decay * steady.value (r) + source_density (r);
      EXPECT_LT (std::abs (residual), 1e-5 * scale) << r;
    }
}

TEST (DiscSource, DecayBalancesTheSourceInTheSteadyState)
{
  // ∫ λ c dA = Q over the plane (midpoint rule in r up to 30 ℓ).
  double       total = 0;
  const double dr    = 0.01;
  for (double r = 0.5 * dr; r < 3000; r += dr)
    total += steady.decay * steady.value (r) * 2 * M_PI * r * dr;
  EXPECT_NEAR (total, steady.rate, 1e-5 * steady.rate);
}

TEST (DiscSource, SmallDiscsTendToThePointSource)
{
  const double l = 100;
  for (const double a : {1.0, 0.1})
    {
      const DiscSourceSteadyState small{a, 3, 1000, 0.1};
      for (const double r : {20.0, 100.0})
        {
          const double point =
            3 / (2 * M_PI * 1000) * std::cyl_bessel_k (0, r / l);
          EXPECT_NEAR (small.value (r), point, 2 * (a / l) * (a / l) * point)
            << a << " " << r;
        }
    }
}

TEST (FixedCentral, GradientsPointToTheClumpAndMatchTheValues)
{
  const Vec3 centre (20, -5, 0);
  for (const char *profile : {"steady disc source", "constant pull", "linear"})
    {
      auto                field  = fixed_central (profile);
      std::vector<Vec3>   points = {{50, 10, 3},
                                    {-30, -40, 0},
                                    {25, -5, 7},
                                    {20, -5, 2}};
      std::vector<double> c;
      std::vector<Vec3>   g;
      field->values_and_gradients (points, c, g);
      ASSERT_EQ (c.size (), points.size ());
      for (std::size_t i = 0; i < points.size (); ++i)
        {
          Vec3 towards (centre[0] - points[i][0], centre[1] - points[i][1], 0);
          if (towards.norm () == 0)
            {
              EXPECT_EQ (g[i].norm (), 0) << profile;
              continue;
            }
          EXPECT_EQ (g[i][2], 0) << profile;
          EXPECT_GT (g[i].dot (towards),
                     0.999999 * g[i].norm () * towards.norm ())
            << profile;
          // The gradient is the derivative of the values, in the plane.
          for (int d = 0; d < 2; ++d)
            {
              const double      h       = 1e-4;
              std::vector<Vec3> shifted = {points[i], points[i]};
              shifted[0][d] += h;
              shifted[1][d] -= h;
              std::vector<double> cs;
              std::vector<Vec3>   gs;
              field->values_and_gradients (shifted, cs, gs);
              EXPECT_NEAR (g[i][d],
                           (cs[0] - cs[1]) / (2 * h),
                           1e-6 * (std::abs (g[i][d]) + 1e-9))
                << profile << " point " << i << " direction " << d;
            }
        }
    }
}
