#include <cello/output/progress_line.h>

#include <cstdio>

namespace cello
{
  ProgressLine::ProgressLine (const bool enabled, const double end_time)
    : enabled (enabled)
    , end_time (end_time)
    , start (Clock::now ())
    , last_draw (start)
  {}


  void
  ProgressLine::update (const double time)
  {
    if (!enabled)
      return;
    const auto   now  = Clock::now ();
    const double wall = std::chrono::duration<double> (now - start).count ();
    if (wall < 2.0 ||
        std::chrono::duration<double> (now - last_draw).count () < 0.5)
      return;
    last_draw             = now;
    const double fraction = end_time > 0 ? time / end_time : 1.0;
    const double eta      = fraction > 0 ? wall * (1 - fraction) / fraction : 0;
    std::printf ("\r[%3.0f%%] t = %.4g of %.4g s, wall %.1f s, ETA %.1f s   ",
                 100 * fraction,
                 time,
                 end_time,
                 wall,
                 eta);
    std::fflush (stdout);
    drawn = true;
  }


  void
  ProgressLine::finish ()
  {
    if (drawn)
      {
        std::printf ("\r%72s\r", "");
        std::fflush (stdout);
      }
  }
} // namespace cello
