// graspsim plan SCENE: sample, approach, close and score grasps (app::PlanScene); write
// grasps.json, grasps.csv and pictures of the best grasps (app::WritePlanFiles).

#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <sstream>

#include "planner/app/app.h"
#include "planner/cli/commands.h"
#include "planner/results.h"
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
  std::optional<int> shake;
  bool strict = false;
  bool keep_rejected = false;
  bool draw_rejected = false;
  std::string hand_look;
  std::string grasp_view;
  std::string resume;
};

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
    std::cerr << line.str() << "   " << std::flush;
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

// the command line's settings over the scene's
// how the pictures look: --draw-rejected, --hand
void ApplyPictureOptions(const PlanOptions& o, planner::SceneSpec& scene) {
  if (o.draw_rejected) scene.output.rejected = true;
  if (!o.hand_look.empty()) scene.render.hand_skin = o.hand_look == "skin";
  if (!o.grasp_view.empty()) scene.render.best_grasp_view = o.grasp_view == "best";
}

void Override(const PlanOptions& o, planner::SceneSpec& scene) {
  if (!o.point.empty()) {
    if (!scene.approach) scene.approach = planner::ApproachSpec{};
    scene.approach->kind = planner::ApproachSpec::Kind::kPoint;
    scene.approach->p_PA = ParsePoint(o.point, "--point") * planner::MetresPerUnit(scene.units);
  }
  planner::PlanSettings& s = scene.planner;
  if (o.time_s || o.grasps) {
    s.time_s = o.time_s;
    s.grasps = o.grasps;
  }
  if (o.threads) s.threads = *o.threads;
  if (o.seed) s.seed = *o.seed;
  if (o.reference) s.query_mode = sim::QueryMode::kReference;
  if (o.volume) s.compute_volume = true;
  if (!o.rank_by.empty()) s.rank_by = planner::ParseRankBy(o.rank_by);
  if (o.keep_rejected) s.rejected_examples = -1;
  if (o.top) scene.output.top = *o.top;
  if (o.no_png) scene.output.png = false;
  if (o.shake) {
    scene.shake.enabled = *o.shake > 0;
    scene.shake.top = *o.shake;
  }
  ApplyPictureOptions(o, scene);
}

void RunPlan(const PlanOptions& o) {
  // --resume DIR: the earlier run's scene and settings; --grasps may raise the count
  std::optional<app::PlanToResume> resume;
  planner::SceneSpec scene;
  if (!o.resume.empty()) {
    resume = app::ReadPlanToResume(o.resume, o.scene);
    scene = resume->scene;
    if (o.seed && *o.seed != scene.planner.seed)
      throw InputError("--seed: a resumed plan keeps its seed (was " + std::to_string(*o.seed) +
                       ", expected " + std::to_string(scene.planner.seed) + ")");
    if (o.threads) scene.planner.threads = *o.threads;
    if (o.grasps) scene.planner.grasps = o.grasps;
    if (o.no_png) scene.output.png = false;
    if (o.top) scene.output.top = *o.top;
    ApplyPictureOptions(o, scene);
    if (o.shake) {  // the shake after planning is not recorded: give the same --shake again
      scene.shake.enabled = *o.shake > 0;
      scene.shake.top = *o.shake;
    }
  } else {
    if (o.scene.empty()) throw InputError("plan: give a scene file or --resume DIR");
    scene = planner::LoadScene(o.scene);
    Override(o, scene);
  }
  const std::string out = resume ? o.resume : app::OutputDir(scene, o.out);
  std::optional<app::PlannedScene> planned;
  std::vector<std::string> written;
  scene.planner.cancel = &CatchInterrupts();
  planner::PlanControl control;
  if (resume) control.resume = &resume->earlier;
  app::WithThreads(scene.planner.threads, [&] {
    const app::SceneMeshes meshes = app::PrepareSceneMeshes(scene);
    for (const std::string& w : app::PlanWarnings(scene, meshes)) {
      if (o.strict) throw InputError(o.scene + ": " + w + " (--strict)");
      std::cerr << "graspsim: warning: " << o.scene << ": " << w << "\n";
    }
    ProgressBar bar(scene.planner.grasps, scene.planner.time_s);
    planned = app::PlanScene(scene, meshes, o.quiet ? planner::PlanProgress{} : std::ref(bar),
                             control);
    written = app::WritePlanFiles(*planned, out);
  });
  const app::PlannedScene& plan = *planned;
  const planner::PlanSettings& s = plan.request.settings;
  std::cout << "scene:          " << scene.file << " (" << scene.grip << ", "
            << (s.query_mode == sim::QueryMode::kReference ? "reference" : "fast") << ", "
            << s.threads << (s.threads == 1 ? " thread" : " threads") << ", seed " << s.seed
            << ")\n";
  if (plan.second) std::cout << planner::FormatTwoHandSummary(plan.second->info);
  std::cout << planner::FormatSummary(plan.result.summary);
  std::cout << planner::FormatBestOfGroups(plan.result.grasps, scene.output.top);
  if (scene.shake.enabled) {
    int shaken = 0, passed = 0;
    for (const planner::GraspResult& g : plan.result.grasps) {
      if (!g.shake) continue;
      ++shaken;
      passed += g.shake->passed;
    }
    std::cout << "shaken:         " << passed << " of " << shaken << " held\n";
    const std::string note = planner::FormatShakeSurfaceNote(plan.result.grasps);
    if (!note.empty()) std::cout << "note:           " << note << "\n";
  }
  std::cout << "wrote:          " << written.front();
  if (scene.output.csv) std::cout << ", " << written[1];
  std::cout << "\n";
  const std::size_t tables = scene.output.csv ? 2 : 1;
  const auto strip = std::find_if(written.begin() + tables, written.end(), [](const std::string& p) {
    return std::filesystem::path(p).filename().string().rfind("shake_", 0) == 0;
  });
  if (strip != written.begin() + tables)
    std::cout << "pictures:       " << strip - written.begin() - tables - 1 << " grasps and "
              << *(strip - 1) << "\n";
  if (strip != written.end())
    std::cout << "shake strips:   " << written.end() - strip << " (" << *strip << ", ...)\n";
  if (plan.result.summary.interrupted) {
    std::cout << "continue with:  graspsim plan --resume " << out << "\n";
    throw Exit{kExitInterrupted};
  }
}

}  // namespace

void AddPlanCommand(CLI::App& app) {
  auto options = std::make_shared<PlanOptions>();
  CLI::App* cmd = app.add_subcommand(
      "plan", "Sample, approach, close and score grasps: grasps.json, grasps.csv, summary");
  cmd->add_option("scene", options->scene, "scene file (YAML); with --resume, the one recorded");
  cmd->add_option("--resume", options->resume,
                  "continue the interrupted plan in this folder (its scene and settings; "
                  "the result equals an uninterrupted run)");
  cmd->add_flag("--keep-rejected", options->keep_rejected,
                "keep every rejected sample in grasps.json (default: counts and 3 per reason)");
  cmd->add_option("-o,--out", options->out, "output folder (default: the scene's output.dir or out/<scene>)");
  auto* time = cmd->add_option("--time", options->time_s, "time budget in seconds");
  auto* grasps = cmd->add_option("--grasps", options->grasps, "number of samples")
                     ->check(CLI::PositiveNumber);
  time->excludes(grasps);
  grasps->excludes(time);
  time->check(CLI::PositiveNumber);
  cmd->add_option("--threads", options->threads,
                  "worker threads for every stage (results do not depend on it)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--seed", options->seed, "plan seed (sample i uses its own generator from it)");
  cmd->add_option("--point", options->point,
                  "approach point x,y,z on the part (part frame, scene units); replaces the scene's");
  cmd->add_flag("--reference", options->reference,
                "straightforward reference path (Bullet contactPairTest, full Qhull hull)");
  cmd->add_option("--rank-by", options->rank_by,
                  "epsilon, volume, natural (human-like) or task (default: the scene's)")
      ->check(CLI::IsMember({"epsilon", "volume", "natural", "task"}));
  cmd->add_flag("-q,--quiet", options->quiet, "no progress bar");
  cmd->add_flag("--no-png", options->no_png, "write no pictures");
  cmd->add_flag("--draw-rejected", options->draw_rejected,
                "when no grasp is usable, picture the rejected ones, each labelled with its "
                "reason (default: a picture of the part with the rejection counts)");
  cmd->add_option("--hand", options->hand_look,
                  "draw the hand as its skin or its collision links (default: render.hand)")
      ->check(CLI::IsMember({"skin", "links"}));
  cmd->add_option("--grasp-view", options->grasp_view,
                  "best: a view per grasp showing its contacts; fixed: render.view (default: "
                  "render.grasp_view)")
      ->check(CLI::IsMember({"best", "fixed"}));
  cmd->add_flag("--strict", options->strict,
                "a part implausible for the hand (under 1/20 or over 20 hand lengths, e.g. wrong "
                "units) or an approach point far off the part is an error (exit 2), not a warning");
  cmd->add_flag("--volume", options->volume,
                "also compute every grasp's hull volume (always with --rank-by volume, --reference)");
  cmd->add_option("--top", options->top, "how many of the best grasps to picture (default: the scene's output.top)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--shake", options->shake,
                  "shake the best N usable grasps after planning (default: the scene's shake "
                  "section; 0 = none)")
      ->check(CLI::NonNegativeNumber);
  cmd->callback([options] { RunPlan(*options); });
}

}  // namespace graspsim::cli
