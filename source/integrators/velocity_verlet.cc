// Velocity Verlet (kick–drift–kick) with the drag in the kicks treated
// semi-implicitly:
//   v_{n+1/2} = v_n + dt/2 (F_n − γ v_n) / m,   x_{n+1} = x_n + dt v_{n+1/2},
//   v_{n+1}   = (v_{n+1/2} + dt/2 F_{n+1} / m) / (1 + dt γ / (2 m)).
// The closing kick of a step needs F_{n+1}, which the time loop computes at
// the start of the next step; so between steps the stored velocity is
// v_{n+1/2} (the trajectory is that of leapfrog, second order in dt).
#include <cello/integrators/interface.h>

#include <cmath>
#include <limits>

namespace cello
{
  namespace
  {
    class VelocityVerlet : public Integrator
    {
    public:
      static void
      declare_parameters (SectionSpec &)
      {}

      explicit VelocityVerlet (const ParameterValues &)
      {}

      void
      advance (Population &p, const double dt, const double drag) override
      {
        const unsigned int n = p.n_nodes ();
        for (unsigned int i = 0; i < n; ++i)
          {
            const double inverse_mass = 1.0 / p.masses[i];
            Vec3        &v            = p.velocities[i];
            if (started)
              v = (v + 0.5 * previous_dt * inverse_mass * p.forces[i]) /
                  (1.0 + 0.5 * previous_dt * drag * inverse_mass);
            v += 0.5 * dt * inverse_mass * (p.forces[i] - drag * v);
            p.positions[i] += dt * v;
          }
        started     = true;
        previous_dt = dt;
      }

      double
      force_time (const double time, const double) const override
      {
        return time;
      }

      // The undamped limit 2 sqrt(m / k); the drag only damps further.
      double
      stable_time_step (const double stiffness,
                        const double mass,
                        const double) const override
      {
        return stiffness > 0 ? 2 * std::sqrt (mass / stiffness)
                             : std::numeric_limits<double>::infinity ();
      }

    private:
      bool   started     = false;
      double previous_dt = 0;
    };
  } // namespace

  CELLO_REGISTER_INTEGRATOR (VelocityVerlet,
                             "velocity Verlet",
                             "",
                             "second-order kick-drift-kick, drag in the kicks")
} // namespace cello
