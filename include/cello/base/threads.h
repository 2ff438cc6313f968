// Loops on the threads of cello --threads N, run in parallel only where
// that pays, as measured while the run goes on.
//
// Every parallel loop of cello gives the same result on any number of
// threads (each item writes only what it owns, or into a buffer of its own
// range read afterwards in order), so each call of a loop is free to run
// on one thread or on all. Which pays depends on the loop's size and on
// the machine: entering a parallel region costs the wake-up and join of
// the threads (~25 µs with the passive wait policy cello runs under,
// base/wait_policy.h, on an idle 2-core VM; doc/performance.md), and on a
// machine that is busy with other work the threads share the cores with
// it, so that a loop that gains 1.3× on an idle machine loses 20 % there.
// So:
// - a loop says what it costs on one thread, in ns (items × a measured
//   cost per item); below parallel_worth_ns it always runs on the calling
//   thread, without entering a region (with libgomp even a one-thread
//   region ends in a futex call);
// - above it, each loop (each call site, and each size class of its work:
//   powers of two) times its calls on one thread and
//   on all, as a moving average of wall time per ns of work, runs the
//   faster way, and tries the other way now and then (after 16 calls, then
//   ever more rarely while the trials confirm the choice, up to 1,024), so
//   that it follows the machine when the load changes;
// - in parallel the work is handed out in chunks, several per thread,
//   taken as threads come free.
#ifndef CELLO_BASE_THREADS_H
#define CELLO_BASE_THREADS_H

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <string>

namespace cello
{
  /// The least work (ns on one thread) a loop must have to be tried in
  /// parallel: four region costs.
  constexpr double parallel_worth_ns = 1e5;

  /// Chunks per thread of a parallel loop.
  constexpr int chunks_per_thread = 8;

  /// How loops above parallel_worth_ns choose: by measurement (the
  /// default), or always in parallel (`CELLO_PARALLEL_LOOPS=always` in the
  /// environment, to see what the measurement saves; the results are the
  /// same either way).
  inline bool
  always_parallel ()
  {
    static const bool always = [] {
      const char *v = std::getenv ("CELLO_PARALLEL_LOOPS");
      return v && std::string (v) == "always";
    }();
    return always;
  }

  /// What the calls of one loop of one size class took, serial and
  /// parallel.
  class LoopRecord
  {
  public:
    /// Whether the next call of work_ns runs in parallel.
    bool
    parallel (const double work_ns)
    {
      if (omp_get_max_threads () == 1 || work_ns < parallel_worth_ns)
        return false;
      if (always_parallel ())
        return true;
      // Both ways measured first (twice: the first parallel call also
      // starts the threads), then the faster, with the other tried after
      // `interval` calls: 16 at first, doubled (up to 1,024) each time the
      // trial confirms the choice, so that on a loaded machine, where a
      // parallel trial can wait a whole time slice for a thread the system
      // took away, the trials become rare.
      if (samples[1] < 2)
        return true;
      if (samples[0] < 2)
        return false;
      const bool faster = seconds_per_ns[1] < seconds_per_ns[0];
      exploring         = ++since_trial >= interval;
      if (exploring)
        since_trial = 0;
      return exploring ? !faster : faster;
    }

    /// Records that a call of @p work_ns took @p seconds, run in parallel
    /// or not.
    void
    record (const bool in_parallel, const double work_ns, const double seconds)
    {
      double      &average = seconds_per_ns[in_parallel];
      const double now     = seconds / work_ns;
      // The first call of each way warms up (threads, caches): not kept.
      if (samples[in_parallel]++ == 0)
        return;
      const bool was_faster =
        seconds_per_ns[in_parallel] <= seconds_per_ns[!in_parallel];
      average = average < 0 ? now : average + (now - average) * weight;
      if (exploring)
        {
          const bool is_faster =
            seconds_per_ns[in_parallel] < seconds_per_ns[!in_parallel];
          interval  = is_faster && !was_faster
                        ? first_interval
                        : std::min (2 * interval, last_interval);
          exploring = false;
        }
    }

  private:
    static constexpr unsigned long first_interval = 16, last_interval = 1024;
    static constexpr double        weight            = 0.25;
    double                         seconds_per_ns[2] = {-1, -1};
    unsigned long                  samples[2]        = {0, 0};
    unsigned long                  interval          = first_interval;
    unsigned long                  since_trial       = 0;
    bool                           exploring         = false;
  };

  /**
   * A parallel loop's records, one per size class (its work in powers of
   * two above parallel_worth_ns): a region's fixed cost weighs on a small
   * call and not on a large one, so what a loop learnt while its work was
   * small (few contacts) says nothing of it once the work has grown.
   */
  class LoopChoice
  {
  public:
    /// Whether the next call of @p work_ns runs in parallel.
    bool
    parallel (const double work_ns)
    {
      return records[size_class (work_ns)].parallel (work_ns);
    }

    /// Records that a call of @p work_ns took @p seconds.
    void
    record (const bool in_parallel, const double work_ns, const double seconds)
    {
      records[size_class (work_ns)].record (in_parallel, work_ns, seconds);
    }

  private:
    static constexpr int classes = 16;
    static int
    size_class (const double work_ns)
    {
      const double ratio = work_ns / parallel_worth_ns;
      return ratio < 2 ? 0 : std::min (classes - 1, int (std::log2 (ratio)));
    }
    LoopRecord records[classes];
  };

  namespace threads_detail
  {
    /// One record per loop (per body type, so per call site).
    template <typename Body>
    LoopChoice &
    choice_for ()
    {
      static LoopChoice choice;
      return choice;
    }

    /// Runs @p run (in parallel or not, as the loop's record says) and
    /// records its time.
    template <typename Body, typename Run>
    void
    timed (const double work_ns, const Run &run)
    {
      LoopChoice &choice   = choice_for<Body> ();
      const bool  parallel = choice.parallel (work_ns);
      if (!parallel && work_ns < parallel_worth_ns)
        {
          run (false);
          return;
        }
      const auto start = std::chrono::steady_clock::now ();
      run (parallel);
      choice.record (parallel,
                     work_ns,
                     std::chrono::duration<double> (
                       std::chrono::steady_clock::now () - start)
                       .count ());
    }
  } // namespace threads_detail

  /// body(i) for i in [0, n); @p work_ns is the loop's cost on one thread.
  /// The body must not throw (catch inside it) and must write only what i
  /// owns. Called from one thread at a time (not nested).
  template <typename Body>
  void
  parallel_for (const long n, const double work_ns, const Body &body)
  {
    threads_detail::timed<Body> (work_ns, [&] (const bool parallel) {
      if (!parallel)
        {
          for (long i = 0; i < n; ++i)
            body (i);
          return;
        }
      const int  threads = omp_get_max_threads ();
      const long chunk   = std::max (1L, n / (chunks_per_thread * threads));
#pragma omp parallel for schedule(dynamic, chunk)
      for (long i = 0; i < n; ++i)
        body (i);
    });
  }

  /// Nodes per chunk of parallel_over_nodes().
  constexpr long nodes_per_chunk = 4096;

  /**
   * body(begin, end) over [0, n) in chunks of nodes_per_chunk (the last
   * one shorter), in parallel or not as the loop's record says, for a pass
   * over node arrays in which each node is its own (@p ns_per_node: its
   * cost a node on one thread). Such a pass is bound by memory: at 10,000
   * cells (0.2 ms) the loop's record keeps it on one thread, at 100,000
   * (2 ms and more) both threads share it.
   */
  template <typename Body>
  void
  parallel_over_nodes (const long n, const double ns_per_node, const Body &body)
  {
    const long chunks = (n + nodes_per_chunk - 1) / nodes_per_chunk;
    parallel_for (chunks, ns_per_node * n, [&] (const long k) {
      body (k * nodes_per_chunk, std::min (n, (k + 1) * nodes_per_chunk));
    });
  }

  /// How many ranges parallel_ranges() may cut a loop of @p work_ns into
  /// (the buffers to have ready): one when it cannot pay, otherwise
  /// chunks_per_thread per thread.
  inline int
  n_ranges_for (const double work_ns)
  {
    const int threads = omp_get_max_threads ();
    return threads > 1 && work_ns >= parallel_worth_ns
             ? chunks_per_thread * threads
             : 1;
  }

  /**
   * body(r, begin, end) for the @p ranges ranges r of [0, n), contiguous
   * and in order (range r is [r n / R, (r + 1) n / R)), in parallel or one
   * after the other as the loop's record says (@p work_ns its cost on one
   * thread). A loop whose ranges write into their own buffers, read
   * afterwards in range order, sees its results in loop order whatever
   * the number of threads or ranges: that is how a parallel loop with
   * scattered writes (contact forces) stays bit-identical to one thread.
   * The body must not throw.
   */
  template <typename Body>
  void
  parallel_ranges (const long   n,
                   const int    ranges,
                   const double work_ns,
                   const Body  &body)
  {
    threads_detail::timed<Body> (work_ns, [&] (const bool parallel) {
      if (!parallel || ranges == 1)
        {
          for (int r = 0; r < ranges; ++r)
            body (r, n * r / ranges, n * (r + 1) / ranges);
          return;
        }
#pragma omp parallel for schedule(dynamic, 1)
      for (int r = 0; r < ranges; ++r)
        body (r, n * r / ranges, n * (r + 1) / ranges);
    });
  }

  /**
   * serial() on the calling thread, or part(t, T) on each of the T threads
   * (t = 0, ..., T − 1) at once, as the loop's record says (@p work_ns:
   * serial()'s cost on one thread). For a pass in which every thread reads
   * all the input and writes only its own part of the output: run one
   * after the other, the parts would read the input T times, which the
   * serial pass reads once.
   */
  template <typename Serial, typename Part>
  void
  serial_or_parts (const double work_ns, const Serial &serial, const Part &part)
  {
    threads_detail::timed<Part> (work_ns, [&] (const bool parallel) {
      if (!parallel)
        {
          serial ();
          return;
        }
#pragma omp parallel
      part (omp_get_thread_num (), omp_get_num_threads ());
    });
  }
} // namespace cello

#endif
