// The diffusion field's two hot paths, set-up excluded:
// - one Crank–Nicolson step (matrices and preconditioner reused) on the
//   square [−500, 500]² with 2^N × 2^N Q1 cells (N = 10: 1.05 M DoFs), with
//   D = 1000, λ = 0.1, dt = 0.01 (D dt/h² ≈ 10), beside a STREAM-like triad
//   measured in the same run so that the step's achieved bandwidth can be
//   compared with what the machine delivers;
// - batched value-and-gradient evaluation at spatially coherent points
//   (clusters of 12 "nodes" a few µm apart, moved a little between calls)
//   on a 512² (262k-cell) mesh, and VectorTools::point_gradient per point
//   (the field's reference path) on the same points for the speed-up;
// - point evaluation on every domain type (the uniform square, the square
//   refined at the source, the disc, a gmsh mesh file) at 40,000 points,
//   points per second of wall time, to compare 1 and 2 ranks per point.
// Run under `mpirun -np 2` for two ranks (the triad then runs on both;
// the point evaluations run a fixed number of iterations, so that the
// ranks meet in every MPI sum).
#include <cello/scenes/cell_distribution.h>
#include <cello/scenes/scene.h>

#include <benchmark/benchmark.h>

#include <malloc.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <fstream>
#include <map>
#include <memory>
#include <numeric>
#include <random>
#include <string>

namespace
{
  std::string
  write_scene (const int          refinement,
               const std::string &preconditioner,
               const double       tolerance)
  {
    const std::string dir =
      "/tmp/cello-bench-field-" + std::to_string (getpid ());
    std::system (("mkdir -p " + dir).c_str ());
    const std::string path = dir + "/field.prm";
    std::ofstream     prm (path);
    prm << "subsection Scene\n  set Time step = 0.01\nend\n"
           "subsection Cells\n  set Number of cells = 0\nend\n"
           "subsection Field\n  set Type = diffusion\n"
           "  set Source radius = 10\n"
           "  set Diffusion coefficient = 1000\n  set Decay rate = 0.1\n"
           "  subsection Diffusion\n"
           "    set Refinement = "
        << refinement << "\n    set Preconditioner = " << preconditioner
        << "\n    set Solver tolerance = " << tolerance
        << "\n    set Error annulus = 399, 400\n  end\nend\n";
    return path;
  }

  // The scenes, one per configuration, built once (their set-up is not
  // timed) and destroyed by main() while MPI, which ends with the static
  // destructors, is still running.
  std::map<std::string, std::unique_ptr<cello::Scene>> scenes;
  /// Heap that building each scene took (small blocks and mmap-ed ones).
  std::map<const cello::Scene *, double> setup_bytes;

  double
  heap_in_use ()
  {
    const auto m = mallinfo2 ();
    return double (m.uordblks) + double (m.hblkhd);
  }

  cello::Scene &
  scene_for (const int refinement, const std::string &pc, const double tol)
  {
    const std::string key =
      std::to_string (refinement) + pc + std::to_string (tol);
    auto &s = scenes[key];
    if (!s)
      {
        std::vector<std::string> notes;
        const double             before = heap_in_use ();
        s                               = std::make_unique<cello::Scene> (
          cello::Scene::load (write_scene (refinement, pc, tol), {}, notes));
        setup_bytes[s.get ()] = heap_in_use () - before;
      }
    return *s;
  }

  double
  observable (const cello::Field &field, const std::string &name)
  {
    std::vector<std::pair<std::string, double>> o;
    field.report (o);
    for (const auto &[key, value] : o)
      if (key == name)
        return value;
    return 0;
  }

  const char *preconditioners[] = {"Jacobi", "BoomerAMG"};

  // A field scene on one of the domain types, 65,536 cells or so each.
  const char *domain_names[] = {"square",
                                "refined square",
                                "disc",
                                "mesh file"};

  cello::Scene &
  domain_scene (const int domain)
  {
    const std::string key = std::string ("domain ") + domain_names[domain];
    auto             &s   = scenes[key];
    if (s)
      return *s;
    const std::string dir =
      "/tmp/cello-bench-field-" + std::to_string (getpid ());
    std::system (("mkdir -p " + dir).c_str ());
    const std::string path =
      dir + "/domain-" + std::to_string (domain) + ".prm";
    {
      std::ofstream prm (path);
      prm << "subsection Scene\n  set Time step = 0.01\nend\n"
             "subsection Cells\n  set Number of cells = 0\nend\n"
             "subsection Field\n  set Type = diffusion\n"
             "  set Source radius = 40\n"
             "  set Diffusion coefficient = 1000\n  set Decay rate = 0.1\n"
             "  subsection Diffusion\n";
      if (domain != 2)
        prm << "    set Error annulus = 399, 400\n";
      if (domain == 0)
        prm << "    set Refinement = 8\n";
      else if (domain == 1)
        prm << "    set Refinement = 7\n    set Source refinement = 1\n"
               "    set Source refinement radius = 300\n";
      else if (domain == 2)
        prm << "    set Domain = disc\n    set Refinement = 6\n"
               "    set Error annulus = 299, 300\n";
      else
        prm << "    set Domain = mesh file\n    set Mesh file = "
            << CELLO_SOURCE_DIR << "/meshes/substrate-square.msh\n"
            << "    set Refinement = 7\n";
      prm << "  end\nend\n";
    }
    std::vector<std::string> notes;
    s = std::make_unique<cello::Scene> (cello::Scene::load (path, {}, notes));
    s->field->advance (0, 0.01);
    return *s;
  }

  void
  crank_nicolson_step (benchmark::State &state)
  {
    const std::string pc    = preconditioners[state.range (1)];
    const double      tol   = std::pow (10.0, -double (state.range (2)));
    cello::Scene     &scene = scene_for (state.range (0), pc, tol);
    const double      heap  = setup_bytes[&scene];
    cello::Field     &field = *scene.field;
    double            t     = 0;
    const double      dt    = 0.01;
    // The Rannacher start-up (two implicit half steps, another matrix)
    // and the first full step's set-up of the Crank–Nicolson system.
    for (int s = 0; s < 3; ++s, t += dt)
      field.advance (t, dt);
    for (auto _ : state)
      {
        field.advance (t, dt);
        t += dt;
      }
    // report() integrates over the mesh: outside the timed loop. The
    // iteration count of the last solve stands for all of them (CG needs
    // about the same each step once the start-up is over).
    const double iterations =
      observable (field, "field_solver_iterations") * state.iterations ();
    const double dofs = observable (field, "field_dofs");
    state.SetLabel (pc + ", tolerance 1e-" + std::to_string (state.range (2)));
    state.counters["dofs"]                 = dofs;
    state.counters["cg_iterations"]        = iterations / state.iterations ();
    state.counters["memory_bytes_per_dof"] = heap / dofs;
    // Bytes a CG iteration moves at least: the matrix (values + column
    // indices, 9 entries a row for Q1) once, and about 10 vector sweeps
    // (SpMV in/out, two dot products, three AXPYs, the Jacobi scaling).
    const double bytes_per_iteration = dofs * (9 * (8 + 4) + 10 * 8);
    state.counters["bandwidth_GBps"] =
      benchmark::Counter (iterations * bytes_per_iteration * 1e-9,
                          benchmark::Counter::kIsRate);
  }
  BENCHMARK (crank_nicolson_step)
    ->Args ({10, 0, 8})
    ->Args ({10, 1, 8})
    ->Args ({10, 0, 12})
    ->Iterations (20) // the same 20 steps (4 to 23) in every configuration
    ->Unit (benchmark::kMillisecond)
    ->UseRealTime ();

  // a[i] = b[i] + s c[i] on arrays far larger than the caches.
  void
  stream_triad (benchmark::State &state)
  {
    const std::size_t   n = std::size_t (1) << 25; // 3 × 256 MiB
    std::vector<double> a (n, 0.0), b (n, 1.0), c (n, 2.0);
    for (auto _ : state)
      {
        const double s = 3.0;
        for (std::size_t i = 0; i < n; ++i)
          a[i] = b[i] + s * c[i];
        benchmark::DoNotOptimize (a.data ());
        benchmark::ClobberMemory ();
      }
    state.counters["bandwidth_GBps"] =
      benchmark::Counter (double (state.iterations ()) * 3 * 8 * n * 1e-9,
                          benchmark::Counter::kIsRate);
  }
  BENCHMARK (stream_triad)->Unit (benchmark::kMillisecond)->UseRealTime ();

  // 12 nodes per "cell", the cells scattered over the inner half of the
  // domain, in the order a population stores them.
  std::vector<cello::Vec3>
  clustered_points (const std::size_t n_cells, std::mt19937 &random)
  {
    std::uniform_real_distribution<double> where (-250, 250), near (-4, 4);
    std::vector<cello::Vec3>               points;
    for (std::size_t c = 0; c < n_cells; ++c)
      {
        const cello::Vec3 centre (where (random), where (random), 0);
        for (int k = 0; k < 12; ++k)
          points.push_back (centre +
                            cello::Vec3 (near (random), near (random), 0));
      }
    return points;
  }

  void
  gradient_evaluation (benchmark::State &state)
  {
    cello::Scene &scene = scene_for (9, "Jacobi", 1e-8);
    scene.field->advance (0, 0.01);
    std::mt19937 random (7);
    auto         points = clustered_points (10000, random);
    std::uniform_real_distribution<double> jitter (-0.05, 0.05);
    std::vector<double>                    c;
    std::vector<cello::Vec3>               g;
    for (auto _ : state)
      {
        // Cells crawl a little between calls.
        state.PauseTiming ();
        for (auto &p : points)
          p += cello::Vec3 (jitter (random), jitter (random), 0);
        state.ResumeTiming ();
        scene.field->values_and_gradients (points, c, g);
        benchmark::DoNotOptimize (g.data ());
      }
    state.SetItemsProcessed (state.iterations () * points.size ());
    state.counters["dofs"] = observable (*scene.field, "field_dofs");
  }
  BENCHMARK (gradient_evaluation)->Unit (benchmark::kMillisecond);

  void
  point_gradient_reference (benchmark::State &state)
  {
    cello::Scene       &scene = scene_for (9, "Jacobi", 1e-8);
    std::mt19937        random (7);
    auto                points = clustered_points (20, random); // 240 points
    std::vector<double> c;
    std::vector<cello::Vec3> g;
    for (auto _ : state)
      {
        scene.field->reference_values_and_gradients (points, c, g);
        benchmark::DoNotOptimize (g.data ());
      }
    state.SetItemsProcessed (state.iterations () * points.size ());
  }
  BENCHMARK (point_gradient_reference)->Unit (benchmark::kMillisecond);

  void
  point_evaluation (benchmark::State &state)
  {
    cello::Scene &scene = domain_scene (int (state.range (0)));
    std::mt19937  random (11);
    // 3,334 cells of 12 nodes over the inner half of the domain (the disc's
    // radius is 300 µm, so its points are drawn inside 250 µm).
    const auto               points = clustered_points (3334, random);
    std::vector<double>      c;
    std::vector<cello::Vec3> g;
    for (auto _ : state)
      {
        scene.field->values_and_gradients (points, c, g);
        benchmark::DoNotOptimize (g.data ());
      }
    state.SetItemsProcessed (state.iterations () * points.size ());
    state.counters["dofs"] = observable (*scene.field, "field_dofs");
    state.counters["outside"] =
      observable (*scene.field, "field_points_outside");
    state.SetLabel (domain_names[state.range (0)]);
  }
  BENCHMARK (point_evaluation)
    ->DenseRange (0, 3)
    ->Iterations (20)
    ->Unit (benchmark::kMillisecond)
    ->UseRealTime ();

  // The same 40,000 points held as cells distributed over the ranks hold
  // them: the cells sorted along an axis (the second argument: 0 = x,
  // 1 = y) and cut into one slab a rank (what the bisection of the
  // centroids makes on two ranks), each rank passing its own points
  // (values_and_gradients_of_own_points()). p4est splits the square
  // domains in y on two ranks, so cutting the cells in x sends half of a
  // rank's points to the other, and in y almost none. Items are all
  // ranks' points, so points per second compare with point_evaluation's
  // on one rank.
  void
  own_point_evaluation (benchmark::State &state)
  {
    cello::Scene            &scene = domain_scene (int (state.range (0)));
    std::mt19937             random (11);
    const auto               points  = clustered_points (3334, random);
    const auto               rank    = std::size_t (cello::mpi_rank ());
    const auto               ranks   = std::size_t (cello::mpi_ranks ());
    const std::size_t        n_cells = points.size () / 12;
    std::vector<std::size_t> order (n_cells);
    std::iota (order.begin (), order.end (), 0);
    const auto axis = long (state.range (1));
    std::sort (order.begin (), order.end (), [&] (auto a, auto b) {
      return points[12 * a][axis] < points[12 * b][axis];
    });
    std::vector<cello::Vec3> mine;
    for (std::size_t k = n_cells * rank / ranks;
         k < n_cells * (rank + 1) / ranks;
         ++k)
      mine.insert (mine.end (),
                   points.begin () + long (12 * order[k]),
                   points.begin () + long (12 * order[k] + 12));
    std::vector<double>      c;
    std::vector<cello::Vec3> g;
    for (auto _ : state)
      {
        scene.field->values_and_gradients_of_own_points (mine, c, g);
        benchmark::DoNotOptimize (g.data ());
      }
    state.SetItemsProcessed (state.iterations () * points.size ());
    state.counters["outside"] =
      observable (*scene.field, "field_points_outside");
    state.SetLabel (std::string (domain_names[state.range (0)]) +
                    (axis == 0 ? ", cells cut in x" : ", cells cut in y"));
  }
  BENCHMARK (own_point_evaluation)
    ->ArgsProduct ({{0, 1, 2, 3}, {0, 1}})
    ->Iterations (20)
    ->Unit (benchmark::kMillisecond)
    ->UseRealTime ();
} // namespace

int
main (int argc, char **argv)
{
  benchmark::Initialize (&argc, argv);
  if (benchmark::ReportUnrecognizedArguments (argc, argv))
    return 1;
  benchmark::RunSpecifiedBenchmarks ();
  scenes.clear ();
  benchmark::Shutdown ();
  return 0;
}
