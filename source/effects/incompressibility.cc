// Exact incompressibility of every cell (Promayon et al. 2003, §2.2.4), a
// constraint imposed as displacements: after the unconstrained step the
// nodes move by Δx_i = λ w_i ∇_i V, with w_i the node's mobility (1/m, 0
// when fixed), and the scalar λ solves V(x + λ W ∇V) = V_0 to round-off.
// V is a cubic in λ whose coefficients one pass over the facets gives, so
// the solve is a scalar Newton iteration on that cubic. A node that a
// contact constraint holds (the substrate) moves only perpendicular to the
// held direction. Whether the volume is then exact is checked by the next
// pass over the constraints, which the time loop repeats until every
// constraint is met.
#include <cello/base/exceptions.h>
#include <cello/base/threads.h>
#include <cello/cells/surface_gradients.h>
#include <cello/effects/cell_projections.h>
#include <cello/effects/interface.h>

#include <algorithm>
#include <cmath>
#include <sstream>

namespace cello
{
  namespace
  {
    class Incompressibility : public Effect
    {
    public:
      static void
      declare_parameters (SectionSpec &section)
      {
        section.declare ("Tolerance",
                         "1e-14",
                         Pattern::real (0, 1e-3),
                         "",
                         "Relative volume error |V − V0| / V0 below which a "
                         "cell is left as it is.");
      }

      explicit Incompressibility (const ParameterValues &section)
        : tolerance (section.get_double ("Tolerance"))
      {}

      void
      initialize (Population &p) override
      {
        rest_volume.resize (p.n_cells ());
        for (unsigned int c = 0; c < p.n_cells (); ++c)
          rest_volume[c] = p.volume (c);
        gradient.resize (p.n_nodes ());
        direction.resize (p.n_nodes ());
      }

      bool
      is_constraint () const override
      {
        return true;
      }

      // After the constraints that hold nodes (substrate, fixed nodes), so
      // that it moves held nodes only along what holds them.
      int
      constraint_order () const override
      {
        return 1;
      }

      // Cells in parallel (effects/cell_projections.h).
      double
      impose (Population &p, const StepContext &context) override
      {
        // ~35 ns a node and pass on one thread (10,000 packed
        // aggregation cells).
        return project_cells (
          p.n_cells (),
          35.0 * p.n_nodes (),
          cell_error,
          [&] (unsigned c) { return project (p, c, context); },
          &p.owned);
      }

      // The rest volume travels with the cell.
      bool
      distributes () const override
      {
        return true;
      }

      void
      pack_cell (const Population &,
                 const unsigned int c,
                 ByteWriter        &out) const override
      {
        out.put (rest_volume[c]);
      }

      void
      begin_cells (Population &p) override
      {
        rest_volume.resize (p.n_cells ());
        gradient.resize (p.n_nodes ());
        direction.resize (p.n_nodes ());
        cell_error.clear ();
      }

      void
      unpack_cell (Population &, const unsigned int c, ByteReader &in) override
      {
        rest_volume[c] = in.get<double> ();
      }

      std::string
      worst_place () const override
      {
        return worst_cell (cell_error, "volume");
      }

      void
      report (const Population &p, Tally &t) const override
      {
        Tally::Column &worst = t.maximum ("max_relative_volume_error");
        for (unsigned int c = 0; c < p.n_cells (); ++c)
          if (p.owned[c])
            worst.add (std::abs (p.volume (c) - rest_volume[c]) /
                       rest_volume[c]);
      }

    private:
      std::vector<double> cell_error; ///< of the last pass, per cell

      double
      project (Population &p, const unsigned int c, const StepContext &context)
      {
        const unsigned int first = p.first_node[c];
        const unsigned int n     = p.first_node[c + 1] - first;
        Vec3              *x     = p.positions.data () + first;
        Vec3              *g     = gradient.data () + first;
        Vec3              *d     = direction.data () + first;
        const double       V0    = rest_volume[c];

        // Most calls find the cell already at its volume: check first.
        const double volume        = p.volume (c);
        double       error         = volume - V0;
        const double initial_error = std::abs (error) / V0;
        if (std::abs (error) <= tolerance * V0)
          return initial_error;

        volume_gradient (x, p.facets_of (c), n, g);
        double slope = 0;
        for (unsigned int i = 0; i < n; ++i)
          {
            d[i]             = p.mobility[first + i] * g[i];
            const Vec3 &held = p.held_direction[first + i];
            d[i] -= d[i].dot (held) * held;
            slope += g[i].dot (d[i]);
          }
        if (std::abs (slope) > 0)
          {
            // Along x + λ d the volume is a cubic, 6 V(λ) = c0 + c1 λ +
            // c2 λ² + c3 λ³, with c0 = 6 V and c1 = 6 ∇V · d. One pass
            // over the facets gives c2, c3; Newton on the scalar cubic then
            // gives the λ of the exact volume, to round-off, from λ = 0.
            const Vec3   o  = x[0];
            const double c0 = 6 * volume;
            double       c2 = 0, c3 = 0;
            for (const auto &f : p.facets_of (c))
              {
                const Vec3  A = x[f[0]] - o, B = x[f[1]] - o, C = x[f[2]] - o;
                const Vec3 &a = d[f[0]], &b = d[f[1]], &e = d[f[2]];
                const Vec3  bxe = b.cross (e);
                c2 += a.dot (b.cross (C) + B.cross (e)) + A.dot (bxe);
                c3 += a.dot (bxe);
              }
            const double c1     = 6 * slope;
            const double target = 6 * V0;
            double       lambda = 0;
            for (unsigned int it = 0; it < max_iterations; ++it)
              {
                const double residual =
                  c0 + lambda * (c1 + lambda * (c2 + lambda * c3)) - target;
                const double derivative =
                  c1 + lambda * (2 * c2 + 3 * lambda * c3);
                const double step = residual / derivative;
                lambda -= step;
                if (std::abs (step) <= 1e-16 * std::abs (lambda))
                  break;
              }
            for (unsigned int i = 0; i < n; ++i)
              x[i] += lambda * d[i];
            // The next pass over the constraints checks the volume again.
            return initial_error;
          }
        std::ostringstream message;
        message << "step " << context.step << " (t = " << context.time
                << " s): the volume of cell " << p.id[c] << " is off by "
                << std::abs (error) / V0
                << " (relative) and cannot be corrected: all its nodes are "
                   "fixed or held";
        throw RunError (message.str ());
      }

      const double tolerance;
      // Newton steps on the scalar cubic; it converges in a handful.
      static constexpr unsigned int max_iterations = 50;
      std::vector<double>           rest_volume;
      std::vector<Vec3>             gradient;
      std::vector<Vec3>             direction;
    };
  } // namespace

  CELLO_REGISTER_EFFECT (Incompressibility,
                         "incompressibility",
                         "Incompressibility",
                         "exact volume of every cell, imposed as displacements")
} // namespace cello
