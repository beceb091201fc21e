#pragma once
// Internal to planner/serve: the hand's surface as one triangle mesh for the page.

#include <Eigen/Geometry>

#include "hand/hand_model.h"
#include "sim/triangle_mesh.h"

namespace graspsim::serve {

/// The surface of `hand` at joint angles q with its palm at X_FH (any frame F), as one mesh in
/// F: today its link shapes (capsules, slabs) tessellated, the shapes collision uses. Throws
/// InputError if q.size() != hand.num_dofs().
sim::TriangleMesh HandSurface(const hand::HandModel& hand, const Eigen::VectorXd& q,
                              const Eigen::Isometry3d& X_FH);

}  // namespace graspsim::serve
