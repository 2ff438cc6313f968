// How threads wait: libgomp reads OMP_WAIT_POLICY once, when the program
// is loaded, before main. Its default lets a thread that waits at the end
// of a loop spin for a while before it sleeps, and on a machine that is
// also running other work the spinning thread takes the core from the
// thread that has the work: a 10,000-cell aggregation step on 2 threads
// beside one CPU-bound process took 1.6× the time of 1 thread, 1.06× with
// the passive policy, which costs nothing measurable on an idle machine
// (doc/performance.md, benchmarks/bench_threads_under_load).
#ifndef CELLO_BASE_WAIT_POLICY_H
#define CELLO_BASE_WAIT_POLICY_H

namespace cello
{
  /**
   * If the run will use more than one thread and neither OMP_WAIT_POLICY
   * nor GOMP_SPINCOUNT is set, starts this program again (same arguments)
   * with OMP_WAIT_POLICY=PASSIVE, so that the choice is made before
   * libgomp reads it. Returns when nothing needs doing, or if the restart
   * fails (the run then goes on with libgomp's default).
   */
  void
  use_passive_wait_policy (int threads, char **argv);

  /// The N of "--threads N" or "--threads=N" in @p argv, else 1.
  int
  threads_requested (int argc, char **argv);
} // namespace cello

#endif
