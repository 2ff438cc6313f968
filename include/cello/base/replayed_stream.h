// A std::mt19937_64 stream kept as the count of numbers it has given, not
// as the generator: its state is 2.5 KB, a count 8 bytes, and a stream
// that is drawn from rarely (a cell's random motility, a few times a
// minute) is cheaper to make again when needed (seed it, discard the
// numbers already given) than to hold for every cell. The numbers are the
// generator's own, bit for bit, whenever and wherever the stream is made
// again. The replay grows with the numbers given, so a stream drawn from
// often (every few steps) is told to keep its generator.
#ifndef CELLO_BASE_REPLAYED_STREAM_H
#define CELLO_BASE_REPLAYED_STREAM_H

#include <cstdint>
#include <memory>
#include <random>

namespace cello
{
  class ReplayedStream
  {
  public:
    /// The stream of the seed sequence (seed, stream, name), of which
    /// @p given numbers have been drawn.
    ReplayedStream (const std::uint64_t seed        = 0,
                    const std::uint64_t stream      = 0,
                    const std::uint64_t name        = 0,
                    const std::uint64_t given_count = 0)
      : key{seed, stream, name}
      , given (given_count)
    {}

    ReplayedStream (const ReplayedStream &other)
      : key{other.key[0], other.key[1], other.key[2]}
      , given (other.given)
    {}

    ReplayedStream &
    operator= (const ReplayedStream &other)
    {
      for (int k = 0; k < 3; ++k)
        key[k] = other.key[k];
      given = other.given;
      live.reset ();
      return *this;
    }

    /// How many numbers the stream has given (what to store).
    std::uint64_t
    count () const
    {
      return given;
    }

    /// Draws from the stream through @p draw (called with a uniform
    /// random bit generator); the generator is made for the call, and
    /// kept from then on with @p keep_generator.
    template <typename Draw>
    void
    draw (const Draw &draw, const bool keep_generator = false)
    {
      std::unique_ptr<std::mt19937_64> made;
      std::mt19937_64                 *g = live.get ();
      if (g == nullptr)
        {
          std::seed_seq sequence{key[0], key[1], key[2]};
          made = std::make_unique<std::mt19937_64> (sequence);
          made->discard (given);
          g = made.get ();
        }
      Counting counting{*g, given};
      draw (counting);
      if (made && keep_generator)
        live = std::move (made);
    }

  private:
    // The generator, counting what it gives.
    struct Counting
    {
      using result_type = std::mt19937_64::result_type;
      static constexpr result_type
      min ()
      {
        return std::mt19937_64::min ();
      }
      static constexpr result_type
      max ()
      {
        return std::mt19937_64::max ();
      }
      result_type
      operator() ()
      {
        ++given;
        return generator ();
      }
      std::mt19937_64 &generator;
      std::uint64_t   &given;
    };

    std::uint64_t                    key[3];
    std::uint64_t                    given;
    std::unique_ptr<std::mt19937_64> live; ///< when told to keep it
  };
} // namespace cello

#endif
