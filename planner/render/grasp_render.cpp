#include "planner/render/grasp_render.h"

#include <cmath>
#include <cstdio>
#include <filesystem>

#include "hand/kinematics.h"
#include "planner/grouping.h"
#include "planner/render/hand_render.h"
#include "sim/contact_sheet.h"
#include "sim/mesh_geometry.h"

namespace graspsim::planner {
namespace {

const sim::Colour kPartColour{0.55f, 0.66f, 0.80f};
const sim::Colour kObstacleColour{0.60f, 0.60f, 0.60f};
const sim::Colour kContactColour{0.10f, 0.60f, 0.20f};

// the part, the hand and the contacts: what the camera frames (obstacles may be far larger)
sim::RenderScene Framed(const PlanRequest& request, const hand::HandModel& hand,
                        const GraspResult& grasp, const hand::HandModel* second_hand) {
  sim::RenderScene scene;
  sim::RenderMesh part;
  part.mesh = request.part_mesh_P;
  part.X_WM = request.X_WP;
  part.colour = kPartColour;
  scene.meshes.push_back(std::move(part));
  AddHandToScene(scene, hand, grasp.joints, grasp.X_WH());
  if (grasp.pair && second_hand)
    AddHandToScene(scene, *second_hand, grasp.pair->second.joints, grasp.pair->second.X_WH());
  const double size = sim::Bounds(request.part_mesh_P).extent().norm();
  const double mu = grasp.quality.mu;
  for (const Contact& c : grasp.contacts) {
    scene.spheres.push_back({c.p_W, 0.004, kContactColour});
    scene.cones.push_back(sim::FrictionCone(c.p_W, c.n_W, mu, std::min(0.02, 0.15 * size)));
  }
  return scene;
}

}  // namespace

sim::RenderScene GraspScene(const PlanRequest& request, const hand::HandModel& hand,
                            const GraspResult& grasp, const hand::HandModel* second_hand) {
  sim::RenderScene scene = Framed(request, hand, grasp, second_hand);
  for (const PlanObstacle& o : request.obstacles) {
    sim::RenderMesh m;
    m.mesh = o.mesh_B;
    m.X_WM = o.X_WB;
    m.colour = kObstacleColour;
    m.opacity = 0.3f;
    m.outline = false;
    scene.meshes.push_back(std::move(m));
  }
  return scene;
}

sim::Image RenderGrasp(sim::Renderer& renderer, const PlanRequest& request,
                       const hand::HandModel& hand, const GraspResult& grasp, sim::View view,
                       const Eigen::Vector3d& approach_W, const hand::HandModel* second_hand) {
  const sim::Camera camera = sim::FrameScene(Framed(request, hand, grasp, second_hand), view,
                                             renderer.aspect(), approach_W);
  return renderer.Render(GraspScene(request, hand, grasp, second_hand), camera);
}

std::vector<std::string> WriteGraspSnapshots(const std::string& dir, const PlanRequest& request,
                                             const hand::HandModel& hand,
                                             const std::vector<GraspResult>& ranked,
                                             const Eigen::Vector3d& approach_W,
                                             const SnapshotSettings& settings,
                                             const hand::HandModel* second_hand) {
  std::vector<std::string> written;
  // the best grasp of each of the first `top` groups; without usable grasps, the first ones
  std::vector<int> shown = GroupLeaders(ranked, settings.top);
  if (shown.empty())
    for (int i = 0; i < std::min<int>(settings.top, static_cast<int>(ranked.size())); ++i)
      shown.push_back(i);
  const int n = static_cast<int>(shown.size());
  if (n <= 0) return written;
  sim::Renderer renderer(settings.width, settings.height, settings.supersample);
  std::vector<sim::Image> images;
  std::vector<std::string> captions;
  for (int i = 0; i < n; ++i) {
    const GraspResult& g = ranked[shown[i]];
    images.push_back(
        RenderGrasp(renderer, request, hand, g, settings.view, approach_W, second_hand));
    char name[64];
    std::snprintf(name, sizeof name, "grasp_%02d_id%d.png", i + 1, g.id);
    const std::string path = (std::filesystem::path(dir) / name).string();
    sim::WritePng(images.back(), path);
    written.push_back(path);
    char caption[160];
    std::snprintf(caption, sizeof caption, "#%d  id %d  eps %.4f", i + 1, g.id, g.epsilon);
    const std::string count =
        g.pair ? std::to_string(g.pair->first.contacts.size()) + "+" +
                     std::to_string(g.pair->second.contacts.size())
               : std::to_string(g.contacts.size());
    std::string second = g.usable() ? count + " contacts" : g.rejection;
    if (g.group > 0) {
      char extra[96];
      std::snprintf(extra, sizeof extra, ", group of %d", g.group_size);
      second += extra;
    }
    if (g.natural) {
      char extra[64];
      std::snprintf(extra, sizeof extra, ", natural %.2f", g.natural->score);
      second += extra;
    }
    captions.push_back(std::string(caption) + "\n" + second);
  }
  const sim::Image sheet =
      sim::ContactSheet(images, captions, std::max(1, std::min(settings.columns, n)));
  const std::string path = (std::filesystem::path(dir) / "contact_sheet.png").string();
  sim::WritePng(sheet, path);
  written.push_back(path);
  return written;
}

}  // namespace graspsim::planner
