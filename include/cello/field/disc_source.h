// The steady state of ∂c/∂t = D Δc − λ c + s on the unbounded plane for a
// uniform disc source of radius a and total rate Q (s = Q / (π a²) inside
// the disc), with ℓ = √(D/λ), α = a/ℓ, ρ = r/ℓ:
//   r ≤ a:  c = (s/λ) (1 − α K1(α) I0(ρ))
//   r ≥ a:  c = (s/λ) α I1(α) K0(ρ)
// (value and derivative continuous at r = a through the Wronskian
// I0 K1 + I1 K0 = 1/α). As a → 0 the outer part tends to the point source
// Q/(2πD) K0(r/ℓ). Used by the fixed central field and to verify the
// diffusion solver. The products are taken in the scaled functions of
// field/scaled_bessel.h, so that a decay length short against the source
// (α in the hundreds) gives the field, not an overflow.
#ifndef CELLO_FIELD_DISC_SOURCE_H
#define CELLO_FIELD_DISC_SOURCE_H

#include <cello/field/scaled_bessel.h>

#include <cmath>

namespace cello
{
  struct DiscSourceSteadyState
  {
    double radius, rate, diffusion, decay;

    /// c(r)
    double
    value (const double r) const
    {
      const double l = std::sqrt (diffusion / decay), alpha = radius / l;
      const double s = rate / (M_PI * radius * radius), rho = r / l;
      if (r <= radius)
        return s / decay * (1 - alpha * bessel_i_times_k (0, rho, 1, alpha));
      return s / decay * alpha * bessel_i_times_k (1, alpha, 0, rho);
    }

    /// dc/dr (≤ 0: the concentration falls away from the source)
    double
    radial_derivative (const double r) const
    {
      const double l = std::sqrt (diffusion / decay), alpha = radius / l;
      const double s = rate / (M_PI * radius * radius), rho = r / l;
      if (r <= radius)
        return -s / decay * alpha * bessel_i_times_k (1, rho, 1, alpha) / l;
      return -s / decay * alpha * bessel_i_times_k (1, alpha, 1, rho) / l;
    }
  };
} // namespace cello

#endif
