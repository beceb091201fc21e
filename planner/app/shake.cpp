// graspsim shake and plan's shake: the best usable grasps of a plan shaken in the physics engine.

#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <optional>
#include <utility>

#include "planner/app/app.h"
#include "planner/app/pictures.h"
#include "sim/atomic_file.h"
#include "sim/error.h"

namespace graspsim::app {
namespace {

namespace fs = std::filesystem;

// The scene named in the file: as given (relative to the working folder, as `graspsim plan`
// records it), else relative to the grasps file's folder.
std::string ResolveScene(const std::string& recorded, const std::string& grasps_path) {
  if (recorded.empty()) throw InputError(grasps_path + ": \"scene\" is missing: give --scene");
  if (fs::exists(recorded)) return recorded;
  const fs::path beside = fs::path(grasps_path).parent_path() / recorded;
  if (!fs::path(recorded).is_absolute() && fs::exists(beside)) return beside.string();
  throw InputError(grasps_path + ": scene '" + recorded + "' not found: give --scene");
}

// The hand model of a two-hand grasp's second hand: the scene's second_hand. Throws InputError
// naming the scene when it has none.
hand::HandModel SecondSceneHand(const planner::SceneSpec& scene, const planner::GraspResult& g) {
  if (!scene.second_hand)
    throw InputError(scene.file + ": grasp " + std::to_string(g.id) + " is a two-hand grasp, "
                     "but the scene has no second_hand to hold the part with");
  return SceneHand(SecondHandScene(scene));
}

// the scene's shake parameters with the grasp's friction
planner::ShakeParams GraspShakeParams(const planner::SceneSpec& scene,
                                      const planner::GraspResult& grasp) {
  planner::ShakeParams params = scene.shake.params;
  params.mu = grasp.quality.mu;
  return params;
}

}  // namespace

PlanFile ReadPlanFile(const std::string& path, const std::string& scene_path) {
  PlanFile plan;
  plan.path = path;
  const std::string text = sim::ReadWholeFile(path);
  plan.grasps = planner::ParseGraspsJson(text, path);
  const planner::PlanFileInfo info = planner::ParsePlanFileInfo(text, path);
  plan.X_WP = info.X_WP;
  plan.scene_path = !scene_path.empty() ? scene_path : ResolveScene(info.scene, path);
  plan.scene = planner::LoadScene(plan.scene_path);
  return plan;
}

planner::ShakePart SceneShakePart(const planner::SceneSpec& scene, const SceneMeshes& meshes,
                                  const Eigen::Isometry3d& X_WP) {
  return planner::ShakePartFromMesh(meshes.part_P, X_WP, scene.part.mass.value_or(1.0),
                                    scene.part.p_PCm, scene.shake.params.part_density);
}

std::vector<int> ShakeGrasps(const planner::SceneSpec& scene, const SceneMeshes& meshes,
                             const hand::HandModel& hand, const Eigen::Isometry3d& X_WP,
                             std::vector<planner::GraspResult>& grasps, int top, int threads) {
  const planner::ShakePart part = SceneShakePart(scene, meshes, X_WP);
  std::vector<int> shaken;
  std::optional<hand::HandModel> second;  // two-hand grasps: the scene's second hand
  for (std::size_t i = 0; i < grasps.size() && static_cast<int>(shaken.size()) < top; ++i) {
    const planner::GraspResult& g = grasps[i];
    if (!g.usable()) continue;
    if (g.pair && !second) second = SecondSceneHand(scene, g);
    shaken.push_back(static_cast<int>(i));
  }
  // the test's mu is each grasp's own: one parallel batch per distinct mu (and hand count)
  std::map<std::pair<double, bool>, std::vector<int>> batches;
  for (int i : shaken) batches[{grasps[i].quality.mu, grasps[i].pair.has_value()}].push_back(i);
  for (const auto& [key, indices] : batches) {
    planner::ShakeParams params = GraspShakeParams(scene, grasps[indices.front()]);
    params.record_strip = true;  // the strip's moments: a few poses, the outcome unchanged
    std::vector<planner::GraspResult> batch;
    for (int i : indices) batch.push_back(grasps[i]);
    const planner::ShakeHands hands(hand, key.second ? &*second : nullptr);
    const std::vector<planner::ShakeReport> reports =
        planner::ShakeGrasps(hands, batch, part, params, ThreadCount(threads));
    for (std::size_t k = 0; k < indices.size(); ++k) grasps[indices[k]].shake = reports[k].outcome;
  }
  return shaken;
}

planner::ShakeReport ShakeGraspReport(const planner::SceneSpec& scene, const SceneMeshes& meshes,
                                      const hand::HandModel& hand, const Eigen::Isometry3d& X_WP,
                                      const planner::GraspResult& grasp, double record_period_s) {
  planner::ShakeParams params = GraspShakeParams(scene, grasp);
  params.record_period_s = record_period_s;
  std::optional<hand::HandModel> second;
  if (grasp.pair) second = SecondSceneHand(scene, grasp);
  return planner::ShakeTestReport({hand, second ? &*second : nullptr}, grasp,
                                  SceneShakePart(scene, meshes, X_WP), params);
}

std::vector<std::string> WriteShakeOutcomes(PlanFile& plan, const SceneMeshes& meshes,
                                            const hand::HandModel& hand,
                                            const std::vector<int>& shaken) {
  std::optional<hand::HandModel> second;  // two-hand grasps: the scene's second hand
  for (int i : shaken)
    if (plan.grasps[i].pair && !second) second = SecondSceneHand(plan.scene, plan.grasps[i]);
  planner::PlanRequest request = ScenePlanRequest(plan.scene, meshes, hand);
  request.X_WP = plan.X_WP;
  const std::vector<std::string> strips = WriteSceneShakeStrips(
      plan.scene, fs::path(plan.path).parent_path().string(), request, hand, plan.grasps, shaken,
      second ? &*second : nullptr);
  std::vector<std::pair<int, planner::ShakeOutcome>> outcomes;
  for (int i : shaken)
    if (plan.grasps[i].shake) outcomes.emplace_back(i, *plan.grasps[i].shake);
  sim::WriteFileAtomically(plan.path, planner::WithShakeOutcomes(sim::ReadWholeFile(plan.path),
                                                                 plan.path, outcomes));
  return strips;
}

}  // namespace graspsim::app
