#include "sim/parallel.h"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <mutex>
#include <set>
#include <stdexcept>
#include <thread>
#include <vector>

namespace graspsim::sim {
namespace {

TEST(RunWorkers, RunsEachWorkerIndexOnce) {
  for (const int threads : {1, 3, 8}) {
    std::mutex mutex;
    std::multiset<int> workers;
    RunWorkers(threads, [&](int w) {
      const std::lock_guard<std::mutex> lock(mutex);
      workers.insert(w);
    });
    std::multiset<int> expected;
    for (int w = 0; w < threads; ++w) expected.insert(w);
    EXPECT_EQ(workers, expected) << threads << " threads";
  }
}

TEST(RunWorkers, RunsMeanwhileOnTheCallingThreadWhileTheWorkersRun) {
  std::atomic<bool> worker_done{false};
  std::atomic<bool> seen_running{false};
  const std::thread::id caller = std::this_thread::get_id();
  std::thread::id meanwhile_on;
  RunWorkers(
      1,
      [&](int) {
        // finishes only once the caller has seen it running
        const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(10);
        while (!seen_running.load() && std::chrono::steady_clock::now() < until)
          std::this_thread::yield();
        worker_done.store(true);
      },
      [&] {
        meanwhile_on = std::this_thread::get_id();
        if (!worker_done.load()) seen_running.store(true);
      });
  EXPECT_TRUE(seen_running.load());
  EXPECT_TRUE(worker_done.load());
  EXPECT_EQ(meanwhile_on, caller);
}

TEST(RunWorkers, RethrowsAWorkersExceptionOnceAllHaveReturned) {
  std::atomic<int> returned{0};
  EXPECT_THROW(RunWorkers(2,
                          [&](int w) {
                            returned.fetch_add(1);
                            if (w == 1) throw std::runtime_error("worker 1 failed");
                          }),
               std::runtime_error);
  EXPECT_EQ(returned.load(), 2);
}

TEST(ParallelBlocks, CoversTheRangeOnceInBlocksOfTheGivenSize) {
  for (const int threads : {1, 2, 4}) {
    std::vector<std::atomic<int>> hits(1000);
    std::mutex mutex;
    std::set<std::pair<int, int>> blocks;
    ParallelBlocks(1000, 64, threads, [&](int begin, int end) {
      for (int i = begin; i < end; ++i) hits[i].fetch_add(1);
      const std::lock_guard<std::mutex> lock(mutex);
      blocks.insert({begin, end});
    });
    for (int i = 0; i < 1000; ++i) ASSERT_EQ(hits[i].load(), 1) << "index " << i << ", " << threads << " threads";
    EXPECT_EQ(blocks.size(), 16u);  // 15 of 64 and the last of 40
    EXPECT_EQ(*blocks.rbegin(), std::make_pair(960, 1000));
  }
}

TEST(ParallelBlocks, DoesNothingForAnEmptyRangeAndRethrowsABlocksException) {
  bool called = false;
  ParallelBlocks(0, 8, 2, [&](int, int) { called = true; });
  EXPECT_FALSE(called);
  EXPECT_THROW(ParallelBlocks(100, 10, 2,
                              [](int begin, int) {
                                if (begin == 50) throw std::invalid_argument("block 5");
                              }),
               std::invalid_argument);
}

TEST(WorkerCount, IsTheAskedNumberOrAtLeastOneForAll) {
  EXPECT_EQ(WorkerCount(3), 3);
  EXPECT_GE(WorkerCount(0), 1);
}

}  // namespace
}  // namespace graspsim::sim
