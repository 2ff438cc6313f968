#include <cello/field/interface.h>

#include <cmath>

namespace cello
{
  double
  Chemoattractant::decay_length () const
  {
    return std::sqrt (diffusion / decay);
  }
} // namespace cello
