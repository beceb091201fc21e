// graspsim shake GRASPS.json [--top N] [--scene SCENE] [--no-png]: the dynamic shake test of the
// best usable grasps of a plan (app::ShakeGrasps); writes a strip picture of each beside GRASPS.json and the
// outcomes back into it (atomically), leaving everything else in the file as it was; prints a table.

#include <CLI/CLI.hpp>
#include <cstdio>
#include <iostream>
#include <numbers>
#include <string>
#include <vector>

#include "planner/app/app.h"
#include "planner/cli/commands.h"
#include "planner/results.h"

namespace graspsim::cli {
namespace {

struct ShakeOptions {
  std::string grasps;
  std::string scene;
  std::optional<int> top;
  int threads = 0;
  bool no_png = false;
};

void Run(const ShakeOptions& o) {
  app::PlanFile plan = app::ReadPlanFile(o.grasps, o.scene);
  if (o.threads > 0) plan.scene.planner.threads = o.threads;
  if (o.no_png) plan.scene.output.png = false;
  const planner::SceneSpec& scene = plan.scene;
  const planner::ShakeParams& p = scene.shake.params;
  const int top = o.top ? *o.top : scene.shake.top;
  std::vector<int> shaken;
  std::vector<std::string> strips;
  hand::HandModel hand = app::SceneHand(scene);
  app::WithThreads(scene.planner.threads, [&] {
    const app::SceneMeshes meshes = app::PrepareSceneMeshes(scene);
    shaken = app::ShakeGrasps(scene, meshes, hand, plan.X_WP, plan.grasps, top,
                              scene.planner.threads);
    if (!shaken.empty()) strips = app::WriteShakeOutcomes(plan, meshes, hand, shaken);
  });
  std::printf("scene:   %s (part %.3f kg, hand %s)\n", plan.scene_path.c_str(),
              scene.part.mass.value_or(1.0), hand.name().c_str());
  // the grip: the hull mode's springs, or the exact modes' grip for the load within the joints'
  // caps (ShakeParams::grip_safety, the *_torque_nm caps)
  char grip[160];
  if (p.mode == planner::ShakeMode::kConvexHull)
    std::snprintf(grip, sizeof grip, "convex hull, finger force %g N", p.max_finger_force_n);
  else
    std::snprintf(grip, sizeof grip,
                  "exact mesh (%s), grip for the load x %g, joint caps MCP %g / PIP %g / DIP %g N m",
                  p.mode == planner::ShakeMode::kExactLinks ? "exact_links" : "exact", p.grip_safety,
                  p.mcp_torque_nm, p.pip_torque_nm, p.dip_torque_nm);
  std::printf("shake:   %g s per direction (+-x, +-y, +-z of the palm), %g s oscillation, %s, "
              "limits %.1f mm / %.1f deg\n",
              p.duration_s, p.oscillation_s, grip, p.slip_m * 1e3,
              p.slip_angle_rad * 180 / std::numbers::pi);
  std::printf("   id   epsilon  passed  slip_mm  slip_deg  time_to_fall_s\n");
  int passed = 0;
  for (int i : shaken) {
    const planner::GraspResult& g = plan.grasps[i];
    passed += g.shake->passed;
    char fall[32] = "-";
    if (g.shake->time_to_fall_s) std::snprintf(fall, sizeof fall, "%.3f", *g.shake->time_to_fall_s);
    std::printf("%5d  %8.5f  %6s  %7.2f  %8.2f  %14s\n", g.id, g.epsilon,
                g.shake->passed ? "yes" : "no", g.shake->slip_m * 1e3,
                g.shake->slip_angle_rad * 180 / std::numbers::pi, fall);
  }
  if (shaken.empty()) {
    std::cout << "no usable grasp to shake\n";
    throw Exit{kExitUnusable};
  }
  std::cout << "passed:  " << passed << " of " << shaken.size() << "\n";
  std::vector<planner::GraspResult> now;  // the grasps shaken by this run (the file may hold more)
  for (int i : shaken) now.push_back(plan.grasps[i]);
  const std::string note = planner::FormatShakeSurfaceNote(now);
  if (!note.empty()) std::cout << "note:    " << note << "\n";
  std::cout << "wrote:   " << o.grasps << "\n";
  for (const std::string& s : strips) std::cout << "strip:   " << s << "\n";
}

}  // namespace

void AddShakeCommand(CLI::App& app) {
  auto options = std::make_shared<ShakeOptions>();
  CLI::App* cmd = app.add_subcommand(
      "shake", "Shake test of the best grasps in Bullet: slip and time to fall, into grasps.json");
  cmd->add_option("grasps", options->grasps, "grasps.json written by graspsim plan")->required();
  cmd->add_option("--top", options->top, "how many of the best usable grasps (default: the scene's shake.top)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--scene", options->scene, "scene file (default: the one grasps.json records)");
  cmd->add_option("--threads", options->threads, "worker threads (default: the scene's)")
      ->check(CLI::PositiveNumber);
  cmd->add_flag("--no-png", options->no_png, "write no strip pictures (only the outcomes into grasps.json)");
  cmd->callback([options] { Run(*options); });
}

}  // namespace graspsim::cli
