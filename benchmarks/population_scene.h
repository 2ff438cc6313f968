// The population scenes of the step benchmarks: the aggregation scene's
// physics (shape memory, gravity, random motility, chemotaxis in the fixed
// central field, contact, adhesion, the clump's fixed nodes, substrate,
// incompressibility, overdamped) for any number of icosahedral cells laid
// out one of three ways:
// - scattered: at the shipped scene's density, 36 cells on the annulus of
//   radii 40 and 150 µm, so 1,824 µm² of substrate a cell (few contacts);
// - dense: 392 µm² a cell (the annulus from 20 µm of area 2 × (14 µm)² a
//   cell; 4.7× the shipped density), the first version of the benchmark;
// - packed: a square lattice of pitch 8.8 µm and no clump, where every
//   cell touches its neighbours (contact and adhesion at work, as in a
//   grown aggregate).
#ifndef CELLO_BENCHMARKS_POPULATION_SCENE_H
#define CELLO_BENCHMARKS_POPULATION_SCENE_H

#include <cello/base/wait_policy.h>
#include <cello/scenes/scene.h>
#include <cello/scenes/simulator.h>

#include <benchmark/benchmark.h>

#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>

namespace cello_benchmarks
{
  enum class Layout
  {
    scattered = 0,
    dense     = 1,
    packed    = 2
  };

  inline const char *
  layout_name (const long layout)
  {
    return layout == 0 ? "scattered" : (layout == 1 ? "dense" : "packed");
  }

  /// Writes the scene under /tmp and returns its path.
  inline std::string
  write_population_scene (const long n_cells, const long layout)
  {
    const std::string dir =
      "/tmp/cello-bench-population-" + std::to_string (getpid ());
    std::system (("mkdir -p " + dir).c_str ());
    const double shipped_area = M_PI * (150.0 * 150 - 40 * 40) / 36;
    const double inner        = layout == long (Layout::scattered) ? 40 : 20;
    const double outer =
      layout == long (Layout::scattered)
        ? std::sqrt (inner * inner + n_cells * shipped_area / M_PI)
        : 20 + 14 * std::sqrt (2.0 * n_cells / M_PI);
    const std::string path = dir + "/population-" + std::to_string (n_cells) +
                             "-" + layout_name (layout) + ".prm";
    std::ofstream prm (path);
    prm << "include " << CELLO_SOURCE_DIR << "/prms/include/aggregation.prm\n"
        << "subsection Scene\n  set Name = population-step\nend\n"
        << "subsection Field\n  set Type = fixed central\nend\n"
        << "subsection Cells\n  set Number of cells = " << n_cells
        << "\n  set Scatter radii = " << inner << ", " << outer
        << (layout == long (Layout::packed)
              ? "\n  set Placement = lattice\n  set Spacing = 8.8"
              : "")
        << "\nend\n";
    // Packed: no clump (the lattice covers the centre), so nothing pinned.
    if (layout == long (Layout::packed))
      prm << "subsection Cells\n  set Clump cells = 0\nend\n"
          << "subsection Scene\n  set Effects = shape memory, gravity, "
             "random motility, chemotaxis, contact, adhesion, substrate, "
             "incompressibility\nend\n"
          << "subsection Adhesion\n  set Stiffness table = A A 1; B B 1; "
             "A B 0\nend\n";
    return path;
  }

  /// A population scene through the real time loop, stepped 20 times to
  /// warm up; step() is one more step.
  class PopulationStepper
  {
  public:
    PopulationStepper (const long                      n_cells,
                       const long                      layout,
                       const std::vector<std::string> &overrides)
      : scene (load (n_cells, layout, overrides))
      , simulator (scene, options ())
    {
      context.dt = scene.settings.time.time_step;
      for (int s = 0; s < 20; ++s)
        simulator.step_cells (context);
    }

    void
    step ()
    {
      ++context.step;
      simulator.step_cells (context);
      context.time += context.dt;
    }

    cello::Scene scene;

  private:
    static cello::Scene
    load (const long                      n_cells,
          const long                      layout,
          const std::vector<std::string> &overrides)
    {
      std::vector<std::string> notes;
      return cello::Scene::load (write_population_scene (n_cells, layout),
                                 overrides,
                                 notes);
    }
    static cello::RunOptions
    options ()
    {
      cello::RunOptions o;
      o.output_directory = "/tmp/cello-bench-population-output";
      return o;
    }
    cello::Simulator   simulator;
    cello::StepContext context;
  };

  /// The benchmarks' main, under the passive wait policy as cello runs
  /// (base/wait_policy.h).
  inline int
  run_as_cello_runs (int argc, char **argv)
  {
    cello::use_passive_wait_policy (2, argv);
    benchmark::Initialize (&argc, argv);
    benchmark::RunSpecifiedBenchmarks ();
    return 0;
  }
} // namespace cello_benchmarks

#endif
