// Helfrich bending of a closed triangulated membrane, E = κ/2 ∫ (2H − c0)²
// dA, discretised after Jülicher (1996): at node i the integrated mean
// curvature M_i = ¼ Σ_{edges e ∋ i} ℓ_e θ_e (θ_e the dihedral angle,
// positive where the surface is convex) and the node's area A_i = ⅓ Σ of
// its facets' areas, so E = Σ_i κ/2 (2 M_i − c0_i A_i)² / A_i. On a sphere
// of any size and any fine mesh E tends to 8πκ (c0 = 0); the forces are
// −∂E/∂x exactly (the gradients of ℓ, θ and A in closed form). Units:
// κ in pN·µm (1e-19 J = 0.1 pN·µm), c0 in 1/µm.
#ifndef CELLO_CELLS_MEMBRANE_BENDING_KERNEL_H
#define CELLO_CELLS_MEMBRANE_BENDING_KERNEL_H

#include <cello/geometry/surface_mesh.h>
#include <cello/geometry/vec.h>

#include <array>
#include <vector>

namespace cello
{
  /// The hinges of a mesh: each interior edge v0 → v1 with the third node
  /// of the facet that has it in this direction (a) and of the facet that
  /// has it reversed (b). Edges of one facet only (a boundary) are left
  /// out, and so are the nodes on them (boundary[i]).
  struct BendingHinges
  {
    std::vector<std::array<unsigned int, 4>> hinge; ///< v0, v1, a, b
    /// The facets (v0, v1, a) and (v1, v0, b) of each hinge.
    std::vector<std::array<unsigned int, 2>> facet;
    std::vector<char>                        boundary;
  };

  BendingHinges
  make_bending_hinges (const SurfaceMesh &mesh);

  /// Per node: the integrated mean curvature M_i and the area A_i, and
  /// per facet its area (scratch for the forces).
  struct CurvatureState
  {
    std::vector<double> mean_curvature, node_area, facet_area;
    std::vector<Vec3>   facet_normal;  ///< unit
    std::vector<double> angle, length; ///< per hinge
  };

  /// Fills @p state for positions @p x.
  void
  compute_curvature (const Vec3               *x,
                     unsigned int              n_nodes,
                     const std::vector<Facet> &facets,
                     const BendingHinges      &hinges,
                     CurvatureState           &state);

  /// 2 M_i / A_i at every node (the local total curvature 2H), for a
  /// spontaneous curvature taken from a reference shape.
  std::vector<double>
  total_curvature (const SurfaceMesh &mesh, const BendingHinges &hinges);

  /// Adds the bending forces (modulus @p kappa, spontaneous curvature per
  /// node @p c0, or all zero when empty) to @p f; returns E. Nodes on a
  /// boundary carry no energy.
  double
  add_membrane_bending_forces (const Vec3                *x,
                               unsigned int               n_nodes,
                               const std::vector<Facet>  &facets,
                               const BendingHinges       &hinges,
                               double                     kappa,
                               const std::vector<double> &c0,
                               CurvatureState            &state,
                               Vec3                      *f);
} // namespace cello

#endif
