#pragma once
// A contact between a hand link and the part, as plain values in the world frame W.

#include <Eigen/Core>
#include <string>

namespace graspsim::planner {

/// One point contact with friction on the part surface.
struct Contact {
  Eigen::Vector3d p_W{Eigen::Vector3d::Zero()};  ///< contact point on the part surface (m, W)
  /// Inward unit normal of the part surface at p_W (W): the direction of the normal force the
  /// finger exerts on the part.
  Eigen::Vector3d n_W{Eigen::Vector3d::UnitZ()};
  std::string link;  ///< name of the hand link that touches (empty when unknown)
};

}  // namespace graspsim::planner
