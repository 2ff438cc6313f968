// ReplayedStream (base/replayed_stream.h) keeps a std::mt19937_64 stream
// as the count of numbers it has given: its numbers must be those of one
// generator drawn from throughout, however the draws are split, whether
// the generator is kept or made again, and after the stream was carried
// as its count (a cell moving to another rank, a checkpoint).
#include <cello/base/replayed_stream.h>

#include <gtest/gtest.h>

#include <random>
#include <vector>

using namespace cello;

namespace
{
  // n uniforms in [0, 1) through the stream, as random motility draws.
  std::vector<double>
  uniforms (ReplayedStream &stream, const int n, const bool keep)
  {
    std::vector<double> out;
    stream.draw (
      [&] (auto &g) {
        std::uniform_real_distribution<double> uniform (0, 1);
        for (int k = 0; k < n; ++k)
          out.push_back (uniform (g));
      },
      keep);
    return out;
  }
} // namespace

TEST (ReplayedStream, GivesTheNumbersOfOneGeneratorDrawnFromThroughout)
{
  const std::uint64_t seed = 12345, stream_index = 1, name = 678;
  std::seed_seq       sequence{seed, stream_index, name};
  std::mt19937_64     reference (sequence);
  std::uniform_real_distribution<double> uniform (0, 1);

  ReplayedStream stream (seed, stream_index, name);
  std::uint64_t  expected_count = 0;
  const int      sizes[]        = {2, 3, 1, 7, 2, 300, 2, 3, 1000, 2};
  for (int round = 0; round < 10; ++round)
    {
      const int  n    = sizes[round];
      const bool keep = round >= 6; // made again, then kept
      for (const double x : uniforms (stream, n, keep))
        EXPECT_EQ (x, uniform (reference)) << "round " << round;
      expected_count += std::uint64_t (n);
      EXPECT_EQ (stream.count (), expected_count);
      if (round == 3 || round == 8)
        {
          // Carried as its count (a rebuild's record, a checkpoint), or
          // copied: the same stream from where it was.
          ReplayedStream carried (seed, stream_index, name, stream.count ());
          stream = carried;
        }
    }
}

TEST (ReplayedStream, StreamsOfOtherNamesDiffer)
{
  ReplayedStream a (1, 1, 0), b (1, 1, 1);
  EXPECT_NE (uniforms (a, 4, false), uniforms (b, 4, false));
}
