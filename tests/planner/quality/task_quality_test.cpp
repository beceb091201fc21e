// Tests of the task-oriented qualities in planner/quality/task_quality.h.

#include "planner/quality/task_quality.h"

#include <gtest/gtest.h>

#include <cmath>

#include "sim/error.h"

namespace graspsim::planner {
namespace {

using Eigen::Isometry3d;
using Eigen::Vector3d;

// Two square pads squeezing a box along x: four point contacts at the corners (+-a, +-h, +-h)
// of each pad, inward normals -+x; centre of mass and torque origin at the box centre.
std::vector<Contact> TwoPads(double a, double h) {
  std::vector<Contact> out;
  for (int side : {-1, 1})
    for (int iy : {-1, 1})
      for (int iz : {-1, 1}) {
        Contact c;
        c.p_W = Vector3d(side * a, iy * h, iz * h);
        c.n_W = Vector3d(-side, 0, 0);
        c.link = side < 0 ? "left_pad" : "right_pad";
        out.push_back(c);
      }
  return out;
}

QualityParams PadParams(double mu) {
  QualityParams p;
  p.mu = mu;
  p.edges = 4;  // edges along +-y and +-z: the pyramid reaches mu along z exactly
  p.torque_scale = 0.05;
  return p;
}

Isometry3d RotationY(double angle) {
  Isometry3d X = Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(angle, Vector3d::UnitY()).toRotationMatrix();
  return X;
}

// Hand calculation. Every edge wrench has x force -side (the normal) and a tangential part of
// at most mu along z; by the symmetry of the corners the mean of the eight contacts' edges along
// a direction has zero torque. So the forces the hull reaches with zero torque are the rectangle
// x in [-1, 1] (all the normal force on one pad), z in [-mu, mu] (friction): a weight across the
// squeeze axis is held up to mu per newton, one along it up to 1, and one at angle theta from the
// axis up to min(1 / sin theta, mu / cos theta) with theta measured from the z axis.
TEST(TaskQuality, OfTwoPadsSqueezingABoxIsMuAcrossTheSqueezeAndOneAlongIt) {
  const double mu = 0.5;
  const std::vector<Contact> pads = TwoPads(0.03, 0.01);
  const QualityParams params = PadParams(mu);
  TaskLoads across;
  across.gravity_W = {Vector3d(0, 0, -1)};
  EXPECT_NEAR(*EvaluateTaskQuality(pads, params, Vector3d::Zero(), across).gravity_load, mu, 1e-9);
  TaskLoads along;
  along.gravity_W = {Vector3d(-1, 0, 0)};
  EXPECT_NEAR(*EvaluateTaskQuality(pads, params, Vector3d::Zero(), along).gravity_load, 1.0, 1e-9);
}

// The hand picks the part up squeezing it vertically (the pads' axis turned onto z): the bottom
// pad carries the weight, load 1. The path then turns the part by 90 degrees about y in steps of
// 15 degrees, so at turn phi the weight pulls at phi from the squeeze axis and the load is
// min(1 / cos phi, mu / sin phi): 1.035, 1, 0.707 (= mu sqrt 2), 0.577, 0.518, 0.5 (= mu). The
// minimum over the whole path is mu at the last pose; over the first half, mu sqrt 2 at 45 deg.
TEST(TaskQuality, OfAPathTurningTheSqueezedBoxByNinetyDegreesIsItsWorstPose) {
  const double mu = 0.5;
  std::vector<Contact> pads = TwoPads(0.03, 0.01);
  const Eigen::Matrix3d R_vertical = RotationY(M_PI / 2).linear();
  for (Contact& c : pads) {
    c.p_W = R_vertical * c.p_W;
    c.n_W = R_vertical * c.n_W;
  }
  const QualityParams params = PadParams(mu);
  std::vector<Isometry3d> path;
  for (int k = 0; k <= 6; ++k) path.push_back(RotationY(k * M_PI / 12));
  TaskLoads loads;
  loads.gravity_W = GravityAlongPath(Isometry3d::Identity(), path, Vector3d(0, 0, -9.81));
  ASSERT_EQ(loads.gravity_W.size(), 7u);
  EXPECT_TRUE(loads.gravity_W.front().isApprox(Vector3d(0, 0, -1), 1e-12));
  EXPECT_NEAR(std::abs(loads.gravity_W.back().x()), 1.0, 1e-12);
  EXPECT_NEAR(loads.gravity_W.back().z(), 0.0, 1e-12);
  TaskLoads start = loads;
  start.gravity_W.resize(1);
  EXPECT_NEAR(*EvaluateTaskQuality(pads, params, Vector3d::Zero(), start).gravity_load, 1.0, 1e-9);
  const TaskQuality full = EvaluateTaskQuality(pads, params, Vector3d::Zero(), loads);
  EXPECT_NEAR(*full.gravity_load, mu, 1e-9);
  EXPECT_EQ(full.worst_pose, 6);
  loads.gravity_W.resize(4);  // poses at 0, 15, 30, 45 degrees of the turn
  const TaskQuality half = EvaluateTaskQuality(pads, params, Vector3d::Zero(), loads);
  EXPECT_NEAR(*half.gravity_load, mu * std::sqrt(2.0), 1e-9);
  EXPECT_EQ(half.worst_pose, 3);
}

// An insertion force pushing the part along the squeeze axis is resisted by one pad's normal
// force: 1 N per newton, so a 2 N push scales by 0.5. A torque about the squeeze axis only by
// friction: an edge at corner (y, z) gives tau_x = y f_z - z f_y, at most mu h per newton
// (|y| = |z| = h), reached with zero net force and no other torque by pairing opposite corners;
// so a 1 N m twist scales by mu h. The set of both scales by the smaller.
TEST(TaskQuality, ScalesATaskWrenchSetToItsWorstMember) {
  const double mu = 0.5, h = 0.01;
  const std::vector<Contact> pads = TwoPads(0.03, h);
  const QualityParams params = PadParams(mu);
  TaskLoads push;
  push.wrenches = {{Vector3d(2, 0, 0), Vector3d::Zero()}};
  EXPECT_NEAR(*EvaluateTaskQuality(pads, params, Vector3d::Zero(), push).wrench_scale, 0.5, 1e-9);
  TaskLoads twist;
  twist.wrenches = {{Vector3d::Zero(), Vector3d(1, 0, 0)}};
  EXPECT_NEAR(*EvaluateTaskQuality(pads, params, Vector3d::Zero(), twist).wrench_scale, mu * h,
              1e-12);
  TaskLoads both = push;
  both.wrenches.push_back(twist.wrenches[0]);
  EXPECT_NEAR(*EvaluateTaskQuality(pads, params, Vector3d::Zero(), both).wrench_scale, mu * h,
              1e-12);
  EXPECT_FALSE(EvaluateTaskQuality(pads, params, Vector3d::Zero(), both).gravity_load);
}

TEST(TaskQuality, IsZeroWithoutForceClosure) {
  std::vector<Contact> pinch = TwoPads(0.03, 0.01);
  pinch = {pinch[0], pinch[7]};  // one point per pad: free to turn about the line between them
  TaskLoads loads;
  loads.gravity_W = {Vector3d(0, 0, -1)};
  loads.wrenches = {{Vector3d(1, 0, 0), Vector3d::Zero()}};
  const TaskQuality q = EvaluateTaskQuality(pinch, PadParams(0.5), Vector3d::Zero(), loads);
  EXPECT_EQ(*q.gravity_load, 0.0);
  EXPECT_EQ(*q.wrench_scale, 0.0);
}

TEST(TaskQuality, ThrowsForAZeroGravity) {
  EXPECT_THROW(GravityAlongPath(Isometry3d::Identity(), {}, Vector3d::Zero()), InputError);
}

}  // namespace
}  // namespace graspsim::planner
