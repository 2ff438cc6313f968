// The MPI ranks of a run, in one place: who this process is, and the
// reductions and gathers the time loop and the cell distribution use over
// MPI_COMM_WORLD. Every call also works when MPI does not run (one
// process): a reduction then returns its argument, a gather its input.
// The reductions are collective whenever MPI runs on several ranks: a
// caller whose ranks hold copies of the same cells (replicated, not
// distributed) must not sum over them.
#ifndef CELLO_BASE_MPI_H
#define CELLO_BASE_MPI_H

#include <cstddef>
#include <cstdint>
#include <vector>

namespace cello
{
  /// Whether MPI is running (started and not finished).
  bool
  mpi_running ();

  /// This process's MPI rank and the number of ranks (0 and 1 when MPI
  /// does not run).
  int
  mpi_rank ();
  int
  mpi_ranks ();

  /// False on MPI ranks other than 0, which compute but write nothing.
  bool
  is_output_rank ();

  /**
   * True for the one process of a run that prints: MPI rank 0, also
   * before MPI is started (from the launcher's rank variable, so that an
   * error in the scene file is printed once under mpirun).
   */
  bool
  is_lead_process ();

  /// True for a process that an MPI launcher started as one of several
  /// ranks (read from its environment, before MPI runs).
  bool
  launched_on_several_ranks ();

  /// Every rank waits for all (nothing without MPI).
  void
  mpi_barrier ();

  /// Stops every rank with @p code (MPI_Abort), or this process without
  /// MPI.
  [[noreturn]] void
  abort_all_ranks (int code);

  /// What combines the ranks' values.
  enum class Reduction
  {
    sum,
    max,
    min
  };

  /// @p values[0..n) combined element by element over all ranks, in
  /// place, the same on every rank (MPI_Allreduce).
  void
  reduce_over_ranks (double *values, std::size_t n, Reduction how);
  void
  reduce_over_ranks (int *values, std::size_t n, Reduction how);
  void
  reduce_over_ranks (unsigned int *values, std::size_t n, Reduction how);
  void
  reduce_over_ranks (unsigned long *values, std::size_t n, Reduction how);
  void
  reduce_over_ranks (std::int64_t *values, std::size_t n, Reduction how);

  template <typename T>
  T
  sum_over_ranks (T value)
  {
    reduce_over_ranks (&value, 1, Reduction::sum);
    return value;
  }
  template <typename T>
  T
  max_over_ranks (T value)
  {
    reduce_over_ranks (&value, 1, Reduction::max);
    return value;
  }
  template <typename T>
  T
  min_over_ranks (T value)
  {
    reduce_over_ranks (&value, 1, Reduction::min);
    return value;
  }
  /// Element by element, in place.
  template <typename T>
  void
  reduce_over_ranks (std::vector<T> &values, const Reduction how)
  {
    reduce_over_ranks (values.data (), values.size (), how);
  }

  /// Rank 0's @p value on every rank (MPI_Bcast).
  int
  broadcast_from_rank_zero (int value);

  /// Every rank's @p value, in rank order, on every rank (MPI_Allgather).
  std::vector<unsigned int>
  all_gather (unsigned int value);

  /// Every MPI rank's @p mine, rank after rank (MPI_Allgatherv), on every
  /// rank (collective); @p offset, if given, receives where this rank's
  /// part starts.
  std::vector<double>
  gather_over_ranks (const std::vector<double> &mine,
                     std::size_t               *offset = nullptr);
} // namespace cello

#endif
