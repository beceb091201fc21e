#pragma once
// A deterministic parallel map over sample indices first, first+1, ...: indices are handed out in
// order from one counter, each worker (sim::RunWorkers: a oneTBB task) owns its state (e.g. its own collision
// world), and the results come back ordered by index. A time budget or a cancel flag only stops
// handing out new indices (an index handed out is always finished), so the results are always
// those of a range first..k-1: with a fixed count they are fully deterministic, with a time budget
// or a cancel deterministic up to how many samples fit. A filtering map keeps only the results
// f chooses to return, so memory grows with the kept results, not with the indices.

#include <algorithm>
#include <atomic>
#include <chrono>
#include <exception>
#include <functional>
#include <mutex>
#include <optional>
#include <thread>

#include <utility>
#include <vector>

#include "sim/parallel.h"

namespace graspsim::planner {

struct MapSettings {
  int first = 0;                         ///< the first index (a resumed run starts past 0)
  int max_count = 0;                     ///< indices first..max_count-1 at most
  /// when set and true, stop handing out indices (checked before each index; signal-safe flag)
  const std::atomic<bool>* cancel = nullptr;
  std::optional<double> time_budget_s;   ///< stop handing out indices after this (s)
  int threads = 1;                       ///< worker threads (>= 1)
  /// called from the calling thread about every `progress_period_s` with (first + done, elapsed s)
  std::function<void(int, double)> progress;
  double progress_period_s = 0.1;
};

/// The kept results of a filtering map, in index order, and where it stopped.
template <class Result>
struct FilteredMap {
  std::vector<Result> kept;
  int end = 0;                 ///< indices first..end-1 were run
  bool cancelled = false;      ///< stopped by settings.cancel before max_count
};

/// Runs f(state, i) for i = first, first+1, ... on settings.threads threads, each with its own
/// state from make_state() (called once per thread, on that thread), keeping the results f
/// returns (std::nullopt: nothing kept). The first exception thrown by make_state or f stops the
/// map and is rethrown.
template <class State, class Result>
FilteredMap<Result> DeterministicFilterMap(
    const MapSettings& settings, const std::function<State()>& make_state,
    const std::function<std::optional<Result>(State&, int)>& f) {
  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  const int threads = std::max(1, settings.threads);
  std::atomic<int> next{settings.first};
  std::atomic<int> done{0};
  std::atomic<bool> stop{false};
  std::atomic<bool> cancelled{false};
  std::atomic<int> running{threads};
  std::vector<std::vector<std::pair<int, Result>>> per_thread(threads);

  const auto elapsed = [&] {
    return std::chrono::duration<double>(Clock::now() - start).count();
  };
  const auto work = [&](int t) {
    // running counts down however the worker ends (an exception included)
    struct Finished {
      std::atomic<int>& running;
      ~Finished() { running.fetch_sub(1); }
    } finished{running};
    try {
      State state = make_state();
      while (!stop.load()) {
        if (settings.time_budget_s && elapsed() >= *settings.time_budget_s) break;
        if (settings.cancel && settings.cancel->load()) {
          cancelled.store(true);
          break;
        }
        const int i = next.fetch_add(1);
        if (i >= settings.max_count) break;
        if (std::optional<Result> r = f(state, i)) per_thread[t].emplace_back(i, std::move(*r));
        done.fetch_add(1);
      }
    } catch (...) {
      stop.store(true);  // the other workers stop too; sim::RunWorkers rethrows the first
      throw;
    }
  };

  // the workers on sim::RunWorkers (oneTBB; std::threads in the TSan build), the calling thread
  // reporting progress meanwhile
  std::function<void()> report;
  if (settings.progress) {
    report = [&] {
      while (running.load() > 0) {
        settings.progress(settings.first + done.load(), elapsed());
        std::this_thread::sleep_for(std::chrono::duration<double>(settings.progress_period_s));
      }
      settings.progress(settings.first + done.load(), elapsed());
    };
  }
  sim::RunWorkers(threads, work, report);

  std::vector<std::pair<int, Result>> all;
  for (auto& v : per_thread)
    for (auto& r : v) all.push_back(std::move(r));
  std::sort(all.begin(), all.end(),
            [](const auto& a, const auto& b) { return a.first < b.first; });
  FilteredMap<Result> out;
  out.kept.reserve(all.size());
  for (auto& r : all) out.kept.push_back(std::move(r.second));
  // every index handed out was finished, and they were handed out in order
  out.end = std::min(settings.max_count, settings.first + done.load());
  out.cancelled = cancelled.load() && out.end < settings.max_count;
  return out;
}

/// DeterministicFilterMap keeping every result: those of indices first..k-1, in order.
template <class State, class Result>
std::vector<Result> DeterministicMap(const MapSettings& settings,
                                     const std::function<State()>& make_state,
                                     const std::function<Result(State&, int)>& f) {
  const std::function<std::optional<Result>(State&, int)> keep_all =
      [&f](State& state, int i) { return std::optional<Result>(f(state, i)); };
  return DeterministicFilterMap<State, Result>(settings, make_state, keep_all).kept;
}

}  // namespace graspsim::planner
