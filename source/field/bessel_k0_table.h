// K0(x) for x in [1, x_max] from a table: the exact steady field in the
// square sums K0 over up to 48 wall images at every quadrature point of
// the annulus, a few hundred million evaluations on a mesh of a million
// cells, which std::cyl_bessel_k makes take half a minute. The table holds
// g(x) = ln(K0(x) eᕽ √x), smooth and slowly varying, with its exact
// derivative g' = −K1/K0 + 1 + 1/(2x), and interpolates by cubic Hermite:
// with 64 nodes per unit the relative error in K0 is below 2e-10 (checked
// against SciPy's k0 at 20,000 random points). Below x = 1 and beyond
// x_max the caller gets std::cyl_bessel_k.
#ifndef CELLO_FIELD_BESSEL_K0_TABLE_H
#define CELLO_FIELD_BESSEL_K0_TABLE_H

#include <cello/field/scaled_bessel.h>

#include <cmath>
#include <vector>

namespace cello
{
  class BesselK0Table
  {
  public:
    explicit BesselK0Table (const double x_max)
      : x_max (x_max)
    {
      const int n = int (std::ceil ((x_max - x_min) * per_unit)) + 1;
      g.resize (n + 1);
      slope.resize (n + 1);
      for (int k = 0; k <= n; ++k)
        {
          const double x  = x_min + k / per_unit;
          const double K0 = std::cyl_bessel_k (0, x);
          g[k]            = std::log (K0) + x + 0.5 * std::log (x);
          slope[k]        = -std::cyl_bessel_k (1, x) / K0 + 1 + 0.5 / x;
        }
    }

    double
    operator() (const double x) const
    {
      return scaled (x) * std::exp (-x);
    }

    /// K0(x) e^x
    double
    scaled (const double x) const
    {
      if (x < x_min || x >= x_max)
        return bessel_k_scaled (0, x);
      const double s = (x - x_min) * per_unit;
      const int    k = int (s);
      const double t = s - k, h = 1 / per_unit;
      const double value = (2 * t * t * t - 3 * t * t + 1) * g[k] +
                           (t * t * t - 2 * t * t + t) * h * slope[k] +
                           (-2 * t * t * t + 3 * t * t) * g[k + 1] +
                           (t * t * t - t * t) * h * slope[k + 1];
      return std::exp (value) / std::sqrt (x);
    }

  private:
    static constexpr double x_min    = 1;
    static constexpr double per_unit = 64;
    double                  x_max;
    std::vector<double>     g, slope;
  };
} // namespace cello

#endif
