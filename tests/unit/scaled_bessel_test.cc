// The scaled modified Bessel functions, and the disc source's field where
// the unscaled ones overflow (a decay length short against the disc).
#include <cello/field/disc_source.h>
#include <cello/field/scaled_bessel.h>

#include <gtest/gtest.h>

#include <cmath>

using namespace cello;

TEST (ScaledBessel, WronskianHoldsOnBothSidesOfTheCrossover)
{
  // I0 K1 + I1 K0 = 1/x, scaled: the exponentials cancel exactly.
  for (const double x : {0.5, 10.0, 300.0, 499.9, 500.1, 2e3, 1e6})
    {
      const double w = bessel_i_scaled (0, x) * bessel_k_scaled (1, x) +
                       bessel_i_scaled (1, x) * bessel_k_scaled (0, x);
      EXPECT_NEAR (w * x, 1, 1e-13) << x;
    }
}

TEST (ScaledBessel, SeriesMeetsTheStandardLibraryAtTheCrossover)
{
  // At 500 from the standard library, one ulp above from the series.
  const double above = std::nextafter (500.0, 1e3);
  for (const int nu : {0, 1})
    {
      const double below_i = bessel_i_scaled (nu, 500),
                   above_i = bessel_i_scaled (nu, above);
      const double below_k = bessel_k_scaled (nu, 500),
                   above_k = bessel_k_scaled (nu, above);
      EXPECT_NEAR (above_i / below_i, 1, 1e-13) << nu;
      EXPECT_NEAR (above_k / below_k, 1, 1e-13) << nu;
    }
}

TEST (ScaledBessel, ProductIsFiniteWhereItsFactorsAreNot)
{
  // I1(800) overflows a double, K0(900) underflows; their product is
  // e^−100 times an ordinary number.
  EXPECT_FALSE (std::isfinite (std::cyl_bessel_i (1.0, 800.0)));
  const double p = bessel_i_times_k (1, 800, 0, 900);
  EXPECT_TRUE (std::isfinite (p));
  EXPECT_GT (p, 0);
  // Against the leading asymptotics e^(a−b) / (2 √(a b)).
  EXPECT_NEAR (p / (std::exp (-100.0) / (2 * std::sqrt (800.0 * 900))),
               1,
               1e-3);
}

TEST (ScaledBessel, ShortDecayLengthGivesAContinuousFiniteDiscField)
{
  // ℓ = 0.1 µm against a disc of 80 µm (α = 800): inside, c tends to
  // s/λ; value and flux continuous at the edge; the flux out of the disc
  // edge balances the decay outside it, within the asymptotics.
  const DiscSourceSteadyState d{80, 3, 1e-2, 1};
  const double                s = d.rate / (M_PI * d.radius * d.radius);
  EXPECT_NEAR (d.value (40) * d.decay / s, 1, 1e-12);
  const double in = d.value (d.radius - 1e-9), out = d.value (d.radius + 1e-9);
  EXPECT_TRUE (std::isfinite (in) && std::isfinite (out));
  EXPECT_NEAR (in / out, 1, 1e-6);
  EXPECT_NEAR (d.radial_derivative (d.radius - 1e-9) /
                 d.radial_derivative (d.radius + 1e-9),
               1,
               1e-6);
  // At the edge, c is half the plateau (the 1-D limit of a straight edge).
  EXPECT_NEAR (d.value (d.radius) * d.decay / s, 0.5, 2e-3);
  for (const double r : {81.0, 90.0, 200.0})
    EXPECT_TRUE (std::isfinite (d.value (r)) && d.value (r) >= 0) << r;
}
