#pragma once
// How a scene's pictures look, shared by the app's commands (not part of the app:: API).

#include "planner/render/grasp_render.h"
#include "planner/scene/scene.h"

namespace graspsim::app {

/// How the scene's grasp pictures look (render.view, render.hand, render.grasp_view).
planner::GraspPictureOptions GraspPictureOptionsOf(const planner::SceneSpec& scene);

}  // namespace graspsim::app
