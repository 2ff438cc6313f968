// In-plane shear and area elasticity of the cell membrane: the Skalak or
// neo-Hookean law on every facet against the cell's rest shape
// (cells/membrane_shear_kernel.h). Energy-based: the forces are −∇E, so
// net force and torque vanish and overdamped motion dissipates E. It gives
// the cell object what shape memory lacks, a shear modulus that holds
// under large stretch (Skalak's law stiffens).
#include <cello/base/threads.h>
#include <cello/cells/membrane_shear_kernel.h>
#include <cello/cells/stiffness_bound.h>
#include <cello/effects/interface.h>
#include <cello/geometry/node_rings.h>

#include <algorithm>

namespace cello
{
  namespace
  {
    class MembraneShear : public Effect
    {
    public:
      static void
      declare_parameters (SectionSpec &section)
      {
        section.declare ("Law",
                         "Skalak",
                         Pattern::selection ({"Skalak", "neo-Hookean"}),
                         "",
                         "Strain energy per rest area: 'Skalak' μ/4 (I1² + "
                         "2 I1 − 2 I2 + C I2²), area modulus K = μ (1 + 2C), "
                         "strain-hardening; 'neo-Hookean' μ/2 (I1 − 1 + "
                         "1/(I2 + 1)), K = 3μ.");
        section.declare ("Shear modulus",
                         "2.5",
                         Pattern::real (0, 1e6),
                         "pN/µm",
                         "μ (1 pN/µm = 1 µN/m; a red cell's is 2.5 ± 0.4, "
                         "Hénon et al. 1999).");
        section.declare ("Area ratio",
                         "1",
                         Pattern::real (0, 1e7),
                         "",
                         "Skalak's C: the area modulus K = μ (1 + 2C). For a "
                         "membrane that cannot stretch, use the surface area "
                         "effect instead of a large C (which stiffens the "
                         "stability limit).");
      }

      explicit MembraneShear (const ParameterValues &section)
      {
        law.law = section.get ("Law") == "Skalak" ? MembraneLaw::skalak
                                                  : MembraneLaw::neo_hookean;
        law.shear_modulus = section.get_double ("Shear modulus");
        law.area_ratio    = section.get_double ("Area ratio");
      }

      void
      initialize (Population &p) override
      {
        rest.clear ();
        bound = 0;
        for (const SurfaceMesh &shape : p.shapes)
          {
            rest.push_back (make_rest_triangles (shape));
            const RestTriangles &r = rest.back ();
            bound                  = std::max (bound,
                              stiffness_row_sum_bound (
                                shape.vertices,
                                compute_node_rings (shape),
                                1,
                                [&] (const std::vector<Vec3> &x,
                                     std::vector<Vec3>       &f) {
                                  add_membrane_shear_forces (x.data (),
                                                             shape.facets,
                                                             r,
                                                             law,
                                                             f.data ());
                                }));
          }
      }

      void
      add_forces (Population &p, const StepContext &) override
      {
        // ~40 ns a node on one thread (cell1 with the membrane).
        parallel_for (long (p.n_cells ()),
                      40.0 * p.n_nodes (),
                      [&] (const long c) {
                        const unsigned int first = p.first_node[c];
                        add_membrane_shear_forces (p.positions.data () + first,
                                                   p.facets_of (unsigned (c)),
                                                   rest[p.shape[c]],
                                                   law,
                                                   p.forces.data () + first);
                      });
      }

      // At the rest shape; Skalak's law stiffens with strain, which the
      // step guards and sub-stepping (Scene/Time step control) catch.
      double
      stiffness (const Population &) const override
      {
        return bound;
      }

      void
      report (const Population &p, Tally &t) const override
      {
        Tally::Column &energy = t.sum ("membrane_shear_energy");
        for (unsigned int c = 0; c < p.n_cells (); ++c)
          {
            if (!p.owned[c])
              continue;
            const unsigned int first = p.first_node[c];
            scratch.assign (p.first_node[c + 1] - first, Vec3::Zero ());
            energy.add (add_membrane_shear_forces (p.positions.data () + first,
                                                   p.facets_of (c),
                                                   rest[p.shape[c]],
                                                   law,
                                                   scratch.data ()));
          }
      }

    private:
      MembraneShearLaw           law;
      std::vector<RestTriangles> rest;
      double                     bound = 0;
      mutable std::vector<Vec3>  scratch;
    };
  } // namespace

  CELLO_REGISTER_EFFECT (MembraneShear,
                         "membrane shear",
                         "Membrane shear",
                         "in-plane hyperelasticity of the membrane (Skalak or "
                         "neo-Hookean, per facet against the rest shape)")
} // namespace cello
