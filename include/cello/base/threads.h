// Loops over cells on the threads of cello --threads N. On one thread the
// loop runs without entering an OpenMP parallel region: with libgomp even
// a one-thread region ends in a futex call (a few µs on a virtual
// machine), which over the five regions of an aggregation step cost about
// a tenth of the step.
#ifndef CELLO_BASE_THREADS_H
#define CELLO_BASE_THREADS_H

#include <omp.h>

namespace cello
{
  /// body(i) for i in [0, n), statically split over the threads; the body
  /// must not throw (catch inside it) and must write only what i owns.
  template <typename Body>
  void
  parallel_for (const long n, const Body &body)
  {
    if (omp_get_max_threads () > 1)
      {
#pragma omp parallel for schedule(static)
        for (long i = 0; i < n; ++i)
          body (i);
      }
    else
      for (long i = 0; i < n; ++i)
        body (i);
  }

  /// The number of ranges parallel_ranges() cuts a loop into.
  inline int
  n_thread_ranges ()
  {
    return omp_get_max_threads ();
  }

  /**
   * body(r, begin, end) for the ranges r = 0 … n_thread_ranges() − 1 of
   * [0, n), contiguous and in order (range r is [r n / R, (r + 1) n / R)),
   * one per thread. A loop whose ranges write into their own buffers,
   * which are then read in range order, sees its results in loop order
   * whatever the number of threads: that is how a parallel loop with
   * scattered writes (contact forces) stays bit-identical to one thread.
   * The body must not throw.
   */
  template <typename Body>
  void
  parallel_ranges (const long n, const Body &body)
  {
    const int ranges = n_thread_ranges ();
    if (ranges == 1)
      {
        body (0, 0L, n);
        return;
      }
#pragma omp parallel for schedule(static, 1) num_threads(ranges)
    for (int r = 0; r < ranges; ++r)
      body (r, n * r / ranges, n * (r + 1) / ranges);
  }
} // namespace cello

#endif
