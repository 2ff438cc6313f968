// The one-line progress report of a run on a terminal: percent, simulated
// time, wall time and ETA, redrawn in place at most twice a second.
#ifndef CELLO_OUTPUT_PROGRESS_LINE_H
#define CELLO_OUTPUT_PROGRESS_LINE_H

#include <chrono>

namespace cello
{
  class ProgressLine
  {
  public:
    /// Shows nothing unless @p enabled; the first line appears after 2 s.
    ProgressLine (bool enabled, double end_time);

    void
    update (double time);

    /// Clears the line.
    void
    finish ();

  private:
    using Clock = std::chrono::steady_clock;
    bool              enabled;
    double            end_time;
    Clock::time_point start;
    Clock::time_point last_draw;
    bool              drawn = false;
  };
} // namespace cello

#endif
