// Fault injection: puts a NaN (or an infinity) into the force of one node
// at one step. It exists to test the step guards (Scene/Step guards): a
// scene that names it must stop in that very step, naming the cell and
// the node. It has no physics; no shipped scene uses it.
#include <cello/base/exceptions.h>
#include <cello/effects/interface.h>

#include <cmath>
#include <limits>

namespace cello
{
  namespace
  {
    class FaultInjection : public Effect
    {
    public:
      static void
      declare_parameters (SectionSpec &section)
      {
        section.declare ("Step",
                         "1",
                         Pattern::integer (1),
                         "",
                         "The step (1 = the first) whose forces are spoilt.");
        section.declare ("Cell", "0", Pattern::integer (0), "", "Cell index.");
        section.declare ("Node",
                         "0",
                         Pattern::integer (0),
                         "",
                         "Node index within the cell.");
        section.declare ("Value",
                         "nan",
                         Pattern::selection ({"nan", "inf"}),
                         "",
                         "What the force's x component becomes.");
      }

      explicit FaultInjection (const ParameterValues &section)
        : step (static_cast<unsigned long> (section.get_integer ("Step")))
        , cell (static_cast<unsigned int> (section.get_integer ("Cell")))
        , node (static_cast<unsigned int> (section.get_integer ("Node")))
        , value (section.get ("Value") == "inf"
                   ? std::numeric_limits<double>::infinity ()
                   : std::numeric_limits<double>::quiet_NaN ())
        , section (section)
      {}

      void
      initialize (Population &p) override
      {
        if (cell >= p.n_cells ())
          section.fail ("Cell",
                        "the scene has " + std::to_string (p.n_cells ()) +
                          " cells");
        if (node >= p.first_node[cell + 1] - p.first_node[cell])
          section.fail ("Node",
                        "cell " + std::to_string (cell) + " has " +
                          std::to_string (p.first_node[cell + 1] -
                                          p.first_node[cell]) +
                          " nodes");
      }

      void
      add_forces (Population &p, const StepContext &context) override
      {
        if (context.step == step && !done)
          {
            p.forces[p.first_node[cell] + node][0] = value;
            done = true; // once, also when the step has sub-steps
          }
      }

    private:
      const unsigned long   step;
      const unsigned int    cell, node;
      const double          value;
      const ParameterValues section;
      bool                  done = false;
    };
  } // namespace

  CELLO_REGISTER_EFFECT (FaultInjection,
                         "fault injection",
                         "Fault injection",
                         "testing aid: a NaN in one node's force at one step")
} // namespace cello
