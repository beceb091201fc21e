#pragma once
// Private to sim/: the check every pose entering a Bullet world goes through.

#include <Eigen/Geometry>
#include <cmath>
#include <sstream>

#include "sim/error.h"

namespace graspsim::sim {

/// Throws InputError "<what> should be a finite rotation and translation (...)" unless X is a
/// finite rigid transform (rotation error <= 1e-6, no reflection).
inline void CheckPose(const Eigen::Isometry3d& X, const char* what) {
  const bool finite = X.matrix().allFinite();
  const double orthonormality =
      finite ? (X.linear().transpose() * X.linear() - Eigen::Matrix3d::Identity()).norm()
             : INFINITY;
  if (!finite || orthonormality > 1e-6 || X.linear().determinant() < 0) {
    std::ostringstream s;
    s << what << " should be a finite rotation and translation (was a matrix with rotation error "
      << orthonormality << ")";
    throw InputError(s.str());
  }
}

}  // namespace graspsim::sim
