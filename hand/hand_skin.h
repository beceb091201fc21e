#pragma once
// A smooth skin over a hand's link shapes, for pictures only (collision stays on the capsules
// and slabs): the smooth union of the links' signed distance fields, meshed by marching
// tetrahedra. Neighbouring bones (parent and child, the palm's metacarpals) blend into each other
// with rounded knuckles and webs; other links (a fingertip pressed on the palm, two fingers side
// by side) meet without a fillet, so fingers stay apart.

#include <Eigen/Geometry>
#include <vector>

#include "hand/hand_model.h"
#include "sim/triangle_mesh.h"

namespace graspsim::hand {

/// How the skin is built (metres, for any hand size).
struct SkinParams {
  double cell_m = 0.0015;    ///< grid spacing of the marching tetrahedra, > 0
  double blend_m = 0.006;    ///< smooth-min radius where neighbouring bones meet, >= 0
  double offset_m = 0.0004;  ///< the skin lies this far outside the link shapes, >= 0 (it must
                             ///< exceed the meshing error, about cell^2 / link radius, for the
                             ///< skin to enclose every shape)
};

/// The skin of `hand` at joint angles q (rad, used as given) with the palm at X_WH, in world
/// coordinates: a closed, consistently wound (outward) triangle mesh enclosing every link shape.
/// Throws InputError if q.size() != hand.num_dofs() or a parameter is out of range.
sim::TriangleMesh HandSkin(const HandModel& hand, const Eigen::Isometry3d& X_WH,
                           const Eigen::VectorXd& q, const SkinParams& params = {});

/// The link (index into hand.links()) whose shapes are nearest to each world point, for the hand
/// at X_WH and q: which bone a skin vertex covers (colouring nails, palm and back).
std::vector<int> NearestLinks(const HandModel& hand, const Eigen::Isometry3d& X_WH,
                              const Eigen::VectorXd& q, const std::vector<Eigen::Vector3d>& p_W);

/// Signed distance (m) from world point p_W to a link shape placed at X_WS: negative inside.
double ShapeSignedDistance(const sim::ConvexShape& shape, const Eigen::Isometry3d& X_WS,
                           const Eigen::Vector3d& p_W);

}  // namespace graspsim::hand
