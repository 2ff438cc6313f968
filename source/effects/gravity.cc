// Gravity: a uniform force field m g on every node.
#include <cello/base/threads.h>
#include <cello/effects/interface.h>

namespace cello
{
  namespace
  {
    class Gravity : public Effect
    {
    public:
      static void
      declare_parameters (SectionSpec &section)
      {
        section.declare ("Acceleration",
                         "0, 0, -9.81e6",
                         Pattern::real_list (3, 3),
                         "µm/s²",
                         "Gravitational acceleration g; each node feels m g. "
                         "Earth's gravity is 9.81e6 µm/s² downwards.");
      }

      explicit Gravity (const ParameterValues &section)
        : g (to_vec (section.get_point ("Acceleration")))
      {}

      // Acts on each node alone: nothing to carry between ranks.
      bool
      distributes () const override
      {
        return true;
      }

      void
      add_forces (Population &population, const StepContext &) override
      {
        Vec3 *const         f       = population.forces.data ();
        const double *const m       = population.masses.data ();
        const Vec3          gravity = g;
        parallel_over_nodes (population.n_nodes (),
                             1.0,
                             [=] (long begin, long end) {
                               for (long i = begin; i < end; ++i)
                                 f[i] += m[i] * gravity;
                             });
      }

    private:
      const Vec3 g;
    };
  } // namespace

  CELLO_REGISTER_EFFECT (Gravity,
                         "gravity",
                         "Gravity",
                         "a uniform force field m g on every node")
} // namespace cello
