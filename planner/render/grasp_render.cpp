#include "planner/render/grasp_render.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <numbers>

#include "hand/kinematics.h"
#include "planner/approach.h"
#include "sim/ray_grid.h"
#include "planner/grouping.h"
#include "planner/render/shake_strip.h"
#include "sim/bitmap_font.h"
#include "sim/contact_sheet.h"
#include "sim/mesh_geometry.h"

namespace graspsim::planner {
namespace {

using Eigen::Isometry3d;
using Eigen::Vector3d;

const sim::Colour kPartColour{0.55f, 0.66f, 0.80f};
const sim::Colour kObstacleColour{0.60f, 0.60f, 0.60f};
const sim::Colour kContactColour{0.10f, 0.60f, 0.20f};
const sim::Colour kRejectedHand{0.85f, 0.42f, 0.40f};
constexpr float kRejectedOpacity = 0.6f;

// the hand's link shapes at a grasp, placed once for many distance queries
struct PlacedHand {
  std::vector<hand::PlacedShape> shapes;
  const hand::HandModel* model;

  PlacedHand(const hand::HandModel& hand, const Isometry3d& X_WH, const Eigen::VectorXd& q)
      : shapes(hand::ShapePoses(hand, hand::LinkPoses(hand, X_WH, q))), model(&hand) {}

  double Distance(const Vector3d& p_W) const {
    double d = 1e300;
    for (const hand::PlacedShape& s : shapes)
      d = std::min(d, hand::ShapeSignedDistance(
                          model->links()[s.link].shapes[s.shape].shape, s.X_WS, p_W));
    return d;
  }

  // the ray from p_W along the unit e_W (up to `length`) passes through a link shape; it starts
  // 1.5 mm out so the link touching a contact hides it only when the ray goes into that link
  bool Blocks(const Vector3d& p_W, const Vector3d& e_W, double length) const {
    for (double t = 0.0015; t < length;) {
      const double d = Distance(p_W + t * e_W);
      if (d < 0) return true;
      t += std::max(d, 0.0005);
    }
    return false;
  }
};

// world copy of the part's triangles that come within `radius` of the box [lo, hi]
sim::TriangleMesh PartNear(const PlanRequest& request, const Vector3d& lo, const Vector3d& hi,
                           double radius) {
  sim::TriangleMesh near;
  const sim::TriangleMesh& m = request.part_mesh_P;
  std::vector<int> index(m.vertices.size(), -1);
  std::vector<Vector3d> p_W(m.vertices.size());
  for (std::size_t v = 0; v < m.vertices.size(); ++v) p_W[v] = request.X_WP * m.vertices[v];
  const Vector3d glo = lo - Vector3d::Constant(radius), ghi = hi + Vector3d::Constant(radius);
  for (const Eigen::Vector3i& f : m.triangles) {
    Vector3d tlo = p_W[f[0]], thi = p_W[f[0]];
    for (int k = 1; k < 3; ++k) {
      tlo = tlo.cwiseMin(p_W[f[k]]);
      thi = thi.cwiseMax(p_W[f[k]]);
    }
    if ((thi.array() < glo.array()).any() || (tlo.array() > ghi.array()).any()) continue;
    Eigen::Vector3i g;
    for (int k = 0; k < 3; ++k) {
      if (index[f[k]] < 0) {
        index[f[k]] = near.num_vertices();
        near.vertices.push_back(p_W[f[k]]);
      }
      g[k] = index[f[k]];
    }
    near.triangles.push_back(g);
  }
  return near;
}

bool FacesEye(const Contact& c, const Vector3d& e_W) {
  return -c.n_W.normalized().dot(e_W) > std::sin(6.0 * std::numbers::pi / 180);
}

// occluders: the part's triangles near the hand, cast along e_W
bool Visible(const Contact& c, const Vector3d& e_W, const PlacedHand& hand,
             const sim::ParallelRays& occluders, double length) {
  if (!FacesEye(c, e_W)) return false;
  if (hand.Blocks(c.p_W, e_W, length)) return false;
  const Vector3d o = c.p_W - 1e-5 * c.n_W.normalized();
  return !occluders.Cast(o).has_value();
}

// the hand's bounds: its shapes' bounds (the skin lies within a few mm of them)
void HandBounds(const PlacedHand& hand, Vector3d& lo, Vector3d& hi) {
  lo = Vector3d::Constant(1e300);
  hi = -lo;
  for (const hand::PlacedShape& s : hand.shapes) {
    const sim::ConvexShape& shape = hand.model->links()[s.link].shapes[s.shape].shape;
    double r = 0, hx = 0, hy = 0, hz = 0;
    if (const auto* c = std::get_if<sim::Capsule>(&shape)) {
      r = c->radius();
      hz = c->half_length();
    } else {
      const sim::Rss& rss = std::get<sim::Rss>(shape);
      r = rss.radius();
      hx = rss.half_x();
      hy = rss.half_y();
    }
    for (int k = 0; k < 8; ++k) {
      const Vector3d p = s.X_WS * Vector3d((k & 1 ? 1 : -1) * hx, (k & 2 ? 1 : -1) * hy,
                                           (k & 4 ? 1 : -1) * hz);
      lo = lo.cwiseMin(p - Vector3d::Constant(r));
      hi = hi.cwiseMax(p + Vector3d::Constant(r));
    }
  }
}

std::vector<Vector3d> CandidateViews(const Vector3d& preferred_W) {
  std::vector<Vector3d> views{preferred_W.normalized()};
  for (const double elevation_deg : {25.0, 50.0, 0.0, 75.0, -30.0}) {
    const double el = elevation_deg * std::numbers::pi / 180;
    for (int a = 0; a < 12; ++a) {
      const double az = a * std::numbers::pi / 6;
      const Vector3d eye(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
      views.push_back(-eye);
    }
  }
  views.push_back(-Vector3d::UnitZ());
  return views;
}

// the part at its pose, alone
sim::RenderScene PartOnly(const PlanRequest& request) {
  sim::RenderScene scene;
  sim::RenderMesh part;
  part.mesh = request.part_mesh_P;
  part.X_WM = request.X_WP;
  part.colour = kPartColour;
  scene.meshes.push_back(std::move(part));
  return scene;
}

// the part, the hand and the contacts of a grasp; the skin mesh (empty for links) and the
// hand's framing points go to the out parameters
sim::RenderScene HandAndPart(const PlanRequest& request, const hand::HandModel& hand,
                             const GraspResult& grasp, HandLook look,
                             std::vector<Vector3d>* hand_points_W,
                             const hand::HandModel* second_hand) {
  sim::RenderScene scene = PartOnly(request);
  HandStyle style;
  style.look = look;
  if (!grasp.usable()) {
    style.colour = kRejectedHand;
    style.opacity = kRejectedOpacity;
  }
  sim::RenderScene hand_only;
  sim::TriangleMesh skin = DrawHand(hand_only, hand, grasp.joints, grasp.X_WH(), style);
  if (grasp.pair && second_hand) {
    const sim::TriangleMesh other = DrawHand(hand_only, *second_hand, grasp.pair->second.joints,
                                             grasp.pair->second.X_WH(), style);
    skin.vertices.insert(skin.vertices.end(), other.vertices.begin(), other.vertices.end());
  }
  if (hand_points_W != nullptr)
    *hand_points_W = look == HandLook::kSkin ? skin.vertices : sim::FramingPoints(hand_only);
  for (auto& m : hand_only.meshes) scene.meshes.push_back(std::move(m));
  for (auto& c : hand_only.capsules) scene.capsules.push_back(std::move(c));
  for (auto& r : hand_only.rsses) scene.rsses.push_back(std::move(r));
  const double size = sim::Bounds(request.part_mesh_P).extent().norm();
  const double mu = grasp.quality.mu;
  for (const Contact& c : grasp.contacts) {
    scene.spheres.push_back({c.p_W, 0.004, kContactColour});
    scene.cones.push_back(sim::FrictionCone(c.p_W, c.n_W, mu, std::min(0.02, 0.15 * size)));
  }
  return scene;
}

void AddObstacles(sim::RenderScene& scene, const PlanRequest& request) {
  for (const PlanObstacle& o : request.obstacles) {
    sim::RenderMesh m;
    m.mesh = o.mesh_B;
    m.X_WM = o.X_WB;
    m.colour = kObstacleColour;
    m.opacity = 0.3f;
    m.outline = false;
    scene.meshes.push_back(std::move(m));
  }
}

}  // namespace

sim::RenderScene GraspScene(const PlanRequest& request, const hand::HandModel& hand,
                            const GraspResult& grasp, const hand::HandModel* second_hand,
                            HandLook look) {
  sim::RenderScene scene = HandAndPart(request, hand, grasp, look, nullptr, second_hand);
  AddObstacles(scene, request);
  return scene;
}

bool ContactVisible(const Contact& c, const Vector3d& view_dir_W, const hand::HandModel& hand,
                    const Isometry3d& X_WH, const Eigen::VectorXd& q,
                    const sim::TriangleMesh& occluders_W) {
  const PlacedHand placed(hand, X_WH, q);
  Vector3d lo, hi;
  HandBounds(placed, lo, hi);
  const double length = (hi - lo).norm() + (c.p_W - 0.5 * (lo + hi)).norm();
  const Vector3d e = -view_dir_W.normalized();
  return Visible(c, e, placed, sim::ParallelRays(occluders_W, e), length);
}

GraspView ChooseGraspView(const PlanRequest& request, const hand::HandModel& hand,
                          const GraspResult& grasp, const Vector3d& preferred_W) {
  const PlacedHand placed(hand, grasp.X_WH(), grasp.joints);
  Vector3d lo, hi;
  HandBounds(placed, lo, hi);
  const double reach = (hi - lo).norm();
  // the part's triangles around the hand and the contacts hide what lies behind them
  Vector3d near_lo = lo, near_hi = hi;
  for (const Contact& c : grasp.contacts) {
    near_lo = near_lo.cwiseMin(c.p_W);
    near_hi = near_hi.cwiseMax(c.p_W);
  }
  const sim::TriangleMesh occluders = PartNear(request, near_lo, near_hi, reach);
  std::vector<Vector3d> hand_points;
  for (const hand::PlacedShape& s : placed.shapes) hand_points.push_back(s.X_WS.translation());
  const double breadth = hand.size().breadth_m;

  GraspView best;
  double best_score = -1e300;
  bool first = true;
  for (const Vector3d& d : CandidateViews(preferred_W)) {
    const Vector3d e = -d;
    const sim::ParallelRays rays(occluders, e);
    GraspView view;
    view.direction_W = d;
    std::vector<Vector3d> seen;
    double facing = 0;  // mean cosine between the seen contacts' outward normals and the eye
    for (const Contact& c : grasp.contacts) {
      const double length = reach + (c.p_W - 0.5 * (lo + hi)).norm();
      if (!Visible(c, e, placed, rays, length)) continue;
      seen.push_back(c.p_W);
      facing += -c.n_W.normalized().dot(e);
    }
    if (!seen.empty()) facing /= double(seen.size());
    view.visible_contacts = static_cast<int>(seen.size());
    if (!seen.empty()) {
      Vector3d centre = Vector3d::Zero();
      for (const Vector3d& p : seen) centre += p;
      centre /= double(seen.size());
      double sum = 0;
      for (const Vector3d& p : seen) {
        const Vector3d r = p - centre;
        sum += (r - r.dot(e) * e).squaredNorm();
      }
      view.spread = std::sqrt(sum / double(seen.size()));
    }
    // the hand's links seen past the part, eyes above the horizon, closeness to the preferred
    int links_seen = 0;
    for (const Vector3d& p : hand_points)
      links_seen += !rays.Cast(p).has_value();
    const double score = view.visible_contacts + 0.4 * std::min(view.spread / breadth, 1.0) +
                         0.2 * facing + 0.2 * links_seen / std::max<double>(1, hand_points.size()) +
                         (e.z() < -0.1 ? -0.45 : 0.1 * e.z()) + 0.05 * e.dot(-preferred_W.normalized());
    if (first || score > best_score + 1e-12) {
      best = view;
      best_score = score;
      first = false;
    }
  }
  return best;
}

std::vector<Vector3d> GraspFramingPoints(const PlanRequest& request,
                                         const std::vector<Vector3d>& hand_W,
                                         const GraspResult& grasp, double radius) {
  std::vector<Vector3d> points = hand_W;
  Vector3d lo = Vector3d::Constant(1e300), hi = -lo;
  for (const Vector3d& p : hand_W) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  for (const Contact& c : grasp.contacts) {
    points.push_back(c.p_W);
    lo = lo.cwiseMin(c.p_W);
    hi = hi.cwiseMax(c.p_W);
  }
  lo -= Vector3d::Constant(radius);
  hi += Vector3d::Constant(radius);
  // the part's vertices in the grown box; the box clipped to the part where it goes on
  Vector3d part_lo = Vector3d::Constant(1e300), part_hi = -part_lo;
  bool beyond = false;
  int inside = 0;
  for (const Vector3d& v : request.part_mesh_P.vertices) {
    const Vector3d p = request.X_WP * v;
    part_lo = part_lo.cwiseMin(p);
    part_hi = part_hi.cwiseMax(p);
    if ((p.array() >= lo.array()).all() && (p.array() <= hi.array()).all()) {
      points.push_back(p);
      ++inside;
    } else {
      beyond = true;
    }
  }
  // a coarse part (a few large triangles) has no vertices near the hand to frame
  if (beyond && inside < 8) {
    const Vector3d clo = part_lo.cwiseMax(lo), chi = part_hi.cwiseMin(hi);
    if ((clo.array() <= chi.array()).all()) {
      for (int k = 0; k < 8; ++k)
        points.push_back(Vector3d(k & 1 ? chi.x() : clo.x(), k & 2 ? chi.y() : clo.y(),
                                  k & 4 ? chi.z() : clo.z()));
    }
  }
  return points;
}

namespace {

// white text (each line cut to fit) on a band of `colour` across the top of the image
void Banner(sim::Image& image, const std::string& text, sim::Rgb8 colour) {
  const int scale = image.width() >= 480 ? 2 : 1;
  const int pad = 4 * scale;
  const int room = std::max(4, (image.width() - 2 * pad) / (sim::kFontAdvance * scale));
  std::string fitted, line;
  for (std::size_t i = 0; i <= text.size(); ++i) {
    if (i == text.size() || text[i] == '\n') {
      if (static_cast<int>(line.size()) > room) line = line.substr(0, room - 3) + "...";
      fitted += (fitted.empty() ? "" : "\n") + line;
      line.clear();
    } else {
      line += text[i];
    }
  }
  const int band = sim::TextHeight(fitted, scale) + 2 * pad;
  for (int y = 0; y < std::min(band, image.height()); ++y)
    for (int x = 0; x < image.width(); ++x) image.blend(x, y, colour, 0.8f);
  sim::DrawText(image, pad, pad, fitted, {255, 255, 255}, scale);
}

}  // namespace

void LabelRejected(sim::Image& image, const std::string& reason) {
  const std::string text = "REJECTED: " + reason;
  Banner(image, text, {170, 30, 30});
}

sim::Image RenderGrasp(sim::Renderer& renderer, const PlanRequest& request,
                       const hand::HandModel& hand, const GraspResult& grasp,
                       const Vector3d& approach_W, const GraspPictureOptions& options,
                       const hand::HandModel* second_hand) {
  return RenderGraspMoments(renderer, request, hand, grasp, approach_W, {Isometry3d::Identity()},
                            options, second_hand)
      .front();
}

std::vector<sim::Image> RenderGraspMoments(sim::Renderer& renderer, const PlanRequest& request,
                                           const hand::HandModel& hand, const GraspResult& grasp,
                                           const Vector3d& approach_W,
                                           const std::vector<Isometry3d>& part_motions_W,
                                           const GraspPictureOptions& options,
                                           const hand::HandModel* second_hand) {
  std::vector<Vector3d> hand_W;
  sim::RenderScene scene =
      HandAndPart(request, hand, grasp, options.hand, &hand_W, second_hand);
  const Vector3d fixed = sim::ViewDirection(options.view, approach_W);
  sim::Camera camera;
  if (options.choose_view) {
    const Vector3d direction_W = options.view_direction_W
                                     ? *options.view_direction_W
                                     : ChooseGraspView(request, hand, grasp, fixed).direction_W;
    camera = sim::FramePoints(GraspFramingPoints(request, hand_W, grasp, 0.15 * hand.size().length_m),
                              direction_W, renderer.aspect(), 30.0, 0.06);
  } else {
    camera = sim::FrameScene(scene, options.view, renderer.aspect(), approach_W);
  }
  if (options.obstacles) AddObstacles(scene, request);
  std::vector<sim::Image> images;
  for (const Isometry3d& D_W : part_motions_W) {
    scene.meshes.front().X_WM = D_W * request.X_WP;  // PartOnly's part
    sim::Image image = renderer.Render(scene, camera);
    if (!grasp.usable() && options.label_rejected) LabelRejected(image, grasp.rejection);
    images.push_back(std::move(image));
  }
  return images;
}

namespace {

// "no usable grasp" and the rejection counts (reasons cut at ':'), most frequent first
std::string RejectionSummary(const std::vector<GraspResult>& ranked,
                             std::map<std::string, int> counts) {
  if (counts.empty())
    for (const GraspResult& g : ranked)
      if (!g.usable()) counts[g.rejection.substr(0, g.rejection.find(':'))]++;
  std::vector<std::pair<int, std::string>> order;
  int total = 0;
  for (const auto& [reason, n] : counts) {
    order.emplace_back(-n, reason);
    total += n;
  }
  std::sort(order.begin(), order.end());
  // built with appends: GCC 12 misreports `"literal" + std::string&&` (-Wrestrict)
  std::string text = "no usable grasp: ";
  text.append(std::to_string(total)).append(" samples rejected");
  for (const auto& [n, reason] : order)
    text.append("\n").append(std::to_string(-n)).append(" x ").append(reason);
  return text;
}

// the part and the obstacles, no hand, with the rejection counts written on it
sim::Image NothingUsable(sim::Renderer& renderer, const PlanRequest& request,
                         const std::vector<GraspResult>& ranked, const Vector3d& approach_W,
                         sim::View view, const std::map<std::string, int>& rejections) {
  sim::RenderScene scene = PartOnly(request);
  const sim::Camera camera = sim::FrameScene(scene, view, renderer.aspect(), approach_W);
  AddObstacles(scene, request);
  sim::Image image = renderer.Render(scene, camera);
  Banner(image, RejectionSummary(ranked, rejections), {60, 60, 66});
  return image;
}

}  // namespace

std::vector<std::string> WriteGraspSnapshots(const std::string& dir, const PlanRequest& request,
                                             const hand::HandModel& hand,
                                             const std::vector<GraspResult>& ranked,
                                             const Vector3d& approach_W,
                                             const SnapshotSettings& settings,
                                             const hand::HandModel* second_hand) {
  std::vector<std::string> written;
  if (ranked.empty()) return written;
  sim::Renderer renderer(settings.width, settings.height, settings.supersample);
  // the best grasp of each of the first `top` groups; without usable grasps, the first ones
  // when asked for, else a picture of why there is none
  std::vector<int> shown = GroupLeaders(ranked, settings.top);
  if (shown.empty() && !settings.rejected) {
    const std::string path = (std::filesystem::path(dir) / "contact_sheet.png").string();
    sim::WritePng(NothingUsable(renderer, request, ranked, approach_W, settings.picture.view,
                               settings.rejections), path);
    written.push_back(path);
    return written;
  }
  if (shown.empty())
    for (int i = 0; i < std::min<int>(settings.top, static_cast<int>(ranked.size())); ++i)
      shown.push_back(i);
  const int n = static_cast<int>(shown.size());
  std::vector<sim::Image> images;
  std::vector<std::string> captions;
  for (int i = 0; i < n; ++i) {
    const GraspResult& g = ranked[shown[i]];
    images.push_back(
        RenderGrasp(renderer, request, hand, g, approach_W, settings.picture, second_hand));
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
    if (g.shake) second += "\nshake: " + ShakeShortVerdict(*g.shake);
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
