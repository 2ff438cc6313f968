// The substrate domain of the diffusion field: a square or a disc
// generated from the prm, or a gmsh mesh read with GridIn, refined
// globally and, optionally, once more per level around the clump. Coordinates
// are relative to the clump centre. Internal to libcello (deal.II).
#ifndef CELLO_FIELD_SUBSTRATE_DOMAIN_H
#define CELLO_FIELD_SUBSTRATE_DOMAIN_H

#include <cello/base/parameter_schema.h>
#include <cello/base/parameter_values.h>
#include <cello/geometry/vec.h>

#include <deal.II/distributed/tria.h>

#include <string>

namespace cello
{
  struct SubstrateDomain
  {
    enum class Shape
    {
      square,
      disc,
      mesh_file
    };

    static void
    declare_parameters (SectionSpec &section);

    explicit SubstrateDomain (const ParameterValues &section);

    /**
     * Fills @p tria: the shape, shifted by −@p centre for a mesh file (so
     * that the clump sits at the origin), refined globally, then
     * `Source refinement` more times within `Source refinement radius`
     * of the origin.
     */
    void
    build (dealii::parallel::distributed::Triangulation<2> &tria,
           const Vec3                                      &centre,
           double source_radius) const;

    /**
     * How many cells build() will make, from the parameters (a mesh file
     * is read for its coarse cells): the coarse cells × 4^Refinement, and
     * the part within the source refinement radius 4 times more per
     * Source refinement level. An estimate (the refined part is taken as
     * its share of the area), for the memory estimate.
     */
    double
    estimated_cells (double source_radius) const;

    /// Axis-parallel square cells everywhere (the fast evaluation path).
    bool
    structured () const
    {
      return shape == Shape::square;
    }

    Shape        shape;
    double       half_width; ///< square half side or disc radius, µm
    std::string  mesh_file;  ///< resolved path, for Shape::mesh_file
    unsigned int refinement, source_refinement;
    double       source_refinement_radius; ///< 0: twice the source radius

  private:
    /// Reads Mesh file into @p serial; a located refusal if it cannot.
    void
    read_mesh_file (dealii::Triangulation<2> &serial) const;

    ParameterValues section;
  };
} // namespace cello

#endif
