// Grasps per second of the planner, fast path vs reference path side by side, on generated
// spheres of ~1k, 20k and 200k triangles grasped with the human hand's Spherical Grip from above.
// Goals (issue 6): fast >= 15x reference at 20k triangles; fast time per grasp growing <= 3x
// from 1k to 200k triangles.

#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <string>

#include "hand/hand_model.h"
#include "planner/plan.h"
#include "tests/planner/test_meshes.h"

namespace {

using graspsim::planner::GraspResult;
using graspsim::planner::Planner;
using graspsim::planner::PlanRequest;

const char* kGrip = "Spherical Grip";

PlanRequest SphereRequest(int triangles, graspsim::sim::QueryMode mode) {
  const int segments = static_cast<int>(std::round(std::sqrt(triangles)));
  const int stacks = std::max(3, triangles / (2 * segments) + 1);
  PlanRequest r;
  r.part_mesh_P = graspsim::planner::testing::Sphere(0.04, segments, stacks);
  r.grip = kGrip;
  r.approach.point_W = Eigen::Vector3d(0.004, 0.003, 0.2);
  r.settings.query_mode = mode;
  r.quality.torque_origin = Eigen::Vector3d::Zero();
  r.quality.torque_scale = 0.04;
  return r;
}

const graspsim::hand::HandModel& Hand() {
  static const graspsim::hand::HandModel hand = graspsim::hand::BuiltInHand("human");
  return hand;
}

struct Measured {
  int triangles = 0;
  double seconds_per_grasp = 0;
  double force_closure_share = 0;
};
std::map<std::pair<int, bool>, Measured>& Table() {
  static std::map<std::pair<int, bool>, Measured> table;
  return table;
}

void BM_Plan(benchmark::State& state) {
  const int triangles = static_cast<int>(state.range(0));
  const bool reference = state.range(1) != 0;
  const PlanRequest request = SphereRequest(
      triangles, reference ? graspsim::sim::QueryMode::kReference : graspsim::sim::QueryMode::kFast);
  const Planner planner(request, Hand());
  Planner::Worker worker = planner.MakeWorker();
  int index = 0, closure = 0;
  for (auto _ : state) {
    const GraspResult g = planner.RunSample(worker, index++);
    closure += g.force_closure;
    benchmark::DoNotOptimize(g.epsilon);
  }
  state.SetItemsProcessed(index);
  state.counters["triangles"] = request.part_mesh_P.num_triangles();
  state.counters["force_closure_share"] = static_cast<double>(closure) / std::max(1, index);
  Measured& m = Table()[{triangles, reference}];
  m.triangles = request.part_mesh_P.num_triangles();
  m.force_closure_share = static_cast<double>(closure) / std::max(1, index);
}

BENCHMARK(BM_Plan)
    ->ArgNames({"triangles", "reference"})
    ->ArgsProduct({{1000, 20000, 200000}, {0, 1}})
    ->Unit(benchmark::kMillisecond)
    ->MinTime(1.0);

// records each run's CPU time per grasp (one thread: the work itself, whatever else runs on the
// machine) for the table printed at the end
class TableReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const Run& run : runs) {
      const std::string name = run.benchmark_name();
      const bool reference = name.find("reference:1") != std::string::npos;
      const std::size_t at = name.find("triangles:");
      if (at == std::string::npos || run.iterations == 0) continue;
      const int triangles = std::stoi(name.substr(at + 10));
      Table()[{triangles, reference}].seconds_per_grasp =
          run.cpu_accumulated_time / static_cast<double>(run.iterations);
    }
    ConsoleReporter::ReportRuns(runs);
  }
};

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  TableReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
  std::printf("\nplanner, one thread, human hand, %s on a sphere (r = 4 cm):\n", kGrip);
  std::printf("%10s  %14s  %14s  %8s  %10s\n", "triangles", "fast grasps/s", "ref grasps/s",
              "speedup", "fast FC");
  double fast_1k = 0, fast_200k = 0;
  for (int n : {1000, 20000, 200000}) {
    const auto f = Table().find({n, false}), r = Table().find({n, true});
    if (f == Table().end() || f->second.seconds_per_grasp <= 0) continue;
    const double fast = 1.0 / f->second.seconds_per_grasp;
    const double ref = r != Table().end() && r->second.seconds_per_grasp > 0
                           ? 1.0 / r->second.seconds_per_grasp
                           : 0.0;
    std::printf("%10d  %14.1f  %14.1f  %7.1fx  %9.0f%%\n", f->second.triangles, fast, ref,
                ref > 0 ? fast / ref : 0.0, 100 * f->second.force_closure_share);
    if (n == 1000) fast_1k = f->second.seconds_per_grasp;
    if (n == 200000) fast_200k = f->second.seconds_per_grasp;
  }
  if (fast_1k > 0 && fast_200k > 0)
    std::printf("fast time per grasp, 200k vs 1k triangles: %.2fx (goal <= 3x)\n",
                fast_200k / fast_1k);
  return 0;
}
