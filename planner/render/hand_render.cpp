#include "planner/render/hand_render.h"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <variant>

#include "hand/kinematics.h"
#include "sim/contact_sheet.h"
#include "sim/error.h"
#include "sim/mesh_geometry.h"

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

HandLook ParseHandLook(const std::string& name) {
  if (name == "skin") return HandLook::kSkin;
  if (name == "links") return HandLook::kLinks;
  throw InputError("unknown hand look \"" + name + "\" (expected skin or links)");
}

namespace {

// skin tones (sRGB): the back of the hand, the palm side, nails and their free edge
const sim::Colour kSkinBack{0.87f, 0.67f, 0.55f};
const sim::Colour kSkinPalm{0.95f, 0.75f, 0.66f};
const sim::Colour kNail{0.96f, 0.80f, 0.78f};
const sim::Colour kNailEdge{0.98f, 0.93f, 0.88f};

double SmoothStep(double lo, double hi, double x) {
  const double t = std::clamp((x - lo) / (hi - lo), 0.0, 1.0);
  return t * t * (3 - 2 * t);
}

// Links that end a finger: bones with shapes that no other link has as its parent bone.
std::vector<bool> Fingertips(const hand::HandModel& hand) {
  std::vector<bool> tip(hand.num_links(), false);
  for (int l = 1; l < hand.num_links(); ++l) tip[l] = !hand.links()[l].shapes.empty();
  for (int l = 1; l < hand.num_links(); ++l) {
    const int p = hand.ParentBone(l);
    if (p >= 0 && !hand.links()[l].shapes.empty()) tip[p] = false;
  }
  return tip;
}

// How much of a nail (0..1) and of its free edge (0..1) covers p_L on a fingertip capsule: on
// the back (-z of the link frame) of the distal 45% of the capsule, within 70% of its radius
// across.
std::pair<double, double> NailWeight(const hand::LinkShape& shape, const Eigen::Vector3d& p_L) {
  const auto* capsule = std::get_if<sim::Capsule>(&shape.shape);
  if (capsule == nullptr) return {0, 0};
  Vector3d a = shape.X_LS * Vector3d(0, 0, -capsule->half_length());
  Vector3d b = shape.X_LS * Vector3d(0, 0, capsule->half_length());
  if (a.y() > b.y()) std::swap(a, b);  // b distal
  const double length = (b - a).norm();
  if (!(length > 0)) return {0, 0};
  const Vector3d axis = (b - a) / length;
  const double r = capsule->radius();
  const double s = (p_L - a).dot(axis) / length;  // 0 at the base, 1 at the tip's centre
  const Vector3d radial = (p_L - a) - s * length * axis;
  Vector3d back = -Vector3d::UnitZ();
  back = (back - back.dot(axis) * axis).normalized();
  const Vector3d side = axis.cross(back);
  const double up = radial.dot(back) / r, across = std::abs(radial.dot(side)) / r;
  const double w = SmoothStep(0.45, 0.6, s) * SmoothStep(0.35, 0.55, up) *
                   (1 - SmoothStep(0.55, 0.72, across)) * (1 - SmoothStep(1.12, 1.22, s + 0.25 * (1 - up)));
  const double edge = SmoothStep(0.95, 1.05, s + 0.15 * (1 - up));
  return {w, edge};
}

}  // namespace

std::vector<sim::Colour> SkinColours(const hand::HandModel& hand, const Isometry3d& X_WH,
                                     const Eigen::VectorXd& q, const sim::TriangleMesh& skin_W) {
  const std::vector<Isometry3d> X_WL = hand::LinkPoses(hand, X_WH, q);
  const std::vector<int> link = hand::NearestLinks(hand, X_WH, q, skin_W.vertices);
  const std::vector<Vector3d> n_W = sim::VertexNormals(skin_W);
  const std::vector<bool> tip = Fingertips(hand);
  std::vector<sim::Colour> colours(skin_W.vertices.size());
  for (std::size_t v = 0; v < colours.size(); ++v) {
    const int l = link[v];
    // palm side (+z of the bone's frame) lighter, back darker
    const double palmar = n_W[v].dot(X_WL[l].linear().col(2));
    sim::Colour c = kSkinBack + float(SmoothStep(-0.35, 0.55, palmar)) * (kSkinPalm - kSkinBack);
    if (tip[l]) {
      const Vector3d p_L = X_WL[l].inverse() * skin_W.vertices[v];
      for (const hand::LinkShape& shape : hand.links()[l].shapes) {
        const auto [w, edge] = NailWeight(shape, p_L);
        const sim::Colour nail = kNail + float(edge) * (kNailEdge - kNail);
        c += float(w) * (nail - c);
      }
    }
    colours[v] = c;
  }
  return colours;
}

sim::TriangleMesh DrawHand(sim::RenderScene& scene, const hand::HandModel& hand,
                           const Eigen::VectorXd& q, const Isometry3d& X_WH,
                           const HandStyle& style) {
  if (style.look == HandLook::kLinks) {
    AddHandToScene(scene, hand, q, X_WH, style.colour.value_or(sim::kSkinColour), style.opacity);
    return {};
  }
  sim::TriangleMesh skin = hand::HandSkin(hand, X_WH, q, style.skin);
  std::vector<sim::Colour> colours =
      style.colour ? std::vector<sim::Colour>(skin.vertices.size(), *style.colour)
                   : SkinColours(hand, X_WH, q, skin);
  sim::RenderMesh item;
  item.mesh = skin;
  item.vertex_colours = std::move(colours);
  item.opacity = style.opacity;
  item.markers_over = style.markers_over;
  item.outline_creases = false;
  scene.meshes.push_back(std::move(item));
  return skin;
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

sim::RenderScene GripScene(const hand::HandModel& hand, const hand::Grip& grip, GripState state,
                           HandLook look) {
  const Isometry3d X_WP = GripPicturePalmPose();
  sim::RenderScene scene;
  scene.background_top = {0.98f, 0.98f, 0.99f};
  scene.background_bottom = {0.86f, 0.88f, 0.91f};
  HandStyle style;
  style.look = look;
  style.markers_over = false;  // the GCP marker inside a closed hand stays hidden
  DrawHand(scene, hand, state == GripState::kClosed ? grip.q_closed : grip.q_open, X_WP, style);
  AddGcpToScene(scene, hand::GcpPose(grip, X_WP), 0.12 * hand.size().breadth_m);
  return scene;
}

sim::Camera GripCamera(const sim::RenderScene& scene, hand::Side side, double aspect,
                       GripView view) {
  return sim::FramePoints(sim::FramingPoints(scene), GripPictureViewDirection(side, view), aspect,
                          30.0, 0.04);
}

sim::Image RenderGrip(sim::Renderer& renderer, const hand::HandModel& hand, const hand::Grip& grip,
                      GripState state, GripView view, HandLook look) {
  const sim::RenderScene scene = GripScene(hand, grip, state, look);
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
                                           int height, int supersample, GripView view,
                                           HandLook look) {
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
      images.push_back(RenderGrip(renderer, hand, grip, state, view, look));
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
