#pragma once
// Checks of closed meshes against the hand's link shapes, shared by the skin tests.

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>
#include <variant>
#include <vector>

#include "hand/hand_model.h"
#include "hand/kinematics.h"
#include "sim/shape_tessellation.h"
#include "sim/triangle_mesh.h"

namespace graspsim::hand::testing {

using Eigen::Isometry3d;
using Eigen::Vector3d;

// Generalised winding number of a closed mesh about p (1 inside, 0 outside), by the solid
// angles of its triangles (Van Oosterom and Strackee 1983).
inline double WindingNumber(const sim::TriangleMesh& m, const Vector3d& p) {
  double total = 0;
  for (const Eigen::Vector3i& t : m.triangles) {
    const Vector3d a = m.vertices[t[0]] - p, b = m.vertices[t[1]] - p, c = m.vertices[t[2]] - p;
    const double la = a.norm(), lb = b.norm(), lc = c.norm();
    const double num = a.dot(b.cross(c));
    const double den = la * lb * lc + a.dot(b) * lc + b.dot(c) * la + c.dot(a) * lb;
    total += 2 * std::atan2(num, den);
  }
  return total / (4 * std::numbers::pi);
}

inline double SignedVolume(const sim::TriangleMesh& m) {
  double v = 0;
  for (const auto& t : m.triangles)
    v += m.vertices[t[0]].dot(m.vertices[t[1]].cross(m.vertices[t[2]])) / 6;
  return v;
}

// points on the surface of every link shape (tessellation vertices lie exactly on it) and the
// shapes' centres, world frame
inline std::vector<Vector3d> ShapeSurfacePoints(const HandModel& hand, const Isometry3d& X_WH,
                                         const Eigen::VectorXd& q) {
  std::vector<Vector3d> points;
  for (const PlacedShape& s : ShapePoses(hand, LinkPoses(hand, X_WH, q))) {
    const sim::ConvexShape& shape = hand.links()[s.link].shapes[s.shape].shape;
    const sim::TriangleMesh surface = std::holds_alternative<sim::Capsule>(shape)
                                          ? sim::TessellateCapsule(std::get<sim::Capsule>(shape), 8)
                                          : sim::TessellateRss(std::get<sim::Rss>(shape), 8);
    for (const Vector3d& v : surface.vertices) points.push_back(s.X_WS * v);
    points.push_back(s.X_WS.translation());
  }
  return points;
}

inline Isometry3d SomePalmPose() {
  Isometry3d X_WH = Isometry3d::Identity();
  X_WH.linear() = Eigen::AngleAxisd(0.7, Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  X_WH.translation() = Vector3d(0.3, -0.2, 0.5);
  return X_WH;
}

}  // namespace graspsim::hand::testing
