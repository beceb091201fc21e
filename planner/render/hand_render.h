#pragma once
// Drawing a hand: its link shapes (capsules, RSS) at forward-kinematics poses, the Grasp Center
// Point as a small frame and the grip's approach arrow, and pictures of a hand's grips.

#include <Eigen/Geometry>
#include <optional>
#include <string>
#include <vector>

#include "hand/hand_model.h"
#include "hand/hand_skin.h"
#include "sim/image.h"
#include "sim/renderer.h"

namespace graspsim::planner {

/// Adds every shape of every link of `hand` at configuration q (used as given) with the palm at
/// X_WP. Throws InputError if q.size() != hand.num_dofs().
void AddHandToScene(sim::RenderScene& scene, const hand::HandModel& hand, const Eigen::VectorXd& q,
                    const Eigen::Isometry3d& X_WP, const sim::Colour& colour = sim::kSkinColour,
                    float opacity = 1.0f);

/// How pictures draw a hand: its smooth skin (hand::HandSkin, for people) or its collision
/// shapes (capsules and slabs, what the planner tests).
enum class HandLook { kSkin, kLinks };

/// "skin" or "links"; throws InputError naming them.
HandLook ParseHandLook(const std::string& name);

/// Vertex colours of a skin mesh (world frame) of the hand at q with the palm at X_WH: the palm
/// side of every bone lighter and pinker than the back, a nail on the back of every fingertip.
std::vector<sim::Colour> SkinColours(const hand::HandModel& hand, const Eigen::Isometry3d& X_WH,
                                     const Eigen::VectorXd& q, const sim::TriangleMesh& skin_W);

/// How DrawHand draws a hand.
struct HandStyle {
  HandLook look = HandLook::kSkin;
  float opacity = 1.0f;                ///< in (0, 1]
  std::optional<sim::Colour> colour;   ///< one colour instead of skin tones (links: kSkinColour)
  /// Skin only: contact spheres and friction cones show over the skin (hidden only by the
  /// part and other meshes), so that contacts under the fingers stay visible.
  bool markers_over = true;
  hand::SkinParams skin;
};

/// Adds the hand at q (used as given) with the palm at X_WH: its skin or its link shapes. Returns
/// the skin mesh (world frame; empty for kLinks). Throws InputError if q.size() != num_dofs().
sim::TriangleMesh DrawHand(sim::RenderScene& scene, const hand::HandModel& hand,
                           const Eigen::VectorXd& q, const Eigen::Isometry3d& X_WH,
                           const HandStyle& style = {});

/// Adds the GCP frame X_WG as a small sphere with short x (red), y (green), z (blue) axes of
/// length `size` (m, > 0), and the approach arrow (y + z)/sqrt(2) of length 3 `size` with its
/// tail at the GCP (the hand moves along it).
void AddGcpToScene(sim::RenderScene& scene, const Eigen::Isometry3d& X_WG, double size);

/// Palm pose of the grip pictures: the fingers (palm y) point up (world +z), the palm (palm z)
/// faces world -y, and the radial side (palm x of a right hand) is world +x.
Eigen::Isometry3d GripPicturePalmPose();

/// Where the grip pictures look from, in the palm's terms: kRadial from the thumb side, in front
/// of the palm and a little above the fingertips (thumb and index in front: the default);
/// kPalmar facing the palm; kUlnar from the little-finger side; kDorsal at the back of the hand;
/// kDistal from beyond the fingertips.
enum class GripView { kRadial, kPalmar, kUlnar, kDorsal, kDistal };

/// "radial", "palmar", "ulnar", "dorsal" or "distal"; throws InputError naming them.
GripView ParseGripView(const std::string& name);

/// Direction the grip pictures look along (world, unit) for a hand side at GripPicturePalmPose.
Eigen::Vector3d GripPictureViewDirection(hand::Side side, GripView view = GripView::kRadial);

/// Which configuration of a grip to draw.
enum class GripState { kOpen, kClosed };

/// The hand (skin or links) in the grip's open or closed configuration at GripPicturePalmPose,
/// with its GCP frame (marker size 12% of the hand breadth) and approach arrow.
sim::RenderScene GripScene(const hand::HandModel& hand, const hand::Grip& grip, GripState state,
                           HandLook look = HandLook::kSkin);

/// Camera framing everything in `scene` from GripPictureViewDirection(side).
sim::Camera GripCamera(const sim::RenderScene& scene, hand::Side side, double aspect,
                       GripView view = GripView::kRadial);

/// GripScene drawn from GripCamera.
sim::Image RenderGrip(sim::Renderer& renderer, const hand::HandModel& hand, const hand::Grip& grip,
                      GripState state, GripView view = GripView::kRadial,
                      HandLook look = HandLook::kSkin);

/// Writes <dir>/<grip>_<state>.png for every grip and state asked for (grip names in lower case,
/// spaces as '_', e.g. tip_pinch_closed.png) and one contact sheet per state,
/// grips_closed.png / grips_open.png (3 columns, grip names as captions), creating dir if
/// needed. Returns the paths written. Throws InputError naming the path if dir cannot be created
/// or a file cannot be written, and if `states` is empty.
std::vector<std::string> WriteGripPictures(const std::string& dir, const hand::HandModel& hand,
                                           const std::vector<GripState>& states, int width,
                                           int height, int supersample = 3,
                                           GripView view = GripView::kRadial,
                                           HandLook look = HandLook::kSkin);

/// "tip_pinch" for "Tip Pinch": lower case, runs of other characters as one '_'.
std::string GripFileStem(const std::string& grip_name);

}  // namespace graspsim::planner
