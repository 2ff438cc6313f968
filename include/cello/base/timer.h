// Wall-clock accounting by named part ("forces/gravity", "output", ...),
// reported in summary.json. Plain std::chrono: the cell module has no
// deal.II and so no TimerOutput.
#ifndef CELLO_BASE_TIMER_H
#define CELLO_BASE_TIMER_H

#include <chrono>
#include <map>
#include <string>

namespace cello
{
  class Timings
  {
  public:
    using Clock = std::chrono::steady_clock;

    /// Adds the time since @p start to part @p name.
    void
    add (const std::string &name, Clock::time_point start)
    {
      seconds[name] +=
        std::chrono::duration<double> (Clock::now () - start).count ();
    }

    const std::map<std::string, double> &
    all () const
    {
      return seconds;
    }

  private:
    std::map<std::string, double> seconds;
  };


  /// Times a scope into one part of a Timings.
  class ScopedTimer
  {
  public:
    ScopedTimer (Timings &timings, std::string name)
      : timings (timings)
      , name (std::move (name))
      , start (Timings::Clock::now ())
    {}
    ~ScopedTimer ()
    {
      timings.add (name, start);
    }
    ScopedTimer (const ScopedTimer &) = delete;
    ScopedTimer &
    operator= (const ScopedTimer &) = delete;

  private:
    Timings                   &timings;
    std::string                name;
    Timings::Clock::time_point start;
  };
} // namespace cello

#endif
