// What a scene will cost, known before anything large is allocated: the
// peak memory (the process as loaded, plus so much per node and per field
// DoF, both measured on this code: doc/stability.md) and the work (node
// steps, field DoF-steps). A scene whose estimate exceeds the memory
// available, or Scene/Memory limit, is refused naming the entry that
// drives it.
#ifndef CELLO_SCENES_RESOURCE_ESTIMATE_H
#define CELLO_SCENES_RESOURCE_ESTIMATE_H

#include <string>

namespace cello
{
  struct ResourceEstimate
  {
    double baseline_bytes   = 0; ///< the process as loaded (its RSS now)
    double population_bytes = 0;
    double field_bytes      = 0;
    double samples_bytes    = 0; ///< Output/Field samples, at the end
    /// The cell pairs of the broad phase and their pushes (pairs_bytes).
    double cell_pairs = 0, pairs_bytes = 0;
    double cells      = 0;
    double nodes      = 0;
    double field_dofs = 0;
    double node_steps = 0; ///< nodes × steps (sub-steps come on top)
    /// node_steps is an upper bound (quasi-static: nodes × steps ×
    /// Static/Maximum iterations), not the expected work.
    bool   node_steps_bound = false;
    double field_dof_steps  = 0; ///< DoFs × field steps

    /// Heap per node of a population with the aggregation scene's effects
    /// (positions, velocities, forces, shape-memory frames, contact and
    /// adhesion scratch, the step guard's copy): 275–332 B measured
    /// (scene.memory_estimate, 100,000 and 10,000 cells), since random
    /// motility keeps each cell's stream as a count (660–700 B with a
    /// generator held per cell).
    static constexpr double bytes_per_node = 300;
    /// Per DoF of the diffusion field (mesh, DoF handler, three PETSc
    /// matrices, vectors, the reference tables): 1.24–1.34 kB measured for
    /// Q1 and Q2.
    static constexpr double bytes_per_field_dof = 1350;
    /// Once per diffusion field, whatever its size (PETSc's set-up, the
    /// finite element's tables, the solver's workspace): 10–12 MB measured
    /// on the 65² and 129² meshes.
    static constexpr double bytes_per_field_solver = 12e6;
    /// Per cell pair of the broad phase: the candidate and its copies in
    /// the lists of contact and adhesion (five pairs of 4-byte indices).
    static constexpr double bytes_per_pair = 40;
    /// Per push of contact's narrow phase (node, facet, weights, force).
    static constexpr double bytes_per_push = 64;
    /// Per point of Output/Field samples (the point, its weight, value and
    /// gradient, and its line of field_samples.csv).
    static constexpr double bytes_per_sample = 150;

    /// What the run writes (the output folder at its fullest: every frame
    /// and row, the checkpoints kept and one being written, the field
    /// samples and a failure dump), by what drives it.
    double frames             = 0; ///< output times
    double frame_bytes        = 0; ///< the cells' frames (VTK, HDF5)
    double field_frame_bytes  = 0; ///< the field's frames
    double checkpoint_bytes   = 0; ///< the checkpoints at once
    double statistics_bytes   = 0; ///< statistics.csv's rows
    double other_output_bytes = 0; ///< the field samples, a failure dump
    /// Per node and frame of the cells' .vtp, by Output/VTK encoding:
    /// 161–186 B raw ('binary'), 124–173 B as text ('ascii'), 32–61 B
    /// compressed (the demo, the red cell and the aggregation scenes;
    /// doc/stability.md), each bounded here by its largest with a margin.
    static constexpr double vtp_bytes_per_node_binary     = 190;
    static constexpr double vtp_bytes_per_node_ascii      = 190;
    static constexpr double vtp_bytes_per_node_compressed = 70;
    /// Per frame file, whatever its size (the XML, the per-cell arrays, its
    /// line in cells.pvd): 4–7 kB for the 66-node cell of compression-cell1.
    static constexpr double vtp_bytes_per_frame = 5000;
    /// Per node and frame of cells.h5 (positions, velocities, cell data).
    static constexpr double hdf5_bytes_per_node = 60;
    /// Per DoF and frame of the field's .vtu: 18 B measured (65² and 129²
    /// meshes).
    static constexpr double field_vtu_bytes_per_dof = 24;
    /// Per node and per field DoF of a checkpoint: 213 B and 190 B
    /// measured (the aggregation scenes with the fixed and the diffusion
    /// field).
    static constexpr double checkpoint_bytes_per_node = 240;
    static constexpr double checkpoint_bytes_per_dof  = 220;
    /// A row of statistics.csv (up to ~60 columns of 12 digits).
    static constexpr double bytes_per_statistics_row = 1200;

    double
    disk_bytes () const
    {
      return frame_bytes + field_frame_bytes + checkpoint_bytes +
             statistics_bytes + other_output_bytes;
    }

    double
    peak_bytes () const
    {
      return baseline_bytes + population_bytes + field_bytes + samples_bytes +
             pairs_bytes;
    }
  };

  /// The resident set size of this process now, bytes (0 if unknown).
  double
  current_rss_bytes ();

  /// The largest resident set size of this process so far, bytes.
  double
  peak_rss_bytes ();

  /// MemAvailable of /proc/meminfo, bytes (0 if unknown).
  double
  available_memory_bytes ();

  /// "185 MB", "3.2 GB": a size for a message.
  std::string
  describe_bytes (double bytes);
} // namespace cello

#endif
