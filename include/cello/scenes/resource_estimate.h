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
