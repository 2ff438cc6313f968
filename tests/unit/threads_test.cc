// How a parallel loop chooses (base/threads.h), fed with made-up timings
// so that the test is deterministic: below the threshold it never goes
// parallel; above, it measures both ways, keeps the faster, tries the
// other ever more rarely while the trials confirm the choice, and follows
// a change (the machine becoming loaded) within a few trials. And the
// loops themselves give the same results on one thread and on two.
#include <cello/base/threads.h>

#include <gtest/gtest.h>

#include <omp.h>

#include <vector>

namespace
{
  // Runs `calls` calls of a loop of `work` ns whose serial and parallel
  // calls take the given seconds per ns; returns how many went parallel.
  unsigned
  parallel_calls (cello::LoopChoice &choice,
                  const unsigned     calls,
                  const double       serial,
                  const double       parallel,
                  const double       work = 1e6)
  {
    unsigned n = 0;
    for (unsigned k = 0; k < calls; ++k)
      {
        const bool p = choice.parallel (work);
        n += p;
        choice.record (p, work, work * (p ? parallel : serial));
      }
    return n;
  }

  class LoopChoiceTest : public ::testing::Test
  {
  protected:
    void
    SetUp () override
    {
      threads = omp_get_max_threads ();
      omp_set_num_threads (2);
    }
    void
    TearDown () override
    {
      omp_set_num_threads (threads);
    }
    int threads = 1;
  };

  TEST_F (LoopChoiceTest, SmallLoopsNeverGoParallel)
  {
    cello::LoopChoice choice;
    for (int k = 0; k < 100; ++k)
      EXPECT_FALSE (choice.parallel (0.5 * cello::parallel_worth_ns));
  }

  TEST_F (LoopChoiceTest, OneThreadNeverGoesParallel)
  {
    omp_set_num_threads (1);
    cello::LoopChoice choice;
    EXPECT_EQ (parallel_calls (choice, 100, 2e-9, 1e-9), 0u);
  }

  TEST_F (LoopChoiceTest, KeepsTheFasterWayAndTriesTheOtherEverMoreRarely)
  {
    // Parallel twice as fast: after the four measuring calls nearly all
    // calls go parallel. The serial trials come after 16, 32, ..., 1,024
    // calls and then every 1,024 (6 trials in the first 1,008 calls, 9 in
    // the next 8,988): at most 17 of 10,000, where trying every 16 calls
    // would make 625.
    const unsigned    trials = 6 + (10000 - 1008) / 1024 + 1;
    cello::LoopChoice fast;
    const unsigned    n = parallel_calls (fast, 10000, 2e-9, 1e-9);
    EXPECT_GE (n, 10000u - 2 - trials);
    EXPECT_LT (n, 10000u - 2 - 5);
    // Parallel slower (a loaded machine): nearly all calls serial.
    cello::LoopChoice slow;
    const unsigned    m = parallel_calls (slow, 10000, 1e-9, 3e-9);
    EXPECT_LE (m, 2u + trials);
    EXPECT_GE (m, 2u + 6u);
  }

  TEST_F (LoopChoiceTest, FollowsTheMachineWhenItChanges)
  {
    cello::LoopChoice choice;
    parallel_calls (choice, 2000, 2e-9, 1e-9); // idle: parallel pays
    // Loaded: parallel now three times slower than serial. Within a few
    // trials (the interval is at most 1,024 calls) it goes serial.
    parallel_calls (choice, 3000, 1e-9, 3e-9);
    EXPECT_LE (parallel_calls (choice, 1000, 1e-9, 3e-9), 2u);
    // And back, once the load has gone.
    parallel_calls (choice, 3000, 2e-9, 1e-9);
    EXPECT_GE (parallel_calls (choice, 1000, 2e-9, 1e-9), 998u);
  }

  // What a loop learnt while its work was small (a region's fixed cost
  // outweighing the gain) does not hold it back once the work has grown.
  TEST_F (LoopChoiceTest, SmallCallsDoNotDecideForLargeOnes)
  {
    cello::LoopChoice choice;
    parallel_calls (choice, 3000, 1e-9, 3e-9, 1.5e5); // small: serial pays
    EXPECT_LE (parallel_calls (choice, 1000, 1e-9, 3e-9, 1.5e5), 2u);
    // 100 times the work, where parallel is twice as fast: after the four
    // measuring calls of its size class, parallel.
    EXPECT_GE (parallel_calls (choice, 100, 2e-9, 1e-9, 1.5e7), 96u);
  }

  // The contract contact relies on: ranges contiguous, in order and
  // covering the loop, so that pushes recorded per range and applied range
  // by range are applied in item order, and scattered sums come out the
  // same bit for bit on one thread and on two.
  TEST_F (LoopChoiceTest, PushesAppliedByRangeAreInItemOrder)
  {
    const long          n = 200000;
    std::vector<double> x (n);
    for (long i = 0; i < n; ++i)
      x[i] = 1.0 / (1.0 + double (i % 977)) * (i % 3 ? 1 : -1e-3);
    const auto scatter_on = [&] (const int threads) {
      omp_set_num_threads (threads);
      const double work   = 1e3 * n;
      const int    ranges = cello::n_ranges_for (work);
      std::vector<std::vector<std::pair<int, double>>> pushes (ranges);
      std::vector<double>                              bucket (7, 0.0);
      cello::parallel_ranges (n,
                              ranges,
                              work,
                              [&] (const int r, const long b, const long e) {
                                pushes[r].clear ();
                                for (long i = b; i < e; ++i)
                                  pushes[r].emplace_back (int (i % 7), x[i]);
                              });
      for (const auto &range : pushes)
        for (const auto &[k, value] : range)
          bucket[k] += value;
      return std::make_pair (bucket, ranges);
    };
    const auto [one, ranges_one] = scatter_on (1);
    const auto [two, ranges_two] = scatter_on (2);
    EXPECT_EQ (ranges_one, 1);
    EXPECT_GT (ranges_two, 2);
    for (int k = 0; k < 7; ++k)
      EXPECT_EQ (one[k], two[k]) << "bucket " << k;
    // Every item once: the buckets hold the plain sums.
    std::vector<double> plain (7, 0.0);
    for (long i = 0; i < n; ++i)
      plain[i % 7] += x[i];
    EXPECT_EQ (one, plain);
  }
} // namespace
