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

    /// True for schemes that divide by the drag (the overdamped limit).
    virtual bool
    needs_drag () const
    {
      return false;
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
