// No chemoattractant: zero concentration and gradient everywhere. A scene
// with this field never builds a finite-element mesh.
#include <cello/field/interface.h>

namespace cello
{
  namespace
  {
    class NoField : public Field
    {
    public:
      static void
      declare_parameters (SectionSpec &)
      {}

      explicit NoField (const ParameterValues &)
      {}

      bool
      has_chemoattractant () const override
      {
        return false;
      }

      void
      advance (double, double) override
      {}

      void
      values_and_gradients (const std::vector<Vec3> &points,
                            std::vector<double>     &values,
                            std::vector<Vec3>       &gradients) override
      {
        values.assign (points.size (), 0.0);
        gradients.assign (points.size (), Vec3::Zero ());
      }
    };
  } // namespace

  CELLO_REGISTER_FIELD (NoField, "none", "", "no chemoattractant field")
} // namespace cello
