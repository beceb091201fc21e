#pragma once
// Pictures of grasps: the part, the obstacles see-through, the hand (its skin, or its links),
// the contact points and their friction cones, from a view chosen per grasp so that the contacts
// show; snapshots of the best grasps and a contact sheet of them.

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "hand/hand_model.h"
#include "planner/plan_request.h"
#include "planner/render/hand_render.h"
#include "planner/results.h"
#include "sim/image.h"
#include "sim/renderer.h"

namespace graspsim::planner {

/// How a grasp picture looks.
struct GraspPictureOptions {
  HandLook hand = HandLook::kSkin;
  /// true: the direction ChooseGraspView picks, the camera framed on the hand and the part near
  /// it (GraspFramingPoints); false: the fixed `view`, framing the whole part and the hand.
  bool choose_view = true;
  sim::View view = sim::View::kIso;  ///< the fixed view, and the one preferred among equals
  /// A rejected grasp's picture says so with its reason in a red band across the top.
  bool label_rejected = true;
  /// With choose_view: look along this unit direction instead of the one ChooseGraspView picks
  /// (framed the same way). Unset: ChooseGraspView's.
  std::optional<Eigen::Vector3d> view_direction_W;
  /// false: leave the obstacles out (the shake test holds the part in free space).
  bool obstacles = true;
};

/// The scene of one grasp: part at its pose, obstacles see-through, the hand in the grasp's
/// pose and joint angles, a sphere at each contact and its friction cone (half angle atan mu),
/// both shown over the skin (only the part and obstacles hide them). A rejected grasp's hand
/// is drawn in a see-through red. A two-hand grasp (grasp.pair) shows second_hand too when it
/// is given.
sim::RenderScene GraspScene(const PlanRequest& request, const hand::HandModel& hand,
                            const GraspResult& grasp, const hand::HandModel* second_hand = nullptr,
                            HandLook look = HandLook::kSkin);

/// Where a grasp's contacts show from: a view direction and what it sees.
struct GraspView {
  Eigen::Vector3d direction_W = -Eigen::Vector3d::UnitZ();  ///< the camera looks along it (unit)
  int visible_contacts = 0;  ///< contacts ContactVisible from it
  double spread = 0;         ///< RMS distance of those contacts from their centroid across it (m)
};

/// Contact c seen by a camera looking along the unit view_dir_W: its outward normal (-n_W) turns
/// towards the eye (by more than 6 degrees from edge-on), no link shape of the hand at
/// (X_WH, q) lies on the ray to the eye, and no triangle of `occluders_W` (world) does.
bool ContactVisible(const Contact& c, const Eigen::Vector3d& view_dir_W,
                    const hand::HandModel& hand, const Eigen::Isometry3d& X_WH,
                    const Eigen::VectorXd& q, const sim::TriangleMesh& occluders_W);

/// The view of a grasp that sees the most of its contacts (ContactVisible, the part's triangles
/// near the hand as occluders), then spreads them the widest across the image, with a little
/// weight for facing them squarely, for seeing the hand's links past the part, for eyes above
/// the horizon and for `preferred_W` (a view direction: ties go to it). Candidates: preferred_W, then eyes at 12
/// azimuths and elevations -30, 0, 25, 50 and 75 degrees, then straight down; deterministic.
GraspView ChooseGraspView(const PlanRequest& request, const hand::HandModel& hand,
                          const GraspResult& grasp, const Eigen::Vector3d& preferred_W);

/// Points a chosen-view picture frames: the hand's points, the contacts, and the part inside the
/// hand's bounds grown by `radius` (m): its vertices there and, when fewer than 8 are there and
/// the part goes on beyond, the corners of its bounds clipped to that box, so a 2 m part does
/// not make the hand a speck.
std::vector<Eigen::Vector3d> GraspFramingPoints(const PlanRequest& request,
                                                const std::vector<Eigen::Vector3d>& hand_W,
                                                const GraspResult& grasp, double radius);

/// Renders one grasp as `options` say; approach_W is the approach direction (kApproach views).
/// A two-hand grasp shows second_hand when given (the view's hand occlusion tests the first).
sim::Image RenderGrasp(sim::Renderer& renderer, const PlanRequest& request,
                       const hand::HandModel& hand, const GraspResult& grasp,
                       const Eigen::Vector3d& approach_W, const GraspPictureOptions& options = {},
                       const hand::HandModel* second_hand = nullptr);

/// RenderGrasp once per part motion D_W (the part's points at D_W * p_W: moments of the shake
/// test, ShakeMoment::D_W), the hand, the contacts and the camera as at the grasp: the scene is
/// built once.
std::vector<sim::Image> RenderGraspMoments(sim::Renderer& renderer, const PlanRequest& request,
                                           const hand::HandModel& hand, const GraspResult& grasp,
                                           const Eigen::Vector3d& approach_W,
                                           const std::vector<Eigen::Isometry3d>& part_motions_W,
                                           const GraspPictureOptions& options = {},
                                           const hand::HandModel* second_hand = nullptr);

/// Writes "REJECTED: <reason>" in a red band across the top of the image (cut to fit).
void LabelRejected(sim::Image& image, const std::string& reason);

struct SnapshotSettings {
  int top = 10;            ///< how many of the ranked grasps
  int width = 800, height = 600, supersample = 2;
  int columns = 5;         ///< of the contact sheet
  GraspPictureOptions picture;
  /// Without usable grasps: false draws no hand, only the part with what was rejected and why;
  /// true draws the first `top` rejected grasps, each labelled with its reason.
  bool rejected = false;
  /// The plan's rejected samples per reason (PlanSummary::rejections) for that picture; empty:
  /// counted from the ranked list (which may keep only a few examples per reason).
  std::map<std::string, int> rejections;
};

/// Writes grasp_<k>_id<id>.png for the best grasp of each of the first `top` groups of the
/// ranked and grouped list (planner/grouping.h) and contact_sheet.png with captions (k, id,
/// epsilon, contacts or reason, group size, natural score, the shake verdict's short form when
/// shaken) into `dir`; returns the paths
/// written. Without usable grasps: the first `top` grasps labelled as rejected when
/// settings.rejected, else only contact_sheet.png showing the part and the rejection counts.
/// Nothing is written for an empty list. Throws InputError if a file cannot be written.
/// Two-hand grasps show second_hand when given.
std::vector<std::string> WriteGraspSnapshots(const std::string& dir, const PlanRequest& request,
                                             const hand::HandModel& hand,
                                             const std::vector<GraspResult>& ranked,
                                             const Eigen::Vector3d& approach_W,
                                             const SnapshotSettings& settings,
                                             const hand::HandModel* second_hand = nullptr);

}  // namespace graspsim::planner
