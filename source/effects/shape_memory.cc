// Elasticity by local shape memory (Promayon et al. 2003, §2.2.3): each
// node remembers its rest position in the local frame of its neighbours,
// (h, φ, ψ) in spherical coordinates, stored here as the equivalent
// Cartesian coordinates in the frame. Each step the target P_t is that
// rest position in the current frame, and a Linear Actuator Force
// k_elas (P_t − P) pulls the node towards it.
//
// The paper applies the force to P alone ("paper" form): the net force on
// a deforming free cell is then not zero and the cell can push itself
// along. The "momentum conserving" form hands −F/k back to each of the k
// neighbours, so that the forces of every node sum to zero.
#include <cello/cells/laf.h>
#include <cello/cells/local_frame.h>
#include <cello/effects/interface.h>
#include <cello/geometry/node_rings.h>

#include <algorithm>
#include <cmath>

namespace cello
{
  namespace
  {
    class ShapeMemory : public Effect
    {
    public:
      static void
      declare_parameters (SectionSpec &section)
      {
        section.declare ("Stiffness",
                         "10",
                         Pattern::real_list (1, 1000, 0),
                         "pN/µm",
                         "k_elas of the shape memory LAF: one value for all "
                         "cells, or one per cell type in the order of the "
                         "types.");
        section.declare ("Form",
                         "momentum conserving",
                         Pattern::selection ({"paper", "momentum conserving"}),
                         "",
                         "'paper': the force acts on the node alone, as in "
                         "Promayon et al. 2003; 'momentum conserving': each "
                         "of the node's k neighbours receives −F/k, so the "
                         "net elastic force is zero.");
      }

      explicit ShapeMemory (const ParameterValues &section)
        : section (section)
        , stiffness_per_type (section.get_reals ("Stiffness"))
        , conserving (section.get ("Form") == "momentum conserving")
      {}

      void
      initialize (Population &p) override
      {
        if (stiffness_per_type.size () != 1 &&
            stiffness_per_type.size () != p.type_names.size ())
          section.fail ("Stiffness",
                        "give one value, or one per cell type (" +
                          std::to_string (p.type_names.size ()) + ")");
        rings.clear ();
        rest.clear ();
        double largest_ratio = 0;
        for (const auto &shape : p.shapes)
          {
            rings.push_back (compute_node_rings (shape));
            const NodeRings  &r = rings.back ();
            std::vector<Vec3> coordinates (shape.vertices.size ());
            for (unsigned int i = 0; i < shape.vertices.size (); ++i)
              {
                const LocalFrame frame =
                  local_frame (shape.vertices.data (),
                               &r.neighbours[r.offset[i]],
                               r.size (i));
                coordinates[i]     = frame.coordinates (shape.vertices[i]);
                double ring_radius = 0;
                for (unsigned int j = r.offset[i]; j < r.offset[i + 1]; ++j)
                  ring_radius +=
                    (shape.vertices[r.neighbours[j]] - frame.origin).norm ();
                ring_radius /= r.size (i);
                largest_ratio = std::max (largest_ratio,
                                          coordinates[i].norm () / ring_radius);
              }
            rest.push_back (std::move (coordinates));
          }
        cell_stiffness.resize (p.n_cells ());
        for (unsigned int c = 0; c < p.n_cells (); ++c)
          cell_stiffness[c] = stiffness_per_type.size () == 1
                                ? stiffness_per_type[0]
                                : stiffness_per_type[p.type[c]];
        // Gershgorin-type row sum of −∂F/∂x at a node: k from the node
        // itself, k from G, and about 2 k h/ρ from the turning frame
        // (h = |P − G|, ρ the ring radius); doubled when the reaction is
        // handed to the neighbours.
        const double k_max = *std::max_element (stiffness_per_type.begin (),
                                                stiffness_per_type.end ());
        stiffness_bound =
          k_max * (2 + 2 * largest_ratio) * (conserving ? 2 : 1);
      }

      void
      add_forces (Population &p, const StepContext &) override
      {
        net_force.setZero ();
        for (unsigned int c = 0; c < p.n_cells (); ++c)
          {
            const NodeRings   &r  = rings[p.shape[c]];
            const auto        &c0 = rest[p.shape[c]];
            const Vec3        *x  = p.positions.data () + p.first_node[c];
            Vec3              *f  = p.forces.data () + p.first_node[c];
            const double       k  = cell_stiffness[c];
            const unsigned int n  = p.first_node[c + 1] - p.first_node[c];
            for (unsigned int i = 0; i < n; ++i)
              {
                const unsigned int *ring  = &r.neighbours[r.offset[i]];
                const unsigned int  size  = r.size (i);
                const LocalFrame    frame = local_frame (x, ring, size);
                const Vec3          force =
                  linear_actuator_force (k, frame.point (c0[i]), x[i]);
                f[i] += force;
                net_force += force;
                if (conserving)
                  {
                    const Vec3 share = force / static_cast<double> (size);
                    for (unsigned int j = 0; j < size; ++j)
                      {
                        f[ring[j]] -= share;
                        net_force -= share;
                      }
                  }
              }
          }
      }

      double
      stiffness (const Population &) const override
      {
        return stiffness_bound;
      }

      void
      report (const Population &, Observables &o) const override
      {
        o.emplace_back ("shape_memory_net_force", net_force.norm ());
      }

    private:
      const ParameterValues          section;
      const std::vector<double>      stiffness_per_type;
      const bool                     conserving;
      std::vector<NodeRings>         rings;
      std::vector<std::vector<Vec3>> rest;
      std::vector<double>            cell_stiffness;
      double                         stiffness_bound = 0;
      Vec3                           net_force       = Vec3::Zero ();
    };
  } // namespace

  CELLO_REGISTER_EFFECT (ShapeMemory,
                         "shape memory",
                         "Shape memory",
                         "elasticity by local shape memory (LAF towards the "
                         "rest position in the frame of the neighbours)")
} // namespace cello
