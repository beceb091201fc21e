#include "planner/render/hand_render.h"

#include <cctype>
#include <filesystem>

#include "hand/kinematics.h"
#include "sim/contact_sheet.h"
#include "sim/error.h"

namespace graspsim::planner {

using Eigen::Isometry3d;
using Eigen::Vector3d;

void AddHandToScene(sim::RenderScene& scene, const hand::HandModel& hand, const Eigen::VectorXd& q,
                    const Isometry3d& X_WP, const sim::Colour& colour, float opacity) {
  const std::vector<Isometry3d> X_WL = hand::LinkPoses(hand, X_WP, q);
  for (const hand::PlacedShape& placed : hand::ShapePoses(hand, X_WL)) {
    sim::AddShape(scene, hand.links()[placed.link].shapes[placed.shape].shape, placed.X_WS, colour,
                  opacity);
  }
}

void AddGcpToScene(sim::RenderScene& scene, const Isometry3d& X_WG, double size) {
  if (!(size > 0))
    throw InputError("GCP marker size should be > 0 (was " + std::to_string(size) + ")");
  const Vector3d o = X_WG.translation();
  const Eigen::Matrix3d R = X_WG.linear();
  scene.spheres.push_back({o, 0.22 * size, {0.15f, 0.15f, 0.15f}});
  const sim::Colour axis_colours[3] = {
      {0.85f, 0.15f, 0.10f}, {0.10f, 0.65f, 0.15f}, {0.10f, 0.30f, 0.90f}};
  for (int k = 0; k < 3; ++k) {
    const Vector3d d = R.col(k).normalized();
    scene.arrows.push_back({o + size * d, d, size, 0.06 * size, axis_colours[k]});
  }
  const Vector3d a = hand::ApproachDirection(Isometry3d(R)).normalized();
  scene.arrows.push_back({o + 3 * size * a, a, 3 * size, 0.09 * size, {0.70f, 0.10f, 0.55f}});
}

Isometry3d GripPicturePalmPose() {
  Isometry3d X_WP = Isometry3d::Identity();
  X_WP.linear().col(0) = Vector3d::UnitX();   // radial (right hand)
  X_WP.linear().col(1) = Vector3d::UnitZ();   // distal: fingers up
  X_WP.linear().col(2) = -Vector3d::UnitY();  // palmar: toward the default eye
  return X_WP;
}

GripView ParseGripView(const std::string& name) {
  if (name == "radial") return GripView::kRadial;
  if (name == "palmar") return GripView::kPalmar;
  if (name == "ulnar") return GripView::kUlnar;
  if (name == "dorsal") return GripView::kDorsal;
  if (name == "distal") return GripView::kDistal;
  throw InputError("unknown grip view \"" + name +
                   "\" (expected radial, palmar, ulnar, dorsal or distal)");
}

Vector3d GripPictureViewDirection(hand::Side side, GripView view) {
  // the eye's direction from the hand in the palm frame (x radial for a right hand, y distal,
  // z palmar), mirrored for a left hand
  const double r = side == hand::Side::kRight ? 1.0 : -1.0;
  Vector3d eye_P(0.75 * r, 0.28, 0.6);
  switch (view) {
    case GripView::kRadial:
      eye_P = {0.75 * r, 0.28, 0.6};
      break;
    case GripView::kPalmar:
      eye_P = {0.3 * r, 0.2, 1.0};
      break;
    case GripView::kUlnar:
      eye_P = {-0.8 * r, 0.2, 0.55};
      break;
    case GripView::kDorsal:
      eye_P = {0.3 * r, 0.2, -1.0};
      break;
    case GripView::kDistal:
      eye_P = {0.25 * r, 1.0, 0.55};
      break;
  }
  return -(GripPicturePalmPose().linear() * eye_P).normalized();
}

sim::RenderScene GripScene(const hand::HandModel& hand, const hand::Grip& grip, GripState state) {
  const Isometry3d X_WP = GripPicturePalmPose();
  sim::RenderScene scene;
  scene.background_top = {0.98f, 0.98f, 0.99f};
  scene.background_bottom = {0.86f, 0.88f, 0.91f};
  AddHandToScene(scene, hand, state == GripState::kClosed ? grip.q_closed : grip.q_open, X_WP);
  AddGcpToScene(scene, hand::GcpPose(grip, X_WP), 0.12 * hand.size().breadth_m);
  return scene;
}

sim::Camera GripCamera(const sim::RenderScene& scene, hand::Side side, double aspect,
                       GripView view) {
  return sim::FramePoints(sim::FramingPoints(scene), GripPictureViewDirection(side, view), aspect,
                          30.0, 0.04);
}

sim::Image RenderGrip(sim::Renderer& renderer, const hand::HandModel& hand, const hand::Grip& grip,
                      GripState state, GripView view) {
  const sim::RenderScene scene = GripScene(hand, grip, state);
  return renderer.Render(scene, GripCamera(scene, hand.side(), renderer.aspect(), view));
}

std::string GripFileStem(const std::string& grip_name) {
  std::string stem;
  bool gap = false;
  for (const char c : grip_name) {
    if (std::isalnum(static_cast<unsigned char>(c))) {
      if (gap && !stem.empty()) stem += '_';
      stem += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
      gap = false;
    } else {
      gap = true;
    }
  }
  return stem.empty() ? "grip" : stem;
}

std::vector<std::string> WriteGripPictures(const std::string& dir, const hand::HandModel& hand,
                                           const std::vector<GripState>& states, int width,
                                           int height, int supersample, GripView view) {
  if (states.empty())
    throw InputError("grip pictures: no state to draw (expected open and/or closed)");
  namespace fs = std::filesystem;
  std::error_code error;
  fs::create_directories(dir, error);
  if (error || !fs::is_directory(dir)) {
    throw InputError(dir + ": cannot create the output folder (was: " +
                     (error ? error.message() : std::string("not a folder")) + ")");
  }
  sim::Renderer renderer(width, height, supersample);
  std::vector<std::string> written;
  for (const GripState state : states) {
    const std::string suffix = state == GripState::kClosed ? "closed" : "open";
    std::vector<sim::Image> images;
    std::vector<std::string> captions;
    for (const hand::Grip& grip : hand.grips()) {
      images.push_back(RenderGrip(renderer, hand, grip, state, view));
      captions.push_back(grip.name);
      const std::string path =
          (fs::path(dir) / (GripFileStem(grip.name) + "_" + suffix + ".png")).string();
      sim::WritePng(images.back(), path);
      written.push_back(path);
    }
    const std::string sheet = (fs::path(dir) / ("grips_" + suffix + ".png")).string();
    sim::WritePng(sim::ContactSheet(images, captions, 3), sheet);
    written.push_back(sheet);
  }
  return written;
}

}  // namespace graspsim::planner
