// graspsim render SCENE: a snapshot of the scene (part, see-through obstacles, the approach arrow
// at the approach point, the hand open at the start of its approach) drawn offscreen to a PNG.

#include <CLI/CLI.hpp>
#include <filesystem>
#include <iostream>
#include <memory>
#include <numbers>
#include <optional>
#include <regex>
#include <sstream>

#include "hand/hand_model.h"
#include "hand/kinematics.h"
#include "planner/cli/commands.h"
#include "planner/render/grasp_render.h"
#include "planner/scene/scene.h"
#include "sim/error.h"
#include "sim/image.h"
#include "sim/mesh_geometry.h"
#include "sim/mesh_report.h"
#include "sim/primitive_distance.h"
#include "sim/renderer.h"

namespace graspsim::cli {
namespace {

using Eigen::Vector3d;

struct RenderOptions {
  std::string scene;
  std::string output;
  std::string view;
  std::string size;
  int supersample = 0;
};

// Part colour (steel blue-grey, as CAD viewers show parts) and see-through obstacles.
const sim::Colour kPartColour{0.62f, 0.68f, 0.77f};
const sim::Colour kObstacleColour{0.80f, 0.78f, 0.74f};
constexpr float kObstacleOpacity = 0.35f;

// The approach of the scene in the world: the arrow's tip on the part surface and its direction.
struct ApproachRay {
  Vector3d p_W;
  Vector3d d_W;
};

// Closest point on the part surface to p_P and the outward unit normal of its triangle (frame P).
std::pair<Vector3d, Vector3d> ClosestSurfacePoint(const sim::TriangleMesh& mesh,
                                                  const Vector3d& p_P) {
  double best = 1e300;
  Vector3d point = p_P, normal = Vector3d::UnitZ();
  for (int t = 0; t < mesh.num_triangles(); ++t) {
    const Eigen::Vector3i& tri = mesh.triangles[t];
    const sim::ClosestPoints c = sim::PointTriangleClosest(
        p_P, mesh.vertices[tri[0]], mesh.vertices[tri[1]], mesh.vertices[tri[2]]);
    const Vector3d a = sim::TriangleAreaVector(mesh, t);
    if (c.distance < best && a.norm() > 0) {
      best = c.distance;
      point = c.q;
      normal = a.normalized();
    }
  }
  return {point, normal};
}

// The approach arrow: tip at the surface point nearest the scene's approach point, pointing
// along the explicit direction or against the surface normal (then tilted as the file says).
std::optional<ApproachRay> ResolveApproach(const planner::SceneSpec& scene,
                                           const sim::TriangleMesh& part_P) {
  if (!scene.approach) return std::nullopt;
  const planner::ApproachSpec& a = *scene.approach;
  if (a.kind != planner::ApproachSpec::Kind::kPoint) {
    std::cerr << "graspsim render: note: " << scene.file << ":" << a.line
              << ": the approach is colouring suggestion " << a.suggested
              << ", which `graspsim color` resolves; no arrow drawn\n";
    return std::nullopt;
  }
  const auto [p_P, n_P] = ClosestSurfacePoint(part_P, a.p_PA);
  const Vector3d d_P = a.direction_P ? a.direction_P->normalized()
                                     : planner::TiltApproach(-n_P, a.tilt).normalized();
  return ApproachRay{scene.part.X_WP * p_P, scene.part.X_WP.linear() * d_P};
}

// The scene's hand: built in or from a file, on the scene's side, scaled to its size.
hand::HandModel SceneHand(const planner::HandSpec& spec) {
  hand::HandModel model =
      hand::LoadHand(spec.file.empty() ? hand::BuiltInHandPath(spec.name) : spec.file);
  const hand::Side side = spec.left ? hand::Side::kLeft : hand::Side::kRight;
  if (model.side() != side) model = hand::MirrorHand(model);
  if (spec.hand_length || spec.hand_breadth) {
    const double length = spec.hand_length.value_or(model.size().length_m);
    // breadth scales with the length unless given
    const double breadth =
        spec.hand_breadth.value_or(model.size().breadth_m * length / model.size().length_m);
    model = hand::ScaleHand(model, length / model.size().length_m,
                            breadth / model.size().breadth_m);
  }
  return model;
}

// Palm pose that puts the grip's GCP at p_WG with its approach direction along d_W, turned
// from the palm's own orientation by the smallest rotation (roll 0 about the approach).
Eigen::Isometry3d PalmPoseForGcp(const hand::Grip& grip, const Vector3d& p_WG,
                                 const Vector3d& d_W) {
  const Vector3d a_P = hand::ApproachDirection(grip.X_PG);
  Eigen::Isometry3d X_WP = Eigen::Isometry3d::Identity();
  X_WP.linear() = Eigen::Quaterniond::FromTwoVectors(a_P, d_W).toRotationMatrix();
  X_WP.translation() = p_WG - X_WP.linear() * grip.X_PG.translation();
  return X_WP;
}

// Draws the hand in the grip's open configuration with its GCP `standoff` back from the approach
// point (where the planner starts the approach), and the GCP as a small green sphere.
void AddOpenHand(const planner::SceneSpec& scene, const ApproachRay& approach,
                 sim::RenderScene& render) {
  const hand::HandModel model = SceneHand(scene.hand);
  const hand::Grip& grip = model.GetGrip(scene.grip);
  const Vector3d p_WG = approach.p_W - scene.planner.standoff * approach.d_W;
  const Eigen::Isometry3d X_WP = PalmPoseForGcp(grip, p_WG, approach.d_W);
  const std::vector<Eigen::Isometry3d> X_WL = hand::LinkPoses(model, X_WP, grip.q_open);
  for (const hand::PlacedShape& placed : hand::ShapePoses(model, X_WL)) {
    sim::AddShape(render, model.links()[placed.link].shapes[placed.shape].shape, placed.X_WS);
  }
  render.spheres.push_back({p_WG, 0.05 * model.size().breadth_m, {0.15f, 0.65f, 0.25f}});
}

// "WxH" -> (W, H); throws InputError naming the option.
std::pair<int, int> ParseSize(const std::string& text) {
  static const std::regex pattern(R"(^\s*(\d{1,5})\s*[xX]\s*(\d{1,5})\s*$)");
  std::smatch m;
  if (std::regex_match(text, m, pattern)) {
    const int w = std::stoi(m[1]), h = std::stoi(m[2]);
    if (w >= 16 && h >= 16 && w <= 8192 && h <= 8192) return {w, h};
  }
  throw InputError("--size: expected WIDTHxHEIGHT with each between 16 and 8192 pixels (was \"" +
                   text + "\")");
}

void RunRender(const RenderOptions& options) {
  const planner::SceneSpec scene = planner::LoadScene(options.scene);

  int width = scene.render.width, height = scene.render.height;
  if (!options.size.empty()) std::tie(width, height) = ParseSize(options.size);
  const int supersample = options.supersample > 0 ? options.supersample : scene.render.supersample;

  // meshes: repaired and oriented outward, scaled to metres
  sim::RenderScene render;
  sim::LoadOptions part_load;
  part_load.unit_scale = scene.part.mesh_scale;
  sim::PreparedMesh part = sim::LoadPreparedMesh(scene.part.mesh, part_load);
  for (const planner::ObstacleSpec& obstacle : scene.obstacles) {
    sim::LoadOptions load;
    load.unit_scale = obstacle.mesh_scale;
    sim::RenderMesh item;
    item.mesh = sim::LoadPreparedMesh(obstacle.mesh, load).mesh;
    item.X_WM = obstacle.X_WO;
    item.colour = kObstacleColour;
    item.opacity = kObstacleOpacity;
    item.outline = false;
    render.meshes.push_back(std::move(item));
  }
  const std::optional<ApproachRay> approach = ResolveApproach(scene, part.mesh);

  // what the camera frames: the part and the arrow (obstacles such as floors may be far larger)
  sim::RenderScene framed;
  sim::RenderMesh part_item;
  part_item.mesh = std::move(part.mesh);
  part_item.X_WM = scene.part.X_WP;
  part_item.colour = kPartColour;
  const sim::Aabb part_box = sim::Bounds(part_item.mesh);
  framed.meshes.push_back(std::move(part_item));
  bool hand_drawn = false;
  if (approach) {
    const double length = 0.35 * part_box.extent().norm();
    framed.arrows.push_back({approach->p_W, approach->d_W, length});
    if (!scene.grip.empty()) {
      AddOpenHand(scene, *approach, framed);
      hand_drawn = true;
    } else {
      std::cerr << "graspsim render: note: the scene names no grip; no hand drawn\n";
    }
  }

  sim::Renderer renderer(width, height, supersample);
  sim::Camera camera;
  std::string view_name;
  if (options.view.empty() && scene.render.camera) {
    const auto& c = *scene.render.camera;
    camera.eye = c.eye;
    camera.target = c.target;
    camera.up = c.up;
    camera.fov_y_deg = c.fov * 180.0 / std::numbers::pi;
    view_name = "scene camera";
  } else {
    sim::View view = options.view.empty() ? planner::ToSimView(scene.render.view)
                                          : sim::ParseView(options.view);
    if (view == sim::View::kApproach && !approach) {
      std::cerr << "graspsim render: note: the approach view needs an approach point; using iso\n";
      view = sim::View::kIso;
    }
    camera = sim::FrameScene(framed, view, renderer.aspect(),
                             approach ? approach->d_W : -Vector3d::UnitZ());
    view_name = sim::ViewName(view) + " view";
  }
  for (sim::RenderMesh& m : framed.meshes) render.meshes.push_back(std::move(m));
  render.arrows = std::move(framed.arrows);
  render.capsules = std::move(framed.capsules);
  render.rsses = std::move(framed.rsses);
  render.spheres = std::move(framed.spheres);

  const sim::Image image = renderer.Render(render, camera);
  namespace fs = std::filesystem;
  fs::path out = options.output;
  if (out.empty()) {
    const fs::path dir = scene.output.dir.empty() ? fs::path("out") / scene.name
                                                  : fs::path(scene.output.dir);
    out = dir / "scene.png";
  }
  if (out.has_parent_path()) {
    std::error_code error;
    fs::create_directories(out.parent_path(), error);
    if (error) {
      throw InputError(out.string() + ": cannot create the output folder (was: " +
                       error.message() + ")");
    }
  }
  sim::WritePng(image, out.string());
  std::cout << "graspsim render: wrote " << out.string() << " (" << width << " x " << height
            << ", " << view_name << (approach ? ", approach arrow" : "")
            << (hand_drawn ? ", open hand" : "") << ")\n";
}

}  // namespace

void AddRenderCommand(CLI::App& app) {
  auto options = std::make_shared<RenderOptions>();
  CLI::App* cmd = app.add_subcommand(
      "render", "Draw the scene (part, see-through obstacles, approach arrow, open hand) to a PNG");
  cmd->add_option("SCENE", options->scene, "scene file (YAML)")->required();
  cmd->add_option("-o,--output", options->output,
                  "PNG file to write (default: <output dir>/scene.png)");
  cmd->add_option("--view", options->view,
                  "approach, iso, front, side or top (default: the scene's render.camera or view)")
      ->check(CLI::IsMember({"approach", "iso", "front", "side", "top"}));
  cmd->add_option("--size", options->size, "image size WIDTHxHEIGHT (default: render.size)");
  cmd->add_option("--supersample", options->supersample,
                  "samples per pixel along each axis, 1 to 4 (default: render.supersample)")
      ->check(CLI::Range(1, 4));
  cmd->callback([options] { RunRender(*options); });
}

}  // namespace graspsim::cli
