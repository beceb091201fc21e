// The shake test's speed, exact mode (static exact mesh, hand driven at its joints) vs the hull
// mode it replaced (dynamic convex hull, sprung contact links), side by side in one run: the
// human hand's best Spherical Grip grasps of a sphere of ~20k triangles (r = 4 cm, 0.2 kg).
// Each iteration shakes one grasp through the whole default test (six gravity directions and
// the oscillation: 8.7 simulated seconds). Goal (issue 11): >= 20 simulated seconds per CPU
// second per grasp in the exact mode.

#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "hand/hand_model.h"
#include "planner/plan.h"
#include "planner/shake/shake.h"
#include "tests/planner/shake/concave_parts.h"
#include "tests/planner/test_meshes.h"

namespace {

using graspsim::planner::GraspResult;
using graspsim::planner::ShakeMode;
using graspsim::planner::ShakeParams;
using graspsim::planner::ShakePart;

constexpr int kGrasps = 5;

const graspsim::hand::HandModel& Hand() {
  static const graspsim::hand::HandModel hand = graspsim::hand::BuiltInHand("human");
  return hand;
}

struct Setup {
  ShakePart part;
  std::vector<GraspResult> grasps;  // the best usable ones
  int triangles = 0;
};

const Setup& Get() {
  static const Setup setup = [] {
    graspsim::planner::PlanRequest r;
    r.part_mesh_O = graspsim::planner::testing::Sphere(0.04, 141, 72);
    r.grip = "Spherical Grip";
    r.approach.point_W = Eigen::Vector3d(0.004, 0.003, 0.2);
    r.settings.grasps = 40;
    r.mass = 0.2;
    r.quality.torque_origin = Eigen::Vector3d::Zero();
    r.quality.torque_scale = 0.04;
    const graspsim::planner::PlanResult plan = graspsim::planner::Plan(r, Hand());
    Setup s;
    s.triangles = r.part_mesh_O.num_triangles();
    s.part = graspsim::planner::ShakePartFromMesh(r.part_mesh_O, r.X_WO, r.mass, {}, 1000);
    for (const GraspResult& g : plan.grasps)
      if (g.usable() && static_cast<int>(s.grasps.size()) < kGrasps) s.grasps.push_back(g);
    return s;
  }();
  return setup;
}

double SimulatedSeconds(const ShakeParams& p) {
  return 6 * (p.settle_s + p.duration_s) + (p.oscillation_s > 0 ? p.settle_s + p.oscillation_s : 0);
}

std::map<int, double>& CpuPerGrasp() {
  static std::map<int, double> m;
  return m;
}

void BM_Shake(benchmark::State& state) {
  const bool hull = state.range(0) != 0;
  const Setup& s = Get();
  if (s.grasps.empty()) {
    state.SkipWithError("the plan found no usable grasp");
    return;
  }
  ShakeParams p;
  p.mode = hull ? ShakeMode::kConvexHull : ShakeMode::kExactMesh;
  if (hull) p.timestep_s = 1.0 / 480;  // the hull mode's own step (its springs need it)
  int i = 0, passed = 0;
  for (auto _ : state) {
    const auto outcome =
        graspsim::planner::ShakeTest(Hand(), s.grasps[i++ % s.grasps.size()], s.part, p);
    passed += outcome.passed;
    benchmark::DoNotOptimize(outcome.slip_m);
  }
  state.counters["triangles"] = s.triangles;
  state.counters["passed_share"] = static_cast<double>(passed) / std::max(1, i);
  state.counters["sim_s_per_cpu_s"] = benchmark::Counter(
      SimulatedSeconds(p) * i, benchmark::Counter::kIsRate);
}

BENCHMARK(BM_Shake)->ArgNames({"hull"})->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)
    ->Iterations(kGrasps);

class TableReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const Run& run : runs) {
      if (run.iterations == 0) continue;
      const bool hull = run.benchmark_name().find("hull:1") != std::string::npos;
      CpuPerGrasp()[hull] = run.cpu_accumulated_time / static_cast<double>(run.iterations);
    }
    ConsoleReporter::ReportRuns(runs);
  }
};

}  // namespace

struct StudyCase {
  const char* name;
  graspsim::sim::TriangleMesh mesh;
  const char* grip;
  Eigen::Vector3d point_W;
  std::optional<Eigen::Vector3d> direction_W;
  double mass;
};

int Agreement(int top, int rejected) {
  namespace t = graspsim::planner::testing;
  const std::vector<StudyCase> cases = {
      {"ball r 40 mm", t::Sphere(0.04, 48, 24), "Spherical Grip", {0.004, 0.003, 0.2}, {}, 0.2},
      {"mug handle", t::Mug(), "Cylindrical Power Grip", {0.08, 0, 0.05}, Eigen::Vector3d(-1, 0, 0), 0.3},
      {"mug handle (fist)", t::Mug(), "Closed Hand", {0.08, 0, 0.05}, Eigen::Vector3d(-1, 0, 0), 0.3},
      {"L-bracket corner", t::LBracket(), "Spherical Grip", {0, 0.03, 0.03}, Eigen::Vector3d(0, -1, -1), 0.2},
      {"T handle", t::THandle(), "Cylindrical Power Grip", {0.02, 0, 0.13}, {}, 0.2},
  };
  std::printf("%-20s %-6s %5s %5s %6s %6s %9s %9s\n", "part", "mode", "FC", "nonFC", "FC+p",
              "nFC+p", "agree", "max off");
  for (const StudyCase& c : cases) {
    const graspsim::planner::PlanRequest r =
        t::ConcaveRequest(c.mesh, c.grip, c.point_W, c.direction_W, c.mass, 200);
    const graspsim::planner::PlanResult plan = graspsim::planner::Plan(r, Hand());
    std::vector<GraspResult> chosen;
    int fc = 0, non = 0;
    for (const GraspResult& g : plan.grasps) {
      if (g.usable() && fc < top) {
        chosen.push_back(g);
        ++fc;
      } else if (!g.force_closure && g.contacts.size() >= 3 && non < rejected) {
        chosen.push_back(g);
        ++non;
      }
    }
    const ShakePart part = graspsim::planner::ShakePartFromMesh(r.part_mesh_O, r.X_WO, r.mass, r.p_OCm, 1000);
    for (int hull : {0, 1}) {
      ShakeParams p;
      p.mode = hull ? ShakeMode::kConvexHull : ShakeMode::kExactMesh;
      if (hull) p.timestep_s = 1.0 / 480;
      const auto reports = graspsim::planner::ShakeGrasps(Hand(), chosen, part, p, 2);
      int fc_pass = 0, non_pass = 0;
      double offset = 0;
      for (std::size_t i = 0; i < chosen.size(); ++i) {
        const bool pass = reports[i].outcome.passed;
        (chosen[i].force_closure ? fc_pass : non_pass) += pass;
        offset = std::max(offset, reports[i].outcome.max_contact_offset_m);
      }
      const int agree = fc_pass + (non - non_pass);
      std::printf("%-20s %-6s %5d %5d %6d %6d %8.0f%% %7.2fmm\n", c.name, hull ? "hull" : "exact",
                  fc, non, fc_pass, non_pass,
                  chosen.empty() ? 0.0 : 100.0 * agree / chosen.size(), 1e3 * offset);
      std::fflush(stdout);
    }
  }
  return 0;
}

int main(int argc, char** argv) {
  for (int i = 1; i < argc; ++i)
    if (std::string(argv[i]) == "--agreement") return Agreement(50, 20);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  TableReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
  ShakeParams p;
  const double sim = SimulatedSeconds(p);
  std::printf("\nshake, one thread, human hand, Spherical Grip on a sphere of %d triangles, "
              "%.1f simulated s per grasp:\n", Get().triangles, sim);
  for (int hull : {0, 1}) {
    const auto it = CpuPerGrasp().find(hull);
    if (it == CpuPerGrasp().end()) continue;
    std::printf("%-11s %8.3f CPU s per grasp  %7.1f simulated s per CPU s\n",
                hull ? "hull (old)" : "exact mesh", it->second, sim / it->second);
  }
  if (CpuPerGrasp().count(0) && CpuPerGrasp().count(1))
    std::printf("exact mesh vs hull: %.1fx faster (goal: >= 20 simulated s per CPU s)\n",
                CpuPerGrasp()[1] / CpuPerGrasp()[0]);
  return 0;
}
