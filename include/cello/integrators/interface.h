// Time integrators of the node equations m a = F − γ v (or γ v = F).
// An integrator advances positions and velocities from the forces of the
// step, without constraints; the time loop imposes those afterwards.
#ifndef CELLO_INTEGRATORS_INTERFACE_H
#define CELLO_INTEGRATORS_INTERFACE_H

#include <cello/base/plugin_registry.h>
#include <cello/cells/population.h>

namespace cello
{
  class Integrator
  {
  public:
    static constexpr const char *plugin_family = "integrator";

    virtual ~Integrator () = default;

    /**
     * Advances population.positions and population.velocities by @p dt
     * from population.forces, with drag @p drag per node (pN·s/µm).
     */
    virtual void
    advance (Population &population, double dt, double drag) = 0;

    /**
     * The largest stable time step for a node of mass @p mass under
     * stiffness @p stiffness (pN/µm) and drag @p drag; infinity when the
     * scheme has no limit there.
     */
    virtual double
    stable_time_step (double stiffness, double mass, double drag) const = 0;

    /**
     * The time at which the forces of the step from @p time to @p time +
     * @p dt are taken. One-force-per-step schemes (Euler) take the
     * midpoint, exact for the impulse of a linear ramp; velocity Verlet
     * overrides it with the step's start, since its kicks are the
     * trapezoidal rule on F(t_n), F(t_n+1): a midpoint there shifts a ramp
     * by dt/2 and makes the scheme first order (the integrator study in
     * doc/accuracy.md found it).
     */
    virtual double
    force_time (const double time, const double dt) const
    {
      return time + 0.5 * dt;
    }

    /// True for schemes that divide by the drag (the overdamped limit).
    virtual bool
    needs_drag () const
    {
      return false;
    }

    /**
     * True for a quasi-static solver: each step of the scene is then a
     * load step, relaxed to equilibrium by repeated calls of advance()
     * with the pseudo-time step pseudo_step() (Simulator::relax), not a
     * step in time.
     */
    virtual bool
    is_quasi_static () const
    {
      return false;
    }

    /// Quasi-static: a new relaxation begins, for a stiffness bound
    /// @p stiffness (pN/µm).
    virtual void
    start_relaxation (double /*stiffness*/)
    {}

    /// Quasi-static: the pseudo-time step of the next advance().
    virtual double
    pseudo_step () const
    {
      return 0;
    }

    /// Quasi-static: equilibrium when no node feels more than this
    /// fraction of the largest force once the constraints have taken
    /// their part.
    virtual double
    force_tolerance () const
    {
      return 0;
    }

    /// Quasi-static: the most iterations a load step may take.
    virtual unsigned long
    maximum_iterations () const
    {
      return 0;
    }
  };

  using IntegratorRegistry = PluginRegistry<Integrator>;
} // namespace cello

#define CELLO_REGISTER_INTEGRATOR(classname, name, section, description) \
  CELLO_REGISTER_PLUGIN (::cello::Integrator,                            \
                         classname,                                      \
                         name,                                           \
                         section,                                        \
                         description)

#endif
