// Throughput of the mechanics kernels, in node-steps per second.
#include <cello/cells/population.h>
#include <cello/effects/interface.h>
#include <cello/integrators/interface.h>

#include <benchmark/benchmark.h>

namespace
{
  cello::Population
  make_population (const unsigned int n_cells, const unsigned int level)
  {
    cello::Population p;
    const auto        shape = p.add_shape (cello::make_icosphere (level, 5.0));
    for (unsigned int c = 0; c < n_cells; ++c)
      p.add_cell (shape, cello::Vec3 (12.0 * c, 0, 5), 0, 1e-7);
    return p;
  }

  cello::ParameterValues
  values_with (const std::string &path, const std::string &value)
  {
    cello::ParameterValues v;
    v.set (path, value, {});
    return v;
  }

  // Gravity and one semi-implicit Euler step: the floor of any step.
  void
  gravity_and_euler (benchmark::State &state)
  {
    auto population =
      make_population (static_cast<unsigned int> (state.range (0)), 2);
    auto gravity = cello::EffectRegistry::instance ()
                     .get ("gravity", "")
                     .create (values_with ("Acceleration", "0, 0, -9.81e6"));
    auto euler = cello::IntegratorRegistry::instance ()
                   .get ("semi-implicit Euler", "")
                   .create (cello::ParameterValues ());
    cello::StepContext context;
    context.dt = 1e-6;
    for (auto _ : state)
      {
        for (auto &f : population.forces)
          f.setZero ();
        gravity->add_forces (population, context);
        euler->advance (population, context.dt, 0.01);
        benchmark::DoNotOptimize (population.positions.data ());
      }
    state.SetItemsProcessed (state.iterations () * population.n_nodes ());
    state.counters["nodes"] = population.n_nodes ();
  }
  BENCHMARK (gravity_and_euler)->Arg (1000)->Unit (benchmark::kMicrosecond);
} // namespace

BENCHMARK_MAIN ();
