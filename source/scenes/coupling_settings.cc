// Section Coupling (scenes/scene_settings.h): the operator splitting of
// the field and the cell steps, and the cells' secretion.
#include <cello/scenes/scene_settings.h>

#include <cmath>
#include <string>

namespace cello
{
  void
  CouplingSettings::declare (SectionSpec &coupling)
  {
    coupling.declare ("Type",
                      "one-way",
                      Pattern::selection ({"one-way", "two-way"}),
                      "",
                      "one-way: the clump is the only source; two-way: "
                      "every other cell also secretes through its footprint "
                      "(needs Field/Type = diffusion).");
    coupling.declare ("Secretion rate",
                      "0.01",
                      Pattern::real (0),
                      "amount/s",
                      "What each cell releases with two-way coupling, shared "
                      "equally by its footprint nodes.");
    coupling.declare ("Footprint height",
                      "0.5",
                      Pattern::real (0),
                      "µm",
                      "A cell's footprint: its nodes with z at most this; a "
                      "cell without such nodes secretes nothing.");
    coupling.declare ("Splitting",
                      "Lie",
                      Pattern::selection ({"Lie", "Strang"}),
                      "",
                      "Lie: the field step, then the cell steps; Strang: "
                      "half the cell steps, the field step, the other half "
                      "(Cell steps per field step must then be even).");
    coupling.declare ("Cell steps per field step",
                      "1",
                      Pattern::integer (1, 1000000),
                      "",
                      "n_sub: the field advances by dt_field = n_sub × "
                      "Scene/Time step; Scene/End time must then be a "
                      "multiple of dt_field.");
    coupling.declare ("Field evaluation",
                      "per field step",
                      Pattern::selection ({"per field step", "per cell step"}),
                      "",
                      "When the field is sampled at the node positions for "
                      "chemotaxis: after each field step (the nodes' "
                      "positions then), or before every cell step.");
  }


  void
  CouplingSettings::read (const ParameterValues &values,
                          const TimeSettings    &time)
  {
    strang                    = values.get ("Coupling/Splitting") == "Strang";
    two_way                   = values.get ("Coupling/Type") == "two-way";
    secretion_rate            = values.get_double ("Coupling/Secretion rate");
    footprint_height          = values.get_double ("Coupling/Footprint height");
    cell_steps_per_field_step = static_cast<unsigned int> (
      values.get_integer ("Coupling/Cell steps per field step"));
    sample_every_cell_step =
      values.get ("Coupling/Field evaluation") == "per cell step";
    if (cell_steps_per_field_step > 1 || strang)
      {
        const double field_step = cell_steps_per_field_step * time.time_step;
        const double steps      = time.end_time / field_step;
        if (std::abs (steps - std::round (steps)) > 1e-9 * steps)
          values.fail ("Scene/End time",
                       "is not a whole number of field steps (dt_field = " +
                         std::to_string (field_step) +
                         " s = Coupling/Cell steps per field step × "
                         "Scene/Time step)");
      }
    if (strang && cell_steps_per_field_step % 2 != 0)
      values.fail ("Coupling/Cell steps per field step",
                   "must be even with Splitting = Strang (half the cell "
                   "steps on each side of the field step)");
  }
} // namespace cello
