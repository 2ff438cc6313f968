// TimeGrid (scenes/time_grid.h): the steps tile [0, End time] and the last
// lands on it exactly; the field's steps of the operator splitting tile
// the same interval once each, Lie at the start of its cell steps and
// Strang centred on them; frames and checkpoints fall on their steps.
#include <cello/scenes/time_grid.h>

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

using namespace cello;

namespace
{
  TimeGrid::Settings
  settings (const double        dt,
            const double        end,
            const unsigned int  n_sub     = 1,
            const bool          strang    = false,
            const unsigned long max_steps = 0)
  {
    TimeGrid::Settings s;
    s.time_step                 = dt;
    s.end_time                  = end;
    s.n_steps                   = (unsigned long)(std::ceil (end / dt - 1e-9));
    s.cell_steps_per_field_step = n_sub;
    s.splitting =
      strang ? TimeGrid::Splitting::strang : TimeGrid::Splitting::lie;
    s.max_steps = max_steps;
    return s;
  }

  struct Interval
  {
    double start, length;
  };

  // The field steps of a whole run, as the time loop asks for them.
  std::vector<Interval>
  field_steps (const TimeGrid &grid)
  {
    std::vector<Interval> steps;
    for (unsigned long step = 1; step <= grid.last_step (); ++step)
      {
        const auto f =
          grid.field_step_before (step, grid.time_after (step - 1));
        if (f.due)
          steps.push_back ({f.start, f.length});
      }
    return steps;
  }
} // namespace


TEST (TimeGrid, StepsTileTheRunAndTheLastLandsOnEndTime)
{
  // 1.05 s in steps of 0.1: ten full steps and a short one of 0.05.
  const TimeGrid grid (settings (0.1, 1.05));
  ASSERT_EQ (grid.n_steps (), 11u);
  EXPECT_EQ (grid.time_after (0), 0.0);
  EXPECT_EQ (grid.time_after (11), 1.05);
  EXPECT_NEAR (grid.step_length (11, grid.time_after (10)), 0.05, 1e-15);
  for (unsigned long step = 1; step <= grid.n_steps (); ++step)
    EXPECT_NEAR (grid.time_after (step - 1) +
                   grid.step_length (step, grid.time_after (step - 1)),
                 grid.time_after (step),
                 1e-15);
  // Times are multiples of the step, not sums of steps.
  EXPECT_EQ (grid.time_after (7), 7 * 0.1);
}


TEST (TimeGrid, LieAdvancesTheFieldOnceAtTheStartOfEachFieldStep)
{
  for (const unsigned int n_sub : {1u, 2u, 5u})
    {
      const TimeGrid grid (settings (0.2, 4.0, n_sub));
      const auto     steps = field_steps (grid);
      ASSERT_EQ (steps.size (), grid.n_steps () / n_sub) << n_sub;
      double covered = 0;
      for (const Interval &f : steps)
        {
          EXPECT_NEAR (f.start, covered, 1e-12);
          EXPECT_NEAR (f.length, n_sub * 0.2, 1e-12);
          covered = f.start + f.length;
        }
      EXPECT_NEAR (covered, 4.0, 1e-12);
    }
  // One cell step per field step: the short last step is the field's too.
  const TimeGrid short_last (settings (0.1, 1.05));
  const auto     steps = field_steps (short_last);
  ASSERT_EQ (steps.size (), 11u);
  EXPECT_NEAR (steps.back ().length, 0.05, 1e-15);
}


TEST (TimeGrid, StrangCentresTheFieldStepOnItsCellSteps)
{
  for (const unsigned int n_sub : {2u, 3u, 4u})
    {
      const TimeGrid grid (settings (0.25, 6.0, n_sub, true));
      const auto     steps = field_steps (grid);
      ASSERT_EQ (steps.size (), grid.n_steps () / n_sub) << n_sub;
      for (std::size_t j = 0; j < steps.size (); ++j)
        {
          // The field step spans the cell steps of its block, and it is
          // taken before the block's middle step.
          EXPECT_NEAR (steps[j].start, j * n_sub * 0.25, 1e-12);
          EXPECT_NEAR (steps[j].length, n_sub * 0.25, 1e-12);
        }
      unsigned long first_due = 0;
      for (unsigned long step = 1; step <= grid.n_steps (); ++step)
        if (grid.field_step_before (step, grid.time_after (step - 1)).due)
          {
            first_due = step;
            break;
          }
      EXPECT_EQ (first_due, 1 + n_sub / 2) << n_sub;
    }
}


TEST (TimeGrid, FramesAndCheckpointsFallOnTheirSteps)
{
  TimeGrid::Settings s = settings (1.0, 10.0);
  s.output_every       = 3;
  s.checkpoint_every   = 4;
  const TimeGrid             grid (s);
  std::vector<unsigned long> frames, checkpoints;
  for (unsigned long step = 1; step <= grid.last_step (); ++step)
    {
      if (grid.output_after (step))
        frames.push_back (step);
      if (grid.checkpoint_after (step))
        checkpoints.push_back (step);
    }
  EXPECT_EQ (frames, (std::vector<unsigned long>{3, 6, 9, 10}));
  EXPECT_EQ (checkpoints, (std::vector<unsigned long>{4, 8}));
  // No Output interval: only the last state (the first is written before
  // the loop).
  s.output_every = 0;
  const TimeGrid last_only (s);
  for (unsigned long step = 1; step < 10; ++step)
    EXPECT_FALSE (last_only.output_after (step));
  EXPECT_TRUE (last_only.output_after (10));
}


TEST (TimeGrid, AStepLimitEndsTheRunEarlyWithAFrame)
{
  const TimeGrid grid (settings (0.5, 10.0, 1, false, 7));
  EXPECT_EQ (grid.last_step (), 7u);
  EXPECT_TRUE (grid.stops_early ());
  EXPECT_TRUE (grid.output_after (7));
  const TimeGrid beyond (settings (0.5, 10.0, 1, false, 100));
  EXPECT_EQ (beyond.last_step (), 20u);
  EXPECT_FALSE (beyond.stops_early ());
}
