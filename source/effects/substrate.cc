// Non-penetration of the substrate, the plane z = Height (§2.2.4): a node
// below it is put back on it, an imposed displacement; the velocity
// adjustment of the time loop then removes the velocity into the plane.
// A node on the plane is held there (normal direction) for the other
// projections of the step, so the volume constraint slides it along the
// plane instead of pushing it back in.
#include <cello/base/threads.h>
#include <cello/cells/length_scale.h>
#include <cello/effects/interface.h>

#include <algorithm>
#include <vector>

namespace cello
{
  namespace
  {
    class Substrate : public Effect
    {
    public:
      static void
      declare_parameters (SectionSpec &section)
      {
        section.declare ("Height",
                         "0",
                         Pattern::real (),
                         "µm",
                         "The substrate is the plane z = Height; nodes stay "
                         "at or above it.");
      }

      explicit Substrate (const ParameterValues &section)
        : height (section.get_double ("Height"))
      {}

      void
      initialize (Population &p) override
      {
        length = largest_cell_size (p);
      }

      bool
      is_constraint () const override
      {
        return true;
      }

      double
      impose (Population &p, const StepContext &) override
      {
        // Over ranges of nodes in parallel where that pays (~1 ns a node on
        // one thread), each range's deepest violation apart: their maximum
        // does not depend on the ranges.
        const long n = p.n_nodes ();
        deepest_of_chunk.assign (std::size_t ((n + nodes_per_chunk - 1) /
                                              nodes_per_chunk),
                                 0.0);
        Vec3 *const                x     = p.positions.data ();
        Vec3 *const                held  = p.held_direction.data ();
        const unsigned char *const owned = p.node_owned.data ();
        double *const              depth = deepest_of_chunk.data ();
        const double               h     = height;
        parallel_over_nodes (n, 1.0, [=] (const long begin, const long end) {
          double deepest = 0;
          for (long i = begin; i < end; ++i)
            if (x[i][2] <= h)
              {
                // A ghost's violation is its owner's to report.
                if (owned[i])
                  deepest = std::max (deepest, h - x[i][2]);
                x[i][2] = h;
                // Held on the plane for the rest of this step's passes.
                held[i] = Vec3::UnitZ ();
              }
          depth[begin / nodes_per_chunk] = deepest;
        });
        double deepest = 0;
        for (const double d : deepest_of_chunk)
          deepest = std::max (deepest, d);
        return deepest / length;
      }

      // Acts on each node alone (a ghost's violation is its owner's): nothing
      // to carry between ranks.
      bool
      distributes () const override
      {
        return true;
      }

      void
      report (const Population &p, Tally &t) const override
      {
        Tally::Column &touching = t.sum ("substrate_contact_nodes");
        for (std::size_t i = 0; i < p.positions.size (); ++i)
          if (p.node_owned[i] && p.positions[i][2] <= height + 1e-9 * length)
            touching.add (1);
      }

    private:
      const double        height;
      double              length = 1;
      std::vector<double> deepest_of_chunk; ///< impose()'s, per node range
    };
  } // namespace

  CELLO_REGISTER_EFFECT (Substrate,
                         "substrate",
                         "Substrate",
                         "non-penetration of the substrate plane z = Height")
} // namespace cello
