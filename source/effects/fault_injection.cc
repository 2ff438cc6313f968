// Fault injection: puts a NaN (or an infinity) into the force of one node
// at one step. It exists to test the step guards (Scene/Step guards): a
// scene that names it must stop in that very step, naming the cell and
// the node. It has no physics; no shipped scene uses it.
#include <cello/base/exceptions.h>
#include <cello/effects/interface.h>

#include <algorithm>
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
        section.declare ("Cell",
                         "0",
                         Pattern::integer (0),
                         "",
                         "The cell, by its index in the scene (the order in "
                         "which the scene placed it, on any number of ranks).");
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
        const unsigned int in_scene =
          p.cells_in_scene > 0 ? p.cells_in_scene : p.n_cells ();
        if (cell >= in_scene)
          section.fail ("Cell",
                        "the scene has " + std::to_string (in_scene) +
                          " cells");
        // The node against the cell's mesh where this rank holds the cell,
        // else against the largest mesh (the same answer on every rank
        // for a scene of one mesh).
        unsigned int nodes = 0;
        for (const SurfaceMesh &shape : p.shapes)
          nodes = std::max (nodes, unsigned (shape.vertices.size ()));
        for (unsigned int c = 0; c < p.n_cells (); ++c)
          if (p.id[c] == cell)
            nodes = p.first_node[c + 1] - p.first_node[c];
        if (node >= nodes)
          section.fail ("Node",
                        "cell " + std::to_string (cell) + " has " +
                          std::to_string (nodes) + " nodes");
      }

      void
      add_forces (Population &p, const StepContext &context) override
      {
        if (context.step != step || done)
          return;
        done = true; // once, also when the step has sub-steps
        // On the rank that owns the cell (with cells distributed, the
        // others hold it as a ghost or not at all).
        for (unsigned int c = 0; c < p.n_cells (); ++c)
          if (p.id[c] == cell && p.owned[c])
            p.forces[p.first_node[c] + node][0] = value;
      }

      // It holds nothing per cell, and spoils the cell where it is owned.
      bool
      distributes () const override
      {
        return true;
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
