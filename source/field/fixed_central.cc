// The paper's fixed central attraction (§4.1) as an analytic field on the
// substrate, centred on the clump. Three documented profiles:
// - "steady disc source" (default): the exact steady state that the
//   diffusion field reaches for the same clump, D, λ and Q on an unbounded
//   substrate (disc_source.h), so that "fixed central versus diffusion"
//   compares like with like;
// - "constant pull": c = −|r| (a gradient of unit length towards the
//   centre everywhere);
// - "linear": c = −|r|²/2 (a gradient growing with the distance, as a
//   spring to the centre).
// r is the distance from the clump centre in the substrate plane.
#include <cello/base/threads.h>
#include <cello/field/disc_source.h>
#include <cello/field/interface.h>

namespace cello
{
  namespace
  {
    class FixedCentral : public Field
    {
    public:
      static void
      declare_parameters (SectionSpec &section)
      {
        section.declare (
          "Profile",
          "steady disc source",
          Pattern::selection (
            {"steady disc source", "constant pull", "linear"}),
          "",
          "'steady disc source': the steady state of the "
          "diffusion field for the clump of the Field section; "
          "'constant pull': c = −r; 'linear': c = −r²/2 (r the "
          "distance to the clump centre in the substrate plane).");
      }

      explicit FixedCentral (const ParameterValues &section)
        : profile (section.get ("Profile") == "linear"
                     ? Profile::linear
                     : (section.get ("Profile") == "constant pull"
                          ? Profile::constant_pull
                          : Profile::steady_disc_source))
      {}

      void
      initialize (const Population &, const Chemoattractant &c) override
      {
        centre = c.centre;
        steady = {c.source_radius, c.source_rate, c.diffusion, c.decay};
      }

      void
      advance (double, double) override
      {}

      void
      values_and_gradients (const std::vector<Vec3> &points,
                            std::vector<double>     &values,
                            std::vector<Vec3>       &gradients) override
      {
        values.resize (points.size ());
        gradients.resize (points.size ());
        // Each point on its own (in parallel: a Bessel function or two per
        // node is a tenth of an aggregation step on one thread).
        parallel_for (long (points.size ()),
                      23.0 * points.size (),
                      [&] (const long i) {
                        const Vec3   d (points[i][0] - centre[0],
                                      points[i][1] - centre[1],
                                      0);
                        const double r = d.norm ();
                        if (profile == Profile::linear)
                          {
                            values[i]    = -0.5 * r * r;
                            gradients[i] = -d;
                            return;
                          }
                        double dc_dr;
                        if (profile == Profile::constant_pull)
                          {
                            values[i] = -r;
                            dc_dr     = -1;
                          }
                        else
                          {
                            values[i] = steady.value (r);
                            dc_dr     = steady.radial_derivative (r);
                          }
                        // At the centre itself the gradient of a radial field
                        // is zero.
                        gradients[i] =
                          r > 0 ? Vec3 (dc_dr * d / r) : Vec3::Zero ();
                      });
      }

    private:
      enum class Profile
      {
        steady_disc_source,
        constant_pull,
        linear
      };
      const Profile         profile;
      Vec3                  centre = Vec3::Zero ();
      DiscSourceSteadyState steady{1, 1, 1, 1};
    };
  } // namespace

  CELLO_REGISTER_FIELD (FixedCentral,
                        "fixed central",
                        "Field/Fixed central",
                        "an analytic field centred on the clump")
} // namespace cello
