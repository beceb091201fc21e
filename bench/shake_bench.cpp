// The shake test's speed in each mode (exact: static exact mesh, hand driven at its joints;
// hull: dynamic convex hull, sprung contact links; links: exact mesh, contact links on drives
// capped through J^T), each (but links) against Bullet's own collision
// algorithms (ShakeParams::reference_collision: the implementation before issue 11's speed-up),
// side by side in one run: the human hand's best Spherical Grip grasps of a sphere of ~20k
// triangles (r = 4 cm, 0.2 kg). Each iteration shakes one grasp through the whole default test
// (six gravity directions and the oscillation: 8.7 simulated seconds). Goal (issue 11): >= 20
// simulated seconds per CPU second per grasp.

#include <benchmark/benchmark.h>

#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <map>
#include <numbers>
#include <optional>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "hand/hand_model.h"
#include "planner/app/app.h"
#include "planner/approach.h"
#include "planner/plan.h"
#include "planner/render/shake_strip.h"
#include "planner/shake/shake.h"
#include "sim/image.h"
#include "sim/renderer.h"
#include "tests/planner/shake/concave_parts.h"
#include "tests/planner/test_meshes.h"

namespace {

using graspsim::planner::GraspResult;
using graspsim::planner::ShakeMode;
using graspsim::planner::ShakeParams;
using graspsim::planner::ShakePart;

constexpr int kGrasps = 3;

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
    r.part_mesh_P = graspsim::planner::testing::Sphere(0.04, 141, 72);
    r.grip = "Spherical Grip";
    r.approach.point_W = Eigen::Vector3d(0.004, 0.003, 0.0397);
    r.settings.grasps = 40;
    r.mass = 0.2;
    r.quality.torque_origin = Eigen::Vector3d::Zero();
    r.quality.torque_scale = 0.04;
    const graspsim::planner::PlanResult plan = graspsim::planner::Plan(r, Hand());
    Setup s;
    s.triangles = r.part_mesh_P.num_triangles();
    s.part = graspsim::planner::ShakePartFromMesh(r.part_mesh_P, r.X_WP, r.mass, {}, 1000);
    for (const GraspResult& g : plan.grasps)
      if (g.usable() && static_cast<int>(s.grasps.size()) < kGrasps) s.grasps.push_back(g);
    return s;
  }();
  return setup;
}

double SimulatedSeconds(const ShakeParams& p) {
  return 6 * (p.settle_s + p.duration_s) + (p.oscillation_s > 0 ? p.settle_s + p.oscillation_s : 0);
}

// the modes by the benchmark's `mode` argument
constexpr ShakeMode kModes[] = {ShakeMode::kExactMesh, ShakeMode::kConvexHull, ShakeMode::kExactLinks};
constexpr const char* kModeNames[] = {"exact", "hull", "links"};

// CPU s per grasp by (mode, reference)
std::map<std::pair<int, int>, double>& CpuPerGrasp() {
  static std::map<std::pair<int, int>, double> m;
  return m;
}

void BM_Shake(benchmark::State& state) {
  const int mode = static_cast<int>(state.range(0));
  const bool reference = state.range(1) != 0;
  const Setup& s = Get();
  if (s.grasps.empty()) {
    state.SkipWithError("the plan found no usable grasp");
    return;
  }
  ShakeParams p;
  p.mode = kModes[mode];
  p.timestep_s = graspsim::planner::DefaultTimestep(p.mode);
  p.solver_iterations = graspsim::planner::DefaultSolverIterations(p.mode);
  p.reference_collision = reference;
  p.stop_when_settled = !reference;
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

// (the links mode without its reference: Bullet's own collision at the links mode's 1/960 s
// would take about 2 CPU min a grasp; at 1/240 s it was 10.8x slower than the fast path)
BENCHMARK(BM_Shake)->ArgNames({"mode", "reference"})
    ->Args({0, 1})->Args({0, 0})->Args({1, 1})->Args({1, 0})->Args({2, 0})
    ->Unit(benchmark::kMillisecond)->Iterations(kGrasps);

class TableReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const Run& run : runs) {
      if (run.iterations == 0) continue;
      const std::string name = run.benchmark_name();
      const int mode = name.find("mode:1") != std::string::npos   ? 1
                       : name.find("mode:2") != std::string::npos ? 2
                                                                  : 0;
      const int reference = name.find("reference:1") != std::string::npos;
      CpuPerGrasp()[{mode, reference}] = run.cpu_accumulated_time / static_cast<double>(run.iterations);
    }
    ConsoleReporter::ReportRuns(runs);
  }
};

}  // namespace

// ---- agreement study (--agreement) ------------------------------------------------------------

// One row of the study: a plan request (the hand's) and the part as the shake test sees it.
struct StudyCase {
  std::string name;
  graspsim::hand::HandModel hand;
  graspsim::planner::PlanRequest request;
  ShakePart part;
  ShakeParams params;
};

// only: the cases whose name contains it; grip_override: the generated parts' grip instead of
// their own (empty: their own)
std::vector<StudyCase> StudyCases(const std::string& only, const std::string& grip_override) {
  namespace t = graspsim::planner::testing;
  namespace app = graspsim::app;
  std::vector<StudyCase> cases;
  const auto want = [&](const std::string& name) {
    return only.empty() || name.find(only) != std::string::npos;
  };
  // the shipped scenes, through the same calls as `graspsim plan --shake`
  for (const char* scene_name : {"cylinder", "cem_box", "tunnel_console"}) {
    if (!want(scene_name)) continue;
    graspsim::planner::SceneSpec scene = graspsim::planner::LoadScene(
        std::string(GRASPSIM_SOURCE_DIR) + "/scenes/" + scene_name + ".yaml");
    const app::SceneMeshes meshes = app::PrepareSceneMeshes(scene);
    StudyCase c{std::string(scene_name) + " (" + scene.grip + ")", app::SceneHand(scene), {}, {}, {}};
    c.request = app::ScenePlanRequest(scene, meshes, c.hand);
    c.part = app::SceneShakePart(scene, meshes, c.request.X_WP);
    c.params = scene.shake.params;
    cases.push_back(std::move(c));
  }
  struct Generated {
    const char* name;
    graspsim::sim::TriangleMesh mesh;
    const char* grip;
    Eigen::Vector3d point_W;
    std::optional<Eigen::Vector3d> direction_W;
    double mass;
  };
  const std::vector<Generated> generated = {
      {"ball r 40 mm", t::Sphere(0.04, 48, 24), "Spherical Grip", {0.004, 0.003, 0.0397}, {}, 0.2},
      {"mug handle", t::Mug(), "Cylindrical Power Grip", {0.08, 0, 0.05}, Eigen::Vector3d(-1, 0, 0), 0.3},
      {"mug, fist round the handle", t::Mug(), "Closed Hand", {0.08, 0, 0.05}, Eigen::Vector3d(-1, 0, 0), 0.3},
      {"L-bracket corner", t::LBracket(), "Spherical Grip", {0, 0.03, 0.03}, Eigen::Vector3d(0, -1, -1), 0.2},
      {"T handle", t::THandle(), "Cylindrical Power Grip", {0.02, 0, 0.13}, {}, 0.2},
      {"torus ring", t::Ring(), "Cylindrical Power Grip", {0.045, 0, 0.01}, Eigen::Vector3d(0, 0, -1), 0.2},
      {"shell rim", t::Shell(), "Diagonal Power Grip", {0.085, 0, 0.048}, Eigen::Vector3d(-1, 0, 0), 0.3},
  };
  for (const Generated& g : generated) {
    if (!want(g.name)) continue;
    const std::string grip = grip_override.empty() ? g.grip : grip_override;
    StudyCase c{std::string(g.name) + " (" + grip + ")", Hand(), {}, {}, {}};
    c.request = t::ConcaveRequest(g.mesh, grip, g.point_W, g.direction_W, g.mass, 200);
    c.part = graspsim::planner::ShakePartFromMesh(c.request.part_mesh_P, c.request.X_WP,
                                                  c.request.mass, c.request.p_PCm, 1000);
    cases.push_back(std::move(c));
  }
  return cases;
}

// The flag's value: --name=value, or `fallback`.
std::string Flag(int argc, char** argv, const std::string& name, const std::string& fallback) {
  const std::string prefix = "--" + name + "=";
  for (int i = 1; i < argc; ++i)
    if (std::string(argv[i]).rfind(prefix, 0) == 0) return std::string(argv[i]).substr(prefix.size());
  return fallback;
}

// --name=V as a number >= minimum (fallback when absent; T = int: a whole number); throws naming
// the flag otherwise.
template <typename T>
T NumberFlag(int argc, char** argv, const std::string& name, T fallback, T minimum) {
  const std::string text = Flag(argc, argv, name, "");
  if (text.empty()) return fallback;
  std::size_t used = 0;
  T value = 0;
  try {
    if constexpr (std::is_integral_v<T>)
      value = std::stoi(text, &used);
    else
      value = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != text.size() || !std::isfinite(static_cast<double>(value)) || value < minimum)
    throw std::runtime_error("--" + name + "=" + text + ": expected a " +
                             (std::is_integral_v<T> ? "whole number" : "number") + " >= " +
                             std::to_string(minimum));
  return value;
}

int IntFlag(int argc, char** argv, const std::string& name, int fallback, int minimum) {
  return NumberFlag<int>(argc, argv, name, fallback, minimum);
}

// For each case: plan 200 samples, shake the best `top` usable grasps and `rejected` samples
// rejected as not force closure with >= 3 contacts, and count how often "epsilon > 0" and
// "passes" agree. One table row per case and mode; with --csv=FILE one line per grasp.
// --modes=exact,hull,links picks the modes (default exact); --torque_scale=X and --grip_force=N
// give the hand X times the joint caps and a squeeze of at least N. --strips=DIR writes the shake strip
// (planner/render/shake_strip.h) of the first --strips_per=N (default 2) disagreements of each
// kind (force closure that fails, non-closure that passes) per case and mode into DIR as
// <case>_<mode>_<fc|nfc>_<pass|fail>_id<id>.png (recording the strip's moments changes no outcome).
int Agreement(int argc, char** argv) {
  const int top = IntFlag(argc, argv, "top", 50, 0);
  const int rejected = IntFlag(argc, argv, "rejected", 20, 0);
  const int threads = IntFlag(argc, argv, "threads", 1, 1);
  const std::string modes = Flag(argc, argv, "modes", "exact");
  const std::string csv_path = Flag(argc, argv, "csv", "");
  const std::string strips_dir = Flag(argc, argv, "strips", "");
  const int strips_per = IntFlag(argc, argv, "strips_per", 2, 0);
  const bool phases = IntFlag(argc, argv, "phases", 0, 0) != 0;  // each trial's figures
  const int only_id = IntFlag(argc, argv, "id", -1, -1);         // that grasp only
  std::optional<graspsim::sim::Renderer> renderer;
  if (!strips_dir.empty()) {
    std::filesystem::create_directories(strips_dir);  // throws, naming the folder, when it cannot
    renderer.emplace(400, 300, 2);
  }
  std::FILE* csv = csv_path.empty() ? nullptr : std::fopen(csv_path.c_str(), "w");
  if (!csv_path.empty() && !csv)
    throw std::runtime_error(csv_path + ": cannot write the CSV (" + std::strerror(errno) + ")");
  if (csv)
    std::fprintf(csv, "case,mode,id,epsilon,force_closure,contacts,passed,offset_mm,"
                      "grip_needed_n,strength_limited_trials,verdict\n");
  // FC-f>s: force-closure grasps that failed in a trial whose squeeze the fingers' strength held
  // below what its load needs (they lose to the torque caps)
  std::printf("| part (grip) | mode | FC | non-FC | FC+p | nFC+p | FC-f>s | agree | max off | CPU s/grasp |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|\n");
  for (StudyCase& c : StudyCases(Flag(argc, argv, "case", ""), Flag(argc, argv, "grip", ""))) {
    c.request.settings.grasps = 200;
    c.request.settings.time_s.reset();
    c.request.settings.threads = threads;
    c.request.settings.rejected_examples = -1;
    const graspsim::planner::PlanResult plan = graspsim::planner::Plan(c.request, c.hand);
    std::fprintf(stderr, "%s: %d samples, %d force closure, %d usable%s%s\n", c.name.c_str(),
                 plan.summary.samples, plan.summary.force_closure, plan.summary.usable,
                 plan.summary.diagnosis.empty() ? "" : ": ", plan.summary.diagnosis.c_str());
    for (const auto& [reason, count] : plan.summary.rejections)
      std::fprintf(stderr, "  rejected %d: %s\n", count, reason.c_str());
    std::vector<GraspResult> chosen;
    int fc = 0, non = 0;
    for (const GraspResult& g : plan.grasps) {
      if (only_id >= 0 && g.id != only_id) continue;
      if (g.usable() && fc < top) {
        chosen.push_back(g);
        ++fc;
      } else if (!g.force_closure && g.contacts.size() >= 3 && non < rejected) {
        chosen.push_back(g);
        ++non;
      }
    }
    for (int m = 0; m < 3; ++m) {
      const std::string mode = kModeNames[m];
      if (modes.find(mode) == std::string::npos) continue;
      ShakeParams p = c.params;
      p.mode = kModes[m];
      p.timestep_s = graspsim::planner::DefaultTimestep(p.mode);
      p.solver_iterations = graspsim::planner::DefaultSolverIterations(p.mode);
      p.mu = c.request.quality.mu;
      const std::string dt = Flag(argc, argv, "dt", ""), iters = Flag(argc, argv, "iters", "");
      if (!dt.empty()) p.timestep_s = 1.0 / std::stod(dt);
      if (!iters.empty()) p.solver_iterations = std::stoi(iters);
      // --torque_scale=X: every joint's torque cap times X; --grip_force=N: the squeeze at
      // least N (then scaled to 70% of the caps like any squeeze): what holds when the hand
      // grips harder; --reflex=0, --follow_load=0, --rolling=0: without the grip reflex,
      // without the link drives following the load, without the patch's rolling resistance
      // (ShakeParams)
      const double torque_scale = NumberFlag<double>(argc, argv, "torque_scale", 1, 1e-3);
      p.mcp_torque_nm *= torque_scale;
      p.pip_torque_nm *= torque_scale;
      p.dip_torque_nm *= torque_scale;
      p.other_torque_nm *= torque_scale;
      p.min_grip_force_n = std::max(p.min_grip_force_n, NumberFlag<double>(argc, argv, "grip_force", 0, 0));
      p.grip_reflex = IntFlag(argc, argv, "reflex", 1, 0) != 0;
      p.follow_load = IntFlag(argc, argv, "follow_load", 1, 0) != 0;
      p.patch_rolling = IntFlag(argc, argv, "rolling", 1, 0) != 0;
      p.task_grip = IntFlag(argc, argv, "task_grip", 1, 0) != 0;
      p.least_force_grip = IntFlag(argc, argv, "least_force", 1, 0) != 0;
      p.standing_grip = NumberFlag<double>(argc, argv, "standing", p.standing_grip, 0);
      // --reference=1: the implementation before the speed-up (Bullet's own collision
      // algorithms, every phase run to its end)
      if (Flag(argc, argv, "reference", "0") == "1") {
        p.reference_collision = true;
        p.stop_when_settled = false;
      }
      p.record_strip = renderer.has_value();
      const std::clock_t t0 = std::clock();
      const auto reports = graspsim::planner::ShakeGrasps(c.hand, chosen, c.part, p, threads);
      const double cpu = static_cast<double>(std::clock() - t0) / CLOCKS_PER_SEC;
      int fc_pass = 0, non_pass = 0, fc_strong = 0, fc_strips = 0, non_strips = 0;
      double offset = 0;
      for (std::size_t i = 0; i < chosen.size(); ++i) {
        const graspsim::planner::ShakeOutcome& o = reports[i].outcome;
        (chosen[i].force_closure ? fc_pass : non_pass) += o.passed;
        fc_strong += chosen[i].force_closure && !o.passed &&
                     o.verdict.find("the fingers' strength gives") != std::string::npos;
        offset = std::max(offset, o.max_contact_offset_m);
        if (csv)
          std::fprintf(csv, "\"%s\",%s,%d,%.6g,%d,%zu,%d,%.3f,%.3f,%d,\"%s\"\n", c.name.c_str(),
                       mode.c_str(), chosen[i].id, chosen[i].epsilon, chosen[i].force_closure ? 1 : 0,
                       chosen[i].contacts.size(), o.passed ? 1 : 0, 1e3 * o.max_contact_offset_m,
                       o.grip_needed_n, o.strength_limited_trials, o.verdict.c_str());
        if (phases)
          for (const graspsim::planner::ShakePhase& ph : reports[i].phases)
            std::fprintf(stderr, "  id %d %-9s squeeze %7.2f N (needs %7.2f)  slip %5.2f mm %5.2f deg%s%s\n",
                         chosen[i].id, ph.name.c_str(), ph.squeeze_n, ph.grip_needed_n, 1e3 * ph.slip_m,
                         ph.slip_angle_rad * 180 / std::numbers::pi,
                         ph.reflex_at_s ? ("  reflex at " + std::to_string(*ph.reflex_at_s)).c_str() : "",
                         ph.fell_at_s ? ("  fell at " + std::to_string(*ph.fell_at_s)).c_str() : "");
        int& strips = chosen[i].force_closure ? fc_strips : non_strips;
        if (renderer && chosen[i].force_closure != o.passed && strips < strips_per) {
          ++strips;
          GraspResult g = chosen[i];
          g.shake = o;
          std::string slug;
          for (char ch : c.name.substr(0, c.name.find(" ("))) slug += std::isalnum(static_cast<unsigned char>(ch)) ? ch : '_';
          const std::string path = strips_dir + "/" + slug + "_" + mode +
                                   (g.force_closure ? "_fc" : "_nfc") + (o.passed ? "_pass" : "_fail") +
                                   "_id" + std::to_string(g.id) + ".png";
          const Eigen::Vector3d approach_W = graspsim::planner::ResolveApproach(
              c.request.approach, c.request.part_mesh_P, c.request.X_WP).d_W;
          graspsim::sim::WritePng(
              graspsim::planner::RenderShakeStrip(*renderer, c.request, c.hand, g, approach_W), path);
          std::fprintf(stderr, "wrote %s: %s\n", path.c_str(), o.verdict.c_str());
        }
      }
      const int agree = fc_pass + (non - non_pass);
      std::printf("| %s | %s | %d | %d | %d | %d | %d | %.0f%% | %.2f mm | %.2f |\n", c.name.c_str(),
                  mode.c_str(), fc, non, fc_pass, non_pass, fc_strong,
                  chosen.empty() ? 0.0 : 100.0 * agree / chosen.size(), 1e3 * offset,
                  chosen.empty() ? 0.0 : cpu / chosen.size());
      std::fflush(stdout);
      if (csv) std::fflush(csv);
    }
  }
  if (csv) std::fclose(csv);
  return 0;
}

int main(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    if (std::string(argv[i]) != "--agreement") continue;
    try {
      return Agreement(argc, argv);
    } catch (const std::exception& e) {  // a bad flag value, an unwritable CSV or strip folder
      std::fprintf(stderr, "shake_bench --agreement: %s\n", e.what());
      return 2;
    }
  }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  TableReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
  ShakeParams p;
  const double sim = SimulatedSeconds(p);
  std::printf("\nshake, one thread, human hand, Spherical Grip on a sphere of %d triangles, "
              "%.1f simulated s per grasp:\n", Get().triangles, sim);
  for (int mode : {0, 1, 2}) {
    for (int reference : {1, 0}) {
      const auto it = CpuPerGrasp().find({mode, reference});
      if (it == CpuPerGrasp().end()) continue;
      std::printf("%-5s %-9s %8.3f CPU s per grasp  %7.2f simulated s per CPU s\n",
                  kModeNames[mode], reference ? "reference" : "fast", it->second,
                  sim / it->second);
    }
    if (CpuPerGrasp().count({mode, 0}) && CpuPerGrasp().count({mode, 1}))
      std::printf("%-5s fast vs reference: %.1fx (goal: >= 20 simulated s per CPU s)\n",
                  kModeNames[mode], CpuPerGrasp()[{mode, 1}] / CpuPerGrasp()[{mode, 0}]);
  }
  return 0;
}
