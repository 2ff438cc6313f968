// Wall-clock accounting by named part ("forces/gravity", "output", ...),
// reported in summary.json. Parts are registered once and then timed by
// index, so that timing a step allocates nothing. Plain std::chrono: the
// cell module has no deal.II and so no TimerOutput.
#ifndef CELLO_BASE_TIMER_H
#define CELLO_BASE_TIMER_H

#include <chrono>
#include <map>
#include <string>
#include <vector>

namespace cello
{
  class Timings
  {
  public:
    using Clock = std::chrono::steady_clock;

    /// The index of part @p name, registered on first use.
    std::size_t
    part (const std::string &name)
    {
      for (std::size_t i = 0; i < names.size (); ++i)
        if (names[i] == name)
          return i;
      names.push_back (name);
      seconds.push_back (0);
      return names.size () - 1;
    }

    /// Adds the time since @p start to part @p index.
    void
    add (const std::size_t index, const Clock::time_point start)
    {
      seconds[index] +=
        std::chrono::duration<double> (Clock::now () - start).count ();
    }

    /// Seconds by part name, in name order.
    std::map<std::string, double>
    all () const
    {
      std::map<std::string, double> out;
      for (std::size_t i = 0; i < names.size (); ++i)
        out[names[i]] = seconds[i];
      return out;
    }

  private:
    std::vector<std::string> names;
    std::vector<double>      seconds;
  };


  /// The wall-clock seconds since @p start.
  inline double
  seconds_since (const Timings::Clock::time_point start)
  {
    return std::chrono::duration<double> (Timings::Clock::now () - start)
      .count ();
  }


  /// Times a scope into one part of a Timings.
  class ScopedTimer
  {
  public:
    ScopedTimer (Timings &timings, const std::size_t part)
      : timings (timings)
      , index (part)
      , start (Timings::Clock::now ())
    {}
    ~ScopedTimer ()
    {
      timings.add (index, start);
    }
    ScopedTimer (const ScopedTimer &) = delete;
    ScopedTimer &
    operator= (const ScopedTimer &) = delete;

  private:
    Timings                   &timings;
    const std::size_t          index;
    Timings::Clock::time_point start;
  };
} // namespace cello

#endif
