// The overdamped limit of m a = F − γ v for cells in a viscous medium,
// where inertia is negligible: γ v = F, advanced by explicit Euler,
//   v_{n+1} = F_n / γ,   x_{n+1} = x_n + dt v_{n+1}.
// Stable while dt ≤ 2 γ / k for the stiffest mode k.
#include <cello/base/threads.h>
#include <cello/integrators/interface.h>

#include <limits>

namespace cello
{
  namespace
  {
    class Overdamped : public Integrator
    {
    public:
      static void
      declare_parameters (SectionSpec &)
      {}

      explicit Overdamped (const ParameterValues &)
      {}

      void
      advance (Population &p, const double dt, const double drag) override
      {
        const double inverse_drag = 1.0 / drag;
        Vec3        *x = p.positions.data (), *v = p.velocities.data ();
        const Vec3  *F = p.forces.data ();
        // ~2 ns a node on one thread.
        parallel_over_nodes (p.n_nodes (), 2.0, [=] (long begin, long end) {
          for (long i = begin; i < end; ++i)
            {
              v[i] = inverse_drag * F[i];
              x[i] += dt * v[i];
            }
        });
      }

      double
      stable_time_step (const double stiffness,
                        const double,
                        const double drag) const override
      {
        return stiffness > 0 ? 2 * drag / stiffness
                             : std::numeric_limits<double>::infinity ();
      }

      bool
      needs_drag () const override
      {
        return true;
      }
    };
  } // namespace

  CELLO_REGISTER_INTEGRATOR (Overdamped,
                             "overdamped",
                             "",
                             "γ v = F by explicit Euler (no inertia)")
} // namespace cello
