#include "sim/parallel.h"

#include <algorithm>
#include <atomic>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

#ifndef GRASPSIM_TSAN
#include <tbb/global_control.h>
#include <tbb/task_arena.h>
#include <tbb/task_group.h>
#endif

namespace graspsim::sim {

int WorkerCount(int threads) {
  if (threads > 0) return threads;
#ifdef GRASPSIM_TSAN
  return static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
#else
  // the program-wide limit (app::WithThreads sets it to --threads + 1: the caller's thread)
  const int allowed = static_cast<int>(
      tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism));
  return std::max(1, std::min(allowed, tbb::this_task_arena::max_concurrency()));
#endif
}

void RunWorkers(int threads, const std::function<void(int worker)>& work,
                const std::function<void()>& meanwhile) {
  const int n = WorkerCount(threads);
  std::mutex error_mutex;
  std::exception_ptr error;
  const auto guarded = [&](int t) {
    try {
      work(t);
    } catch (...) {
      const std::lock_guard<std::mutex> lock(error_mutex);
      if (!error) error = std::current_exception();
    }
  };
#ifdef GRASPSIM_TSAN
  std::vector<std::thread> pool;
  pool.reserve(n);
  for (int t = 0; t < n; ++t) pool.emplace_back(guarded, t);
  if (meanwhile) meanwhile();
  for (std::thread& t : pool) t.join();
#else
  // an arena of n slots, none reserved for the caller, so the caller is free to run `meanwhile`
  // while n workers run (the same throughput as a std::thread pool of that size, measured on
  // the cylinder scene, without oversubscribing the cores when stages nest)
  tbb::task_arena arena(n, 0);
  tbb::task_group group;
  arena.execute([&] {
    for (int t = 0; t < n; ++t) group.run([&guarded, t] { guarded(t); });
  });
  if (meanwhile) meanwhile();
  arena.execute([&] { group.wait(); });
#endif
  if (error) std::rethrow_exception(error);
}

void ParallelBlocks(int n, int block, int threads, const std::function<void(int, int)>& body) {
  if (n <= 0) return;
  block = std::max(1, block);
  const int blocks = (n + block - 1) / block;
  const int workers = std::min(WorkerCount(threads), blocks);
  std::atomic<int> next{0};
  std::atomic<bool> failed{false};
  RunWorkers(workers, [&](int) {
    try {
      for (int b = next.fetch_add(1); b < blocks && !failed.load(); b = next.fetch_add(1))
        body(b * block, std::min(n, (b + 1) * block));
    } catch (...) {
      failed.store(true);
      throw;
    }
  });
}

}  // namespace graspsim::sim
