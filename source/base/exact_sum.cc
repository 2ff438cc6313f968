#include <cello/base/exact_sum.h>

#include <algorithm>
#include <cmath>

namespace cello
{
  namespace
  {
    constexpr int lowest_exponent = -1074; // the weight of limb 0's bit 0

    using Limbs = std::array<std::int64_t, ExactSum::n_limbs>;

    // Moves each limb's bits above 32 into the next: all limbs but the
    // last end in [0, 2^32), the last keeps the sign of the whole.
    void
    carry_limbs (Limbs &limb)
    {
      for (unsigned int i = 0; i + 1 < limb.size (); ++i)
        {
          const std::int64_t c = limb[i] >> 32; // floor division by 2^32
          limb[i] -= c * (std::int64_t (1) << 32);
          limb[i + 1] += c;
        }
    }

    unsigned int
    bit_length (const unsigned __int128 x)
    {
      const std::uint64_t high = std::uint64_t (x >> 64);
      const std::uint64_t low  = std::uint64_t (x);
      if (high != 0)
        return 128 - unsigned (__builtin_clzll (high));
      return low != 0 ? 64 - unsigned (__builtin_clzll (low)) : 0;
    }
  } // namespace


  void
  ExactSum::add (const double x)
  {
    if (x == 0)
      return;
    if (!std::isfinite (x))
      {
        non_finite += x;
        return;
      }
    // |x| = m 2^(b + lowest_exponent) with the integer m < 2^53.
    int          e;
    const double f = std::frexp (std::abs (x), &e);
    auto         m = std::uint64_t (std::ldexp (f, 53));
    int          b = e - 53 - lowest_exponent;
    if (b < 0) // a subnormal: the bits shifted out are zeros
      {
        m >>= -b;
        b = 0;
      }
    const unsigned int      k = unsigned (b) / 32;
    const unsigned __int128 v = static_cast<unsigned __int128> (m)
                                << (unsigned (b) % 32);
    const std::int64_t parts[3] = {std::int64_t (v & 0xffffffffu),
                                   std::int64_t ((v >> 32) & 0xffffffffu),
                                   std::int64_t (v >> 64)};
    const std::int64_t sign     = x > 0 ? 1 : -1;
    for (unsigned int j = 0; j < 3; ++j)
      limb[k + j] += sign * parts[j];
    if (++pending == (1u << 30))
      carry ();
  }


  void
  ExactSum::carry ()
  {
    carry_limbs (limb);
    pending = 0;
  }


  void
  ExactSum::merge (const ExactSum &other)
  {
    carry ();
    const Limbs theirs = other.limbs ();
    for (unsigned int i = 0; i < n_limbs; ++i)
      limb[i] += theirs[i];
    carry ();
    non_finite += other.non_finite;
  }


  std::array<std::int64_t, ExactSum::n_limbs>
  ExactSum::limbs () const
  {
    Limbs copy = limb;
    carry_limbs (copy);
    return copy;
  }


  void
  ExactSum::set_limbs (const std::array<std::int64_t, n_limbs> &sum)
  {
    limb = sum;
    carry ();
  }


  double
  ExactSum::value () const
  {
    if (non_finite != 0 || std::isnan (non_finite))
      return non_finite;
    Limbs      l        = limbs ();
    const bool negative = l[n_limbs - 1] < 0;
    if (negative)
      {
        for (auto &x : l)
          x = -x;
        carry_limbs (l);
      }
    int h = int (n_limbs) - 1;
    while (h >= 0 && l[h] == 0)
      --h;
    if (h < 0)
      return 0;
    // The top three limbs hold at least 65 significant bits; what lies
    // below only decides ties (a sticky bit).
    const int         lowest = std::max (0, h - 2);
    unsigned __int128 top    = 0;
    for (int i = h; i >= lowest; --i)
      top = (top << 32) | static_cast<unsigned __int128> (l[i]);
    bool sticky = false;
    for (int i = 0; i < lowest; ++i)
      sticky = sticky || l[i] != 0;
    const unsigned int bits  = bit_length (top);
    const unsigned int shift = bits > 63 ? bits - 63 : 0;
    if (shift > 0)
      {
        sticky =
          sticky ||
          (top & ((static_cast<unsigned __int128> (1) << shift) - 1)) != 0;
        top >>= shift;
      }
    // 63 bits and the sticky bit below the 53 kept: the conversion
    // rounds once, to nearest, as the exact sum would.
    const std::uint64_t u = std::uint64_t (top) | (sticky ? 1u : 0u);
    const double        r =
      std::ldexp (double (u), 32 * lowest + int (shift) + lowest_exponent);
    return negative ? -r : r;
  }
} // namespace cello
