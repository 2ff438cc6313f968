// Non-penetration of the substrate, the plane z = Height (§2.2.4): a node
// below it is put back on it, an imposed displacement; the velocity
// adjustment of the time loop then removes the velocity into the plane.
// A node on the plane is held there (normal direction) for the other
// projections of the step, so the volume constraint slides it along the
// plane instead of pushing it back in.
#include <cello/cells/length_scale.h>
#include <cello/effects/interface.h>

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
        double             deepest = 0;
        const unsigned int n       = p.n_nodes ();
        for (unsigned int i = 0; i < n; ++i)
          {
            Vec3 &x = p.positions[i];
            if (x[2] <= height)
              {
                // A ghost's violation is its owner's to report.
                if (p.node_owned[i])
                  deepest = std::max (deepest, height - x[2]);
                x[2] = height;
                // Held on the plane for the rest of this step's passes.
                p.held_direction[i] = Vec3::UnitZ ();
              }
          }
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
      const double height;
      double       length = 1;
    };
  } // namespace

  CELLO_REGISTER_EFFECT (Substrate,
                         "substrate",
                         "Substrate",
                         "non-penetration of the substrate plane z = Height")
} // namespace cello
