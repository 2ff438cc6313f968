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
} // namespace cello

#endif
