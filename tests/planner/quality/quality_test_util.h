#pragma once
// Grasps with known answers for the quality tests.

#include <Eigen/Core>
#include <vector>

#include "planner/quality/contact.h"

namespace graspsim::planner::testing {

/// Contacts at the centres of the six faces of the cube [-a, a]^3 + centre, inward normals.
inline std::vector<Contact> CubeFaceCentreContacts(double a,
                                                   const Eigen::Vector3d& centre = {0, 0, 0}) {
  std::vector<Contact> contacts;
  for (int axis = 0; axis < 3; ++axis) {
    for (double sign : {1.0, -1.0}) {
      Contact c;
      c.p_W = centre + sign * a * Eigen::Vector3d::Unit(axis);
      c.n_W = -sign * Eigen::Vector3d::Unit(axis);
      contacts.push_back(c);
    }
  }
  return contacts;
}

}  // namespace graspsim::planner::testing
