// The cost of one output frame (output/): a statistics.csv row, a .pvd
// entry and the cells' .vtp, against the number of frames already written
// (10 to 10,000: the cost must stay flat, the files are appended to, not
// rewritten) and against the population (1,000 and 10,000 icosphere-2
// cells of 162 nodes, and 10,000 of 12), for the compressed (zlib), raw
// binary and ASCII .vtp.
// Wall time; the files go to a scratch directory under /tmp.
#include <cello/cells/population.h>
#include <cello/geometry/surface_mesh.h>
#include <cello/output/hdf5_trajectory.h>
#include <cello/output/statistics_table.h>
#include <cello/output/vtk_output.h>

#include <benchmark/benchmark.h>

#include <filesystem>
#include <string>

namespace
{
  cello::Population
  population (const long n_cells, const long level)
  {
    cello::Population p;
    p.type_names = {"A", "B"};
    const auto shape =
      p.add_shape (level == 0 ? cello::make_icosahedron (5)
                              : cello::make_icosphere (unsigned (level), 5));
    const long side = 100;
    for (long i = 0; i < n_cells; ++i)
      p.add_cell (shape,
                  cello::Vec3 (11.0 * double (i % side),
                               11.0 * double (i / side),
                               5),
                  unsigned (i % 2),
                  1e-7);
    p.forces.assign (p.n_nodes (), cello::Vec3 (0.1, 0.2, 0.3));
    return p;
  }

  std::string
  scratch (const std::string &name)
  {
    const auto directory =
      std::filesystem::temp_directory_path () / ("cello_bench_output_" + name);
    std::filesystem::remove_all (directory);
    std::filesystem::create_directories (directory / "vtk");
    return directory.string ();
  }

  cello::StatisticsTable::Row
  row (const double time)
  {
    cello::StatisticsTable::Row r{{"time", time}, {"step", time * 100}};
    for (int i = 0; i < 40; ++i)
      r.emplace_back ("observable_" + std::to_string (i), time * i + 0.1);
    return r;
  }

  // range(0): frames written before; range(1): cells (0: statistics and
  // .pvd only, no .vtp); range(2): 0 compressed, 1 binary, 2 ASCII;
  // range(3): the cells' icosphere level (0: the icosahedron, 12 nodes).
  void
  output_frame (benchmark::State &state)
  {
    const long               frames = state.range (0), cells = state.range (1);
    const cello::VtkEncoding encodings[] = {cello::VtkEncoding::compressed,
                                            cello::VtkEncoding::binary,
                                            cello::VtkEncoding::ascii};
    const auto               encoding    = encodings[state.range (2)];
    const cello::Population  p =
      population (std::max (cells, 1L), state.range (3));
    const std::string directory =
      scratch (std::to_string (frames) + "_" + std::to_string (cells));
    cello::StatisticsTable statistics;
    cello::PvdSeries       series;
    statistics.open (directory + "/statistics.csv");
    series.open (directory + "/cells.pvd");
    long        frame = 0;
    std::string name;
    for (; frame < frames; ++frame)
      {
        statistics.add_row (row (double (frame)));
        series.add (double (frame), "vtk/cells_00000.vtp");
      }
    for (auto _ : state)
      {
        name = "vtk/cells_" + std::to_string (frame % 4) + ".vtp";
        if (cells > 0)
          cello::write_cells_vtp (p, directory + "/" + name, encoding);
        series.add (double (frame), name);
        statistics.add_row (row (double (frame)));
        ++frame;
      }
    state.counters["frames before"] = double (frames);
    state.counters["nodes"]         = cells > 0 ? double (p.n_nodes ()) : 0;
    if (cells > 0)
      state.counters["vtp bytes"] =
        double (std::filesystem::file_size (directory + "/" + name));
    std::filesystem::remove_all (directory);
  }

  // The cells' frame in the HDF5 trajectory (Output/Format = hdf5): a
  // group of five datasets in cells.h5 and an entry of cells.xdmf.
  // range(0): frames written before; range(1): cells; range(2): level.
  void
  hdf5_frame (benchmark::State &state)
  {
    const long              frames = state.range (0), cells = state.range (1);
    const cello::Population p = population (cells, state.range (2));
    const std::string       directory =
      scratch ("h5_" + std::to_string (frames) + "_" + std::to_string (cells));
    cello::Hdf5Trajectory trajectory;
    trajectory.open (directory, p);
    unsigned int frame = 0;
    for (; frame < frames; ++frame)
      trajectory.write_frame (p, double (frame), frame);
    const auto before = std::filesystem::file_size (directory + "/cells.h5");
    for (auto _ : state)
      {
        trajectory.write_frame (p, double (frame), frame);
        ++frame;
      }
    state.counters["frames before"] = double (frames);
    state.counters["nodes"]         = double (p.n_nodes ());
    state.counters["bytes per frame"] =
      double (std::filesystem::file_size (directory + "/cells.h5") - before) /
      double (state.iterations ());
    std::filesystem::remove_all (directory);
  }
} // namespace

// (The frames are raw float64: 15.5 MB per 1,000 cells of 162 nodes, so
// the frames written before stay few enough for a scratch disk.)
BENCHMARK (hdf5_frame)
  ->ArgsProduct ({{10, 200}, {1000}, {2}})
  ->UseRealTime ()
  ->Unit (benchmark::kMillisecond);
BENCHMARK (hdf5_frame)
  ->ArgsProduct ({{10, 20}, {10000}, {2}})
  ->UseRealTime ()
  ->Unit (benchmark::kMillisecond);
BENCHMARK (hdf5_frame)
  ->ArgsProduct ({{10, 1000}, {10000}, {0}})
  ->UseRealTime ()
  ->Unit (benchmark::kMillisecond);

// The per-frame cost of the row and the .pvd entry alone, flat in frames.
BENCHMARK (output_frame)
  ->ArgsProduct ({{10, 100, 1000, 10000}, {0}, {0}, {0}})
  ->UseRealTime ()
  ->Unit (benchmark::kMicrosecond);
// With the cells' .vtp: 1,000 and 10,000 cells of 162 nodes, each
// encoding; and 10,000 icosahedral cells (the aggregation scenes' 12 nodes).
BENCHMARK (output_frame)
  ->ArgsProduct ({{10, 10000}, {1000, 10000}, {0, 1, 2}, {2}})
  ->UseRealTime ()
  ->Unit (benchmark::kMillisecond);
BENCHMARK (output_frame)
  ->ArgsProduct ({{10, 10000}, {10000}, {0, 1, 2}, {0}})
  ->UseRealTime ()
  ->Unit (benchmark::kMillisecond);

BENCHMARK_MAIN ();
