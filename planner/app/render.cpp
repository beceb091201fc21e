// graspsim render: the scene as the planner sees it before it starts (part, see-through
// obstacles, the approach arrow at the snapped point, the open hand where its approach starts).
#include <algorithm>

#include "planner/app/app.h"
#include "planner/app/pictures.h"
#include "planner/render/grasp_render.h"
#include "planner/render/hand_render.h"
#include "planner/render/shake_strip.h"
#include "sim/error.h"
#include "sim/mesh_geometry.h"
#include "sim/renderer.h"

namespace graspsim::app {
namespace {

// Part colour (steel blue-grey, as CAD viewers show parts) and see-through obstacles.
const sim::Colour kPartColour{0.62f, 0.68f, 0.77f};
const sim::Colour kObstacleColour{0.80f, 0.78f, 0.74f};
constexpr float kObstacleOpacity = 0.35f;
const sim::Colour kGcpColour{0.15f, 0.65f, 0.25f};

// the approach as the planner resolved it for this request (the direction the pictures face)
Eigen::Vector3d ApproachDirection(const planner::PlanRequest& request) {
  return planner::ResolveApproach(request.approach, request.part_mesh_P, request.X_WP).d_W;
}

}  // namespace

SceneImage RenderScene(const planner::SceneSpec& scene, const SceneMeshes& meshes,
                       const std::string& view_name, int width, int height, int supersample) {
  SceneImage out;
  if (width <= 0 || height <= 0) {
    width = scene.render.width;
    height = scene.render.height;
  }
  if (supersample <= 0) supersample = scene.render.supersample;

  // what the camera frames: the part, the arrow and the hand (obstacles such as floors may be
  // far larger)
  sim::RenderScene framed;
  sim::RenderMesh part;
  part.mesh = meshes.part_P;
  part.X_WM = scene.part.X_WP;
  part.colour = kPartColour;
  framed.meshes.push_back(std::move(part));

  std::optional<planner::ApproachLine> line;
  if (scene.approach) {
    // the approach as the planner resolves it, at the part's scene pose
    planner::SceneSpec at_pose = scene;
    at_pose.assembly_path.clear();
    line = planner::ResolveApproach(SceneApproach(at_pose, meshes), meshes.part_P, scene.part.X_WP);
    framed.arrows.push_back({line->p_W, line->d_W, 0.35 * sim::Bounds(meshes.part_P).extent().norm()});
    out.arrow = true;
    if (!scene.grip.empty()) {
      const hand::HandModel hand = SceneHand(at_pose);
      planner::PlanRequest request = ScenePlanRequest(at_pose, meshes, hand);
      request.settings.grasps = 1;
      const planner::Planner planner(request, hand);
      const Eigen::Isometry3d X_WH = planner.StartPalmPose(0.0);
      const hand::Grip& grip = hand.GetGrip(scene.grip);
      planner::HandStyle style;
      style.look = scene.render.hand_skin ? planner::HandLook::kSkin : planner::HandLook::kLinks;
      planner::DrawHand(framed, hand, grip.q_open, X_WH, style);
      framed.spheres.push_back({X_WH * grip.X_HG.translation(), 0.05 * hand.size().breadth_m, kGcpColour});
      out.hand = true;
    } else {
      out.notes.push_back("the scene names no grip; no hand drawn");
    }
  }

  sim::Renderer renderer(width, height, supersample);
  sim::Camera camera;
  if (view_name.empty() && scene.render.camera) {
    camera = *scene.render.camera;
    out.view = "scene camera";
  } else {
    sim::View view = view_name.empty() ? scene.render.view : sim::ParseView(view_name);
    if (view == sim::View::kApproach && !line) {
      out.notes.push_back("the approach view needs an approach point; using iso");
      view = sim::View::kIso;
    }
    camera = sim::FrameScene(framed, view, renderer.aspect(),
                             line ? line->d_W : -Eigen::Vector3d::UnitZ());
    out.view = sim::ViewName(view) + " view";
  }
  sim::RenderScene all = std::move(framed);
  for (const PreparedObstacle& o : meshes.obstacles) {
    sim::RenderMesh item;
    item.mesh = o.mesh_B;
    item.X_WM = o.X_WB;
    item.colour = kObstacleColour;
    item.opacity = kObstacleOpacity;
    item.outline = false;
    all.meshes.push_back(std::move(item));
  }
  out.image = renderer.Render(all, camera);
  return out;
}

planner::GraspPictureOptions GraspPictureOptionsOf(const planner::SceneSpec& scene) {
  planner::GraspPictureOptions options;
  options.hand = scene.render.hand_skin ? planner::HandLook::kSkin : planner::HandLook::kLinks;
  options.choose_view = scene.render.best_grasp_view;
  options.view = scene.render.view;
  return options;
}

std::vector<std::string> WriteSceneShakeStrips(const planner::SceneSpec& scene,
                                               const std::string& dir,
                                               const planner::PlanRequest& request,
                                               const hand::HandModel& hand,
                                               std::vector<planner::GraspResult>& grasps,
                                               const std::vector<int>& shaken,
                                               const hand::HandModel* second_hand) {
  if (!scene.output.png || shaken.empty()) return {};
  planner::ShakeStripSettings settings;
  settings.width = std::max(1, scene.render.width / 2);
  settings.height = std::max(1, scene.render.height / 2);
  settings.supersample = scene.render.supersample;
  settings.picture = GraspPictureOptionsOf(scene);
  return planner::WriteShakeStrips(dir, request, hand, grasps, shaken,
                                   ApproachDirection(request), settings, second_hand);
}

sim::Image RenderSceneGrasp(const planner::SceneSpec& scene, const SceneMeshes& meshes,
                            const planner::GraspResult& grasp, const std::string& view_name,
                            int width, int height, int supersample) {
  if (width <= 0 || height <= 0) {
    width = scene.render.width;
    height = scene.render.height;
  }
  if (supersample <= 0) supersample = scene.render.supersample;
  planner::GraspPictureOptions options = GraspPictureOptionsOf(scene);
  if (!view_name.empty()) {
    options.view = sim::ParseView(view_name);
    options.choose_view = false;
  }
  const hand::HandModel hand = SceneHand(scene);
  const planner::PlanRequest request = ScenePlanRequest(scene, meshes, hand);
  sim::Renderer renderer(width, height, supersample);
  return planner::RenderGrasp(renderer, request, hand, grasp, ApproachDirection(request), options);
}

}  // namespace graspsim::app
