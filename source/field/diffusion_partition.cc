// The mesh's partition as the distributed cells see it: which rank owns
// the part of the substrate under a point (Parallel/Cell ownership =
// field partition; class in diffusion.h).
#include "diffusion.h"

#include <limits>

namespace cello
{
  namespace diffusion_field
  {

    // Each rank claims the points that locate() puts in one of its cells
    // (the point evaluation's own rule, so a point has one owner however
    // many ranks' cells touch it), after the O(1) test against its box;
    // an MPI_MIN gives every rank every claim. A point no rank claims
    // (outside the mesh) goes to the nearest part's box, which every rank
    // knows alike (rank_boxes).
    std::vector<int>
    Diffusion::owning_ranks (const std::vector<Vec3> &points)
    {
      const int ranks = int (Utilities::MPI::n_mpi_processes (communicator));
      const int me    = int (Utilities::MPI::this_mpi_process (communicator));
      std::vector<int> owner (points.size (), ranks); // ranks: unclaimed
      std::pair<Triangulation<dim>::active_cell_iterator, Point<dim>> found;
      for (std::size_t i = 0; i < points.size (); ++i)
        {
          const Point<dim> p (points[i][0] - chemo.centre[0],
                              points[i][1] - chemo.centre[1]);
          if (rank_boxes[me].point_inside (p) && locate (p, found))
            owner[i] = me;
        }
      MPI_Allreduce (MPI_IN_PLACE,
                     owner.data (),
                     int (owner.size ()),
                     MPI_INT,
                     MPI_MIN,
                     communicator);
      for (std::size_t i = 0; i < points.size (); ++i)
        if (owner[i] == ranks)
          {
            const Point<dim> p (points[i][0] - chemo.centre[0],
                                points[i][1] - chemo.centre[1]);
            double           nearest = std::numeric_limits<double>::infinity ();
            for (int r = 0; r < ranks; ++r)
              {
                const auto &[lower, upper] =
                  rank_boxes[r].get_boundary_points ();
                if (lower[0] > upper[0])
                  continue; // an empty part
                double squared = 0;
                for (unsigned int d = 0; d < dim; ++d)
                  {
                    const double out =
                      std::max ({lower[d] - p[d], p[d] - upper[d], 0.0});
                    squared += out * out;
                  }
                if (squared < nearest)
                  {
                    nearest  = squared;
                    owner[i] = r;
                  }
              }
          }
      return owner;
    }

  } // namespace diffusion_field
} // namespace cello
