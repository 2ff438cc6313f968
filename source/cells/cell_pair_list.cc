#include <cello/cells/cell_pair_list.h>

#include <algorithm>

namespace cello
{
  namespace
  {
    // The skin, relative to the largest margin asked for: wider means
    // fewer broad-phase searches and more candidates to filter. On 10,000
    // packed aggregation cells (margins 0.5 and 1.5 µm) over 200 steps the
    // search ran 45, 17, 8, 5 and 3 times for 0.1, 0.25, 0.5, 1 and 2,
    // and from 0.25 up its cost (~0.4 ms a step) was lost in the noise of
    // the step (doc/performance.md).
    constexpr double skin_per_margin = 0.5;
  } // namespace


  void
  CellPairList::build ()
  {
    skin = skin_per_margin * largest_margin;
    // A little over margin + skin, so that rounding in the comparisons
    // below can never drop a pair the filter would keep.
    built_margin = largest_margin + 1.01 * skin;
    finder.find (box_lower, box_upper, built_margin, candidates);
    std::sort (candidates.begin (), candidates.end ());
    built_lower = box_lower;
    built_upper = box_upper;
    ++builds;
  }


  void
  CellPairList::update (const Population &p)
  {
    if (!used)
      return;
    compute_cell_boxes (p, box_lower, box_upper);
    bool moved = built_lower.size () != box_lower.size ();
    // A pair within m now was within m + skin at the build if no face of
    // either box has moved more than skin/2 since (per coordinate).
    const double half_skin = 0.5 * skin;
    for (std::size_t c = 0; c < box_lower.size () && !moved; ++c)
      moved =
        ((box_lower[c] - built_lower[c]).cwiseAbs ().maxCoeff () > half_skin ||
         (box_upper[c] - built_upper[c]).cwiseAbs ().maxCoeff () > half_skin);
    if (moved)
      build ();
  }


  const std::vector<CellPairList::Pair> &
  CellPairList::within (const Population &p, const double margin)
  {
    if (!used || margin > largest_margin)
      {
        used           = true;
        largest_margin = std::max (largest_margin, margin);
        compute_cell_boxes (p, box_lower, box_upper);
        build ();
      }
    answer.clear ();
    for (const Pair &pair : candidates)
      {
        const auto a = pair.first, b = pair.second;
        if ((box_lower[a].array () <= box_upper[b].array () + margin).all () &&
            (box_lower[b].array () <= box_upper[a].array () + margin).all ())
          answer.push_back (pair);
      }
    return answer;
  }
} // namespace cello
