// One full mechanics step of the cell object — shape memory (each form)
// and cytoskeleton links, or the membrane (shear, bending, optionally the
// exact area); semi-implicit Euler, exact incompressibility and the
// substrate — through the real time loop (Simulator::step_cells), on
// 1,000 cells of 162 nodes. Reports node-steps per second, the bytes of
// state per node, and checks that the step allocates nothing.
#include <cello/scenes/scene.h>
#include <cello/scenes/simulator.h>

#include <benchmark/benchmark.h>

// The counting operator new below hands out malloc memory that operator
// delete frees; GCC cannot see that the pair matches.
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"

#include <malloc.h>
#include <unistd.h>

#include <atomic>
#include <cstdlib>
#include <fstream>
#include <new>
#include <string>

namespace
{
  std::atomic<long> allocations{0};
}

void *
operator new (std::size_t size)
{
  allocations.fetch_add (1, std::memory_order_relaxed);
  if (void *p = std::malloc (size == 0 ? 1 : size))
    return p;
  throw std::bad_alloc ();
}
void
operator delete (void *p) noexcept
{
  std::free (p);
}
void
operator delete (void *p, std::size_t) noexcept
{
  std::free (p);
}
void *
operator new[] (std::size_t size)
{
  return operator new (size);
}
void
operator delete[] (void *p) noexcept
{
  std::free (p);
}
void
operator delete[] (void *p, std::size_t) noexcept
{
  std::free (p);
}

namespace
{
  // Shape memory in its three forms, then the membrane (shear and
  // bending) instead of shape memory and links, then with the area exact.
  const char *forms[] = {"energy",
                         "reaction to neighbours",
                         "paper",
                         "membrane",
                         "membrane + area"};

  std::string
  write_scene (const unsigned int n_cells, const char *form)
  {
    const std::string dir = "/tmp/cello-bench-" + std::to_string (getpid ());
    std::system (("mkdir -p " + dir).c_str ());
    // Horizontal links across the icosphere: node i to its antipode.
    {
      const auto    sphere = cello::make_icosphere (2, 5.0);
      std::ofstream links (dir + "/sphere.links");
      for (unsigned int i = 0; i < sphere.vertices.size (); ++i)
        for (unsigned int j = i + 1; j < sphere.vertices.size (); ++j)
          if ((sphere.vertices[i] + sphere.vertices[j]).norm () < 1e-9)
            links << i << ' ' << j << '\n';
    }
    const std::string model (form);
    const bool        membrane = model.rfind ("membrane", 0) == 0;
    std::ofstream     prm (dir + "/bench.prm");
    prm << "subsection Scene\n"
        << (membrane ? "  set Effects = membrane shear, membrane bending, " +
                         std::string (
                           model == "membrane + area" ? "surface area, " : "") +
                         "incompressibility, substrate, gravity\n"
                     : "  set Effects = shape memory, cytoskeleton, "
                       "incompressibility, substrate, gravity\n")
        << "  set Time step = 1e-5\n"
           "end\n"
           "subsection Cells\n"
           "  set Mesh = icosphere 2\n"
           "  set Number of cells = "
        << n_cells
        << "\n"
           "  set Height = 5\n"
           "end\n"
           "subsection Shape memory\n"
           "  set Form = "
        << form
        << "\n"
           "end\n"
           "subsection Cytoskeleton\n"
           "  set Links file = sphere.links\n"
           "end\n"
           "subsection Gravity\n"
           "  set Acceleration = 0, 0, -9.81e6\n"
           "end\n";
    return dir + "/bench.prm";
  }

  void
  full_cell_step (benchmark::State &state)
  {
    std::vector<std::string> notes;
    const std::size_t        heap_before = mallinfo2 ().uordblks;
    cello::Scene             scene =
      cello::Scene::load (write_scene (state.range (0), forms[state.range (1)]),
                          {},
                          notes);
    const std::string model (forms[state.range (1)]);
    state.SetLabel (
      model.rfind ("membrane", 0) == 0 ? model : "shape memory: " + model);
    cello::RunOptions options;
    options.output_directory = "/tmp/cello-bench-output";
    cello::Simulator simulator (scene, options);
    const double     heap_bytes =
      double (mallinfo2 ().uordblks) - double (heap_before);
    cello::StepContext context;
    context.dt = scene.settings.time.time_step;
    // Warm up into a steady state: cells resting on the substrate.
    for (int s = 0; s < 100; ++s)
      simulator.step_cells (context);
    for (auto _ : state)
      {
        ++context.step;
        simulator.step_cells (context);
        context.time += context.dt;
      }
    // Outside the timed loop, so that the harness's own allocations do not
    // count: ten more steps must allocate nothing.
    const long before = allocations.load ();
    for (int s = 0; s < 10; ++s)
      simulator.step_cells (context);
    const long  allocated = allocations.load () - before;
    const auto &p         = scene.population;
    state.SetItemsProcessed (state.iterations () * p.n_nodes ());
    state.counters["nodes"]              = p.n_nodes ();
    state.counters["allocs_in_10_steps"] = double (allocated);
    // State the step touches, per node: the population's arrays (x, v,
    // F, held direction, mass, mobility) and the simulator's scratch
    // positions; the volume projection's gradient and direction are
    // per block of four cells (effects/incompressibility.cc).
    const double per_node =
      4 * sizeof (cello::Vec3) + 2 * sizeof (double) + sizeof (cello::Vec3);
    state.counters["state_bytes_per_node"] = per_node;
    // Everything the scene and the time loop hold on the heap, per node.
    state.counters["heap_bytes_per_node"] = heap_bytes / p.n_nodes ();
  }
  BENCHMARK (full_cell_step)
    ->Args ({1000, 0})
    ->Args ({1000, 1})
    ->Args ({1000, 2})
    ->Args ({1000, 3})
    ->Args ({1000, 4})
    ->Unit (benchmark::kMillisecond);
} // namespace

BENCHMARK_MAIN ();
