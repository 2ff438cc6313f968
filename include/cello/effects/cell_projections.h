// Constraints projected cell by cell (the volume, the area): each cell's
// projection moves only its own nodes, so the cells run in parallel and
// the largest error does not depend on the order. An error cannot leave
// a parallel loop: the one of the lowest cell is thrown after it, the
// same whatever the number of threads.
#ifndef CELLO_EFFECTS_CELL_PROJECTIONS_H
#define CELLO_EFFECTS_CELL_PROJECTIONS_H

#include <cello/base/exceptions.h>
#include <cello/base/threads.h>

#include <algorithm>
#include <sstream>
#include <string>
#include <vector>

namespace cello
{
  /// cell_error[c] = project (c) for every cell; returns the largest.
  /// @p work_ns: what the pass costs on one thread (base/threads.h).
  /// With @p owned (Population::owned), ghost cells are projected too but
  /// their errors are left out (0): their owner reports them.
  template <typename Project>
  double
  project_cells (const unsigned int                n_cells,
                 const double                      work_ns,
                 std::vector<double>              &cell_error,
                 const Project                    &project,
                 const std::vector<unsigned char> *owned = nullptr)
  {
    long        failed_cell = -1;
    std::string failure;
    cell_error.assign (n_cells, 0.0);
    parallel_for (long (n_cells), work_ns, [&] (const long c) {
      try
        {
          cell_error[c] = project (unsigned (c));
        }
      catch (const RunError &e)
        {
#pragma omp critical(cello_cell_projection_failure)
          if (failed_cell < 0 || c < failed_cell)
            {
              failed_cell = c;
              failure     = e.what ();
            }
        }
    });
    if (failed_cell >= 0)
      throw RunError (failure);
    if (owned != nullptr)
      for (unsigned int c = 0; c < n_cells; ++c)
        if (!(*owned)[c])
          cell_error[c] = 0;
    return cell_error.empty ()
             ? 0
             : *std::max_element (cell_error.begin (), cell_error.end ());
  }

  /// "cell 3, relative <what> error 2e-9": where the largest error was.
  inline std::string
  worst_cell (const std::vector<double> &cell_error, const std::string &what)
  {
    const auto worst =
      std::max_element (cell_error.begin (), cell_error.end ());
    if (worst == cell_error.end ())
      return "";
    std::ostringstream place;
    place << "cell " << worst - cell_error.begin () << ", relative " << what
          << " error " << *worst;
    return place.str ();
  }
} // namespace cello

#endif
