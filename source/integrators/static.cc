// A quasi-static solver: each step of the scene is a load step (the loads
// at its end), and the cells are relaxed to equilibrium under the loads
// and the constraints — E minimised, for the energy-based effects — by
// FIRE (Bitzek et al. 2006, "Structural relaxation made simple"): inertial
// pseudo-dynamics with unit masses whose velocity is turned towards the
// force while the power F·v stays positive, and stopped (with a shorter
// step) when it turns negative. The constraints are imposed after every
// move as displacements, as in the time loop, so the relaxation moves on
// their manifold. The Simulator stops a load step when no node feels more
// than Force tolerance once the constraints have taken their part.
#include <cello/integrators/interface.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace cello
{
  namespace
  {
    class Static : public Integrator
    {
    public:
      static void
      declare_parameters (SectionSpec &section)
      {
        section.declare ("Relative force tolerance",
                         "1e-5",
                         Pattern::real (0, 1),
                         "",
                         "A load step is at equilibrium when the force left "
                         "at every node, once the constraints' reactions are "
                         "taken off, is below this fraction of the forces in "
                         "play (the largest sum over the effects of the "
                         "sizes of their forces at a node).");
        section.declare ("Maximum iterations",
                         "100000",
                         Pattern::integer (1, 1000000000),
                         "",
                         "Relaxation iterations allowed per load step; "
                         "more stops the run naming the step and the "
                         "residual.");
      }

      explicit Static (const ParameterValues &section)
        : tolerance (section.get_double ("Relative force tolerance"))
        , iterations (static_cast<unsigned long> (
            section.get_integer ("Maximum iterations")))
      {}

      void
      start_relaxation (const double stiffness) override
      {
        // Unit masses: the pseudo-dynamics is stable below 2/√k.
        step_max  = 0.5 / std::sqrt (std::max (stiffness, 1e-300));
        step      = 0.1 * step_max;
        step_used = step;
        alpha     = alpha_start;
        positive  = 0;
        fresh     = true;
      }

      void
      advance (Population &p, const double, const double) override
      {
        const unsigned int n = p.n_nodes ();
        if (fresh)
          for (auto &v : p.velocities)
            v.setZero ();
        fresh = false;
        // The power of the force on the motion, and FIRE's mixing.
        double power = 0, f2 = 0, v2 = 0;
        for (unsigned int i = 0; i < n; ++i)
          {
            if (p.mobility[i] == 0)
              continue;
            power += p.forces[i].dot (p.velocities[i]);
            f2 += p.forces[i].squaredNorm ();
            v2 += p.velocities[i].squaredNorm ();
          }
        if (power > 0)
          {
            const double mix = f2 > 0 ? alpha * std::sqrt (v2 / f2) : 0;
            for (unsigned int i = 0; i < n; ++i)
              p.velocities[i] =
                (1 - alpha) * p.velocities[i] + mix * p.forces[i];
            if (++positive > 5)
              {
                step = std::min (1.1 * step, step_max);
                alpha *= 0.99;
              }
          }
        else
          {
            // Uphill: stop, and shorten the step. Going uphill at the
            // ceiling is a sign the ceiling is above the stability limit
            // (the stiffness bound is the rest shape's, and a strain-
            // hardening membrane is stiffer under load): only then does
            // the ceiling come down. Below it an uphill turn is FIRE's
            // ordinary overshoot, and a ceiling lowered on every one of
            // them would shrink geometrically and stall fine meshes.
            for (auto &v : p.velocities)
              v.setZero ();
            if (step >= step_max)
              step_max *= 0.95;
            step *= 0.5;
            alpha    = alpha_start;
            positive = 0;
          }
        // Semi-implicit Euler of the unit-mass pseudo-dynamics; fixed
        // nodes (mobility 0) do not move.
        for (unsigned int i = 0; i < n; ++i)
          {
            if (p.mobility[i] == 0)
              {
                p.velocities[i].setZero ();
                continue;
              }
            p.velocities[i] += step_used * p.forces[i];
            p.positions[i] += step_used * p.velocities[i];
          }
        step_used = step;
      }

      // Each load step is solved to equilibrium: there is no stability
      // limit on it.
      double
      stable_time_step (double, double, double) const override
      {
        return std::numeric_limits<double>::infinity ();
      }

      // The loads of the load step ending at time + dt; the Simulator
      // passes that end as the time.
      double
      force_time (const double time, const double) const override
      {
        return time;
      }

      bool
      is_quasi_static () const override
      {
        return true;
      }

      double
      pseudo_step () const override
      {
        return step_used;
      }

      double
      force_tolerance () const override
      {
        return tolerance;
      }

      unsigned long
      maximum_iterations () const override
      {
        return iterations;
      }

    private:
      static constexpr double alpha_start = 0.1;
      const double            tolerance;
      const unsigned long     iterations;
      double                  step_max = 0, step = 0, step_used = 0;
      double                  alpha    = alpha_start;
      unsigned int            positive = 0;
      bool                    fresh    = true;
    };
  } // namespace

  CELLO_REGISTER_INTEGRATOR (Static,
                             "static",
                             "Static",
                             "quasi-static: every step a load step relaxed "
                             "to equilibrium (FIRE with the constraints "
                             "imposed as displacements)")
} // namespace cello
