// Yield of the planner on a generated bottle-like part (body radius 35 mm) grasped from the side
// with the human hand's Cylindrical Power Grip, one thread: samples/s, force-closure share,
// force-closure grasps/s and usable distinct groups/s per core, for the first-contact approach
// (the paper's) vs palm seating, and uniform rolls vs rolls spent near those that worked.
// Goal (issue 12): >= 260 force-closure grasps/s per core.

#include <benchmark/benchmark.h>

#include <cstdio>
#include <ctime>
#include <map>
#include <string>

#include "hand/hand_model.h"
#include "planner/plan.h"
#include "tests/planner/test_meshes.h"

namespace {

using graspsim::planner::ApproachMode;
using graspsim::planner::PlanRequest;
using graspsim::planner::PlanResult;

const graspsim::hand::HandModel& Hand() {
  static const graspsim::hand::HandModel hand = graspsim::hand::BuiltInHand("human");
  return hand;
}

PlanRequest BottleRequest(bool seat, bool near, int samples) {
  PlanRequest r;
  r.part_mesh_P = graspsim::planner::testing::Bottle(64);
  r.grip = "Cylindrical Power Grip";
  r.approach.point_W = Eigen::Vector3d(0.1, 0, 0.08);
  r.settings.grasps = samples;
  r.settings.threads = 1;
  r.settings.approach_mode = seat ? ApproachMode::kSeatPalm : ApproachMode::kFirstContact;
  r.settings.sample_near_good_rolls = near;
  r.p_PCm = Eigen::Vector3d(0, 0, 0.1);
  r.quality.torque_origin = r.p_PCm;
  r.quality.torque_scale = 0.15;
  return r;
}

struct Row {
  double samples = 0, force_closure = 0, groups = 0, cpu_s = 0;
};
std::map<std::string, Row>& Table() {
  static std::map<std::string, Row> table;
  return table;
}

std::string Label(bool seat, bool near) {
  return std::string(seat ? "seat palm" : "first contact") + (near ? ", near good rolls" : ", uniform rolls");
}

void BM_BottleYield(benchmark::State& state) {
  const bool seat = state.range(0) != 0, near = state.range(1) != 0;
  const PlanRequest request = BottleRequest(seat, near, 1500);
  double samples = 0, closure = 0, groups = 0, cpu_s = 0;
  for (auto _ : state) {
    // process CPU time: the work itself, whatever else runs on the machine
    const std::clock_t c0 = std::clock();
    const PlanResult result = graspsim::planner::Plan(request, Hand());
    cpu_s += static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
    samples += result.summary.samples;
    closure += result.summary.force_closure;
    groups += result.summary.groups;
  }
  using benchmark::Counter;
  state.counters["samples_per_s"] = Counter(samples, Counter::kIsRate);
  state.counters["fc_per_s"] = Counter(closure, Counter::kIsRate);
  state.counters["groups_per_s"] = Counter(groups, Counter::kIsRate);
  state.counters["fc_share"] = samples > 0 ? closure / samples : 0;
  Row& row = Table()[Label(seat, near)];
  row.samples = samples;
  row.force_closure = closure;
  row.groups = groups;
  row.cpu_s = cpu_s;
}

BENCHMARK(BM_BottleYield)
    ->ArgNames({"seat", "near"})
    ->ArgsProduct({{0, 1}, {0, 1}})
    ->Unit(benchmark::kSecond)
    ->Iterations(1);

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  std::printf("\nbottle (r = 35 mm), Cylindrical Power Grip from the side, one thread (CPU time):\n");
  std::printf("%-34s %10s %9s %8s %11s\n", "", "samples/s", "FC share", "FC/s", "groups/s");
  for (const auto& [label, row] : Table()) {
    if (row.cpu_s <= 0) continue;
    std::printf("%-34s %10.1f %8.0f%% %8.1f %11.1f\n", label.c_str(), row.samples / row.cpu_s,
                100 * row.force_closure / std::max(1.0, row.samples), row.force_closure / row.cpu_s,
                row.groups / row.cpu_s);
  }
  std::printf("goal: >= 260 force-closure grasps/s per core\n");
  return 0;
}
