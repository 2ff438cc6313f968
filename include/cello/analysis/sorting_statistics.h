// How sorted an aggregate is, measured on its contact graph (who touches
// whom), for any number of cell groups:
// - the segregation index: the fraction of contacts between cells of the
//   same group (1 − the heterotypic contact fraction of Graner & Glazier);
// - its distribution under random relabelling of the groups among the same
//   cells (a seeded permutation test: the contacts stay, the labels are
//   shuffled), as mean, standard deviation, z-score and one-sided p-value
//   (1 + #{relabellings at least as segregated}) / (1 + #relabellings);
// - the same-group clusters (connected components of the same-group
//   contacts) and, per group, the fraction of its cells in its largest one.
// Only cells with a group (≥ 0) and at least one contact with another such
// cell count: the aggregated cells. Cost O(cells + contacts × relabellings).
#ifndef CELLO_ANALYSIS_SORTING_STATISTICS_H
#define CELLO_ANALYSIS_SORTING_STATISTICS_H

#include <cstdint>
#include <utility>
#include <vector>

namespace cello
{
  struct SortingStatistics
  {
    unsigned int        aggregated_cells = 0;
    unsigned int        contacts         = 0;
    double              index            = 0; ///< same-group contact fraction
    double              random_mean      = 0;
    double              random_sd        = 0;
    double              z                = 0; ///< 0 when random_sd is 0
    double              p                = 1;
    unsigned int        clusters         = 0;     ///< same-group clusters
    std::vector<double> largest_cluster_fraction; ///< per group
  };

  /**
   * @p group per cell (−1: not counted, such as the clump), @p n_groups
   * groups, @p edges the contacts (pairs of cells, each once), @p
   * permutations relabellings drawn from a generator seeded by @p seed.
   */
  SortingStatistics
  sorting_statistics (
    const std::vector<int>                                   &group,
    unsigned int                                              n_groups,
    const std::vector<std::pair<unsigned int, unsigned int>> &edges,
    unsigned int                                              permutations,
    std::uint64_t                                             seed);
} // namespace cello

#endif
