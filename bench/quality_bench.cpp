// Grasp quality: the project's evaluation (planner::EvaluateGrasp) against the straightforward
// full Qhull hull with "Qt" plus a facet scan (EvaluateGraspReference), side by side on the same
// seeded random grasps (3 to 12 contacts on an ellipsoid, 8 pyramid edges). Each iteration
// scores every set once; the summary gives (in thread CPU time) the speed ratios and checks that every epsilon
// agrees with the reference to 1e-9.

#include <benchmark/benchmark.h>

#include <time.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <string>

#include "planner/quality/quality.h"
#include "tests/planner/quality/random_contacts.h"

namespace {

using graspsim::planner::Contact;
using graspsim::planner::EvaluateGrasp;
using graspsim::planner::EvaluateGraspReference;
using graspsim::planner::GraspQuality;
using graspsim::planner::QualityParams;

constexpr int kSets = 100;

const std::vector<std::vector<Contact>>& Sets() {
  static const std::vector<std::vector<Contact>> sets = [] {
    std::vector<std::vector<Contact>> s;
    for (int i = 0; i < kSets; ++i) s.push_back(graspsim::planner::testing::RandomGrasp(i));
    return s;
  }();
  return sets;
}

enum class Mode { kReference, kExact, kWithVolume, kRanking };

QualityParams ParamsFor(Mode mode) {
  QualityParams p = graspsim::planner::testing::RandomGraspParams();
  p.need_volume = mode == Mode::kWithVolume;
  p.exact_nonclosure_epsilon = mode != Mode::kRanking;
  return p;
}

GraspQuality Evaluate(Mode mode, const std::vector<Contact>& contacts, const QualityParams& p) {
  return mode == Mode::kReference ? EvaluateGraspReference(contacts, p) : EvaluateGrasp(contacts, p);
}

// CPU time of this thread (s): the ratio does not depend on how loaded the machine is.
double ThreadSeconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

std::map<std::string, double>& SecondsPerPass() {
  static std::map<std::string, double> seconds;
  return seconds;
}

void BM_Quality(benchmark::State& state, Mode mode, const std::string& name) {
  const QualityParams params = ParamsFor(mode);
  double total = 0.0;
  int closure = 0;
  for (auto _ : state) {
    const double start = ThreadSeconds();
    closure = 0;
    for (const std::vector<Contact>& contacts : Sets()) {
      GraspQuality q = Evaluate(mode, contacts, params);
      closure += q.force_closure;
      benchmark::DoNotOptimize(q);
    }
    total += ThreadSeconds() - start;
  }
  SecondsPerPass()[name] = total / static_cast<double>(state.iterations());
  state.counters["sets"] = kSets;
  state.counters["force_closure"] = closure;
  state.counters["cpu_ms_per_set"] = 1e3 * SecondsPerPass()[name] / kSets;
}

// Checks each mode against the reference: epsilon to 1e-9 (for the ranking mode only where
// the grasp is force closure; elsewhere it must be a bound in [reference, tolerance]).
int CountMismatches(Mode mode) {
  const QualityParams reference_params = ParamsFor(Mode::kReference);
  const QualityParams params = ParamsFor(mode);
  int bad = 0;
  for (const std::vector<Contact>& contacts : Sets()) {
    const GraspQuality r = EvaluateGraspReference(contacts, reference_params);
    const GraspQuality q = EvaluateGrasp(contacts, params);
    bool ok = q.force_closure == r.force_closure;
    if (mode != Mode::kRanking || r.force_closure) {
      ok = ok && std::abs(q.epsilon - r.epsilon) <= 1e-9;
    } else {
      ok = ok && q.epsilon >= r.epsilon - 1e-12 &&
           q.epsilon <= graspsim::planner::kForceClosureTolerance;
    }
    if (mode == Mode::kWithVolume) ok = ok && std::abs(q.volume - r.volume) <= 1e-9 * r.volume;
    bad += !ok;
  }
  return bad;
}

}  // namespace

BENCHMARK_CAPTURE(BM_Quality, reference_full_hull_Qt, Mode::kReference, "reference")
    ->Unit(benchmark::kMillisecond)
    ->MinTime(2.0);
BENCHMARK_CAPTURE(BM_Quality, fast_exact_epsilon, Mode::kExact, "exact")
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Quality, fast_epsilon_and_volume, Mode::kWithVolume, "volume")
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Quality, fast_ranking, Mode::kRanking, "ranking")
    ->Unit(benchmark::kMillisecond);

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  const auto& s = SecondsPerPass();
  if (s.count("reference") == 0) return 0;
  const double ref = s.at("reference");
  std::printf(
      "\nsummary (%d sets of 3-12 contacts x 8 edges, thread CPU time; reference %.2f ms/set):\n",
      kSets, 1e3 * ref / kSets);
  const struct {
    const char* key;
    Mode mode;
    const char* what;
  } rows[] = {{"exact", Mode::kExact, "exact epsilon for every grasp (default params)"},
              {"volume", Mode::kWithVolume, "exact epsilon + volume (need_volume)"},
              {"ranking", Mode::kRanking, "exact epsilon if force closure, bound otherwise"}};
  for (const auto& row : rows) {
    if (s.count(row.key) == 0) continue;
    std::printf("  %-52s %7.3f ms/set  %6.1fx faster  mismatches vs reference: %d\n", row.what,
                1e3 * s.at(row.key) / kSets, ref / s.at(row.key), CountMismatches(row.mode));
  }
  return 0;
}
