// Which cells touch: the pairs of cells in which a node of one lies within
// a gap of the other's surface (or inside it). The broad phase is the
// hashed grid of cells/cell_pairs.h (O(N)); the narrow phase tests only the
// nodes inside the other cell's bounding box grown by the gap, so the cost
// is O(pairs) for cells of a given mesh. This is the graph in which sorting
// is measured (analysis/sorting_statistics.h): who actually touches whom,
// not whose centroids happen to be close.
#ifndef CELLO_CELLS_CONTACT_GRAPH_H
#define CELLO_CELLS_CONTACT_GRAPH_H

#include <cello/cells/cell_pairs.h>
#include <cello/cells/population.h>

#include <vector>

namespace cello
{
  class ContactGraph
  {
  public:
    using Edge = CellPairFinder::Pair;

    /**
     * Fills @p edges (first < second, sorted) with the pairs of cells that
     * touch within @p gap (µm), among the cells whose @p included flag is
     * set (all cells when it is empty).
     */
    void
    find (const Population        &p,
          double                   gap,
          const std::vector<char> &included,
          std::vector<Edge>       &edges);

  private:
    bool
    node_near (const Population &p,
               unsigned int      a,
               unsigned int      b,
               double            gap) const;

    CellPairFinder    finder;
    std::vector<Edge> candidates;
  };
} // namespace cello

#endif
