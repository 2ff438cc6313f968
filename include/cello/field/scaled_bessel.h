// The modified Bessel functions with their exponential taken out,
// I_ν(x) e^−x and K_ν(x) e^x (ν = 0, 1), finite for every x ≥ 0: the
// exact fields of a disc source multiply an I by a K of other arguments,
// and for a short decay length (x = r/ℓ in the hundreds) I overflows and
// K underflows although their product is an ordinary number. Up to x = 500
// from the standard library; beyond, the asymptotic series (Abramowitz &
// Stegun 9.7.1–2) to eight terms, whose first omitted term there is 1e-21
// (four terms would leave 2e-12).
#ifndef CELLO_FIELD_SCALED_BESSEL_H
#define CELLO_FIELD_SCALED_BESSEL_H

#include <cmath>

namespace cello
{
  namespace scaled_bessel_detail
  {
    constexpr double crossover = 500;

    // Σ_k (±1)^k Π_{j<k} (μ − (2j+1)²) / (k! (8x)^k), k = 0..7.
    inline double
    series (const int nu, const double x, const double sign)
    {
      const double mu = 4.0 * nu * nu, z = 8 * x;
      double       term = 1, sum = 1;
      for (int k = 1; k <= 7; ++k)
        {
          term *= sign * (mu - double ((2 * k - 1) * (2 * k - 1))) / (k * z);
          sum += term;
        }
      return sum;
    }
  } // namespace scaled_bessel_detail

  /// I_ν(x) e^−x
  inline double
  bessel_i_scaled (const int nu, const double x)
  {
    if (x <= scaled_bessel_detail::crossover)
      return std::cyl_bessel_i (double (nu), x) * std::exp (-x);
    return scaled_bessel_detail::series (nu, x, -1) / std::sqrt (2 * M_PI * x);
  }

  /// K_ν(x) e^x
  inline double
  bessel_k_scaled (const int nu, const double x)
  {
    if (x <= scaled_bessel_detail::crossover)
      return std::cyl_bessel_k (double (nu), x) * std::exp (x);
    return scaled_bessel_detail::series (nu, x, 1) * std::sqrt (M_PI / (2 * x));
  }

  /// I_μ(a) K_ν(b), also where I_μ(a) alone overflows or K_ν(b)
  /// underflows. Within the standard library's range the plain product
  /// (one rounding fewer), beyond it the scaled functions times e^(a − b).
  inline double
  bessel_i_times_k (const int mu, const double a, const int nu, const double b)
  {
    if (a <= scaled_bessel_detail::crossover &&
        b <= scaled_bessel_detail::crossover)
      return std::cyl_bessel_i (double (mu), a) *
             std::cyl_bessel_k (double (nu), b);
    return bessel_i_scaled (mu, a) * bessel_k_scaled (nu, b) * std::exp (a - b);
  }
} // namespace cello

#endif
