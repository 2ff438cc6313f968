// The Linear Actuator Force (Promayon et al. 2003, §2.2.2), the common
// building block of cello's forces: a spring of stiffness k from a node P
// to a target P_t, F = k (P_t − P). (The paper prints the sign the other
// way round; the force attracts P towards P_t, as its text says.)
#ifndef CELLO_CELLS_LAF_H
#define CELLO_CELLS_LAF_H

#include <cello/geometry/vec.h>

namespace cello
{
  inline Vec3
  linear_actuator_force (const double k, const Vec3 &target, const Vec3 &p)
  {
    return k * (target - p);
  }
} // namespace cello

#endif
