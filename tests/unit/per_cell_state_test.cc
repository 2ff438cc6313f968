// PerCellState (cells/per_cell_state.h): the arrays a part of the run
// declares once must come back whole from a checkpoint, travel with their
// cell to another population (any subset, any order of ids), follow a
// division by the rule each declares, and lose exactly the removed cell.
#include <cello/cells/per_cell_state.h>
#include <cello/geometry/surface_mesh.h>

#include <gtest/gtest.h>

#include <random>
#include <vector>

using namespace cello;

namespace
{
  // A population of n icosahedral cells with the given ids.
  Population
  cells_with_ids (const std::vector<unsigned int> &ids)
  {
    Population p;
    p.random_seed    = 99;
    const auto shape = p.add_shape (make_icosahedron (1));
    for (std::size_t c = 0; c < ids.size (); ++c)
      p.add_cell (shape, Vec3 (3.0 * c, 0, 0), 0, 1.0);
    p.id = ids;
    return p;
  }

  // What an effect might keep: a real, a vector, a count, a stream, and
  // an array rebuilt on restart.
  struct Owner
  {
    std::vector<double>         amount;
    std::vector<Vec3>           direction;
    std::vector<unsigned long>  events;
    std::vector<double>         timer;
    std::vector<ReplayedStream> streams;
    std::vector<double>         rebuilt;
    PerCellState                state;

    Owner ()
    {
      state.declare (amount, "amount", OnDivision::split);
      state.declare (direction, "direction", OnDivision::copy);
      state.declare (events, "events", OnDivision::kept_by_mother);
      state.declare (timer, "timer", OnDivision::reset, Checkpointed::yes, 5.0);
      state.declare_streams (streams, "numbers drawn", 1);
      state.declare (rebuilt,
                     "rebuilt",
                     OnDivision::copy,
                     Checkpointed::no,
                     -1.0);
    }

    // Distinct values for every cell of p, streams drawn from.
    void
    fill (const Population &p)
    {
      state.resize (p.n_cells ());
      std::mt19937_64                        g (7);
      std::uniform_real_distribution<double> u (-1, 1);
      for (unsigned int c = 0; c < p.n_cells (); ++c)
        {
          amount[c]       = u (g);
          direction[c]    = Vec3 (u (g), u (g), u (g));
          events[c]       = g () % 1000;
          timer[c]        = u (g);
          streams[c]      = ReplayedStream (p.random_seed, 1, p.id[c]);
          const int draws = int (g () % 5);
          streams[c].draw ([&] (auto &r) {
            for (int k = 0; k < draws; ++k)
              r ();
          });
          rebuilt[c] = u (g);
        }
    }
  };

  // The next number of a stream (it advances).
  std::uint64_t
  next (ReplayedStream &stream)
  {
    std::uint64_t x = 0;
    stream.draw ([&] (auto &r) { x = r (); });
    return x;
  }
} // namespace


TEST (PerCellState, ACheckpointGivesBackEveryCheckpointedArrayBitForBit)
{
  const Population p = cells_with_ids ({0, 1, 2, 3, 4});
  Owner            a;
  a.fill (p);
  StateArchive archive;
  a.state.save ("effects/x/", archive);
  EXPECT_TRUE (archive.has ("effects/x/amount"));
  EXPECT_TRUE (archive.has ("effects/x/numbers drawn"));
  EXPECT_FALSE (archive.has ("effects/x/rebuilt"));

  Owner b;
  b.state.load ("effects/x/", archive, p);
  ASSERT_EQ (b.amount.size (), p.n_cells ());
  for (unsigned int c = 0; c < p.n_cells (); ++c)
    {
      EXPECT_EQ (b.amount[c], a.amount[c]);
      EXPECT_EQ (b.direction[c], a.direction[c]);
      EXPECT_EQ (b.events[c], a.events[c]);
      EXPECT_EQ (b.streams[c].count (), a.streams[c].count ());
      EXPECT_EQ (next (b.streams[c]), next (a.streams[c]));
      EXPECT_EQ (b.rebuilt[c], -1.0); // sized, at its initial value
    }
}


TEST (PerCellState, ACheckpointOfAnotherPopulationSizeIsRefusedNamingTheEntry)
{
  Owner            a;
  const Population five = cells_with_ids ({0, 1, 2, 3, 4});
  a.fill (five);
  StateArchive archive;
  a.state.save ("effects/x/", archive);
  Owner            b;
  const Population four = cells_with_ids ({0, 1, 2, 3});
  try
    {
      b.state.load ("effects/x/", archive, four);
      FAIL () << "a checkpoint of five cells loaded into four";
    }
  catch (const RunError &e)
    {
      EXPECT_NE (std::string (e.what ()).find ("'effects/x/amount'"),
                 std::string::npos)
        << e.what ();
    }
}


TEST (PerCellState, ACellsRecordCarriesAllItsValuesToAnotherPopulation)
{
  const Population from = cells_with_ids ({3, 5, 8, 13, 21});
  Owner            a;
  a.fill (from);
  // The new population holds cells 21, 5 and 13 of the old one, with
  // their ids (as a rank after a rebuild).
  const std::vector<unsigned int> taken{4, 1, 3};
  std::vector<unsigned int>       ids;
  for (const unsigned int c : taken)
    ids.push_back (from.id[c]);
  const Population  to = cells_with_ids (ids);
  std::vector<char> bytes;
  {
    ByteWriter out (bytes);
    for (const unsigned int c : taken)
      a.state.pack (c, out);
  }
  Owner b;
  b.state.resize (to.n_cells ());
  ByteReader in (bytes.data (), bytes.data () + bytes.size ());
  for (unsigned int c = 0; c < to.n_cells (); ++c)
    b.state.unpack (to, c, in);
  EXPECT_TRUE (in.done ());
  for (unsigned int c = 0; c < to.n_cells (); ++c)
    {
      const unsigned int old = taken[c];
      EXPECT_EQ (b.amount[c], a.amount[old]);
      EXPECT_EQ (b.direction[c], a.direction[old]);
      EXPECT_EQ (b.events[c], a.events[old]);
      EXPECT_EQ (b.rebuilt[c], a.rebuilt[old]); // travels, not saved
      EXPECT_EQ (next (b.streams[c]), next (a.streams[old]));
    }
}


TEST (PerCellState, ADivisionFollowsEachArraysRule)
{
  Population p = cells_with_ids ({0, 1, 2});
  Owner      a;
  a.fill (p);
  const auto          amount        = a.amount;
  const auto          direction     = a.direction;
  const auto          events        = a.events;
  const std::uint64_t drawn         = a.streams[1].count ();
  ReplayedStream      mother_stream = a.streams[1];
  // Cell 1 divides; her daughter, id 3, goes first (index 0), so the
  // mother moves to index 2.
  const double fraction = 0.3;
  p.id                  = {3, 0, 1, 2};
  a.state.divide (p, 1, 0, fraction);
  ASSERT_EQ (a.amount.size (), 4u);
  const unsigned int mother = 2, daughter = 0;
  EXPECT_DOUBLE_EQ (a.amount[mother], fraction * amount[1]);
  EXPECT_DOUBLE_EQ (a.amount[daughter], (1 - fraction) * amount[1]);
  EXPECT_NEAR (a.amount[mother] + a.amount[daughter],
               amount[1],
               1e-15 * std::abs (amount[1]));
  EXPECT_EQ (a.direction[mother], direction[1]);
  EXPECT_EQ (a.direction[daughter], direction[1]);
  EXPECT_EQ (a.events[mother], events[1]);
  EXPECT_EQ (a.events[daughter], 0ul);
  EXPECT_EQ (a.timer[mother], 5.0);
  EXPECT_EQ (a.timer[daughter], 5.0);
  // The other cells keep their values, shifted past the daughter.
  EXPECT_EQ (a.amount[1], amount[0]);
  EXPECT_EQ (a.amount[3], amount[2]);
  EXPECT_EQ (a.events[3], events[2]);
  // The mother goes on with her stream; the daughter starts the stream
  // of her own id.
  EXPECT_EQ (a.streams[mother].count (), drawn);
  EXPECT_EQ (next (a.streams[mother]), next (mother_stream));
  ReplayedStream fresh (p.random_seed, 1, 3);
  EXPECT_EQ (a.streams[daughter].count (), 0u);
  EXPECT_EQ (next (a.streams[daughter]), next (fresh));
}


TEST (PerCellState, ARemovedCellTakesOnlyItsOwnValues)
{
  const Population p = cells_with_ids ({0, 1, 2, 3});
  Owner            a;
  a.fill (p);
  const auto amount = a.amount;
  const auto events = a.events;
  a.state.remove (1);
  ASSERT_EQ (a.amount.size (), 3u);
  ASSERT_EQ (a.streams.size (), 3u);
  EXPECT_EQ (a.amount[0], amount[0]);
  EXPECT_EQ (a.amount[1], amount[2]);
  EXPECT_EQ (a.amount[2], amount[3]);
  EXPECT_EQ (a.events[2], events[3]);
}


TEST (PerCellState, ADeclarationThatCannotHoldIsRefused)
{
  std::vector<unsigned int> counts;
  std::vector<double>       x, y;
  PerCellState              state;
  EXPECT_THROW (state.declare (counts, "counts", OnDivision::split),
                std::logic_error);
  state.declare (x, "x", OnDivision::copy);
  EXPECT_THROW (state.declare (y, "x", OnDivision::copy), std::logic_error);
  Population p = cells_with_ids ({0, 1});
  state.resize (2);
  p.id = {0, 2, 1};
  EXPECT_THROW (state.divide (p, 1, 1, 1.5), std::logic_error);
}
