#include "planner/render/shake_strip.h"

#include <cstdio>
#include <filesystem>
#include <numbers>

#include "sim/contact_sheet.h"
#include "sim/error.h"

namespace graspsim::planner {
namespace {

double Degrees(double rad) { return rad * 180 / std::numbers::pi; }

// A strip turns its camera square to the part's slip when the slip is at least this (m); the
// direction of a smaller one says nothing.
constexpr double kStripSlipShown = 1e-4;

}  // namespace

std::string ShakeStripName(int rank, int id) {
  char name[64];
  std::snprintf(name, sizeof name, "shake_%02d_id%d.png", rank, id);
  return name;
}

std::string ShakeShortVerdict(const ShakeOutcome& o) {
  char text[96];
  if (o.passed || !o.time_to_fall_s) {
    std::snprintf(text, sizeof text, "held, %.1f mm %.1f deg", o.slip_m * 1e3,
                  Degrees(o.slip_angle_rad));
    return text;
  }
  // the verdict's first word says how: "ejected", "slipped" or "rotated"
  const std::string how = o.verdict.substr(0, o.verdict.find(' '));
  std::snprintf(text, sizeof text, "%s in %s at %.3f s", how.empty() ? "fell" : how.c_str(),
                o.failed_phase.c_str(), *o.time_to_fall_s);
  return text;
}

std::string ShakeMomentCaption(const ShakeMoment& m) {
  char text[160];
  std::snprintf(text, sizeof text, "%s  %.3f s  trial %s\nslip %.1f mm  %.1f deg", m.label.c_str(),
                m.t_s, m.phase.c_str(), m.slip_m * 1e3, Degrees(m.slip_angle_rad));
  return text;
}

Eigen::Vector3d ShakeStripViewDirection(const PlanRequest& request, const hand::HandModel& hand,
                                        const GraspResult& grasp,
                                        const Eigen::Vector3d& approach_W,
                                        const GraspPictureOptions& options) {
  const Eigen::Vector3d chosen =
      ChooseGraspView(request, hand, grasp, sim::ViewDirection(options.view, approach_W))
          .direction_W;
  if (!grasp.shake) return chosen;
  const Eigen::Vector3d p_WC = request.X_WP * request.p_PCm;
  Eigen::Vector3d d_W = Eigen::Vector3d::Zero();  // the largest displacement of the centre
  for (const ShakeMoment& m : grasp.shake->strip_frames) {
    const Eigen::Vector3d d = m.D_W * p_WC - p_WC;
    if (d.norm() > d_W.norm()) d_W = d;
  }
  if (d_W.norm() < kStripSlipShown) return chosen;
  // square to the slip and, where it can be, to the approach too: from the side of the hand,
  // which then does not stand between the eye and the part
  const Eigen::Vector3d e = d_W.normalized();
  Eigen::Vector3d v = e.cross(approach_W.normalized());
  if (v.norm() < 0.2) v = chosen - chosen.dot(e) * e;  // slipping along the approach
  if (v.norm() < 1e-3) v = e.unitOrthogonal();
  v.normalize();
  return v.dot(chosen) < 0 ? Eigen::Vector3d(-v) : v;
}

sim::Image RenderShakeStrip(sim::Renderer& renderer, const PlanRequest& request,
                            const hand::HandModel& hand, const GraspResult& grasp,
                            const Eigen::Vector3d& approach_W, const GraspPictureOptions& options,
                            const hand::HandModel* second_hand) {
  if (!grasp.shake || grasp.shake->strip_frames.empty())
    throw InputError("shake strip: grasp " + std::to_string(grasp.id) +
                     " has no recorded shake moments (shake it with ShakeParams::record_strip)");
  GraspPictureOptions look = options;
  look.obstacles = false;  // the test holds the part in free space
  if (options.choose_view)
    look.view_direction_W = ShakeStripViewDirection(request, hand, grasp, approach_W, options);
  std::vector<Eigen::Isometry3d> motions;
  std::vector<std::string> captions;
  for (const ShakeMoment& m : grasp.shake->strip_frames) {
    motions.push_back(m.D_W);
    captions.push_back(ShakeMomentCaption(m));
  }
  const std::vector<sim::Image> pictures =
      RenderGraspMoments(renderer, request, hand, grasp, approach_W, motions, look, second_hand);
  return sim::ContactSheet(pictures, captions, static_cast<int>(pictures.size()));
}

std::vector<std::string> WriteShakeStrips(const std::string& dir, const PlanRequest& request,
                                          const hand::HandModel& hand,
                                          std::vector<GraspResult>& grasps,
                                          const std::vector<int>& shaken,
                                          const Eigen::Vector3d& approach_W,
                                          const ShakeStripSettings& settings,
                                          const hand::HandModel* second_hand) {
  std::vector<std::string> written;
  sim::Renderer renderer(settings.width, settings.height, settings.supersample);
  for (int i : shaken) {
    GraspResult& g = grasps[i];
    if (!g.shake || g.shake->strip_frames.empty()) continue;
    const std::string name = ShakeStripName(i + 1, g.id);
    const std::string path = (std::filesystem::path(dir) / name).string();
    sim::WritePng(RenderShakeStrip(renderer, request, hand, g, approach_W, settings.picture,
                                   second_hand),
                  path);
    g.shake->strip = name;
    written.push_back(path);
  }
  return written;
}

}  // namespace graspsim::planner
