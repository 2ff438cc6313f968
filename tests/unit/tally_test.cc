// The exact sum and the tally the statistics are reduced with
// (base/exact_sum.h, output/tally.h): a sum does not depend on the order
// of its terms or on how they are split into partial sums, it is the exact
// sum rounded once, and a tally split over parts (as over MPI ranks) and
// combined equals the tally of the whole.
#include <cello/base/exact_sum.h>
#include <cello/output/tally.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <random>
#include <vector>

using namespace cello;

namespace
{
  double
  exact_sum (const std::vector<double> &terms)
  {
    ExactSum s;
    for (const double x : terms)
      s.add (x);
    return s.value ();
  }

  // Terms over most of the double range, both signs, with cancellations.
  std::vector<double>
  wide_terms (const unsigned int n, const unsigned int seed)
  {
    std::mt19937_64                        random (seed);
    std::uniform_real_distribution<double> mantissa (-1, 1);
    std::uniform_int_distribution<int>     exponent (-300, 300);
    std::vector<double>                    terms;
    for (unsigned int i = 0; i < n; ++i)
      {
        const double x = std::ldexp (mantissa (random), exponent (random));
        terms.push_back (x);
        if (i % 7 == 0)
          terms.push_back (-x); // cancels exactly
      }
    return terms;
  }
} // namespace


TEST (ExactSum, DoesNotDependOnTheOrderOfItsTerms)
{
  std::vector<double> terms = wide_terms (5000, 1);
  const double        first = exact_sum (terms);
  std::mt19937        random (2);
  for (int shuffle = 0; shuffle < 20; ++shuffle)
    {
      std::shuffle (terms.begin (), terms.end (), random);
      EXPECT_EQ (exact_sum (terms), first) << "shuffle " << shuffle;
    }
  std::sort (terms.begin (), terms.end ());
  EXPECT_EQ (exact_sum (terms), first);
}


TEST (ExactSum, PartialSumsMergedOrAddedLimbByLimbEqualTheWhole)
{
  const std::vector<double> terms = wide_terms (3000, 3);
  const double              whole = exact_sum (terms);
  for (const unsigned int parts : {2u, 3u, 7u})
    {
      std::vector<ExactSum> partial (parts);
      for (std::size_t i = 0; i < terms.size (); ++i)
        partial[(i * 2654435761u) % parts].add (terms[i]);
      ExactSum merged;
      for (const ExactSum &p : partial)
        merged.merge (p);
      EXPECT_EQ (merged.value (), whole) << parts << " parts, merged";
      // What an MPI_SUM over the limbs does.
      std::array<std::int64_t, ExactSum::n_limbs> limbs{};
      for (const ExactSum &p : partial)
        {
          const auto l = p.limbs ();
          for (unsigned int k = 0; k < limbs.size (); ++k)
            limbs[k] += l[k];
        }
      ExactSum added;
      added.set_limbs (limbs);
      EXPECT_EQ (added.value (), whole) << parts << " parts, limb by limb";
    }
}


TEST (ExactSum, IsTheExactSumRoundedOnce)
{
  // Catastrophic cancellation: a plain sum gives 0.
  EXPECT_EQ (exact_sum ({1e100, 1.0, -1e100}), 1.0);
  EXPECT_EQ (exact_sum ({1.0, 1e-300, -1.0}), 1e-300);
  // 2^53 + 1 is a tie between 2^53 and 2^53 + 2, which goes to even
  // (2^53); a tiny positive term makes it round up.
  const double two53 = std::ldexp (1.0, 53);
  EXPECT_EQ (exact_sum ({two53, 1.0}), two53);
  EXPECT_EQ (exact_sum ({two53, 1.0, std::ldexp (1.0, -60)}), two53 + 2);
  EXPECT_EQ (exact_sum ({two53, 1.0, -std::ldexp (1.0, -60)}), two53);
  EXPECT_EQ (exact_sum ({-two53, -1.0, -std::ldexp (1.0, -60)}), -two53 - 2);
  // Integers are summed exactly (counts).
  std::vector<double> ones (100000, 1.0);
  EXPECT_EQ (exact_sum (ones), 100000.0);
  // 0.1 ten times: the exact sum of the ten doubles, rounded, is 1 (the
  // plain sum is 0.9999999999999999).
  EXPECT_EQ (exact_sum (std::vector<double> (10, 0.1)), 1.0);
  // The extremes of the range.
  const double largest = std::numeric_limits<double>::max ();
  const double tiny    = std::numeric_limits<double>::denorm_min ();
  EXPECT_EQ (exact_sum ({largest, -largest, tiny}), tiny);
  EXPECT_EQ (exact_sum ({largest, largest}),
             std::numeric_limits<double>::infinity ());
  EXPECT_EQ (exact_sum ({}), 0.0);
  EXPECT_TRUE (
    std::isnan (exact_sum ({1.0, std::numeric_limits<double>::quiet_NaN ()})));
}


TEST (ExactSum, AgreesWithALongDoubleSumOfSameSignTerms)
{
  // Positive terms of moderate range: an 80-bit sum is within one double
  // ulp of the exact one.
  std::mt19937_64                        random (4);
  std::uniform_real_distribution<double> uniform (0, 1);
  std::vector<double>                    terms;
  long double                            reference = 0;
  for (int i = 0; i < 10000; ++i)
    {
      terms.push_back (uniform (random));
      reference += terms.back ();
    }
  const double sum = exact_sum (terms);
  EXPECT_LE (std::abs (double (reference) - sum),
             std::nextafter (sum, INFINITY) - sum);
}


TEST (Tally, SplitOverPartsAndCombinedEqualsTheWhole)
{
  // Cells 0..n−1 with values; each part tallies the cells it "owns" (as a
  // rank does), in its own order, then the parts are combined as
  // reduce_over_ranks() does.
  const unsigned int                     n = 500;
  std::vector<double>                    value (n);
  std::mt19937_64                        random (5);
  std::uniform_real_distribution<double> uniform (-10, 10);
  for (double &v : value)
    v = uniform (random);
  const auto tally_of = [&] (const std::vector<unsigned int> &cells) {
    Tally          t;
    Tally::Column &sum   = t.sum ("sum");
    Tally::Column &top   = t.maximum ("top", -1);
    Tally::Column &mean  = t.ratio ("mean");
    Tally::Column &net   = t.norm ("net");
    Tally::Column &parts = t.components ("aggregates", "largest");
    t.value ("constant", 42);
    for (const unsigned int c : cells)
      {
        sum.add (value[c]);
        top.add (value[c]);
        mean.add (value[c], 1);
        net.add (Vec3 (value[c], 1, -value[c] * value[c]));
        parts.add_cell ();
        // Chains 0-1-2, 10-11, and 100..199 joined in a line.
        if (c == 0 || c == 1 || c == 10 || (c >= 100 && c < 199))
          parts.add_edge (c, c + 1);
      }
    return t;
  };
  std::vector<unsigned int> all (n);
  for (unsigned int c = 0; c < n; ++c)
    all[c] = c;
  Tally whole = tally_of (all);
  whole.finish ();
  const auto expected = whole.observables ();

  for (const unsigned int n_parts : {2u, 4u})
    {
      std::vector<Tally> parts;
      for (unsigned int r = 0; r < n_parts; ++r)
        {
          std::vector<unsigned int> mine;
          for (unsigned int c = n; c-- > 0;) // reversed: order must not matter
            if ((c * 7 + c / 13) % n_parts == r)
              mine.push_back (c);
          parts.push_back (tally_of (mine));
        }
      // The reduction: limbs and specials added, maxima, edges appended.
      Tally::Parts combined = parts[0].parts ();
      for (unsigned int r = 1; r < n_parts; ++r)
        {
          const Tally::Parts p = parts[r].parts ();
          for (std::size_t k = 0; k < p.limbs.size (); ++k)
            combined.limbs[k] += p.limbs[k];
          for (std::size_t k = 0; k < p.specials.size (); ++k)
            combined.specials[k] += p.specials[k];
          for (std::size_t k = 0; k < p.maxima.size (); ++k)
            combined.maxima[k] = std::max (combined.maxima[k], p.maxima[k]);
          combined.edges.insert (combined.edges.end (),
                                 p.edges.begin (),
                                 p.edges.end ());
        }
      Tally &t = parts[0];
      t.set_parts (combined);
      t.finish ();
      const auto got = t.observables ();
      ASSERT_EQ (got.size (), expected.size ());
      for (std::size_t k = 0; k < got.size (); ++k)
        {
          EXPECT_EQ (got[k].first, expected[k].first);
          EXPECT_EQ (got[k].second, expected[k].second)
            << got[k].first << ", " << n_parts << " parts";
        }
      EXPECT_EQ (t.component_of ("aggregates", 2), 0);
      EXPECT_EQ (t.component_of ("aggregates", 11), 10);
      EXPECT_EQ (t.component_of ("aggregates", 150), 100);
      EXPECT_EQ (t.component_of ("aggregates", 300), -1);
    }
  // The components: {0,1,2}, {10,11}, {100..199}.
  std::map<std::string, double> o (expected.begin (), expected.end ());
  EXPECT_EQ (o.at ("aggregates"), 3);
  EXPECT_EQ (o.at ("largest"), 100);
  EXPECT_EQ (o.at ("constant"), 42);
  EXPECT_EQ (o.at ("top"), *std::max_element (value.begin (), value.end ()));
}


TEST (Tally, EmptyColumnsHaveTheirDefaults)
{
  Tally t;
  t.sum ("sum");
  t.maximum ("top", -7);
  t.ratio ("mean");
  t.components ("aggregates", "largest");
  t.finish ();
  const auto                    got = t.observables ();
  std::map<std::string, double> o (got.begin (), got.end ());
  EXPECT_EQ (o.at ("sum"), 0);
  EXPECT_EQ (o.at ("top"), -7);
  EXPECT_EQ (o.at ("mean"), 0);
  EXPECT_EQ (o.at ("aggregates"), 0);
  EXPECT_EQ (o.at ("largest"), 0);
}
