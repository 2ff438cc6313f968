// The time grid of a run (design.md, "Operator splitting"), as integer
// arithmetic: steps of Scene/Time step up to End time (the last one short
// so that it lands on End time), the field's steps of the operator
// splitting (Lie: at the first cell step of each field step; Strang:
// mid-way through it), and the steps after which an output or a
// checkpoint is due. Nothing here reads a clock or a file: the time loop
// asks it, and the tests check it on its own.
#ifndef CELLO_SCENES_TIME_GRID_H
#define CELLO_SCENES_TIME_GRID_H

namespace cello
{
  class TimeGrid
  {
  public:
    enum class Splitting
    {
      lie,
      strang
    };

    struct Settings
    {
      double        time_step = 0; ///< s
      double        end_time  = 0; ///< s
      unsigned long n_steps   = 0; ///< steps to end_time (last may be short)
      /// Cell steps in one field step (Coupling/Cell steps per field step).
      unsigned int  cell_steps_per_field_step = 1;
      Splitting     splitting                 = Splitting::lie;
      unsigned long output_every     = 0; ///< 0: the first and last only
      unsigned long checkpoint_every = 0; ///< 0: none by simulated time
      unsigned long max_steps        = 0; ///< > 0: stop there (--max-steps)
    };

    explicit TimeGrid (const Settings &settings)
      : s (settings)
    {}

    /// The steps of the scene.
    unsigned long
    n_steps () const
    {
      return s.n_steps;
    }

    /// The last step the run takes: n_steps(), or --max-steps if fewer.
    unsigned long
    last_step () const
    {
      return s.max_steps > 0 && s.max_steps < s.n_steps ? s.max_steps
                                                        : s.n_steps;
    }

    /// True when --max-steps stops the run before End time.
    bool
    stops_early () const
    {
      return last_step () < s.n_steps;
    }

    /// The time at the end of @p step (0 for step 0), s: a multiple of
    /// the time step, and exactly End time after the last step.
    double
    time_after (const unsigned long step) const
    {
      return step == s.n_steps ? s.end_time : double (step) * s.time_step;
    }

    /**
     * The length of @p step (1-based) that starts at @p start, s: the
     * time step, or what is left to End time for the last one. (@p start
     * is time_after (step − 1), or the time a checkpoint was taken at.)
     */
    double
    step_length (const unsigned long step, const double start) const
    {
      return step == s.n_steps ? s.end_time - start : s.time_step;
    }

    /// A field step of the splitting: from @p start, for @p length.
    struct FieldStep
    {
      bool   due    = false;
      double start  = 0; ///< s
      double length = 0; ///< s
    };

    /**
     * Whether the field advances before cell @p step (1-based), which
     * starts at @p time, and over which interval. Lie: at the first cell
     * step of each field step (with one cell step per field step, the
     * short last step too; otherwise End time is a multiple of the field
     * step, checked on loading). Strang: before the middle cell step, the
     * field step centred on the cells' half steps around it.
     */
    FieldStep
    field_step_before (const unsigned long step, const double time) const
    {
      const unsigned int n_sub = s.cell_steps_per_field_step;
      const unsigned int k     = (step - 1) % n_sub;
      if (s.splitting == Splitting::lie && k == 0)
        return {true,
                time,
                n_sub == 1 ? step_length (step, time) : n_sub * s.time_step};
      if (s.splitting == Splitting::strang && k == n_sub / 2)
        return {true, time - k * s.time_step, n_sub * s.time_step};
      return {};
    }

    /// Whether a frame is written after @p step (always after the last
    /// one the run takes).
    bool
    output_after (const unsigned long step) const
    {
      return step == last_step () ||
             (s.output_every > 0 && step % s.output_every == 0);
    }

    /// Whether a checkpoint is due by simulated time after @p step.
    bool
    checkpoint_after (const unsigned long step) const
    {
      return s.checkpoint_every > 0 && step % s.checkpoint_every == 0;
    }

  private:
    Settings s;
  };
} // namespace cello

#endif
