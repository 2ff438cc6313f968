// A sum of doubles that does not depend on the order of its terms: every
// term is added exactly into a fixed-point accumulator wide enough for the
// whole double range (a Kulisch accumulator of 32-bit limbs), and the
// value is the exact sum rounded once to the nearest double. Partial sums
// made on several MPI ranks therefore combine (merge(), or an integer
// MPI_SUM over limbs()) into what one rank summing every term gives, bit
// for bit, whichever cells each rank held (scenes/tally.h).
#ifndef CELLO_BASE_EXACT_SUM_H
#define CELLO_BASE_EXACT_SUM_H

#include <array>
#include <cstdint>

namespace cello
{
  class ExactSum
  {
  public:
    /// 32-bit limbs from 2^−1074 (the smallest subnormal) past 2^1024,
    /// with room for carries.
    static constexpr unsigned int n_limbs = 70;

    void
    add (double x);

    /// Adds another accumulator (exact).
    void
    merge (const ExactSum &other);

    /// The exact sum rounded to the nearest double (ties to even; NaN or
    /// ±inf if a term was). A result in the subnormal range may be off by
    /// its last place.
    double
    value () const;

    /// The limbs with carries propagated (every limb but the last in
    /// [0, 2^32)), so that summing them limb by limb over up to 2^31
    /// accumulators cannot overflow; set_limbs() takes such a sum back.
    std::array<std::int64_t, n_limbs>
    limbs () const;
    void
    set_limbs (const std::array<std::int64_t, n_limbs> &sum);

    /// Terms that were not finite, summed as doubles (0 if none).
    double
    special () const
    {
      return non_finite;
    }
    void
    set_special (double value)
    {
      non_finite = value;
    }

  private:
    void
    carry ();

    std::array<std::int64_t, n_limbs> limb{};
    /// Terms added since the last carry: each adds less than 2^32 to a
    /// limb, so 2^30 of them fit in an int64 with margin.
    std::uint32_t pending    = 0;
    double        non_finite = 0;
  };
} // namespace cello

#endif
