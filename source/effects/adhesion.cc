// Dynamic links and aggregates (§4.1). When two cells come close, a link
// joins their two closest facets (closest by facet centroids, within the
// link distance): each node of one facet targets the nearest node of the
// other and vice versa, through LAFs whose stiffness comes from the
// differentiation table k(type_i, type_j); a pair whose k is 0 never
// links (A/B "without effect"). A linked node pair pulls both ways, equal
// and opposite, so links conserve momentum. Aggregates follow the links:
// each step the connected components of the link graph are found afresh
// (union–find), which creates, merges, splits and destroys them exactly as
// the links say; a cell alone is in no aggregate (−1).
//
// How links live and die (all off by default, which is the first
// version's behaviour: links made on contact, kept on the facets first
// chosen, broken only by stretch):
// - binding time τ_on: a close, unlinked pair links in a step with
//   probability 1 − exp(−dt/τ_on) (0: at once);
// - re-anchoring: every step a link moves to the currently closest facets
//   of its two cells, so that linked cells can roll and slide over each
//   other instead of dragging the first facets along;
// - breaking by stretch (a node pair farther apart than the break length),
//   by force (Bell's law: rate k0 exp(F/F_b), F the link's tension, the
//   sum of k × stretch over its node pairs, and F_b = n_pairs k ℓ_b, so a
//   weaker link holds proportionally less), and by age (older than the
//   maximum age).
// Random draws are counter-based (base/counter_random.h), named by the
// cell pair and the step: the same seed gives the same links whatever the
// order of visits, and a restart needs no generator state.
//
// The statistics this effect reports: aggregates, the largest aggregate
// (cells), links, links made and broken (by cause), the homotypic fraction
// of links (same Cells/Type groups), the mean lifetime of the links broken so
// far and the mean age of the present ones. How sorted the cells are is
// measured on the contact graph by the Sorting section
// (analysis/sorting_observer.h).
#include <cello/base/counter_random.h>
#include <cello/base/threads.h>
#include <cello/effects/interface.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <sstream>
#include <tuple>

namespace cello
{
  namespace
  {
    struct Link
    {
      unsigned int a, b;        ///< cells, a < b
      unsigned int pairs[6][2]; ///< linked nodes (global)
      unsigned int n_pairs = 0;
      unsigned int facet_a = 0, facet_b = 0; ///< the linked facets
      double       k    = 0;
      double       born = 0; ///< s
    };

    // What one thread range of a parallel loop over links works with, on a
    // cache line of its own.
    struct alignas (64) Scratch
    {
      std::vector<Vec3> centroids_a, centroids_b;
      std::vector<Link> made; ///< new links of the range
    };

    // A link as a cell's record carries it to another rank: cells by id,
    // nodes by their cell (the top bit: b) and their place in it.
    struct PackedLink
    {
      unsigned int a, b, facet_a, facet_b, n_pairs;
      unsigned int pairs[6][2];
      double       k, born;
    };
    constexpr unsigned int of_cell_b = 1u << 31;

    // Streams of the counter-based draws (the placement, random motility
    // and the sorting statistics have theirs).
    constexpr std::uint64_t binding_stream = 11, breaking_stream = 12;


    /// A cell's counts of the links it was the lower cell of.
    struct LinkCounts
    {
      unsigned long made = 0, broken_by[3] = {0, 0, 0}, re_anchored = 0;
    };
  } // namespace

  // In a checkpoint, five integers per cell.
  template <>
  struct CellValueLayout<LinkCounts>
  {
    using Number                        = std::uint64_t;
    static constexpr unsigned int width = 5;
    static void
    write (const LinkCounts &c, Number *out)
    {
      out[0] = c.made;
      out[1] = c.broken_by[0];
      out[2] = c.broken_by[1];
      out[3] = c.broken_by[2];
      out[4] = c.re_anchored;
    }
    static LinkCounts
    read (const Number *in)
    {
      return LinkCounts{in[0], {in[1], in[2], in[3]}, in[4]};
    }
  };

  namespace
  {
    class Adhesion : public Effect
    {
    public:
      static void
      declare_parameters (SectionSpec &section)
      {
        section.declare (
          "Stiffness table",
          "A A 1; B B 1; A B 0",
          Pattern::text (),
          "pN/µm",
          "The differentiation table: 'T1 T2 k' triples "
          "separated by ';' over the names of Cells/Types, or of "
          "Cells/Type groups (a group's name stands for all its "
          "types; order within a pair does not matter; a pair "
          "not listed has k = 0 and never links).");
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
        section.declare ("Binding time",
                         "0",
                         Pattern::real (0),
                         "s",
                         "τ_on: two close cells not linked yet link in a step "
                         "dt with probability 1 − exp(−dt/τ_on); 0 links them "
                         "at once.");
        section.declare ("Re-anchor",
                         "false",
                         Pattern::boolean (),
                         "",
                         "Every step, move each link to the currently closest "
                         "facets of its two cells (keeping its age), so that "
                         "linked cells can roll and slide over each other; "
                         "false keeps the facets first chosen.");
        section.declare ("Bell rate",
                         "0",
                         Pattern::real (0),
                         "1/s",
                         "k0 of breaking by force (Bell): a link breaks in a "
                         "step with probability 1 − exp(−k0 exp(F/F_b) dt), F "
                         "its tension (Σ k × stretch over its node pairs); 0: "
                         "no breaking by force.");
        section.declare ("Bell length",
                         "1",
                         Pattern::real (0),
                         "µm",
                         "ℓ_b: the force scale of Bell's law is F_b = n k ℓ_b "
                         "for a link of n node pairs of stiffness k, so a "
                         "weaker link holds proportionally less.");
        section.declare ("Maximum age",
                         "0",
                         Pattern::real (0),
                         "s",
                         "A link older than this breaks; 0: links do not age.");
      }

      explicit Adhesion (const ParameterValues &section)
        : section (section)
        , link_distance (section.get_double ("Link distance"))
        , break_length (section.get_double ("Break length"))
        , binding_time (section.get_double ("Binding time"))
        , re_anchor (section.get_bool ("Re-anchor"))
        , bell_rate (section.get_double ("Bell rate"))
        , bell_length (section.get_double ("Bell length"))
        , maximum_age (section.get_double ("Maximum age"))
      {
        if (!(break_length > link_distance))
          section.fail ("Break length",
                        "must exceed Link distance, or links would break as "
                        "they form");
        if (bell_rate > 0 && !(bell_length > 0))
          section.fail ("Bell length",
                        "must be positive when Bell rate is (it is the "
                        "force scale of breaking)");
        // A cell's counts and the lifetimes of its broken links: totals
        // over the cells, which a division leaves unchanged.
        cell_state.declare (counts,
                            "counts per cell",
                            OnDivision::kept_by_mother);
        cell_state.declare (lifetimes,
                            "lifetimes per cell",
                            OnDivision::kept_by_mother);
      }

      void
      initialize (Population &p) override
      {
        const unsigned int n = unsigned (p.type_names.size ());
        table.assign (n * n, 0.0);
        std::stringstream entries (section.get ("Stiffness table"));
        std::string       entry;
        // Which entry set each pair: a pair set by two entries (directly,
        // in the other order, or through a type group) would keep one of
        // the two values without a word.
        std::vector<int>         set_by (n * n, -1);
        std::vector<std::string> entry_texts;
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
            const int here = int (entry_texts.size ());
            entry_texts.push_back (
              entry.substr (entry.find_first_not_of (" \t")));
            for (const unsigned int i : types_named (p, t1))
              for (const unsigned int j : types_named (p, t2))
                {
                  const int before = set_by[i * n + j];
                  if (before >= 0 && before != here)
                    section.fail ("Stiffness table",
                                  "'" + entry_texts[here] +
                                    "' sets the pair (" + p.type_names[i] +
                                    ", " + p.type_names[j] + ") that '" +
                                    entry_texts[before] +
                                    "' set already; give each pair once");
                  set_by[i * n + j] = set_by[j * n + i] = here;
                  table[i * n + j] = table[j * n + i] = k;
                }
          }
        p.aggregate.assign (p.n_cells (), -1);
        random_seed = p.random_seed;
        parent.resize (p.n_cells ());
        size.resize (p.n_cells ());
        links.clear ();
        counts.assign (p.n_cells (), LinkCounts{});
        lifetimes.assign (p.n_cells (), 0.0);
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
      after_step (Population &p, const StepContext &context) override
      {
        const double now = context.time + context.dt;
        last_time        = now;
        // Re-anchoring, each link on its own (in parallel).
        if (re_anchor)
          {
            // ~1 µs a link on one thread (400 centroid distances).
            const double cost   = 1000.0 * links.size ();
            const int    ranges = n_ranges_for (cost);
            scratch.resize (ranges);
            moved.assign (links.size (), 0);
            parallel_ranges (
              long (links.size ()),
              ranges,
              cost,
              [&] (const int r, const long begin, const long end) {
                Scratch &s = scratch[r];
                for (long l = begin; l < end; ++l)
                  {
                    Link              &link = links[l];
                    const unsigned int fa = link.facet_a, fb = link.facet_b;
                    // Farther than the break length, the link breaks below.
                    if (closest_facets (p,
                                        link.a,
                                        link.b,
                                        break_length,
                                        link,
                                        s))
                      moved[l] = link.facet_a != fa || link.facet_b != fb;
                  }
              });
            for (std::size_t l = 0; l < links.size (); ++l)
              counts[links[l].a].re_anchored += moved[l];
          }
        // Breaks: each link's fate in parallel (its draws are its own),
        // then the broken ones taken out in order.
        const double break2 = break_length * break_length;
        fate.resize (links.size ());
        // ~60 ns a link on one thread (10,000 packed cells, 5,500 links).
        parallel_for (long (links.size ()),
                      60.0 * links.size (),
                      [&] (const long l) {
                        fate[l] = char (
                          break_cause (p, links[l], break2, now, context));
                      });
        std::size_t kept = 0;
        for (std::size_t l = 0; l < links.size (); ++l)
          {
            if (fate[l] < 0)
              {
                if (kept != l)
                  links[kept] = links[l];
                ++kept;
                continue;
              }
            ++counts[links[l].a].broken_by[int (fate[l])];
            lifetimes[links[l].a] += now - links[l].born;
          }
        links.resize (kept);
        // New links between close cells not linked yet: the pairs in ranges
        // in parallel, each range's new links into its own list, the lists
        // joined in range order, so in pair order on any number of threads.
        CellPairList &list = context.pairs ? *context.pairs : own_pairs;
        if (!context.pairs)
          own_pairs.update (p);
        const auto &pairs = list.within (p, link_distance);
        index_partners (p.n_cells ());
        const unsigned int n_types = unsigned (p.type_names.size ());
        const double       p_bind =
          binding_time > 0 ? -std::expm1 (-context.dt / binding_time) : 1.0;
        // ~5 ns a pair on one thread (10,000 packed cells, 30,000 pairs)
        // and ~1 µs a candidate, of which there are at most p_bind × the
        // pairs not linked yet (all of them at the start with links made
        // at once): an upper bound, which the loop's record then corrects.
        const double unlinked =
          std::max (0.0, double (pairs.size ()) - double (links.size ()));
        const double cost   = 5.0 * pairs.size () + 1000.0 * p_bind * unlinked;
        const int    ranges = n_ranges_for (cost);
        scratch.resize (ranges);
        parallel_ranges (
          long (pairs.size ()),
          ranges,
          cost,
          [&] (const int r, const long begin, const long end) {
            Scratch &s = scratch[r];
            s.made.clear ();
            // The candidates first, in a tight loop; their closest facets
            // after it.
            for (long q = begin; q < end; ++q)
              {
                const auto [a, b] = pairs[q];
                const double k    = table[p.type[a] * n_types + p.type[b]];
                if (k == 0 || is_linked (a, b))
                  continue;
                if (p_bind < 1 &&
                    !(draw (binding_stream, p.id[a], p.id[b], context.step) <
                      p_bind))
                  continue;
                Link &link = s.made.emplace_back ();
                link.a     = a;
                link.b     = b;
                link.k     = k;
                link.born  = now;
              }
            std::size_t kept = 0;
            for (Link &link : s.made)
              if (closest_facets (p, link.a, link.b, link_distance, link, s))
                s.made[kept++] = link;
            s.made.resize (kept);
          });
        for (const Scratch &s : scratch)
          for (const Link &link : s.made)
            {
              links.push_back (link);
              ++counts[link.a].made;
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
      report (const Population &p, Tally &t) const override
      {
        // Aggregates are the connected components of the links over all
        // ranks (a rank's own union-find, update_aggregates(), sees only
        // the cells it holds).
        Tally::Column &aggregates =
          t.components ("aggregates", "largest_aggregate");
        Tally::Column &n_links     = t.sum ("links");
        Tally::Column &made        = t.sum ("links_made");
        Tally::Column &broken      = t.sum ("links_broken");
        Tally::Column &homotypic   = t.ratio ("homotypic_link_fraction");
        Tally::Column &by_stretch  = t.sum ("links_broken_by_stretch");
        Tally::Column &by_force    = t.sum ("links_broken_by_force");
        Tally::Column &by_age      = t.sum ("links_broken_by_age");
        Tally::Column &re_anchored = t.sum ("links_re_anchored");
        Tally::Column &lifetime    = t.ratio ("mean_link_lifetime");
        Tally::Column &age         = t.ratio ("mean_link_age");
        Tally::Column &tension     = t.ratio ("mean_link_tension");
        // The counts are kept per cell (the lower of each link), and a
        // link is tallied where its lower cell is owned.
        for (unsigned int c = 0; c < p.n_cells (); ++c)
          if (p.owned[c])
            {
              aggregates.add_cell ();
              const LinkCounts   &n = counts[c];
              const unsigned long b =
                n.broken_by[0] + n.broken_by[1] + n.broken_by[2];
              made.add (double (n.made));
              broken.add (double (b));
              by_stretch.add (double (n.broken_by[0]));
              by_force.add (double (n.broken_by[1]));
              by_age.add (double (n.broken_by[2]));
              re_anchored.add (double (n.re_anchored));
              lifetime.add (lifetimes[c], double (b));
            }
        for (const Link &link : links)
          if (p.owned[link.a])
            {
              aggregates.add_edge (p.id[link.a], p.id[link.b]);
              n_links.add (1);
              homotypic.add (
                p.group_of_cell (link.a) == p.group_of_cell (link.b) ? 1 : 0,
                1);
              age.add (last_time - link.born, 1);
              tension.add (tension_of (p, link), 1);
            }
      }

      // Distributed cells: a link lives on every rank that holds both its
      // cells, which compute it alike (the draws are named by cell ids).
      // A cell's record carries its counts and all its links; the new
      // population keeps the links whose two cells it holds, in the order
      // one rank has them (by birth, then cell pair: the order they were
      // made in).
      bool
      distributes () const override
      {
        return true;
      }

      double
      interaction_range () const override
      {
        return std::max (link_distance, break_length);
      }

      // The break length is always the larger (checked on loading).
      std::string
      interaction_range_entry () const override
      {
        return "Adhesion/Break length";
      }

      void
      begin_pack (const Population &p) override
      {
        link_start.assign (p.n_cells () + 1, 0);
        for (const Link &link : links)
          {
            ++link_start[link.a + 1];
            ++link_start[link.b + 1];
          }
        for (unsigned int c = 0; c < p.n_cells (); ++c)
          link_start[c + 1] += link_start[c];
        link_of_cell.resize (link_start.back ());
        std::vector<unsigned int> next (link_start.begin (),
                                        link_start.end () - 1);
        for (unsigned int l = 0; l < links.size (); ++l)
          {
            link_of_cell[next[links[l].a]++] = l;
            link_of_cell[next[links[l].b]++] = l;
          }
      }

      void
      pack_cell (const Population  &p,
                 const unsigned int c,
                 ByteWriter        &out) const override
      {
        Effect::pack_cell (p, c, out);
        out.put (link_start[c + 1] - link_start[c]);
        for (unsigned int k = link_start[c]; k < link_start[c + 1]; ++k)
          {
            const Link        &link = links[link_of_cell[k]];
            PackedLink         packed{p.id[link.a],
                              p.id[link.b],
                              link.facet_a,
                              link.facet_b,
                              link.n_pairs,
                              {},
                              link.k,
                              link.born};
            const unsigned int start_b = p.first_node[link.b];
            for (unsigned int q = 0; q < 6; ++q)
              for (int side = 0; side < 2; ++side)
                {
                  const unsigned int i = link.pairs[q][side];
                  packed.pairs[q][side] =
                    i >= start_b && i < p.first_node[link.b + 1]
                      ? (i - start_b) | of_cell_b
                      : i - p.first_node[link.a];
                }
            out.put (packed);
          }
      }

      void
      begin_cells (Population &p) override
      {
        Effect::begin_cells (p);
        parent.resize (p.n_cells ());
        size.resize (p.n_cells ());
        links.clear ();
        incoming.clear ();
      }

      void
      unpack_cell (Population &p, const unsigned int c, ByteReader &in) override
      {
        Effect::unpack_cell (p, c, in);
        const unsigned int n = in.get<unsigned int> ();
        for (unsigned int k = 0; k < n; ++k)
          incoming.push_back (in.get<PackedLink> ());
      }

      void
      end_cells (Population &p) override
      {
        std::sort (incoming.begin (),
                   incoming.end (),
                   [] (const PackedLink &x, const PackedLink &y) {
                     return std::tie (x.born, x.a, x.b) <
                            std::tie (y.born, y.a, y.b);
                   });
        const auto index_of = [&] (const unsigned int id) {
          const auto at = std::lower_bound (p.id.begin (), p.id.end (), id);
          return at != p.id.end () && *at == id ? long (at - p.id.begin ())
                                                : -1L;
        };
        for (std::size_t k = 0; k < incoming.size (); ++k)
          {
            const PackedLink &x = incoming[k];
            if (k > 0 && incoming[k - 1].a == x.a && incoming[k - 1].b == x.b)
              continue; // the same link from the record of its other cell
            const long a = index_of (x.a), b = index_of (x.b);
            if (a < 0 || b < 0)
              continue;
            Link link;
            link.a       = unsigned (a);
            link.b       = unsigned (b);
            link.facet_a = x.facet_a;
            link.facet_b = x.facet_b;
            link.n_pairs = x.n_pairs;
            link.k       = x.k;
            link.born    = x.born;
            for (unsigned int q = 0; q < 6; ++q)
              for (int side = 0; side < 2; ++side)
                {
                  const unsigned int code = x.pairs[q][side];
                  link.pairs[q][side] =
                    code & of_cell_b ? p.first_node[b] + (code & ~of_cell_b)
                                     : p.first_node[a] + code;
                }
            links.push_back (link);
          }
        incoming.clear ();
        p.aggregate.assign (p.n_cells (), -1);
        update_aggregates (p);
      }

      // The links, one row each: cells, facets, pair count and the
      // twelve linked nodes (integers); stiffness and birth time (reals).
      void
      save_state (const std::string &prefix, StateArchive &a) const override
      {
        std::vector<std::uint64_t> nodes;
        std::vector<double>        values;
        for (const Link &link : links)
          {
            nodes.insert (
              nodes.end (),
              {link.a, link.b, link.facet_a, link.facet_b, link.n_pairs});
            for (const auto &pair : link.pairs)
              nodes.insert (nodes.end (), {pair[0], pair[1]});
            values.insert (values.end (), {link.k, link.born});
          }
        a.put (prefix + "links/nodes", std::move (nodes));
        a.put (prefix + "links/stiffness and birth", std::move (values));
        Effect::save_state (prefix, a);
        a.put_scalar (prefix + "last time", last_time);
      }

      void
      load_state (const std::string  &prefix,
                  const StateArchive &a,
                  Population         &p) override
      {
        const auto &nodes  = a.get_integers (prefix + "links/nodes");
        const auto &values = a.get_reals (prefix + "links/stiffness and birth");
        const std::size_t n = values.size () / 2;
        if (nodes.size () != 17 * n)
          throw RunError ("checkpoint entry '" + prefix +
                          "links/nodes' does not match its links");
        links.assign (n, Link{});
        for (std::size_t l = 0; l < n; ++l)
          {
            const std::uint64_t *row  = nodes.data () + 17 * l;
            Link                &link = links[l];
            link.a                    = unsigned (row[0]);
            link.b                    = unsigned (row[1]);
            link.facet_a              = unsigned (row[2]);
            link.facet_b              = unsigned (row[3]);
            link.n_pairs              = unsigned (row[4]);
            for (int q = 0; q < 6; ++q)
              {
                link.pairs[q][0] = unsigned (row[5 + 2 * q]);
                link.pairs[q][1] = unsigned (row[6 + 2 * q]);
              }
            link.k    = values[2 * l];
            link.born = values[2 * l + 1];
            if (link.a >= p.n_cells () || link.b >= p.n_cells () ||
                link.n_pairs > 6)
              throw RunError ("checkpoint entry '" + prefix +
                              "links/nodes' names cells this scene has not");
          }
        Effect::load_state (prefix, a, p);
        last_time = a.get_scalar (prefix + "last time");
        update_aggregates (p);
      }

    private:
      // The types a name of the table stands for: the types of the group
      // it names (Cells/Type groups), else the type itself.
      std::vector<unsigned int>
      types_named (const Population &p, const std::string &name) const
      {
        std::vector<unsigned int> types;
        for (std::size_t g = 0; g < p.group_names.size (); ++g)
          if (p.group_names[g] == name)
            for (std::size_t t = 0; t < p.type_group.size (); ++t)
              if (p.type_group[t] == int (g))
                types.push_back (unsigned (t));
        if (!types.empty ())
          return types;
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
        return {unsigned (t)};
      }

      double
      draw (const std::uint64_t stream,
            const unsigned int  a,
            const unsigned int  b,
            const unsigned long step) const
      {
        return counter_uniform (seed_of_stream (stream),
                                (std::uint64_t (a) << 32) | b,
                                step);
      }

      std::uint64_t
      seed_of_stream (const std::uint64_t stream) const
      {
        return mix64 (random_seed ^ mix64 (stream));
      }

      // Σ k × stretch over the node pairs of @p link, pN.
      static double
      tension_of (const Population &p, const Link &link)
      {
        double tension = 0;
        for (unsigned int q = 0; q < link.n_pairs; ++q)
          tension += link.k * (p.positions[link.pairs[q][0]] -
                               p.positions[link.pairs[q][1]])
                                .norm ();
        return tension;
      }

      // Why @p link breaks in this step: 0 stretch, 1 force (Bell), 2 age;
      // −1 if it holds.
      int
      break_cause (const Population  &p,
                   const Link        &link,
                   const double       break2,
                   const double       now,
                   const StepContext &context) const
      {
        double tension = 0;
        for (unsigned int q = 0; q < link.n_pairs; ++q)
          {
            const double d2 =
              (p.positions[link.pairs[q][0]] - p.positions[link.pairs[q][1]])
                .squaredNorm ();
            if (d2 > break2)
              return 0;
            tension += link.k * std::sqrt (d2);
          }
        if (bell_rate > 0)
          {
            const double F_b  = link.n_pairs * link.k * bell_length;
            const double rate = bell_rate * std::exp (tension / F_b);
            if (draw (breaking_stream,
                      p.id[link.a],
                      p.id[link.b],
                      context.step) < -std::expm1 (-rate * context.dt))
              return 1;
          }
        if (maximum_age > 0 && now - link.born > maximum_age)
          return 2;
        return -1;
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

      // The two closest facets, if their centroids are within @p within;
      // then each node of either targets the nearest node of the other.
      bool
      closest_facets (const Population  &p,
                      const unsigned int a,
                      const unsigned int b,
                      const double       within,
                      Link              &link,
                      Scratch           &s) const
      {
        const auto &fa = p.facets_of (a), &fb = p.facets_of (b);
        auto       &centroids_a = s.centroids_a, &centroids_b = s.centroids_b;
        centroids_a.resize (fa.size ());
        centroids_b.resize (fb.size ());
        for (unsigned int i = 0; i < fa.size (); ++i)
          centroids_a[i] = facet_centroid (p, a, fa[i]);
        for (unsigned int j = 0; j < fb.size (); ++j)
          centroids_b[j] = facet_centroid (p, b, fb[j]);
        double   best = std::numeric_limits<double>::max ();
        unsigned ia = 0, ib = 0;
        for (unsigned int i = 0; i < fa.size (); ++i)
          for (unsigned int j = 0; j < fb.size (); ++j)
            {
              const double d = (centroids_a[i] - centroids_b[j]).squaredNorm ();
              if (d < best)
                {
                  best = d;
                  ia   = i;
                  ib   = j;
                }
            }
        if (best > within * within)
          return false;
        link.a             = a;
        link.b             = b;
        link.facet_a       = ia;
        link.facet_b       = ib;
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

      // Per cell, the cells it is the lower one of a link with (CSR): a
      // cell has a few links, so a pair's lookup scans a few numbers.
      void
      index_partners (const unsigned int n_cells)
      {
        partner_start.assign (n_cells + 1, 0);
        for (const Link &link : links)
          ++partner_start[link.a + 1];
        for (unsigned int c = 0; c < n_cells; ++c)
          partner_start[c + 1] += partner_start[c];
        partners.resize (links.size ());
        next_partner.assign (partner_start.begin (), partner_start.end () - 1);
        for (const Link &link : links)
          partners[next_partner[link.a]++] = link.b;
      }

      bool
      is_linked (const unsigned int a, const unsigned int b) const
      {
        return std::find (partners.begin () + partner_start[a],
                          partners.begin () + partner_start[a + 1],
                          b) != partners.begin () + partner_start[a + 1];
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
      }

      const ParameterValues section;
      const double          link_distance, break_length, binding_time;
      const bool            re_anchor;
      const double          bell_rate, bell_length, maximum_age;
      std::vector<double>   table;
      std::vector<Link>     links;
      /// Per cell, the upper cells of its links (index_partners()).
      std::vector<unsigned int> partner_start, partners, next_partner;
      std::vector<char>         fate; ///< per link this step: break_cause()
      CellPairList              own_pairs; ///< outside the time loop
      std::vector<Scratch>      scratch;   ///< per thread range
      std::vector<unsigned int> parent, size;
      std::uint64_t             random_seed = 0;
      /// What happened to the links of which a cell is the lower one.
      std::vector<LinkCounts> counts;    ///< per cell
      std::vector<double>     lifetimes; ///< per cell, of its broken links, s
      std::vector<char>       moved;     ///< per link, re-anchored this step
      double                  last_time = 0;
      /// Distributed cells: per cell, its links (CSR over links, by
      /// begin_pack()), and the links of the records read.
      std::vector<unsigned int> link_start, link_of_cell;
      std::vector<PackedLink>   incoming;
    };
  } // namespace

  CELLO_REGISTER_EFFECT (Adhesion,
                         "adhesion",
                         "Adhesion",
                         "dynamic links between the closest facets of cells "
                         "in contact, and the aggregates they form")
} // namespace cello
