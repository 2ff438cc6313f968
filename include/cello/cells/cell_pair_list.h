// The pairs of cells within interaction range, shared by every effect of a
// step (contact's repulsion, adhesion's new links): one list, built by the
// broad phase (cells/cell_pairs.h) with a margin plus a skin and kept while
// no face of a cell's bounding box has moved more than half the skin since
// (a Verlet list over cells). A request for a margin m filters the list by
// the boxes of now, so its answer is exactly the pairs whose boxes grown by
// m overlap now — what a fresh search finds — in sorted order, however
// long ago the list was built: the skin changes the cost, never the pairs.
//
// The time loop calls update() whenever the nodes may have moved (before
// the forces, before the after-step events); the effects call within().
#ifndef CELLO_CELLS_CELL_PAIR_LIST_H
#define CELLO_CELLS_CELL_PAIR_LIST_H

#include <cello/cells/cell_pairs.h>

#include <vector>

namespace cello
{
  class CellPairList
  {
  public:
    using Pair = CellPairFinder::Pair;

    /// The cells' bounding boxes now; rebuilds the candidate list if a box
    /// face has moved more than half the skin since it was built (or the
    /// cells changed). Does nothing until within() has been asked once.
    void
    update (const Population &p);

    /// The pairs (first < second, sorted) whose boxes, grown by @p margin
    /// (µm), overlap at the last update(). Valid until the next call.
    const std::vector<Pair> &
    within (const Population &p, double margin);

    /// The cells' boxes at the last update().
    const std::vector<Vec3> &
    lower () const
    {
      return box_lower;
    }
    const std::vector<Vec3> &
    upper () const
    {
      return box_upper;
    }

    /// The cells are others (moved between MPI ranks): the next update()
    /// rebuilds the list.
    void
    invalidate ()
    {
      built_lower.clear ();
      built_upper.clear ();
    }

    /// How often the broad phase has run (a deterministic cost).
    unsigned long
    n_builds () const
    {
      return builds;
    }

    /// Candidate pairs the list holds now.
    std::size_t
    n_candidates () const
    {
      return candidates.size ();
    }

  private:
    void
    build ();

    CellPairFinder                 finder;
    std::vector<Pair>              candidates, answer;
    std::vector<std::vector<Pair>> range_answers; ///< within()'s, per range
    std::vector<Vec3> box_lower, box_upper, built_lower, built_upper;
    double            largest_margin = -1; ///< asked for so far
    double            built_margin   = -1; ///< covered by the candidates
    double            skin           = 0;
    bool              used           = false;
    unsigned long     builds         = 0;
  };
} // namespace cello

#endif
