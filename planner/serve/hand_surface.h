#pragma once
// Internal to planner/serve: the hand's surface as one triangle mesh for the page.

#include <Eigen/Geometry>

#include "hand/hand_model.h"
#include "sim/triangle_mesh.h"

namespace graspsim::serve {

/// What the page draws of a hand: its link shapes (capsules, slabs: the shapes collision uses,
/// cheap) or its smooth skin (hand::HandSkin, as the pictures draw it, on a coarser grid).
enum class HandLook { kLinks, kSkin };

/// The grid of the page's skin (m): coarser than the pictures' 1.5 mm (README "serve" gives the
/// triangle counts and costs measured).
inline constexpr double kPageSkinCellM = 0.003;

/// The surface of `hand` at joint angles q with its palm at X_FH (any frame F), as one mesh in
/// F. Throws InputError if q.size() != hand.num_dofs().
sim::TriangleMesh HandSurface(const hand::HandModel& hand, const Eigen::VectorXd& q,
                              const Eigen::Isometry3d& X_FH, HandLook look = HandLook::kLinks);

}  // namespace graspsim::serve
