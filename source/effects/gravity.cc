// Gravity: a uniform force field m g on every node.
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
        const unsigned int n = population.n_nodes ();
        for (unsigned int i = 0; i < n; ++i)
          population.forces[i] += population.masses[i] * g;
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
