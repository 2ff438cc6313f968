// Do threads pay, also on a machine that is doing other work? The
// population step of bench_population_step (population_scene.h) on 1 and
// 2 threads, on an idle machine and beside one CPU-bound process (a child
// that spins from before the timed steps to after them), in wall time.
// The claim of doc/performance.md: 2 threads are never more than 10 %
// slower than 1, with or without the load. Run as cello runs, under the
// passive wait policy (base/wait_policy.h); to see libgomp's default
// instead, run with GOMP_SPINCOUNT=300000 (its default spin count), which
// cello then leaves alone.
#include <benchmark/benchmark.h>

#include "population_scene.h"
#include <omp.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <string>

namespace
{
  // A CPU-bound process until killed.
  pid_t
  start_load ()
  {
    const pid_t child = fork ();
    if (child == 0)
      {
        volatile unsigned long spin = 0;
        for (;;)
          spin = spin + 1;
      }
    return child;
  }

  void
  step_under_load (benchmark::State &state)
  {
    omp_set_num_threads (int (state.range (2)));
    cello_benchmarks::PopulationStepper run (state.range (0),
                                             state.range (1),
                                             {"Output/VTK=false"});
    const bool                          loaded = state.range (3) != 0;
    const pid_t                         load   = loaded ? start_load () : -1;
    for (auto _ : state)
      run.step ();
    if (load > 0)
      {
        kill (load, SIGKILL);
        waitpid (load, nullptr, 0);
      }
    state.SetItemsProcessed (state.iterations () *
                             run.scene.population.n_nodes ());
    state.SetLabel (
      std::string (cello_benchmarks::layout_name (state.range (1))) + ", " +
      std::to_string (state.range (2)) + " thread(s)" +
      (loaded ? ", beside a CPU-bound process" : ", idle"));
  }
  // Arguments: cells, layout (0 scattered, 2 packed), threads, load.
  BENCHMARK (step_under_load)
    ->ArgsProduct ({{100, 1000, 10000}, {0, 2}, {1, 2}, {0, 1}})
    ->Unit (benchmark::kMillisecond)
    ->MinTime (2)
    ->UseRealTime ();

  // What entering a parallel region costs: a loop of two empty items on
  // two threads (the cost every parallel loop pays; base/threads.h).
  void
  parallel_region (benchmark::State &state)
  {
    omp_set_num_threads (2);
    const bool  loaded = state.range (0) != 0;
    const pid_t load   = loaded ? start_load () : -1;
    long        items  = 0;
    for (auto _ : state)
      {
#pragma omp parallel for schedule(static) reduction(+ : items)
        for (int i = 0; i < 2; ++i)
          items += 1;
      }
    if (load > 0)
      {
        kill (load, SIGKILL);
        waitpid (load, nullptr, 0);
      }
    benchmark::DoNotOptimize (items);
    state.SetLabel (loaded ? "beside a CPU-bound process" : "idle");
  }
  BENCHMARK (parallel_region)
    ->Arg (0)
    ->Arg (1)
    ->Unit (benchmark::kMicrosecond)
    ->UseRealTime ();
} // namespace

int
main (int argc, char **argv)
{
  return cello_benchmarks::run_as_cello_runs (argc, argv);
}
