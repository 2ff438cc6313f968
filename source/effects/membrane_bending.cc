// Helfrich bending of the cell membrane, κ/2 ∫ (2H − c0)² dA, in
// Jülicher's discretisation (cells/membrane_bending_kernel.h): forces are
// −∇E, zero net force and torque. The spontaneous curvature is a value, or
// the rest shape's own (a biconcave red cell then rests as it was made).
#include <cello/base/threads.h>
#include <cello/cells/membrane_bending_kernel.h>
#include <cello/cells/stiffness_bound.h>
#include <cello/effects/interface.h>
#include <cello/geometry/node_rings.h>

#include <algorithm>

namespace cello
{
  namespace
  {
    class MembraneBending : public Effect
    {
    public:
      static void
      declare_parameters (SectionSpec &section)
      {
        section.declare ("Bending modulus",
                         "0.2",
                         Pattern::real (0, 1e6),
                         "pN·µm",
                         "κ (0.1 pN·µm = 1e-19 J; a red cell's is about "
                         "2e-19 J).");
        section.declare ("Spontaneous curvature",
                         "0",
                         Pattern::real (-1e3, 1e3),
                         "1/µm",
                         "c0 in (2H − c0)², with 2H = 2/R on a sphere of "
                         "radius R (outward normal).");
        section.declare ("Reference",
                         "value",
                         Pattern::selection ({"value", "rest shape"}),
                         "",
                         "'value': c0 = Spontaneous curvature at every node; "
                         "'rest shape': c0 at each node is the rest shape's "
                         "2H there, so the rest shape has no bending energy.");
      }

      explicit MembraneBending (const ParameterValues &section)
        : kappa (section.get_double ("Bending modulus"))
        , c0 (section.get_double ("Spontaneous curvature"))
        , from_rest_shape (section.get ("Reference") == "rest shape")
      {}

      void
      initialize (Population &p) override
      {
        hinges.clear ();
        curvature.clear ();
        bound = 0;
        for (const SurfaceMesh &shape : p.shapes)
          {
            hinges.push_back (make_bending_hinges (shape));
            curvature.push_back (
              from_rest_shape
                ? total_curvature (shape, hinges.back ())
                : std::vector<double> (shape.vertices.size (), c0));
            const BendingHinges       &h  = hinges.back ();
            const std::vector<double> &cc = curvature.back ();
            CurvatureState             state;
            bound =
              std::max (bound,
                        stiffness_row_sum_bound (
                          shape.vertices,
                          compute_node_rings (shape),
                          2,
                          [&] (const std::vector<Vec3> &x,
                               std::vector<Vec3>       &f) {
                            add_membrane_bending_forces (x.data (),
                                                         unsigned (x.size ()),
                                                         shape.facets,
                                                         h,
                                                         kappa,
                                                         cc,
                                                         state,
                                                         f.data ());
                          }));
          }
      }

      void
      add_forces (Population &p, const StepContext &) override
      {
        // ~180 ns a node on one thread (cell1 with the membrane).
        parallel_for (long (p.n_cells ()),
                      180.0 * p.n_nodes (),
                      [&] (const long c) {
                        thread_local CurvatureState state;
                        const unsigned int          first = p.first_node[c];
                        add_membrane_bending_forces (p.positions.data () +
                                                       first,
                                                     p.first_node[c + 1] -
                                                       first,
                                                     p.facets_of (unsigned (c)),
                                                     hinges[p.shape[c]],
                                                     kappa,
                                                     curvature[p.shape[c]],
                                                     state,
                                                     p.forces.data () + first);
                      });
      }

      double
      stiffness (const Population &) const override
      {
        return bound;
      }

      void
      report (const Population &p, Tally &t) const override
      {
        Tally::Column &energy = t.sum ("membrane_bending_energy");
        for (unsigned int c = 0; c < p.n_cells (); ++c)
          {
            if (!p.owned[c])
              continue;
            const unsigned int first = p.first_node[c];
            scratch.assign (p.first_node[c + 1] - first, Vec3::Zero ());
            energy.add (
              add_membrane_bending_forces (p.positions.data () + first,
                                           p.first_node[c + 1] - first,
                                           p.facets_of (c),
                                           hinges[p.shape[c]],
                                           kappa,
                                           curvature[p.shape[c]],
                                           state,
                                           scratch.data ()));
          }
      }

    private:
      const double                     kappa, c0;
      const bool                       from_rest_shape;
      std::vector<BendingHinges>       hinges;
      std::vector<std::vector<double>> curvature; ///< c0 per node, per shape
      double                           bound = 0;
      mutable std::vector<Vec3>        scratch;
      mutable CurvatureState           state;
    };
  } // namespace

  CELLO_REGISTER_EFFECT (MembraneBending,
                         "membrane bending",
                         "Membrane bending",
                         "Helfrich bending of the membrane (Jülicher's "
                         "discretisation), with a spontaneous curvature or "
                         "that of the rest shape")
} // namespace cello
