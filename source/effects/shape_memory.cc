// Elasticity by local shape memory (Promayon et al. 2003, §2.2.3): each
// node remembers its rest position in the local frame of its neighbours,
// (h, φ, ψ) in spherical coordinates, stored here as the equivalent
// Cartesian coordinates c in the frame. Each step the target T is that
// rest position in the current frame, and a Linear Actuator Force
// F = k_elas (T − P) pulls the node towards it. Three forms differ in what
// the neighbours feel:
//
// - "paper": nothing; F acts on P alone, as in the paper. The net force on
//   a deforming cell is not zero, so a free cell can push itself along,
//   and the force field does work around closed paths.
// - "reaction to neighbours": each of the k neighbours gets −F/k, the
//   reaction to moving their barycentre G. The net force is zero; the net
//   torque is not.
// - "energy": the forces are −∇E of E = ½ k Σ |P − T(neighbours)|², so
//   each neighbour also gets the reaction to turning the frame. Net force
//   and net torque are zero, and with drag the motion dissipates E.
#include <cello/base/exceptions.h>
#include <cello/base/threads.h>
#include <cello/cells/laf.h>
#include <cello/cells/local_frame.h>
#include <cello/cells/shape_memory_kernel.h>
#include <cello/effects/interface.h>
#include <cello/geometry/node_rings.h>

#include <algorithm>
#include <cmath>

namespace cello
{
  namespace
  {
    using Form = ShapeMemoryForm;

    // Adds the shape memory forces of one cell (stiffness k) to f.
    void
    add_cell_forces (const Vec3        *x,
                     const unsigned int n,
                     const NodeRings   &rings,
                     const Vec3        *rest,
                     const double       k,
                     const Form         form,
                     Vec3              *f)
    {
      add_shape_memory_forces<1> (&x, &f, &k, rings, rest, n, form);
    }


    // Four cells at once; on machines with AVX2 the loader picks a clone
    // compiled for it (x86-64-v3), elsewhere the baseline one.
    __attribute__ ((target_clones ("arch=x86-64-v3", "default"))) void
    add_forces_of_four_cells (const Vec3 *const    *x,
                              Vec3 *const          *f,
                              const double         *k,
                              const NodeRings      &rings,
                              const Vec3           *rest,
                              const unsigned int    n,
                              const ShapeMemoryForm form)
    {
      add_shape_memory_forces<4> (x, f, k, rings, rest, n, form);
    }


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
                         "energy",
                         Pattern::selection (
                           {"paper", "reaction to neighbours", "energy"}),
                         "",
                         "'paper': the force acts on the node alone (Promayon "
                         "et al. 2003); 'reaction to neighbours': each of the "
                         "k neighbours also gets −F/k (zero net force); "
                         "'energy': forces are the gradient of ½ k Σ|P − T|² "
                         "(zero net force and torque, dissipative with drag).");
      }

      explicit ShapeMemory (const ParameterValues &section)
        : section (section)
        , stiffness_per_type (section.get_reals ("Stiffness"))
        , form (section.get ("Form") == "paper"
                  ? Form::paper
                  : (section.get ("Form") == "energy" ? Form::energy
                                                      : Form::reaction))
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
        unit_stiffness_bound = 0;
        for (const auto &shape : p.shapes)
          {
            rings.push_back (compute_node_rings (shape));
            const NodeRings &r = rings.back ();
            for (unsigned int i = 0; i + 1 < r.offset.size (); ++i)
              if (r.size (i) > max_ring_size || r.size (i) < 3)
                throw InputError (
                  "shape memory needs 3 to " + std::to_string (max_ring_size) +
                  " neighbours per node; node " + std::to_string (i) +
                  " of the cell mesh has " + std::to_string (r.size (i)));
            std::vector<Vec3> coordinates (shape.vertices.size ());
            for (unsigned int i = 0; i < shape.vertices.size (); ++i)
              coordinates[i] = local_frame (shape.vertices.data (),
                                            &r.neighbours[r.offset[i]],
                                            r.size (i))
                                 .coordinates (shape.vertices[i]);
            rest.push_back (std::move (coordinates));
            unit_stiffness_bound =
              std::max (unit_stiffness_bound,
                        gershgorin_bound (shape, r, rest.back ()));
          }
        end_cells (p);
      }

      // The rest shapes are per mesh, the stiffness per type: a cell's
      // record holds nothing of this effect.
      bool
      distributes () const override
      {
        return true;
      }

      void
      end_cells (Population &p) override
      {
        cell_stiffness.resize (p.n_cells ());
        for (unsigned int c = 0; c < p.n_cells (); ++c)
          cell_stiffness[c] = stiffness_per_type.size () == 1
                                ? stiffness_per_type[0]
                                : stiffness_per_type[p.type[c]];
      }

      void
      add_forces (Population &p, const StepContext &) override
      {
        // One shape for all cells (the usual case): blocks of four cells
        // in parallel, each block writing only its own cells' nodes, so
        // the result does not depend on the number of threads.
        if (p.shapes.size () == 1)
          {
            const long blocks = long (p.n_cells () / 4);
            // ~30 ns a node on one thread (10,000 aggregation cells).
            parallel_for (blocks, 30.0 * p.n_nodes (), [&] (const long b) {
              add_forces_of_block (p, unsigned (4 * b), 4);
            });
            add_forces_of_block (p, unsigned (4 * blocks), p.n_cells () % 4);
            return;
          }
        // Several shapes: runs of up to four consecutive cells that share
        // one, serially.
        unsigned int c = 0;
        while (c < p.n_cells ())
          {
            unsigned int w = 1;
            while (w < 4 && c + w < p.n_cells () &&
                   p.shape[c + w] == p.shape[c])
              ++w;
            add_forces_of_block (p, c, w);
            c += w;
          }
      }

      // Cells [c, c + w), w ≤ 4, all of the shape of cell c.
      void
      add_forces_of_block (Population        &p,
                           const unsigned int c,
                           const unsigned int w)
      {
        if (w == 0)
          return;
        const unsigned int shape = p.shape[c];
        const unsigned int n     = p.first_node[c + 1] - p.first_node[c];
        const Vec3        *x[4];
        Vec3              *f[4];
        double             k[4];
        // A block of fewer than four is filled up with copies of its first
        // cell whose forces go to scratch: every cell then goes through the
        // same four-lane kernel, whose arithmetic (fused multiply-adds
        // where the machine has them) is not the scalar one's. So a cell's
        // forces do not depend on which cells it is grouped with, and
        // cells distributed over MPI ranks get the forces one rank gives.
        thread_local std::vector<Vec3> padding;
        if (w < 4)
          padding.assign (n, Vec3::Zero ());
        for (unsigned int l = 0; l < 4; ++l)
          {
            const unsigned int cell = l < w ? c + l : c;
            x[l]                    = p.positions.data () + p.first_node[cell];
            f[l] =
              l < w ? p.forces.data () + p.first_node[cell] : padding.data ();
            k[l] = cell_stiffness[cell];
          }
        add_forces_of_four_cells (x,
                                  f,
                                  k,
                                  rings[shape],
                                  rest[shape].data (),
                                  n,
                                  form);
      }

      double
      stiffness (const Population &) const override
      {
        const double k_max = *std::max_element (stiffness_per_type.begin (),
                                                stiffness_per_type.end ());
        return k_max * unit_stiffness_bound;
      }

      // The net force and torque (about each cell's centroid) of the
      // elastic forces alone, summed over the cells.
      void
      report (const Population &p, Tally &t) const override
      {
        Tally::Column &net_force  = t.norm ("elastic_net_force");
        Tally::Column &net_torque = t.norm ("elastic_net_torque");
        // ½ k Σ |P − T|²: the potential of the 'energy' form (for the
        // other forms only a measure of the deformation), pN·µm.
        Tally::Column &total_energy = t.sum ("elastic_energy");
        for (unsigned int c = 0; c < p.n_cells (); ++c)
          {
            if (!p.owned[c])
              continue;
            double             energy = 0;
            Vec3               force = Vec3::Zero (), torque = Vec3::Zero ();
            const unsigned int n = p.first_node[c + 1] - p.first_node[c];
            const Vec3        *x = p.positions.data () + p.first_node[c];
            const NodeRings   &r = rings[p.shape[c]];
            for (unsigned int i = 0; i < n; ++i)
              energy +=
                0.5 * cell_stiffness[c] *
                (x[i] - local_frame (x, &r.neighbours[r.offset[i]], r.size (i))
                          .point (rest[p.shape[c]][i]))
                  .squaredNorm ();
            scratch.assign (n, Vec3::Zero ());
            add_cell_forces (x,
                             n,
                             rings[p.shape[c]],
                             rest[p.shape[c]].data (),
                             cell_stiffness[c],
                             form,
                             scratch.data ());
            const Vec3 centre = p.centroid (c);
            for (unsigned int i = 0; i < n; ++i)
              {
                force += scratch[i];
                torque += (x[i] - centre).cross (scratch[i]);
              }
            net_force.add (force);
            net_torque.add (torque);
            total_energy.add (energy);
          }
      }

    private:
      // Largest Gershgorin row sum of −∂F/∂x at the rest shape for k = 1,
      // from central differences of the forces of one cell. Shapes larger
      // than a few thousand nodes use the cheaper bound 2 + 2 h/ρ per
      // node (h = |P − G|, ρ the ring radius), doubled unless the form is
      // the paper's.
      double
      gershgorin_bound (const SurfaceMesh       &shape,
                        const NodeRings         &r,
                        const std::vector<Vec3> &c0) const
      {
        const unsigned int n =
          static_cast<unsigned int> (shape.vertices.size ());
        if (n > 4000)
          {
            double ratio = 0;
            for (unsigned int i = 0; i < n; ++i)
              {
                double           ring_radius = 0;
                const LocalFrame frame =
                  local_frame (shape.vertices.data (),
                               &r.neighbours[r.offset[i]],
                               r.size (i));
                for (unsigned int j = r.offset[i]; j < r.offset[i + 1]; ++j)
                  ring_radius +=
                    (shape.vertices[r.neighbours[j]] - frame.origin).norm ();
                ratio =
                  std::max (ratio, c0[i].norm () * r.size (i) / ring_radius);
              }
            return (2 + 2 * ratio) * (form == Form::paper ? 1 : 2);
          }
        double size = 0;
        for (const auto &v : shape.vertices)
          size = std::max (size, (v - shape.vertices[0]).norm ());
        const double      eps = 1e-6 * size;
        std::vector<Vec3> x   = shape.vertices, plus (n), minus (n);
        std::vector<Vec3> row_sum (n, Vec3::Zero ());
        for (unsigned int j = 0; j < n; ++j)
          for (unsigned int d = 0; d < 3; ++d)
            {
              const double original = x[j][d];
              plus.assign (n, Vec3::Zero ());
              minus.assign (n, Vec3::Zero ());
              x[j][d] = original + eps;
              add_cell_forces (x.data (),
                               n,
                               r,
                               c0.data (),
                               1.0,
                               form,
                               plus.data ());
              x[j][d] = original - eps;
              add_cell_forces (x.data (),
                               n,
                               r,
                               c0.data (),
                               1.0,
                               form,
                               minus.data ());
              x[j][d] = original;
              for (unsigned int i = 0; i < n; ++i)
                row_sum[i] += ((plus[i] - minus[i]) / (2 * eps)).cwiseAbs ();
            }
        double bound = 0;
        for (const auto &s : row_sum)
          bound = std::max (bound, s.maxCoeff ());
        return bound;
      }

      const ParameterValues          section;
      const std::vector<double>      stiffness_per_type;
      const Form                     form;
      std::vector<NodeRings>         rings;
      std::vector<std::vector<Vec3>> rest;
      std::vector<double>            cell_stiffness;
      double                         unit_stiffness_bound = 0;
      mutable std::vector<Vec3>      scratch;
    };
  } // namespace

  CELLO_REGISTER_EFFECT (ShapeMemory,
                         "shape memory",
                         "Shape memory",
                         "elasticity by local shape memory (LAF towards the "
                         "rest position in the frame of the neighbours)")
} // namespace cello
