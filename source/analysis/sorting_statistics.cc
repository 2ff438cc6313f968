#include <cello/analysis/sorting_statistics.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>

namespace cello
{
  namespace
  {
    unsigned int
    root (std::vector<unsigned int> &parent, unsigned int c)
    {
      while (parent[c] != c)
        c = parent[c] = parent[parent[c]];
      return c;
    }
  } // namespace


  SortingStatistics
  sorting_statistics (
    const std::vector<int>                                   &group,
    const unsigned int                                        n_groups,
    const std::vector<std::pair<unsigned int, unsigned int>> &edges,
    const unsigned int                                        permutations,
    const std::uint64_t                                       seed)
  {
    SortingStatistics s;
    s.largest_cluster_fraction.assign (n_groups, 0.0);
    // The aggregated cells, renumbered 0..n-1, and the counted contacts.
    const unsigned int        n_cells = unsigned (group.size ());
    std::vector<int>          local (n_cells, -1);
    std::vector<int>          label;
    std::vector<unsigned int> cell;
    std::vector<std::pair<unsigned int, unsigned int>> contacts;
    contacts.reserve (edges.size ());
    for (const auto &[a, b] : edges)
      {
        if (a == b || group[a] < 0 || group[b] < 0)
          continue;
        for (const unsigned int c : {a, b})
          if (local[c] < 0)
            {
              local[c] = int (label.size ());
              label.push_back (group[c]);
              cell.push_back (c);
            }
        contacts.emplace_back (unsigned (local[a]), unsigned (local[b]));
      }
    const unsigned int n = unsigned (label.size ());
    s.aggregated_cells   = n;
    s.contacts           = unsigned (contacts.size ());
    if (contacts.empty ())
      return s;

    const auto same_fraction = [&] (const std::vector<int> &l) {
      unsigned long same = 0;
      for (const auto &[a, b] : contacts)
        same += l[a] == l[b];
      return double (same) / double (contacts.size ());
    };
    s.index = same_fraction (label);

    // Same-group clusters by union–find over the same-group contacts.
    std::vector<unsigned int> parent (n), size (n, 0);
    std::iota (parent.begin (), parent.end (), 0u);
    for (const auto &[a, b] : contacts)
      if (label[a] == label[b])
        {
          const unsigned int x = root (parent, a), y = root (parent, b);
          if (x != y)
            parent[std::max (x, y)] = std::min (x, y);
        }
    std::vector<unsigned int> members (n_groups, 0), largest (n_groups, 0);
    for (unsigned int c = 0; c < n; ++c)
      {
        ++size[root (parent, c)];
        ++members[unsigned (label[c])];
      }
    for (unsigned int c = 0; c < n; ++c)
      if (parent[c] == c)
        {
          ++s.clusters;
          const unsigned int g = unsigned (label[c]);
          largest[g]           = std::max (largest[g], size[c]);
        }
    for (unsigned int g = 0; g < n_groups; ++g)
      s.largest_cluster_fraction[g] =
        members[g] > 0 ? double (largest[g]) / members[g] : 0.0;

    // The permutation test: the same contacts, the labels shuffled.
    if (permutations == 0)
      return s;
    std::seed_seq    sequence{std::uint32_t (seed), std::uint32_t (seed >> 32)};
    std::mt19937_64  generator (sequence);
    std::vector<int> shuffled = label;
    double           sum = 0, sum2 = 0;
    unsigned int     at_least = 0;
    for (unsigned int k = 0; k < permutations; ++k)
      {
        // Fisher–Yates with our own draw: std::shuffle's is not specified,
        // so it could differ between standard libraries.
        for (unsigned int i = n - 1; i > 0; --i)
          {
            const unsigned int j = unsigned (generator () % (i + 1));
            std::swap (shuffled[i], shuffled[j]);
          }
        const double x = same_fraction (shuffled);
        sum += x;
        sum2 += x * x;
        // A tie counts as at least as segregated (the conservative side).
        at_least += x >= s.index - 1e-12;
      }
    s.random_mean = sum / permutations;
    s.random_sd   = std::sqrt (
      std::max (0.0, sum2 / permutations - s.random_mean * s.random_mean) *
      permutations / std::max (1u, permutations - 1));
    s.z = s.random_sd > 0 ? (s.index - s.random_mean) / s.random_sd : 0.0;
    s.p = (1.0 + at_least) / (1.0 + permutations);
    return s;
  }
} // namespace cello
