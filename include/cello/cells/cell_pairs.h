// The broad phase of cell–cell interactions: the pairs of cells whose
// axis-aligned bounding boxes, grown by a margin, overlap. A uniform grid
// whose pitch is the largest box plus the margin, hashed into a table of
// linked lists: O(N) per call, and no allocation once the arrays have
// grown to the population.
#ifndef CELLO_CELLS_CELL_PAIRS_H
#define CELLO_CELLS_CELL_PAIRS_H

#include <cello/cells/population.h>

#include <utility>
#include <vector>

namespace cello
{
  /// Each cell's axis-aligned bounding box, into @p lower and @p upper.
  void
  compute_cell_boxes (const Population  &p,
                      std::vector<Vec3> &lower,
                      std::vector<Vec3> &upper);

  class CellPairFinder
  {
  public:
    using Pair = std::pair<unsigned int, unsigned int>;

    /// Fills @p pairs (first < second, each pair once) for @p margin, µm.
    void
    find (const Population &p, double margin, std::vector<Pair> &pairs);

    /// The same for given boxes, one per cell (lower and upper are not
    /// kept).
    void
    find (const std::vector<Vec3> &box_lower,
          const std::vector<Vec3> &box_upper,
          double                   margin,
          std::vector<Pair>       &pairs);

    /// The bounding boxes of the last find(), per cell.
    std::vector<Vec3> lower, upper;

  private:
    std::vector<int>  head, next;
    std::vector<long> key_x, key_y, key_z;
  };
} // namespace cello

#endif
