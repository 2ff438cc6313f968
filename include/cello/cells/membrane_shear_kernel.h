// In-plane hyperelasticity of a membrane, per constant-strain triangle
// against its rest triangle. With F the 3×2 deformation gradient of a
// triangle (rest plane → current) and C = FᵀF, the invariants
// I1 = tr C − 2 = λ1² + λ2² − 2 and I2 = det C − 1 = λ1²λ2² − 1 give the
// strain energy per rest area W(I1, I2):
//
// - Skalak et al. (1973): W = μ/4 (I1² + 2 I1 − 2 I2 + C I2²), shear
//   modulus μ and area-dilation modulus K = μ (1 + 2C); strain-hardening.
// - neo-Hookean (a thin incompressible sheet): W = μ/2 (I1 − 1 + 1/(I2+1)),
//   K = 3μ; strain-softening in area.
//
// E = Σ_t A_t W, and the forces are −∂E/∂x exactly (first Piola stress
// P = 2 F ∂W/∂C on the triangle's edge vectors). Units: μ in pN/µm
// (1 pN/µm = 1 µN/m), x in µm, E in pN·µm.
#ifndef CELLO_CELLS_MEMBRANE_SHEAR_KERNEL_H
#define CELLO_CELLS_MEMBRANE_SHEAR_KERNEL_H

#include <cello/geometry/surface_mesh.h>
#include <cello/geometry/vec.h>

#include <vector>

namespace cello
{
  enum class MembraneLaw
  {
    skalak,
    neo_hookean
  };

  struct MembraneShearLaw
  {
    MembraneLaw law           = MembraneLaw::skalak;
    double      shear_modulus = 0; ///< μ, pN/µm
    double      area_ratio    = 1; ///< Skalak's C (K = μ (1 + 2C))

    /// The small-strain area-dilation modulus K, pN/µm.
    double
    area_modulus () const
    {
      return law == MembraneLaw::skalak ? shear_modulus * (1 + 2 * area_ratio)
                                        : 3 * shear_modulus;
    }

    /// W and its derivatives ∂W/∂I1, ∂W/∂I2.
    void
    evaluate (double I1, double I2, double &W, double &W1, double &W2) const;
  };

  /// Per facet of the rest shape: its area and the inverse of its edge
  /// matrix in the facet's own plane, upper triangular [[p, q], [0, s]].
  struct RestTriangles
  {
    std::vector<double> area;
    std::vector<double> p, q, s;
  };

  RestTriangles
  make_rest_triangles (const SurfaceMesh &rest);

  /// Adds the forces of the law on the cell with node positions @p x and
  /// facets @p facets (those of the rest shape) to @p f; returns E.
  double
  add_membrane_shear_forces (const Vec3               *x,
                             const std::vector<Facet> &facets,
                             const RestTriangles      &rest,
                             const MembraneShearLaw   &law,
                             Vec3                     *f);
} // namespace cello

#endif
