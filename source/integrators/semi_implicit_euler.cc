// Semi-implicit (symplectic) Euler with implicit drag:
//   v_{n+1} = (v_n + dt F_n / m) / (1 + dt γ / m),   x_{n+1} = x_n + dt
//   v_{n+1}.
// Treating the drag implicitly removes the explicit limit dt < 2 m / γ
// and makes the terminal velocity F / γ an exact fixed point.
#include <cello/integrators/interface.h>

#include <cmath>
#include <limits>

namespace cello
{
  namespace
  {
    class SemiImplicitEuler : public Integrator
    {
    public:
      static void
      declare_parameters (SectionSpec &)
      {}

      explicit SemiImplicitEuler (const ParameterValues &)
      {}

      void
      advance (Population &p, const double dt, const double drag) override
      {
        const unsigned int n = p.n_nodes ();
        for (unsigned int i = 0; i < n; ++i)
          {
            const double inverse_mass = 1.0 / p.masses[i];
            p.velocities[i] =
              (p.velocities[i] + dt * inverse_mass * p.forces[i]) /
              (1.0 + dt * drag * inverse_mass);
            p.positions[i] += dt * p.velocities[i];
          }
      }

      // For m ẍ = −k x − γ ẋ with γ implicit, the amplification matrix
      // stays bounded while dt² k / m ≤ 4 + 2 dt γ / m, i.e. at least up to
      // dt = 2 sqrt(m / k) (the undamped limit, returned here) and beyond
      // it when the drag is strong.
      double
      stable_time_step (const double stiffness,
                        const double mass,
                        const double drag) const override
      {
        if (stiffness <= 0)
          return std::numeric_limits<double>::infinity ();
        const double a = stiffness / mass, b = drag / mass;
        // Largest dt with a dt² − 2 b dt − 4 ≤ 0.
        return (b + std::sqrt (b * b + 4 * a)) / a;
      }
    };
  } // namespace

  CELLO_REGISTER_INTEGRATOR (SemiImplicitEuler,
                             "semi-implicit Euler",
                             "",
                             "symplectic Euler with implicit drag")
} // namespace cello
