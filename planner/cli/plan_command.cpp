// graspsim plan SCENE: sample, approach, close and score grasps; write grasps.json, grasps.csv
// and the summary (and snapshots of the best grasps).

#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <sstream>

#include "hand/hand_model.h"
#include "planner/cli/commands.h"
#include "planner/render/grasp_render.h"
#include "planner/plan.h"
#include "planner/results.h"
#include "planner/scene/scene.h"
#include "planner/app/scene_plan.h"
#include "sim/error.h"

namespace graspsim::cli {
namespace {

struct PlanOptions {
  std::string scene;
  std::string out;
  std::optional<double> time_s;
  std::optional<int> grasps;
  std::optional<int> threads;
  std::optional<std::uint64_t> seed;
  std::string point;
  bool reference = false;
  std::string rank_by;
  bool quiet = false;
  bool no_png = false;
  bool volume = false;
  std::optional<int> top;
};

Eigen::Vector3d ParsePoint(const std::string& text) {
  std::vector<double> v;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    try {
      std::size_t used = 0;
      v.push_back(std::stod(item, &used));
      if (used != item.size()) v.push_back(NAN);
    } catch (const std::exception&) {
      v.push_back(NAN);
    }
  }
  if (v.size() != 3 || !std::isfinite(v[0]) || !std::isfinite(v[1]) || !std::isfinite(v[2]))
    throw InputError("--point: expected three numbers x,y,z (was '" + text + "')");
  return {v[0], v[1], v[2]};
}

// a one-line bar with the estimated time left, redrawn in place on a terminal
class ProgressBar {
 public:
  ProgressBar(std::optional<int> total, std::optional<double> time_s)
      : total_(total), time_s_(time_s), enabled_(::isatty(2) == 1) {}
  void operator()(int done, double elapsed) {
    if (!enabled_) return;
    double fraction = 0;
    if (total_ && *total_ > 0) fraction = static_cast<double>(done) / *total_;
    if (time_s_ && *time_s_ > 0) fraction = std::max(fraction, std::min(1.0, elapsed / *time_s_));
    fraction = std::min(1.0, fraction);
    const int width = 30;
    const int filled = static_cast<int>(fraction * width);
    std::ostringstream line;
    line << "\r[" << std::string(filled, '#') << std::string(width - filled, '.') << "] "
         << std::setw(3) << static_cast<int>(fraction * 100) << "% " << done << " grasps";
    if (fraction > 0.01 && fraction < 1)
      line << ", " << std::fixed << std::setprecision(0) << elapsed * (1 - fraction) / fraction
           << " s left";
    line << "   ";
    std::cerr << line.str() << std::flush;
    drawn_ = true;
  }
  ~ProgressBar() {
    if (drawn_) std::cerr << "\r" << std::string(72, ' ') << "\r" << std::flush;
  }

 private:
  std::optional<int> total_;
  std::optional<double> time_s_;
  bool enabled_;
  bool drawn_ = false;
};

void RunPlan(const PlanOptions& o) {
  planner::SceneSpec scene = planner::LoadScene(o.scene);
  if (!o.point.empty()) {
    if (!scene.approach) scene.approach = planner::ApproachSpec{};
    scene.approach->kind = planner::ApproachSpec::Kind::kPoint;
    scene.approach->p_PA = ParsePoint(o.point) * planner::MetresPerUnit(scene.units);
  }
  planner::ScenePlan plan = planner::PrepareScenePlan(scene);
  planner::PlanSettings& s = plan.request.settings;
  if (o.time_s || o.grasps) {
    s.time_s = o.time_s;
    s.grasps = o.grasps;
  }
  if (o.threads) s.threads = *o.threads;
  if (o.seed) s.seed = *o.seed;
  if (o.reference) s.query_mode = sim::QueryMode::kReference;
  if (o.volume) s.compute_volume = true;
  if (o.rank_by == "volume") s.rank_by = planner::RankBy::kVolume;
  if (o.rank_by == "epsilon") s.rank_by = planner::RankBy::kEpsilon;

  std::filesystem::path out = o.out;
  if (out.empty()) out = scene.output.dir.empty() ? std::filesystem::path("out") / scene.name
                                                  : std::filesystem::path(scene.output.dir);
  std::error_code ec;
  std::filesystem::create_directories(out, ec);
  if (ec) throw InputError(out.string() + ": cannot create the output folder (" + ec.message() + ")");

  planner::PlanResult result;
  {
    ProgressBar bar(s.grasps, s.time_s);
    result = planner::Plan(plan.request, plan.hand,
                           o.quiet ? planner::PlanProgress{} : planner::PlanProgress(std::ref(bar)));
  }
  planner::RunInfo info;
  info.scene = o.scene;
  info.hand = plan.hand.name();
  for (const hand::Dof& d : plan.hand.dofs()) info.dof_names.push_back(d.name);
  for (const hand::Link& l : plan.hand.links()) info.link_names.push_back(l.name);
  info.settings = s;
  info.approach = result.approach;
  info.X_WO = plan.request.X_WO;
  planner::WriteFileAtomically((out / "grasps.json").string(),
                               planner::GraspsJson(info, result.summary, result.grasps));
  if (scene.output.csv)
    planner::WriteFileAtomically((out / "grasps.csv").string(), planner::GraspsCsv(result.grasps));

  std::vector<std::string> pictures;
  if (scene.output.png && !o.no_png && !result.grasps.empty()) {
    planner::SnapshotSettings shots;
    shots.top = o.top ? *o.top : scene.output.top;
    shots.width = scene.render.width;
    shots.height = scene.render.height;
    shots.supersample = scene.render.supersample;
    shots.view = planner::ToSimView(scene.render.view);
    pictures = planner::WriteGraspSnapshots(out.string(), plan.request, plan.hand, result.grasps,
                                            result.approach.d_W, shots);
  }

  std::cout << "scene:          " << o.scene << " (" << scene.grip << ", "
            << (s.query_mode == sim::QueryMode::kReference ? "reference" : "fast") << ", "
            << s.threads << (s.threads == 1 ? " thread" : " threads") << ", seed " << s.seed
            << ")\n";
  std::cout << planner::FormatSummary(result.summary);
  std::cout << "wrote:          " << (out / "grasps.json").string();
  if (scene.output.csv) std::cout << ", " << (out / "grasps.csv").string();
  std::cout << "\n";
  if (!pictures.empty())
    std::cout << "pictures:       " << pictures.size() - 1 << " grasps and "
              << pictures.back() << "\n";
}

}  // namespace

void AddPlanCommand(CLI::App& app) {
  auto options = std::make_shared<PlanOptions>();
  CLI::App* cmd = app.add_subcommand(
      "plan", "Sample, approach, close and score grasps: grasps.json, grasps.csv, summary");
  cmd->add_option("scene", options->scene, "scene file (YAML)")->required();
  cmd->add_option("-o,--out", options->out, "output folder (default: the scene's output.dir or out/<scene>)");
  auto* time = cmd->add_option("--time", options->time_s, "time budget in seconds");
  auto* grasps = cmd->add_option("--grasps", options->grasps, "number of samples")
                     ->check(CLI::PositiveNumber);
  time->excludes(grasps);
  grasps->excludes(time);
  time->check(CLI::PositiveNumber);
  cmd->add_option("--threads", options->threads, "worker threads (results do not depend on it)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--seed", options->seed, "plan seed (sample i uses its own generator from it)");
  cmd->add_option("--point", options->point,
                  "approach point x,y,z on the part (part frame, scene units); replaces the scene's");
  cmd->add_flag("--reference", options->reference,
                "straightforward reference path (Bullet contactPairTest, full Qhull hull)");
  cmd->add_option("--rank-by", options->rank_by, "epsilon or volume (default: the scene's)")
      ->check(CLI::IsMember({"epsilon", "volume"}));
  cmd->add_flag("-q,--quiet", options->quiet, "no progress bar");
  cmd->add_flag("--no-png", options->no_png, "write no pictures");
  cmd->add_flag("--volume", options->volume,
                "also compute every grasp's hull volume (always with --rank-by volume, --reference)");
  cmd->add_option("--top", options->top, "how many of the best grasps to picture (default: the scene's output.top)")
      ->check(CLI::NonNegativeNumber);
  cmd->callback([options] { RunPlan(*options); });
}

}  // namespace graspsim::cli
