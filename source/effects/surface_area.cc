// Conservation of each cell's membrane area, as a constraint or a penalty.
// 'constraint': after the unconstrained step the nodes move by
// Δx_i = λ w_i ∇_i A (w_i the mobility, held directions removed, as for
// the volume), λ from a scalar Newton iteration on A(x + λ d) = A0, so the
// area is exact to round-off; the time loop's passes couple it with the
// volume. 'penalty': E = K/2 (A − A0)² / A0, forces −∇E.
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
    class SurfaceArea : public Effect
    {
    public:
      static void
      declare_parameters (SectionSpec &section)
      {
        section.declare ("Form",
                         "constraint",
                         Pattern::selection ({"constraint", "penalty"}),
                         "",
                         "'constraint': each cell's area is kept exact by "
                         "imposed displacements (like the volume); "
                         "'penalty': an energy K/2 (A − A0)²/A0.");
        section.declare ("Modulus",
                         "500",
                         Pattern::real (0, 1e9),
                         "pN/µm",
                         "K of the penalty (a red cell's area modulus is "
                         "about 3e5 pN/µm); unused by the constraint.");
        section.declare ("Volume neutral",
                         "true",
                         Pattern::boolean (),
                         "",
                         "Constraint: correct the area along the part of ∇A "
                         "that does not change the volume (to first order), "
                         "so that with incompressibility the two "
                         "constraints meet in a few passes instead of "
                         "undoing each other.");
        section.declare ("Tolerance",
                         "1e-12",
                         Pattern::real (0, 1e-3),
                         "",
                         "Constraint: relative area error |A − A0|/A0 below "
                         "which a cell is left as it is.");
      }

      explicit SurfaceArea (const ParameterValues &section)
        : constraint (section.get ("Form") == "constraint")
        , modulus (section.get_double ("Modulus"))
        , tolerance (section.get_double ("Tolerance"))
        , volume_neutral (section.get_bool ("Volume neutral"))
      {}

      void
      initialize (Population &p) override
      {
        rest_area.resize (p.n_cells ());
        for (unsigned int c = 0; c < p.n_cells (); ++c)
          rest_area[c] = surface_area (p.positions.data () + p.first_node[c],
                                       p.facets_of (c));
        gradient.resize (p.n_nodes ());
        direction.resize (p.n_nodes ());
        volume_direction.resize (p.n_nodes ());
        cell_error.assign (p.n_cells (), 0.0);
        // Penalty stiffness at rest, K/A0 g gᵀ: row sum K/A0 |g_i| Σ|g_j|.
        bound = 0;
        if (!constraint)
          for (unsigned int c = 0; c < p.n_cells (); ++c)
            {
              const unsigned int first = p.first_node[c];
              const unsigned int n     = p.first_node[c + 1] - first;
              surface_area_and_gradient (p.positions.data () + first,
                                         p.facets_of (c),
                                         n,
                                         gradient.data () + first);
              double largest = 0, sum = 0;
              for (unsigned int i = 0; i < n; ++i)
                {
                  largest =
                    std::max (largest,
                              gradient[first + i].cwiseAbs ().maxCoeff ());
                  sum += gradient[first + i].cwiseAbs ().sum ();
                }
              bound = std::max (bound, modulus / rest_area[c] * largest * sum);
            }
      }

      bool
      is_constraint () const override
      {
        return constraint;
      }

      int
      constraint_order () const override
      {
        return 1;
      }

      void
      add_forces (Population &p, const StepContext &) override
      {
        if (constraint)
          return;
        parallel_for (long (p.n_cells ()),
                      35.0 * p.n_nodes (),
                      [&] (const long c) {
                        const unsigned int first = p.first_node[c];
                        const unsigned int n     = p.first_node[c + 1] - first;
                        Vec3              *g     = gradient.data () + first;
                        const double       A =
                          surface_area_and_gradient (p.positions.data () +
                                                       first,
                                                     p.facets_of (unsigned (c)),
                                                     n,
                                                     g);
                        const double tension =
                          modulus * (A - rest_area[c]) / rest_area[c];
                        for (unsigned int i = 0; i < n; ++i)
                          p.forces[first + i] -= tension * g[i];
                      });
      }

      double
      stiffness (const Population &) const override
      {
        return bound;
      }

      // Cells in parallel (effects/cell_projections.h).
      double
      impose (Population &p, const StepContext &context) override
      {
        // ~35 ns a node on one thread (a volume projection's cost).
        return project_cells (p.n_cells (),
                              35.0 * p.n_nodes (),
                              cell_error,
                              [&] (unsigned c) {
                                return project (p, c, context);
                              });
      }

      std::string
      worst_place () const override
      {
        return worst_cell (cell_error, "area");
      }

      void
      report (const Population &p, Tally &t) const override
      {
        Tally::Column &worst = t.maximum ("max_relative_area_error");
        for (unsigned int c = 0; c < p.n_cells (); ++c)
          if (p.owned[c])
            worst.add (
              std::abs (surface_area (p.positions.data () + p.first_node[c],
                                      p.facets_of (c)) -
                        rest_area[c]) /
              rest_area[c]);
      }

    private:
      double
      project (Population &p, const unsigned int c, const StepContext &context)
      {
        const unsigned int first  = p.first_node[c];
        const unsigned int n      = p.first_node[c + 1] - first;
        const auto        &facets = p.facets_of (c);
        Vec3              *x      = p.positions.data () + first;
        Vec3              *g      = gradient.data () + first;
        Vec3              *d      = direction.data () + first;
        const double       A0     = rest_area[c];
        double             A      = surface_area_and_gradient (x, facets, n, g);
        const double       initial_error = std::abs (A - A0) / A0;
        if (initial_error <= tolerance)
          return initial_error;
        for (unsigned int i = 0; i < n; ++i)
          {
            d[i]             = p.mobility[first + i] * g[i];
            const Vec3 &held = p.held_direction[first + i];
            d[i] -= d[i].dot (held) * held;
          }
        if (volume_neutral)
          {
            // d −= (∇V·d)/(∇V·W∇V) W∇V, W the mobility with held
            // directions removed: then ∇V·d = 0.
            Vec3 *v = volume_direction.data () + first;
            volume_gradient (x, facets, n, v);
            double vd = 0, vv = 0;
            for (unsigned int i = 0; i < n; ++i)
              {
                const Vec3 &held = p.held_direction[first + i];
                Vec3        w    = p.mobility[first + i] * v[i];
                w -= w.dot (held) * held;
                vd += v[i].dot (d[i]);
                vv += v[i].dot (w);
                v[i] = w;
              }
            if (vv > 0)
              for (unsigned int i = 0; i < n; ++i)
                d[i] -= (vd / vv) * v[i];
          }
        double slope = 0;
        for (unsigned int i = 0; i < n; ++i)
          slope += g[i].dot (d[i]);
        if (!(slope > 0))
          {
            std::ostringstream message;
            message << located (context) << ": the area of cell " << c
                    << " is off by " << initial_error
                    << " (relative) and cannot be corrected: all its nodes "
                       "are fixed or held";
            throw RunError (message.str ());
          }
        // A(x + λ d) = A0 by the chord method: the slope at λ = 0 for
        // the next iterations, so each needs the area alone, not its
        // gradient (a step's error is small, and there the chord converges
        // about as fast as Newton). Where it does not at least halve the
        // residual, the slope is taken afresh (a Newton step); a step that
        // does not reduce the residual is halved. The next pass over the
        // constraints checks the result.
        double     applied = 0, accepted = 0, derivative = slope;
        double     residual = A - A0;
        const auto move_to  = [&] (const double lambda) {
          for (unsigned int i = 0; i < n; ++i)
            x[i] += (lambda - applied) * d[i];
          applied = lambda;
          return surface_area (x, facets) - A0;
        };
        for (unsigned int it = 0; it < max_iterations; ++it)
          {
            const double step = -residual / derivative;
            double       t = 1, trial = move_to (accepted + step);
            while (!(std::abs (trial) < std::abs (residual)) && t > 1e-6)
              {
                t *= 0.5;
                trial = move_to (accepted + t * step);
              }
            if (!(std::abs (trial) < std::abs (residual)))
              {
                move_to (accepted); // no progress: leave it to the passes
                break;
              }
            accepted        = applied;
            const bool slow = std::abs (trial) > 0.5 * std::abs (residual);
            residual        = trial;
            if (!(std::abs (residual) > 1e-15 * A0))
              break;
            if (slow)
              {
                surface_area_and_gradient (x, facets, n, g);
                derivative = 0;
                for (unsigned int i = 0; i < n; ++i)
                  derivative += g[i].dot (d[i]);
              }
          }
        return initial_error;
      }

      const bool                constraint;
      const double              modulus, tolerance;
      const bool                volume_neutral;
      static constexpr unsigned max_iterations = 30;
      std::vector<double>       rest_area, cell_error;
      std::vector<Vec3>         gradient, direction, volume_direction;
      double                    bound = 0;
    };
  } // namespace

  CELLO_REGISTER_EFFECT (SurfaceArea,
                         "surface area",
                         "Surface area",
                         "conservation of each cell's membrane area, exact "
                         "(a constraint like the volume) or by a penalty")
} // namespace cello
