#include <cello/cells/membrane_shear_kernel.h>

#include <cmath>

namespace cello
{
  void
  MembraneShearLaw::evaluate (const double I1,
                              const double I2,
                              double      &W,
                              double      &W1,
                              double      &W2) const
  {
    const double mu = shear_modulus;
    if (law == MembraneLaw::skalak)
      {
        W  = 0.25 * mu * (I1 * I1 + 2 * I1 - 2 * I2 + area_ratio * I2 * I2);
        W1 = 0.5 * mu * (I1 + 1);
        W2 = 0.5 * mu * (area_ratio * I2 - 1);
      }
    else
      {
        const double J2 = I2 + 1;
        W               = 0.5 * mu * (I1 - 1 + 1 / J2);
        W1              = 0.5 * mu;
        W2              = -0.5 * mu / (J2 * J2);
      }
  }


  RestTriangles
  make_rest_triangles (const SurfaceMesh &rest)
  {
    RestTriangles r;
    const auto    n = rest.facets.size ();
    r.area.resize (n);
    r.p.resize (n);
    r.q.resize (n);
    r.s.resize (n);
    for (std::size_t t = 0; t < n; ++t)
      {
        const Facet &f      = rest.facets[t];
        const Vec3   e1     = rest.vertices[f[1]] - rest.vertices[f[0]];
        const Vec3   e2     = rest.vertices[f[2]] - rest.vertices[f[0]];
        const Vec3   normal = e1.cross (e2);
        // The facet's plane: u along e1, w = n̂ × u; edges (a, 0), (b, c).
        const double a = e1.norm ();
        const Vec3   u = e1 / a;
        const Vec3   w = normal.normalized ().cross (u);
        const double b = e2.dot (u), c = e2.dot (w);
        r.area[t] = 0.5 * a * c;
        r.p[t]    = 1 / a;
        r.q[t]    = -b / (a * c);
        r.s[t]    = 1 / c;
      }
    return r;
  }


  double
  add_membrane_shear_forces (const Vec3               *x,
                             const std::vector<Facet> &facets,
                             const RestTriangles      &rest,
                             const MembraneShearLaw   &law,
                             Vec3                     *f)
  {
    double energy = 0;
    for (std::size_t t = 0; t < facets.size (); ++t)
      {
        const Facet &v  = facets[t];
        const Vec3   g1 = x[v[1]] - x[v[0]], g2 = x[v[2]] - x[v[0]];
        const double p = rest.p[t], q = rest.q[t], s = rest.s[t];
        // F = [g1 g2] D⁻¹: columns F0 = p g1, F1 = q g1 + s g2.
        const Vec3   F0 = p * g1, F1 = q * g1 + s * g2;
        const double c00 = F0.squaredNorm (), c01 = F0.dot (F1),
                     c11 = F1.squaredNorm ();
        const double I1 = c00 + c11 - 2, I2 = c00 * c11 - c01 * c01 - 1;
        double       W, W1, W2;
        law.evaluate (I1, I2, W, W1, W2);
        energy += rest.area[t] * W;
        // S = ∂W/∂C = W1 I + W2 adj(C); P = 2 F S.
        const double S00 = W1 + W2 * c11, S01 = -W2 * c01, S11 = W1 + W2 * c00;
        const Vec3   P0 = 2 * (S00 * F0 + S01 * F1);
        const Vec3   P1 = 2 * (S01 * F0 + S11 * F1);
        // ∂E/∂[g1 g2] = A P D⁻ᵀ.
        const Vec3 d1 = rest.area[t] * (p * P0 + q * P1);
        const Vec3 d2 = rest.area[t] * (s * P1);
        f[v[1]] -= d1;
        f[v[2]] -= d2;
        f[v[0]] += d1 + d2;
      }
    return energy;
  }
} // namespace cello
