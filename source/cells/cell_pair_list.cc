#include <cello/base/threads.h>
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

    // The candidates [begin, end) whose boxes grown by @p margin overlap,
    // into @p out; how many. Every coordinate is tested and the pair
    // written whether kept or not: no branch on the outcome, which is
    // unpredictable.
    std::size_t
    pairs_within (const CellPairList::Pair *candidates,
                  const long                begin,
                  const long                end,
                  const Vec3               *lower,
                  const Vec3               *upper,
                  const double              margin,
                  CellPairList::Pair       *out)
    {
      std::size_t n = 0;
      for (long q = begin; q < end; ++q)
        {
          const auto  a = candidates[q].first, b = candidates[q].second;
          const Vec3 &la = lower[a], &ua = upper[a], &lb = lower[b],
                     &ub = upper[b];
          const bool keep =
            (la[0] <= ub[0] + margin) & (la[1] <= ub[1] + margin) &
            (la[2] <= ub[2] + margin) & (lb[0] <= ua[0] + margin) &
            (lb[1] <= ua[1] + margin) & (lb[2] <= ua[2] + margin);
          out[n] = candidates[q];
          n += keep;
        }
      return n;
    }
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
    // The candidates in ranges, each range's pairs into its own list, the
    // lists joined in range order: the pairs in sorted order on any number
    // of threads. ~5 ns a candidate on one thread (10,000 packed
    // aggregation cells, 39,000 candidates).
    const long   n      = long (candidates.size ());
    const double cost   = 5.0 * n;
    const int    ranges = n_ranges_for (cost);
    range_answers.resize (ranges);
    parallel_ranges (n,
                     ranges,
                     cost,
                     [&] (const int r, const long begin, const long end) {
                       std::vector<Pair> &out =
                         ranges == 1 ? answer : range_answers[r];
                       out.resize (std::size_t (end - begin));
                       out.resize (pairs_within (candidates.data (),
                                                 begin,
                                                 end,
                                                 box_lower.data (),
                                                 box_upper.data (),
                                                 margin,
                                                 out.data ()));
                     });
    if (ranges > 1)
      {
        answer.clear ();
        for (const std::vector<Pair> &part : range_answers)
          answer.insert (answer.end (), part.begin (), part.end ());
      }
    return answer;
  }
} // namespace cello
