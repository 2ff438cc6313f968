// Dynamic links and aggregates (§4.1). When two cells come close, a link
// joins their two closest facets (closest by facet centroids, within the
// link distance): each node of one facet targets the nearest node of the
// other and vice versa, through LAFs whose stiffness comes from the
// differentiation table k(type_i, type_j); a pair whose k is 0 never
// links (A/B "without effect"). A linked node pair pulls both ways, equal
// and opposite, so links conserve momentum. A link breaks when one of its
// node pairs is stretched beyond the break length. Aggregates follow the
// links: each step the connected components of the link graph are found
// afresh (union–find), which creates, merges, splits and destroys them
// exactly as the links say; a cell alone is in no aggregate (−1).
//
// The statistics this effect reports: number of aggregates, the largest
// aggregate (cells), links, the homotypic fraction of links, and a
// segregation index — the fraction of neighbouring cell pairs (centroids
// closer than the neighbour distance) of the same type — with its
// expectation if the types were relabelled at random among the same cells.
#include <cello/cells/cell_pairs.h>
#include <cello/effects/interface.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <sstream>

namespace cello
{
  namespace
  {
    struct Link
    {
      unsigned int a, b;        ///< cells, a < b
      unsigned int pairs[6][2]; ///< linked nodes (global)
      unsigned int n_pairs = 0;
      double       k       = 0;
    };


    class Adhesion : public Effect
    {
    public:
      static void
      declare_parameters (SectionSpec &section)
      {
        section.declare ("Stiffness table",
                         "A A 1; B B 1; A B 0",
                         Pattern::text (),
                         "pN/µm",
                         "The differentiation table: 'T1 T2 k' triples "
                         "separated by ';' over the names of Cells/Types "
                         "(order within a pair does not matter; a pair not "
                         "listed has k = 0 and never links).");
        section.declare ("Link distance",
                         "1",
                         Pattern::real (0),
                         "µm",
                         "Two cells link when the centroids of their closest "
                         "facets are closer than this.");
        section.declare ("Break length",
                         "3",
                         Pattern::real (0),
                         "µm",
                         "A link breaks when one of its node pairs is farther "
                         "apart than this.");
        section.declare ("Neighbour distance",
                         "12",
                         Pattern::real (0),
                         "µm",
                         "Cells whose centroids are closer are neighbours for "
                         "the segregation index.");
      }

      explicit Adhesion (const ParameterValues &section)
        : section (section)
        , link_distance (section.get_double ("Link distance"))
        , break_length (section.get_double ("Break length"))
        , neighbour_distance (section.get_double ("Neighbour distance"))
      {
        if (!(break_length > link_distance))
          section.fail ("Break length",
                        "must exceed Link distance, or links would break as "
                        "they form");
      }

      void
      initialize (Population &p) override
      {
        const unsigned int n = unsigned (p.type_names.size ());
        table.assign (n * n, 0.0);
        std::stringstream entries (section.get ("Stiffness table"));
        std::string       entry;
        while (std::getline (entries, entry, ';'))
          {
            std::istringstream words (entry);
            std::string        t1, t2, extra;
            double             k = 0;
            if (entry.find_first_not_of (" \t") == std::string::npos)
              continue;
            if (!(words >> t1 >> t2 >> k) || (words >> extra) || !(k >= 0))
              section.fail ("Stiffness table",
                            "'" + entry + "' is not 'TYPE TYPE k' with k >= 0");
            const auto i = type_index (p, t1), j = type_index (p, t2);
            table[i * n + j] = table[j * n + i] = k;
          }
        p.aggregate.assign (p.n_cells (), -1);
        parent.resize (p.n_cells ());
        size.resize (p.n_cells ());
        links.clear ();
      }

      void
      add_forces (Population &p, const StepContext &) override
      {
        for (const Link &link : links)
          for (unsigned int q = 0; q < link.n_pairs; ++q)
            {
              const unsigned int i = link.pairs[q][0], j = link.pairs[q][1];
              const Vec3         F = link.k * (p.positions[j] - p.positions[i]);
              p.forces[i] += F;
              p.forces[j] -= F;
            }
      }

      void
      after_step (Population &p, const StepContext &) override
      {
        // Breaks.
        const double break2 = break_length * break_length;
        const auto   before = links.size ();
        links.erase (std::remove_if (links.begin (),
                                     links.end (),
                                     [&] (const Link &link) {
                                       for (unsigned int q = 0;
                                            q < link.n_pairs;
                                            ++q)
                                         if ((p.positions[link.pairs[q][0]] -
                                              p.positions[link.pairs[q][1]])
                                               .squaredNorm () > break2)
                                           return true;
                                       return false;
                                     }),
                     links.end ());
        broken += before - links.size ();
        // New links between close cells not linked yet.
        finder.find (p, link_distance, pairs);
        linked.clear ();
        for (const Link &link : links)
          linked.emplace_back (link.a, link.b);
        std::sort (linked.begin (), linked.end ());
        const unsigned int n_types = unsigned (p.type_names.size ());
        for (const auto &[a, b] : pairs)
          {
            const double k = table[p.type[a] * n_types + p.type[b]];
            if (k == 0 || std::binary_search (linked.begin (),
                                              linked.end (),
                                              CellPairFinder::Pair (a, b)))
              continue;
            Link link;
            if (closest_facets (p, a, b, link))
              {
                link.k = k;
                links.push_back (link);
                ++made;
              }
          }
        update_aggregates (p);
      }

      double
      stiffness (const Population &) const override
      {
        // A node in a few links, each pulling both ways.
        double largest = 0;
        for (const double k : table)
          largest = std::max (largest, k);
        return 6 * largest;
      }

      void
      report (const Population &p, Observables &o) const override
      {
        unsigned int n_aggregates = 0, largest = p.n_cells () > 0 ? 1 : 0;
        for (unsigned int c = 0; c < p.n_cells (); ++c)
          if (p.aggregate[c] == int (c))
            {
              ++n_aggregates;
              largest = std::max (largest, size[c]);
            }
        unsigned int homotypic = 0;
        for (const Link &link : links)
          homotypic += p.type[link.a] == p.type[link.b];
        o.emplace_back ("aggregates", double (n_aggregates));
        o.emplace_back ("largest_aggregate", double (largest));
        o.emplace_back ("links", double (links.size ()));
        o.emplace_back ("links_made", double (made));
        o.emplace_back ("links_broken", double (broken));
        o.emplace_back ("homotypic_link_fraction",
                        links.empty () ? 0.0
                                       : double (homotypic) / links.size ());
        const auto [index, random] = segregation (p);
        o.emplace_back ("segregation_index", index);
        o.emplace_back ("segregation_random", random);
      }

    private:
      unsigned int
      type_index (const Population &p, const std::string &name) const
      {
        const int t = p.type_index (name);
        if (t < 0)
          {
            std::string known;
            for (const auto &t : p.type_names)
              known += (known.empty () ? "'" : ", '") + t + "'";
            section.fail ("Stiffness table",
                          "names the type '" + name + "'; the types are " +
                            known);
          }
        return unsigned (t);
      }

      Vec3
      facet_centroid (const Population  &p,
                      const unsigned int c,
                      const Facet       &f) const
      {
        const unsigned int base = p.first_node[c];
        return (p.positions[base + f[0]] + p.positions[base + f[1]] +
                p.positions[base + f[2]]) /
               3.0;
      }

      // The two closest facets, if their centroids are within the link
      // distance; then each node of either targets the nearest node of the
      // other.
      bool
      closest_facets (const Population  &p,
                      const unsigned int a,
                      const unsigned int b,
                      Link              &link) const
      {
        const auto &fa = p.facets_of (a), &fb = p.facets_of (b);
        double      best = std::numeric_limits<double>::max ();
        unsigned    ia = 0, ib = 0;
        for (unsigned int i = 0; i < fa.size (); ++i)
          {
            const Vec3 ca = facet_centroid (p, a, fa[i]);
            for (unsigned int j = 0; j < fb.size (); ++j)
              {
                const double d =
                  (ca - facet_centroid (p, b, fb[j])).squaredNorm ();
                if (d < best)
                  {
                    best = d;
                    ia   = i;
                    ib   = j;
                  }
              }
          }
        if (best > link_distance * link_distance)
          return false;
        link.a             = a;
        link.b             = b;
        link.n_pairs       = 0;
        const auto nearest = [&] (const unsigned int node,
                                  const unsigned int other,
                                  const Facet       &facet) {
          unsigned int choice = 0;
          double       d      = std::numeric_limits<double>::max ();
          for (int v = 0; v < 3; ++v)
            {
              const unsigned int j = p.first_node[other] + facet[v];
              const double       e =
                (p.positions[j] - p.positions[node]).squaredNorm ();
              if (e < d)
                {
                  d      = e;
                  choice = j;
                }
            }
          return choice;
        };
        for (int v = 0; v < 3; ++v)
          {
            const unsigned int i          = p.first_node[a] + fa[ia][v];
            link.pairs[link.n_pairs][0]   = i;
            link.pairs[link.n_pairs++][1] = nearest (i, b, fb[ib]);
            const unsigned int j          = p.first_node[b] + fb[ib][v];
            link.pairs[link.n_pairs][0]   = j;
            link.pairs[link.n_pairs++][1] = nearest (j, a, fa[ia]);
          }
        return true;
      }

      unsigned int
      root (unsigned int c)
      {
        while (parent[c] != c)
          c = parent[c] = parent[parent[c]];
        return c;
      }

      void
      update_aggregates (Population &p)
      {
        std::iota (parent.begin (), parent.end (), 0u);
        std::fill (size.begin (), size.end (), 0u);
        for (const Link &link : links)
          {
            const unsigned int x = root (link.a), y = root (link.b);
            if (x != y)
              parent[std::max (x, y)] = std::min (x, y);
          }
        for (unsigned int c = 0; c < p.n_cells (); ++c)
          ++size[root (c)];
        for (unsigned int c = 0; c < p.n_cells (); ++c)
          {
            const unsigned int r = root (c);
            p.aggregate[c]       = size[r] > 1 ? int (r) : -1;
          }
        // size[] is kept per root for report().
      }

      // (fraction of same-type neighbour pairs, its expectation under a
      // random relabelling of the types among the same cells), clump and
      // cells without neighbours left out of the relabelling.
      std::pair<double, double>
      segregation (const Population &p) const
      {
        const unsigned int clump = unsigned (p.clump_type ()); // or ~0u
        unsigned long      same = 0, total = 0;
        std::vector<bool>  involved (p.n_cells (), false);
        std::vector<Vec3>  centre (p.n_cells ());
        for (unsigned int c = 0; c < p.n_cells (); ++c)
          centre[c] = p.centroid (c);
        for (unsigned int a = 0; a < p.n_cells (); ++a)
          for (unsigned int b = a + 1; b < p.n_cells (); ++b)
            if (p.type[a] != clump && p.type[b] != clump &&
                (centre[a] - centre[b]).norm () < neighbour_distance)
              {
                ++total;
                same += p.type[a] == p.type[b];
                involved[a] = involved[b] = true;
              }
        if (total == 0)
          return {0, 0};
        std::vector<double> count (p.type_names.size (), 0.0);
        double              n = 0;
        for (unsigned int c = 0; c < p.n_cells (); ++c)
          if (involved[c])
            {
              ++count[p.type[c]];
              ++n;
            }
        double pairs_same = 0;
        for (const double m : count)
          pairs_same += m * (m - 1);
        return {double (same) / total, pairs_same / (n * (n - 1))};
      }

      const ParameterValues section;
      const double          link_distance, break_length, neighbour_distance;
      std::vector<double>   table;
      std::vector<Link>     links;
      std::vector<CellPairFinder::Pair> pairs, linked;
      CellPairFinder                    finder;
      std::vector<unsigned int>         parent, size;
      unsigned long                     made = 0, broken = 0;
    };
  } // namespace

  CELLO_REGISTER_EFFECT (Adhesion,
                         "adhesion",
                         "Adhesion",
                         "dynamic links between the closest facets of cells "
                         "in contact, and the aggregates they form")
} // namespace cello
