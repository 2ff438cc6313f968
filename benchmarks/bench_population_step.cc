// A population step of the aggregation scene's physics through the real
// time loop (Simulator::step_cells), for 100 to 100,000 icosahedral cells
// scattered at the shipped scene's density, dense, or packed
// (population_scene.h). Reports node-steps per second of wall time; the
// growth of the cost with N is in doc/performance.md. Third argument: the
// number of threads; fifth: the links of the shipped scenes (binding
// within a second, breaking by force) or the first version's (made at
// once, broken only by stretch), to show what the dynamic links cost.
// Run under the passive wait policy, as cello is (base/wait_policy.h).
#include <benchmark/benchmark.h>

#include "population_scene.h"
#include <omp.h>

#include <string>

namespace
{
  void
  population_step (benchmark::State &state)
  {
    omp_set_num_threads (int (state.range (2)));
    std::vector<std::string> overrides = {"Output/VTK=false",
                                          std::string ("Scene/Step guards=") +
                                            (state.range (3) ? "true"
                                                             : "false")};
    if (!state.range (4))
      for (const char *first_version :
           {"Adhesion/Binding time=0", "Adhesion/Bell rate=0"})
        overrides.push_back (first_version);
    cello_benchmarks::PopulationStepper run (state.range (0),
                                             state.range (1),
                                             overrides);
    for (auto _ : state)
      run.step ();
    const cello::Population &population = run.scene.population;
    state.SetItemsProcessed (state.iterations () * population.n_nodes ());
    state.counters["cells"] = population.n_cells ();
    state.SetLabel (
      std::string (cello_benchmarks::layout_name (state.range (1))) + ", " +
      std::to_string (state.range (2)) + " thread(s)" +
      (state.range (3) ? "" : ", no step guards") +
      (state.range (4) ? "" : ", first version's links"));
  }
  // Arguments: cells, layout (0 scattered, 1 dense, 2 packed), threads,
  // step guards (Scene/Step guards), dynamic links.
  BENCHMARK (population_step)
    ->ArgsProduct ({{100, 1000, 10000}, {0, 1, 2}, {1, 2}, {1}, {1}})
    ->Unit (benchmark::kMillisecond)
    ->UseRealTime ();
  // 100,000 cells: a few steps each (a step takes a tenth of a second).
  BENCHMARK (population_step)
    ->ArgsProduct ({{100000}, {0, 2}, {1, 2}, {1}, {1}})
    ->Unit (benchmark::kMillisecond)
    ->Iterations (10)
    ->UseRealTime ();
  // What the guards cost: the same step with them off.
  BENCHMARK (population_step)
    ->ArgsProduct ({{10000}, {0, 2}, {1}, {0}, {1}})
    ->Unit (benchmark::kMillisecond)
    ->UseRealTime ();
  // What the dynamic links cost: the first version's links.
  BENCHMARK (population_step)
    ->ArgsProduct ({{1000, 10000}, {2}, {1}, {1}, {0}})
    ->Unit (benchmark::kMillisecond)
    ->UseRealTime ();
} // namespace

int
main (int argc, char **argv)
{
  return cello_benchmarks::run_as_cello_runs (argc, argv);
}
