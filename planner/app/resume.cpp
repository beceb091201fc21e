// plan --resume: an interrupted grasps.json read back as the start of the same run.
#include <filesystem>

#include "planner/app/app.h"
#include "sim/atomic_file.h"
#include "sim/error.h"

namespace graspsim::app {

void RequireResumable(const planner::SceneSpec& scene) {
  if (!scene.second_hand) return;
  throw InputError(scene.file, scene.second_hand->line,
                   "plan --resume: a two-hand plan cannot be resumed: its grasps.json keeps only "
                   "the pairs, not the samples of each hand that the pairing searches, and the "
                   "pair planner always runs to its end (it never writes an interrupted file); "
                   "plan the scene again");
}

PlanToResume ReadPlanToResume(const std::string& dir, const std::string& scene_path) {
  const std::string path = (std::filesystem::path(dir) / "grasps.json").string();
  if (!std::filesystem::exists(path))
    throw InputError(path + ": nothing to resume (no grasps.json in " + dir + ")");
  PlanFile file = ReadPlanFile(path, scene_path);
  const planner::PlanFileInfo info = planner::ParsePlanFileInfo(sim::ReadWholeFile(path), path);
  RequireResumable(file.scene);
  PlanToResume out;
  out.grasps_path = path;
  out.scene = std::move(file.scene);
  // the recorded settings decide the samples; only the thread count may change
  const int threads = out.scene.planner.threads;
  const int max_samples = out.scene.planner.max_samples;
  out.scene.planner = info.settings;
  out.scene.planner.threads = threads;
  out.scene.planner.max_samples = max_samples;
  out.earlier.grasps = std::move(file.grasps);
  out.earlier.summary = info.summary;
  out.earlier.approach.p_W = info.approach_point_W;
  return out;
}

}  // namespace graspsim::app
