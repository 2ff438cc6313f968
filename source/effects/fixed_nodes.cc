// Fixed nodes (§3.1: the basal nodes attached to the substratum): a set of
// nodes of every cell keeps its initial position, an imposed displacement,
// and has mobility 0 in the other projections (volume), which therefore
// never move it.
#include <cello/base/exceptions.h>
#include <cello/cells/length_scale.h>
#include <cello/effects/interface.h>
#include <cello/geometry/node_sets.h>

#include <algorithm>

namespace cello
{
  namespace
  {
    class FixedNodes : public Effect
    {
    public:
      static void
      declare_parameters (SectionSpec &section)
      {
        section.declare ("Node set",
                         "lowest 5 along z",
                         Pattern::text (),
                         "",
                         "Which nodes of every cell are fixed, chosen on its "
                         "initial shape: 'all', 'lowest K along x|y|z', "
                         "'highest K along x|y|z', 'nearest K to X, Y, Z', "
                         "'within R of X, Y, Z' or 'nodes I J ...'.");
        section.declare ("Cell types",
                         "",
                         Pattern::text (),
                         "",
                         "Comma-separated cell types whose nodes are fixed "
                         "(Cells/Types, or 'clump'); empty: every cell.");
      }

      explicit FixedNodes (const ParameterValues &section)
        : section (section)
      {}

      void
      initialize (Population &p) override
      {
        length = largest_cell_size (p);
        nodes.clear ();
        anchors.clear ();
        const auto types = section.get_list ("Cell types");
        for (const auto &t : types)
          if (p.type_index (t) < 0)
            section.fail ("Cell types",
                          "names '" + t +
                            "', which is not a cell type of "
                            "this scene");
        for (unsigned int c = 0; c < p.n_cells (); ++c)
          {
            if (!types.empty () &&
                std::find (types.begin (),
                           types.end (),
                           p.type_names[p.type[c]]) == types.end ())
              continue;
            const std::vector<Vec3>   cell (p.positions.begin () +
                                            p.first_node[c],
                                          p.positions.begin () +
                                            p.first_node[c + 1]);
            std::vector<unsigned int> chosen;
            try
              {
                chosen = select_nodes (cell, section.get ("Node set"));
              }
            catch (const InputError &e)
              {
                section.fail ("Node set", e.what ());
              }
            for (const unsigned int i : chosen)
              {
                nodes.push_back (p.first_node[c] + i);
                anchors.push_back (p.positions[p.first_node[c] + i]);
                p.mobility[p.first_node[c] + i] = 0;
              }
          }
      }

      bool
      is_constraint () const override
      {
        return true;
      }

      double
      impose (Population &p, const StepContext &) override
      {
        double largest = 0;
        for (std::size_t k = 0; k < nodes.size (); ++k)
          {
            Vec3 &x = p.positions[nodes[k]];
            if (p.node_owned[nodes[k]]) // a ghost's is its owner's
              largest = std::max (largest, (x - anchors[k]).norm ());
            x = anchors[k];
          }
        return largest / length;
      }

      // A cell's fixed nodes and their anchors travel with it (nodes[] is
      // grouped by cell, in increasing cell order).
      bool
      distributes () const override
      {
        return true;
      }

      void
      pack_cell (const Population  &p,
                 const unsigned int c,
                 ByteWriter        &out) const override
      {
        const auto first = std::partition_point (nodes.begin (),
                                                 nodes.end (),
                                                 [&] (const unsigned int i) {
                                                   return i < p.first_node[c];
                                                 });
        auto       last  = first;
        while (last != nodes.end () && *last < p.first_node[c + 1])
          ++last;
        out.put (static_cast<unsigned int> (last - first));
        for (auto i = first; i != last; ++i)
          {
            out.put (*i - p.first_node[c]);
            out.put (anchors[i - nodes.begin ()]);
          }
      }

      void
      begin_cells (Population &) override
      {
        nodes.clear ();
        anchors.clear ();
      }

      void
      unpack_cell (Population &p, const unsigned int c, ByteReader &in) override
      {
        const auto n = in.get<unsigned int> ();
        for (unsigned int k = 0; k < n; ++k)
          {
            nodes.push_back (p.first_node[c] + in.get<unsigned int> ());
            anchors.push_back (in.get<Vec3> ());
          }
      }

      void
      report (const Population &p, Tally &t) const override
      {
        Tally::Column &fixed = t.sum ("fixed_nodes");
        for (const unsigned int i : nodes)
          if (p.node_owned[i])
            fixed.add (1);
      }

    private:
      const ParameterValues     section;
      std::vector<unsigned int> nodes;
      std::vector<Vec3>         anchors;
      double                    length = 1;
    };
  } // namespace

  CELLO_REGISTER_EFFECT (
    FixedNodes,
    "fixed nodes",
    "Fixed nodes",
    "a node set of every cell held at its initial position")
} // namespace cello
