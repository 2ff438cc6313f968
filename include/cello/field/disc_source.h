// The steady state of ∂c/∂t = D Δc − λ c + s on the unbounded plane for a
// uniform disc source of radius a and total rate Q (s = Q / (π a²) inside
// the disc), with ℓ = √(D/λ), α = a/ℓ, ρ = r/ℓ:
//   r ≤ a:  c = (s/λ) (1 − α K1(α) I0(ρ))
//   r ≥ a:  c = (s/λ) α I1(α) K0(ρ)
// (value and derivative continuous at r = a through the Wronskian
// I0 K1 + I1 K0 = 1/α). As a → 0 the outer part tends to the point source
// Q/(2πD) K0(r/ℓ). Used by the fixed central field and to verify the
// diffusion solver.
#ifndef CELLO_FIELD_DISC_SOURCE_H
#define CELLO_FIELD_DISC_SOURCE_H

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
      const double s = rate / (M_PI * radius * radius);
      if (r <= radius)
        return s / decay *
               (1 - alpha * std::cyl_bessel_k (1, alpha) *
                      std::cyl_bessel_i (0, r / l));
      return s / decay * alpha * std::cyl_bessel_i (1, alpha) *
             std::cyl_bessel_k (0, r / l);
    }

    /// dc/dr (≤ 0: the concentration falls away from the source)
    double
    radial_derivative (const double r) const
    {
      const double l = std::sqrt (diffusion / decay), alpha = radius / l;
      const double s = rate / (M_PI * radius * radius);
      if (r <= radius)
        return -s / decay * alpha * std::cyl_bessel_k (1, alpha) *
               std::cyl_bessel_i (1, r / l) / l;
      return -s / decay * alpha * std::cyl_bessel_i (1, alpha) *
             std::cyl_bessel_k (1, r / l) / l;
    }
  };
} // namespace cello

#endif
