#include "planner/sampling.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <string>

#include "planner/parallel.h"

namespace graspsim::planner {
namespace {

TEST(DrawSample, IsAPureFunctionOfSeedAndIndex) {
  for (int i : {0, 1, 17, 1000}) {
    const Sample a = DrawSample(42, i), b = DrawSample(42, i);
    EXPECT_EQ(a.seed, b.seed);
    EXPECT_EQ(a.roll, b.roll);
    EXPECT_EQ(a.index, i);
  }
}

TEST(DrawSample, GivesDistinctSeedsForNeighbouringSeedsAndIndices) {
  std::set<std::uint64_t> seeds;
  for (std::uint64_t seed = 0; seed < 20; ++seed)
    for (int i = 0; i < 50; ++i) seeds.insert(DrawSample(seed, i).seed);
  EXPECT_EQ(seeds.size(), 1000u);
}

TEST(DrawSample, RollsAreInRangeAndCoverTheCircleUniformly) {
  // 8 bins of 4000 samples: each bin holds 500 +- 5 sigma (sigma = sqrt(500 * 7/8) ~ 21)
  int bins[8] = {};
  for (int i = 0; i < 4000; ++i) {
    const double roll = DrawSample(3, i).roll;
    ASSERT_GE(roll, 0);
    ASSERT_LT(roll, 2 * M_PI);
    ++bins[static_cast<int>(roll / (2 * M_PI) * 8)];
  }
  for (int b : bins) EXPECT_NEAR(b, 500, 105);
}

TEST(DeterministicMap, ReturnsResultsInIndexOrderWhateverTheThreadCount) {
  const std::function<int()> make = [] { return 0; };
  const std::function<std::uint64_t(int&, int)> f = [](int& calls, int i) {
    ++calls;
    return DrawSample(9, i).seed;
  };
  MapSettings one, four;
  one.max_count = four.max_count = 500;
  four.threads = 4;
  const auto a = DeterministicMap(one, make, f);
  const auto b = DeterministicMap(four, make, f);
  ASSERT_EQ(a.size(), 500u);
  EXPECT_EQ(a, b);
  for (int i = 0; i < 500; ++i) EXPECT_EQ(a[i], DrawSample(9, i).seed);
}

TEST(DeterministicMap, StopsOnATimeBudgetWithAPrefixOfIndices) {
  const std::function<int()> make = [] { return 0; };
  const std::function<int(int&, int)> f = [](int&, int i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
    return i;
  };
  MapSettings s;
  s.max_count = 1000000;
  s.time_budget_s = 0.5;  // long enough for the workers to start on a loaded machine
  s.threads = 3;
  const auto r = DeterministicMap(s, make, f);
  ASSERT_FALSE(r.empty());
  EXPECT_LT(r.size(), 1000000u);
  for (std::size_t i = 0; i < r.size(); ++i) EXPECT_EQ(r[i], static_cast<int>(i));
}

TEST(DeterministicMap, GivesEachThreadItsOwnStateAndReportsProgress) {
  std::atomic<int> states{0};
  const std::function<int()> make = [&] {
    ++states;
    return 0;
  };
  const std::function<int(int&, int)> f = [](int& mine, int) { return ++mine; };
  int last_done = -1;
  MapSettings s;
  s.max_count = 100;
  s.threads = 2;
  s.progress = [&](int done, double) { last_done = done; };
  const auto r = DeterministicMap(s, make, f);
  EXPECT_EQ(states.load(), 2);
  EXPECT_EQ(last_done, 100);
  int total = 0;
  for (int v : r) total += v == 1;  // each thread's first sample sees a fresh state
  EXPECT_GE(total, 1);
  EXPECT_LE(total, 2);
}

TEST(DeterministicMap, StopsHandingOutIndicesOnceCancelled) {
  // one thread: sample 10 raises the flag, so 0..10 are done and nothing after
  std::atomic<bool> cancel{false};
  const std::function<int()> make = [] { return 0; };
  // samples after 10 wait for the flag, so none ends before it is raised
  const std::function<int(int&, int)> f = [&](int&, int i) {
    if (i == 10) cancel.store(true);
    while (i > 10 && !cancel.load()) std::this_thread::yield();
    return i;
  };
  MapSettings s;
  s.max_count = 1000;
  s.cancel = &cancel;
  const auto r = DeterministicMap(s, make, f);
  ASSERT_EQ(r.size(), 11u);
  for (int i = 0; i <= 10; ++i) EXPECT_EQ(r[i], i);
  // three threads: a prefix; each of the other two threads ends at most one more sample
  cancel.store(false);
  s.threads = 3;
  const auto p = DeterministicMap(s, make, f);
  ASSERT_GE(p.size(), 11u);
  EXPECT_LE(p.size(), 13u);
  for (std::size_t i = 0; i < p.size(); ++i) EXPECT_EQ(p[i], static_cast<int>(i));
}

TEST(DeterministicMap, RethrowsTheFirstErrorOfAWorker) {
  const std::function<int()> make = [] { return 0; };
  const std::function<int(int&, int)> f = [](int&, int i) {
    if (i == 7) throw std::runtime_error("sample 7 failed");
    return i;
  };
  MapSettings s;
  s.max_count = 100;
  s.threads = 2;
  EXPECT_THROW(DeterministicMap(s, make, f), std::runtime_error);
}

TEST(DrawSampleNear, IsTheUniformSampleWithoutGoodRollsOrWithAZeroShare) {
  for (int i = 0; i < 50; ++i) {
    EXPECT_EQ(DrawSampleNear(9, i, {}, 0.5, 0.1).roll, DrawSample(9, i).roll);
    EXPECT_EQ(DrawSampleNear(9, i, {1.0, 2.0}, 0.0, 0.1).roll, DrawSample(9, i).roll);
  }
}

TEST(DrawSampleNear, SpendsAboutTheShareOfSamplesCloseToTheGoodRolls) {
  const std::vector<double> good = {0.5, 4.0};
  int near = 0;
  const int n = 4000;
  for (int i = 0; i < n; ++i) {
    const double roll = DrawSampleNear(3, i, good, 0.5, 0.05).roll;
    EXPECT_GE(roll, 0.0);
    EXPECT_LT(roll, 2 * M_PI);
    EXPECT_EQ(roll, DrawSampleNear(3, i, good, 0.5, 0.05).roll) << "deterministic";
    near += std::abs(roll - 0.5) < 0.2 || std::abs(roll - 4.0) < 0.2;
  }
  // half drawn near (within 4 sigma), plus the uniform half's 0.8 / 2 pi share of the circle
  const double expected = n * (0.5 + 0.5 * 0.8 / (2 * M_PI));
  EXPECT_NEAR(near, expected, 0.05 * n);
}

}  // namespace
}  // namespace graspsim::planner
