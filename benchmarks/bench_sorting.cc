// The sorting statistics of one output (analysis/sorting_observer.h): the
// contact graph of a packed aggregate of icosahedral cells (a square
// lattice 1 µm wider than a cell, every cell touching its four
// neighbours within the 1.5 µm contact gap), the
// segregation index, 1,000 relabellings, the same-type clusters and the
// rearrangement since the previous output, for 100 to 10,000 cells. The
// cost per output should grow as the number of contacts (O(pairs)), not as
// the square of the cells (the centroid index it replaced). Reports
// contacts per second.
#include <cello/analysis/sorting_observer.h>
#include <cello/cells/population.h>
#include <cello/geometry/surface_mesh.h>

#include <benchmark/benchmark.h>

#include <cmath>

namespace
{
  cello::Population
  packed_lattice (const long n_cells)
  {
    cello::Population p;
    p.type_names       = {"A", "B"};
    p.type_group       = {0, 1};
    p.group_names      = {"A", "B"};
    const auto  shape  = p.add_shape (cello::make_icosahedron (5));
    cello::Vec3 extent = cello::Vec3::Zero ();
    for (const auto &v : p.shapes[shape].vertices)
      extent = extent.cwiseMax (v.cwiseAbs ());
    const double pitch_x = 2 * extent[0] + 1, pitch_y = 2 * extent[1] + 1;
    const long   side = long (std::ceil (std::sqrt (double (n_cells))));
    for (long i = 0; i < n_cells; ++i)
      p.add_cell (shape,
                  cello::Vec3 (pitch_x * double (i % side),
                               pitch_y * double (i / side),
                               5),
                  unsigned ((i * 7919) % 3 == 0), // a mixed labelling
                  1e-7);
    return p;
  }

  void
  sorting_output (benchmark::State &state)
  {
    const cello::Population p = packed_lattice (state.range (0));
    cello::ParameterValues  values;
    values.set ("Statistics", "true", {});
    values.set ("Contact gap", "1.5", {});
    values.set ("Permutations", "1000", {});
    cello::SortingObserver observer (values);
    unsigned long          output = 0;
    observer.measure (p, 0, output++);
    for (auto _ : state)
      {
        observer.measure (p, double (output), output);
        ++output;
      }
    const double contacts = double (observer.contacts ().size ());
    state.SetItemsProcessed (long (state.iterations () * contacts));
    state.counters["cells"]    = double (p.n_cells ());
    state.counters["contacts"] = contacts;
  }
  BENCHMARK (sorting_output)
    ->Arg (100)
    ->Arg (1000)
    ->Arg (10000)
    ->Unit (benchmark::kMillisecond)
    ->UseRealTime ();
} // namespace

BENCHMARK_MAIN ();
