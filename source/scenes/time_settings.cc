// Section Scene's time grid (scenes/scene_settings.h): End time, Time
// step, its control against the stability limit, the step guards and the
// output interval, counted in integers.
#include <cello/base/exceptions.h>
#include <cello/scenes/scene_settings.h>

#include <algorithm>
#include <cmath>

namespace cello
{
  void
  TimeSettings::declare (SectionSpec &scene)
  {
    scene.declare ("End time",
                   "1",
                   Pattern::real (0),
                   "s",
                   "Simulated time at which the run stops.");
    scene.declare ("Time step",
                   "1e-3",
                   Pattern::real (0),
                   "s",
                   "Time step of the cell mechanics (and the grid of the "
                   "output and coupling times); must be positive. See Time "
                   "step control for steps above the explicit stability "
                   "limit of the effects.");
    scene.declare (
      "Time step control",
      "refuse",
      Pattern::selection ({"refuse", "substep", "adaptive", "unchecked"}),
      "",
      "What cello does with the explicit stability limit of the named "
      "effects (a Gershgorin bound of their stiffness over the node mass, "
      "or over the drag for the overdamped integrator): refuse a Time step "
      "above it, naming the allowed value; substep, splitting every step "
      "into the fewest equal sub-steps below Stability fraction × limit; "
      "or adaptive, choosing that number again at every step from the "
      "current limit and from Maximum node displacement; unchecked runs "
      "the given step whatever the limit, only to see what the limit "
      "prevents (the stability suite's broken variants).");
    scene.declare ("Stability fraction",
                   "0.9",
                   Pattern::real (1e-3, 1),
                   "",
                   "Sub-steps are at most this fraction of the stability "
                   "limit.");
    scene.declare ("Maximum node displacement",
                   "0",
                   Pattern::real (0),
                   "µm",
                   "adaptive only: sub-steps are also short enough that "
                   "the fastest node of the last sub-step moves at most "
                   "this far in one; 0: no such bound.");
    scene.declare ("Step guards",
                   "true",
                   Pattern::boolean (),
                   "",
                   "Every step, check that positions, velocities, forces "
                   "and field values are finite, that no facet has "
                   "collapsed below 1e-6 of its rest area and no cell has "
                   "turned inside out; stop the run in that step, naming "
                   "cell and node, with the last good state in "
                   "failure/. Turn off only to see what they prevent.");
    scene.declare ("Output interval",
                   "0.1",
                   Pattern::real (0),
                   "s",
                   "Simulated time between two outputs (VTK files and "
                   "statistics rows); 0 writes only the first and last "
                   "state.");
  }


  // The time loop counts steps in integers: End time / Time step steps
  // (a short last one lands on End time) and an output every
  // Output interval / Time step of them. Both are checked here, so that
  // no run is cut short by an overflow and no output time falls between
  // steps (or repeats forever once the interval is below the rounding of
  // the time).
  void
  TimeSettings::read (const ParameterValues    &scene,
                      std::vector<std::string> &notes)
  {
    end_time                  = scene.get_double ("End time");
    time_step                 = scene.get_double ("Time step");
    time_step_control         = scene.get ("Time step control") == "substep"
                                  ? TimeStepControl::substep
                                : scene.get ("Time step control") == "adaptive"
                                  ? TimeStepControl::adaptive
                                : scene.get ("Time step control") == "unchecked"
                                  ? TimeStepControl::unchecked
                                  : TimeStepControl::refuse;
    stability_fraction        = scene.get_double ("Stability fraction");
    maximum_node_displacement = scene.get_double ("Maximum node displacement");
    step_guards               = scene.get_bool ("Step guards");
    output_interval           = scene.get_double ("Output interval");

    if (!(time_step > 0))
      scene.fail ("Time step", "must be positive");
    if (time_step > end_time && end_time > 0)
      scene.fail ("Time step",
                  "is longer than Scene/End time = " + scene.get ("End time") +
                    "; shorten it");
    const double steps = end_time / time_step;
    if (!(steps <= double (maximum_steps)))
      scene.fail ("End time",
                  "needs " + short_number (steps) +
                    " steps of Scene/Time step = " + short_number (time_step) +
                    " s; at most " + short_number (double (maximum_steps)) +
                    " (2^53, the exact range of the step counter) are "
                    "allowed: with this Time step, End time <= " +
                    short_number (double (maximum_steps) * time_step) + " s");
    n_steps =
      end_time > 0 ? static_cast<unsigned long> (std::ceil (steps - 1e-9)) : 0;
    output_every = 0;
    // The default interval is no one's choice: put it on the step grid
    // (with a note) instead of refusing an entry the scene never set.
    if (output_interval > 0 && scene.origin ("Output interval").file.empty ())
      {
        const double every =
          std::max (1.0, std::round (output_interval / time_step));
        if (std::abs (every * time_step - output_interval) >
            1e-9 * output_interval)
          notes.push_back ("Scene/Output interval (the default " +
                           short_number (output_interval) +
                           " s) is not a whole number of Scene/Time step = " +
                           short_number (time_step) + " s: an output every " +
                           short_number (every) + " steps (" +
                           short_number (every * time_step) + " s)");
        output_every = static_cast<unsigned long> (every);
        return;
      }
    if (output_interval > 0)
      {
        const double every = output_interval / time_step;
        const double whole = std::round (every);
        if (every < 1 - 1e-9)
          scene.fail ("Output interval",
                      "is shorter than Scene/Time step = " +
                        short_number (time_step) +
                        " s; outputs come at the end of steps: give a "
                        "whole multiple of the time step, or 0 for the "
                        "first and last state only");
        if (std::abs (every - whole) > 1e-9 * every)
          scene.fail ("Output interval",
                      "is not a whole multiple of Scene/Time step = " +
                        short_number (time_step) +
                        " s (outputs come at the end of steps); the "
                        "nearest are " +
                        short_number (std::floor (every) * time_step) +
                        " and " + short_number (std::ceil (every) * time_step) +
                        " s");
        output_every = static_cast<unsigned long> (whole);
      }
  }
} // namespace cello
