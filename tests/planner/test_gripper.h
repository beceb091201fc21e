#pragma once
// A two-finger parallel gripper for planner tests, where answers are known by hand.

#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "hand/hand_model.h"

namespace graspsim::planner::testing {

inline Eigen::Isometry3d TranslationOf(const Eigen::Vector3d& p) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = p;
  return X;
}

/// A parallel gripper in the palm frame H: palm plate in the xy plane, two fingers (proximal and
/// distal capsules) rising along +z from x = +-3 cm and flexing towards each other in the xz
/// plane. Approach = +z of H; the GCP sits 4 cm in front of the palm.
inline hand::HandModel Gripper() {
  using Eigen::Isometry3d;
  using Eigen::Vector3d;
  std::vector<hand::Link> links;
  std::vector<hand::Dof> dofs;
  hand::Link palm;
  palm.name = "palm";
  palm.finger = "palm";
  palm.shapes.push_back({sim::Rss(0.005, 0.035, 0.012), Isometry3d::Identity()});
  links.push_back(palm);
  for (int side = 0; side < 2; ++side) {
    const std::string finger = side == 0 ? "left" : "right";
    const double x = side == 0 ? -0.03 : 0.03;
    // flexion about -y for the right finger and +y for the left one turns each tip inward
    const Vector3d axis = side == 0 ? Vector3d(Vector3d::UnitY()) : Vector3d(-Vector3d::UnitY());
    for (int k = 0; k < 2; ++k) {
      hand::Dof d;
      d.name = finger + (k == 0 ? "_mcp" : "_pip");
      d.joint = d.name;
      d.finger = finger;
      d.parent_link = k == 0 ? 0 : static_cast<int>(links.size()) - 1;
      d.child_link = static_cast<int>(links.size());
      d.X_LJ = TranslationOf(k == 0 ? Vector3d(x, 0, 0.006) : Vector3d(0, 0, 0.04));
      d.axis_J = axis;
      d.lower = -0.5;
      d.upper = 1.6;
      hand::Link l;
      l.name = finger + (k == 0 ? "_proximal" : "_distal");
      l.finger = finger;
      l.parent_dof = static_cast<int>(dofs.size());
      l.parent_link = d.parent_link;
      l.joint = d.joint;
      const double half = k == 0 ? 0.02 : 0.015;
      l.shapes.push_back({sim::Capsule(k == 0 ? 0.006 : 0.005, half - 0.004),
                          TranslationOf(Vector3d(0, 0, half))});
      dofs.push_back(d);
      links.push_back(l);
    }
  }
  hand::Grip grip;
  grip.name = "Pinch";
  grip.q_open = Eigen::VectorXd::Constant(4, -0.3);
  grip.q_closed = Eigen::VectorXd::Constant(4, 1.2);
  grip.X_HG = Isometry3d::Identity();
  grip.X_HG.linear() = Eigen::AngleAxisd(M_PI / 4, Vector3d::UnitX()).toRotationMatrix();
  grip.X_HG.translation() = Vector3d(0, 0, 0.04);
  grip.finger_order = {"left", "right"};
  return hand::HandModel("gripper", hand::Side::kRight, hand::HandSize{}, links, dofs, {grip}, {});
}

}  // namespace graspsim::planner::testing
