// Exact incompressibility of every cell (Promayon et al. 2003, §2.2.4), a
// constraint imposed as displacements: after the unconstrained step the
// nodes move by Δx_i = λ w_i ∇_i V, with w_i the node's mobility (1/m, 0
// when fixed), and the scalar λ solves V(x + λ W ∇V) = V_0 by Newton's
// method to round-off. V is a cubic in λ, so Newton converges in a few
// iterations from λ = 0.
#include <cello/base/exceptions.h>
#include <cello/effects/interface.h>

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
        section.declare ("Newton tolerance",
                         "1e-14",
                         Pattern::real (0, 1e-3),
                         "",
                         "Relative volume error |V − V0| / V0 at which the "
                         "Newton iteration for the multiplier stops.");
        section.declare ("Maximum Newton iterations",
                         "30",
                         Pattern::integer (1, 1000),
                         "",
                         "Newton iterations per cell and projection before "
                         "the run stops with an error naming the cell.");
      }

      explicit Incompressibility (const ParameterValues &section)
        : tolerance (section.get_double ("Newton tolerance"))
        , max_iterations (static_cast<unsigned int> (
            section.get_integer ("Maximum Newton iterations")))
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

      double
      impose (Population &p, const StepContext &context) override
      {
        double worst = 0;
        for (unsigned int c = 0; c < p.n_cells (); ++c)
          worst = std::max (worst, project (p, c, context));
        return worst;
      }

      void
      report (const Population &p, Observables &o) const override
      {
        double worst = 0;
        for (unsigned int c = 0; c < p.n_cells (); ++c)
          worst = std::max (worst,
                            std::abs (p.volume (c) - rest_volume[c]) /
                              rest_volume[c]);
        o.emplace_back ("max_relative_volume_error", worst);
      }

    private:
      // ∇_i V = (1/6) Σ over the facets (i, j, k) around i of x_j × x_k.
      void
      volume_gradient (const Population &p, const unsigned int c, Vec3 *g) const
      {
        const unsigned int first = p.first_node[c];
        const Vec3        *x     = p.positions.data () + first;
        for (unsigned int i = 0; i < p.first_node[c + 1] - first; ++i)
          g[i].setZero ();
        for (const auto &f : p.facets_of (c))
          {
            g[f[0]] += x[f[1]].cross (x[f[2]]);
            g[f[1]] += x[f[2]].cross (x[f[0]]);
            g[f[2]] += x[f[0]].cross (x[f[1]]);
          }
        for (unsigned int i = 0; i < p.first_node[c + 1] - first; ++i)
          g[i] /= 6.0;
      }

      double
      project (Population &p, const unsigned int c, const StepContext &context)
      {
        const unsigned int first = p.first_node[c];
        const unsigned int n     = p.first_node[c + 1] - first;
        Vec3              *x     = p.positions.data () + first;
        Vec3              *g     = gradient.data () + first;
        Vec3              *d     = direction.data () + first;
        const double       V0    = rest_volume[c];

        volume_gradient (p, c, g);
        for (unsigned int i = 0; i < n; ++i)
          d[i] = p.mobility[first + i] * g[i];

        double       error         = p.volume (c) - V0;
        const double initial_error = std::abs (error) / V0;
        for (unsigned int it = 0; it < max_iterations; ++it)
          {
            if (std::abs (error) <= tolerance * V0)
              return initial_error;
            // f(λ) = V(x + λ d) − V0 with x updated in place each
            // iteration; f'(0) = ∇V(x) · d.
            double slope = 0;
            for (unsigned int i = 0; i < n; ++i)
              slope += g[i].dot (d[i]);
            if (!(std::abs (slope) > 0))
              break;
            const double lambda = -error / slope;
            for (unsigned int i = 0; i < n; ++i)
              x[i] += lambda * d[i];
            volume_gradient (p, c, g);
            error = p.volume (c) - V0;
          }
        if (std::abs (error) <= tolerance * V0)
          return initial_error;
        std::ostringstream message;
        message << "step " << context.step << " (t = " << context.time
                << " s): the volume of cell " << c << " did not converge in "
                << max_iterations << " Newton iterations (relative error "
                << std::abs (error) / V0
                << "); the cell may be too deformed or all its nodes fixed";
        throw RunError (message.str ());
      }

      const double        tolerance;
      const unsigned int  max_iterations;
      std::vector<double> rest_volume;
      std::vector<Vec3>   gradient;
      std::vector<Vec3>   direction;
    };
  } // namespace

  CELLO_REGISTER_EFFECT (Incompressibility,
                         "incompressibility",
                         "Incompressibility",
                         "exact volume of every cell, imposed as displacements")
} // namespace cello
