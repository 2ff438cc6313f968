// Random numbers that are a pure function of their coordinates (a seed
// and up to three counters, say a cell pair and a step), from the
// splitmix64 finaliser. A draw depends on nothing but what names it: not on
// the order in which links or cells are visited, the thread that visits
// them, or the rank that owns them, and a restarted run draws the same
// numbers without a generator state to save.
#ifndef CELLO_BASE_COUNTER_RANDOM_H
#define CELLO_BASE_COUNTER_RANDOM_H

#include <cstdint>

namespace cello
{
  inline std::uint64_t
  mix64 (std::uint64_t x)
  {
    x += 0x9e3779b97f4a7c15ULL;
    x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
    x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
    return x ^ (x >> 31);
  }

  /// Uniform in [0, 1), 53 random bits, named by (seed, a, b, c).
  inline double
  counter_uniform (const std::uint64_t seed,
                   const std::uint64_t a,
                   const std::uint64_t b = 0,
                   const std::uint64_t c = 0)
  {
    const std::uint64_t h = mix64 (mix64 (mix64 (mix64 (seed) ^ a) ^ b) ^ c);
    return double (h >> 11) * 0x1.0p-53;
  }
} // namespace cello

#endif
