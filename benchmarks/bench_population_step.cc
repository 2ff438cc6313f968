// A population step of the aggregation scene's physics — shape memory,
// gravity, random motility, chemotaxis (fixed central field), contact,
// adhesion, the clump's fixed nodes, substrate and incompressibility,
// overdamped — through the real time loop (Simulator::step_cells), for
// 100, 1,000 and 10,000 icosahedral cells, either scattered at the
// scene's starting density (one cell per 2 × (14 µm)² of substrate, few
// contacts) or packed on a square lattice of pitch 8.8 µm, where most
// cells touch their neighbours (contact and adhesion at work, as in a
// grown aggregate). Reports node-steps per second; the growth of the cost
// with N is in doc/performance.md. Third argument: the number of threads
// (shape memory, incompressibility and chemotaxis run cells in parallel);
// fifth: the links of the shipped scenes (binding within a second,
// breaking by force) or the first version's (made at once, broken only by
// stretch), to show what the dynamic links cost.
#include <cello/scenes/scene.h>
#include <cello/scenes/simulator.h>

#include <benchmark/benchmark.h>

#include <omp.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <string>

namespace
{
  std::string
  write_scene (const long n_cells, const bool packed)
  {
    const std::string dir =
      "/tmp/cello-bench-population-" + std::to_string (getpid ());
    std::system (("mkdir -p " + dir).c_str ());
    const double  outer = 20 + 14 * std::sqrt (2.0 * n_cells / M_PI);
    std::ofstream prm (dir + "/population.prm");
    prm << "include " << CELLO_SOURCE_DIR << "/prms/include/aggregation.prm\n"
        << "subsection Scene\n  set Name = population-step\nend\n"
        << "subsection Field\n  set Type = fixed central\nend\n"
        << "subsection Cells\n  set Number of cells = " << n_cells
        << "\n  set Scatter radii = 20, " << outer
        << (packed ? "\n  set Placement = lattice\n  set Spacing = 8.8" : "")
        << "\nend\n";
    // Packed: no clump (the lattice covers the centre), so nothing pinned.
    if (packed)
      prm << "subsection Cells\n  set Clump cells = 0\nend\n"
          << "subsection Scene\n  set Effects = shape memory, gravity, "
             "random motility, chemotaxis, contact, adhesion, substrate, "
             "incompressibility\nend\n"
          << "subsection Adhesion\n  set Stiffness table = A A 1; B B 1; "
             "A B 0\nend\n";
    return dir + "/population.prm";
  }

  void
  population_step (benchmark::State &state)
  {
    omp_set_num_threads (int (state.range (2)));
    std::vector<std::string> notes;
    std::vector<std::string> overrides = {"Output/VTK=false",
                                          std::string ("Scene/Step guards=") +
                                            (state.range (3) ? "true"
                                                             : "false")};
    if (!state.range (4))
      for (const char *first_version :
           {"Adhesion/Binding time=0", "Adhesion/Bell rate=0"})
        overrides.push_back (first_version);
    cello::Scene scene =
      cello::Scene::load (write_scene (state.range (0), state.range (1)),
                          overrides,
                          notes);
    cello::RunOptions options;
    options.output_directory = "/tmp/cello-bench-population-output";
    cello::Simulator   simulator (scene, options);
    cello::StepContext context;
    context.dt = scene.settings.time_step;
    for (int s = 0; s < 20; ++s)
      simulator.step_cells (context);
    for (auto _ : state)
      {
        ++context.step;
        simulator.step_cells (context);
        context.time += context.dt;
      }
    state.SetItemsProcessed (state.iterations () * scene.population.n_nodes ());
    state.counters["cells"] = scene.population.n_cells ();
    state.SetLabel (std::string (state.range (1) ? "packed" : "scattered") +
                    ", " + std::to_string (state.range (2)) + " thread(s)" +
                    (state.range (3) ? "" : ", no step guards") +
                    (state.range (4) ? "" : ", first version's links"));
  }
  // Arguments: cells, packed, threads, step guards (Scene/Step guards),
  // dynamic links.
  BENCHMARK (population_step)
    ->ArgsProduct ({{100, 1000, 10000}, {0, 1}, {1, 2}, {1}, {1}})
    ->Unit (benchmark::kMillisecond)
    ->UseRealTime ();
  // What the guards cost: the same step with them off.
  BENCHMARK (population_step)
    ->ArgsProduct ({{10000}, {0, 1}, {1}, {0}, {1}})
    ->Unit (benchmark::kMillisecond)
    ->UseRealTime ();
  // What the dynamic links cost: the first version's links.
  BENCHMARK (population_step)
    ->ArgsProduct ({{1000, 10000}, {1}, {1}, {1}, {0}})
    ->Unit (benchmark::kMillisecond)
    ->UseRealTime ();
} // namespace

BENCHMARK_MAIN ();
