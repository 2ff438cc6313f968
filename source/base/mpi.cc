// The rank helpers of base/mpi.h over MPI_COMM_WORLD.
#include <cello/base/mpi.h>

#include <mpi.h>

#include <cstdlib>
#include <numeric>
#include <string>

namespace cello
{
  namespace
  {
    MPI_Op
    operation (const Reduction how)
    {
      switch (how)
        {
          case Reduction::sum:
            return MPI_SUM;
          case Reduction::max:
            return MPI_MAX;
          case Reduction::min:
            return MPI_MIN;
        }
      return MPI_SUM;
    }

    template <typename T>
    void
    reduce (T                 *values,
            const std::size_t  n,
            const Reduction    how,
            const MPI_Datatype type)
    {
      if (n == 0 || mpi_ranks () < 2)
        return;
      MPI_Allreduce (MPI_IN_PLACE,
                     values,
                     int (n),
                     type,
                     operation (how),
                     MPI_COMM_WORLD);
    }
  } // namespace


  bool
  mpi_running ()
  {
    int initialised = 0, finalised = 0;
    MPI_Initialized (&initialised);
    MPI_Finalized (&finalised);
    return initialised && !finalised;
  }


  int
  mpi_rank ()
  {
    int rank = 0;
    if (mpi_running ())
      MPI_Comm_rank (MPI_COMM_WORLD, &rank);
    return rank;
  }


  int
  mpi_ranks ()
  {
    int size = 1;
    if (mpi_running ())
      MPI_Comm_size (MPI_COMM_WORLD, &size);
    return size;
  }


  bool
  is_output_rank ()
  {
    return mpi_rank () == 0;
  }


  bool
  launched_on_several_ranks ()
  {
    for (const char *variable :
         {"OMPI_COMM_WORLD_SIZE", "PMIX_SIZE", "PMI_SIZE"})
      if (const char *size = std::getenv (variable))
        return std::atoi (size) > 1;
    return false;
  }


  bool
  is_lead_process ()
  {
    if (mpi_running ())
      return mpi_rank () == 0;
    for (const char *variable :
         {"OMPI_COMM_WORLD_RANK", "PMIX_RANK", "PMI_RANK"})
      if (const char *rank = std::getenv (variable))
        return std::string (rank) == "0";
    return true;
  }


  void
  mpi_barrier ()
  {
    if (mpi_running ())
      MPI_Barrier (MPI_COMM_WORLD);
  }


  void
  abort_all_ranks (const int code)
  {
    if (mpi_running ())
      MPI_Abort (MPI_COMM_WORLD, code);
    std::exit (code);
  }


  void
  reduce_over_ranks (double *values, const std::size_t n, const Reduction how)
  {
    reduce (values, n, how, MPI_DOUBLE);
  }
  void
  reduce_over_ranks (int *values, const std::size_t n, const Reduction how)
  {
    reduce (values, n, how, MPI_INT);
  }
  void
  reduce_over_ranks (unsigned int     *values,
                     const std::size_t n,
                     const Reduction   how)
  {
    reduce (values, n, how, MPI_UNSIGNED);
  }
  void
  reduce_over_ranks (unsigned long    *values,
                     const std::size_t n,
                     const Reduction   how)
  {
    reduce (values, n, how, MPI_UNSIGNED_LONG);
  }
  void
  reduce_over_ranks (std::int64_t     *values,
                     const std::size_t n,
                     const Reduction   how)
  {
    reduce (values, n, how, MPI_INT64_T);
  }


  int
  broadcast_from_rank_zero (int value)
  {
    if (mpi_ranks () > 1)
      MPI_Bcast (&value, 1, MPI_INT, 0, MPI_COMM_WORLD);
    return value;
  }


  std::vector<unsigned int>
  all_gather (unsigned int value)
  {
    std::vector<unsigned int> all (std::size_t (mpi_ranks ()), value);
    if (all.size () > 1)
      MPI_Allgather (&value,
                     1,
                     MPI_UNSIGNED,
                     all.data (),
                     1,
                     MPI_UNSIGNED,
                     MPI_COMM_WORLD);
    return all;
  }


  std::vector<double>
  gather_over_ranks (const std::vector<double> &mine, std::size_t *offset)
  {
    const int size = mpi_ranks (), rank = mpi_rank ();
    if (offset)
      *offset = 0;
    if (size < 2)
      return mine;
    int              n = int (mine.size ());
    std::vector<int> counts (size), offsets (size, 0);
    MPI_Allgather (&n, 1, MPI_INT, counts.data (), 1, MPI_INT, MPI_COMM_WORLD);
    std::partial_sum (counts.begin (), counts.end () - 1, offsets.begin () + 1);
    std::vector<double> all (std::size_t (offsets.back ()) +
                             std::size_t (counts.back ()));
    MPI_Allgatherv (mine.data (),
                    n,
                    MPI_DOUBLE,
                    all.data (),
                    counts.data (),
                    offsets.data (),
                    MPI_DOUBLE,
                    MPI_COMM_WORLD);
    if (offset)
      *offset = std::size_t (offsets[rank]);
    return all;
  }
} // namespace cello
