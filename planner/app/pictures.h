#pragma once
// How a scene's pictures look, shared by the app's commands (not part of the app:: API).

#include <string>
#include <vector>

#include "planner/render/grasp_render.h"
#include "planner/scene/scene.h"

namespace graspsim::app {

/// How the scene's grasp pictures look (render.view, render.hand, render.grasp_view).
planner::GraspPictureOptions GraspPictureOptionsOf(const planner::SceneSpec& scene);

/// Writes the shake strips of grasps[i], i in `shaken`, into dir when the scene writes pictures
/// (output.png): planner::WriteShakeStrips, each picture half the scene's render size, looking
/// as GraspPictureOptionsOf says; the strip file names go into the grasps' shake outcomes.
/// Returns the paths written.
std::vector<std::string> WriteSceneShakeStrips(const planner::SceneSpec& scene,
                                               const std::string& dir,
                                               const planner::PlanRequest& request,
                                               const hand::HandModel& hand,
                                               std::vector<planner::GraspResult>& grasps,
                                               const std::vector<int>& shaken,
                                               const hand::HandModel* second_hand);

}  // namespace graspsim::app
