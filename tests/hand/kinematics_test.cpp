// Forward kinematics, limits, couplings and per-finger interpolation on a toy hand built from an
// inline hand file, checked against poses computed by hand.
#include <gtest/gtest.h>

#include <cmath>

#include "hand/hand_model.h"
#include "hand/kinematics.h"
#include "sim/error.h"

namespace graspsim::hand {
namespace {

constexpr double kPi = 3.14159265358979323846;

// palm -> a (joint at x = 100 mm, axis z) -> b (joint at x = 100 mm in a, axis z, b = 0.5 a + 10 deg)
const char* kToy = R"(name: toy
units: mm
reference_size: {length: 200, breadth: 100}
links:
  - name: palm
    shapes:
      - rss: {radius: 10, half_x: 20, half_y: 20}
  - name: a
    finger: f
    parent: palm
    joint:
      name: ja
      position: [100, 0, 0]
      dofs:
        - {name: qa, axis: [0, 0, 1], limits_deg: [-90, 90]}
    shapes:
      - capsule: {radius: 5, from: [0, 0, 0], to: [100, 0, 0]}
  - name: b
    finger: f
    parent: a
    joint:
      name: jb
      position: [100, 0, 0]
      dofs:
        - name: qb
          axis: [0, 0, 1]
          limits_deg: [0, 60]
          coupling: {dof: qa, ratio: 0.5, offset_deg: 10}
  - name: c
    finger: g
    parent: palm
    joint:
      name: jc
      position: [0, 50, 0]
      dofs:
        - {name: qc1, axis: [1, 0, 0], limits_deg: [0, 90]}
        - {name: qc2, axis: [0, 1, 0], limits_deg: [-45, 45]}
grips:
  - name: Toy Grip
    finger_order: [g, f]
    gcp: {position: [150, 0, 20], approach: [0, 0, 1], x_axis: [1, 0, 0]}
    open_deg: [0, 10, 0, 0]
    closed_deg: [80, 50, 90, 40]
)";

HandModel Toy() { return ParseHand(kToy, "toy.yaml"); }

TEST(LinkPoses, RotatingTheFirstJointNinetyDegreesAboutZMovesTheTipToAKnownPoint) {
  const HandModel m = Toy();
  Eigen::VectorXd q = Eigen::VectorXd::Zero(4);
  q[0] = kPi / 2;
  const auto X = LinkPoses(m, Eigen::Isometry3d::Identity(), q);
  // a sits at (0.1, 0, 0) rotated 90 deg; b's origin is 0.1 m along a's rotated x = +y
  EXPECT_TRUE(X[m.FindLink("a")].translation().isApprox(Eigen::Vector3d(0.1, 0, 0), 1e-12));
  EXPECT_TRUE(X[m.FindLink("b")].translation().isApprox(Eigen::Vector3d(0.1, 0.1, 0), 1e-12));
  EXPECT_TRUE(X[m.FindLink("b")].linear().col(0).isApprox(Eigen::Vector3d(0, 1, 0), 1e-12));
}

TEST(LinkPoses, ComposesWithThePalmPose) {
  const HandModel m = Toy();
  Eigen::VectorXd q(4);
  q << 0.3, 0.2, 0.5, -0.1;
  Eigen::Isometry3d X_WP = Eigen::Isometry3d::Identity();
  X_WP.linear() = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  X_WP.translation() = Eigen::Vector3d(1, -2, 0.5);
  const auto X0 = LinkPoses(m, Eigen::Isometry3d::Identity(), q);
  const auto X1 = LinkPoses(m, X_WP, q);
  for (int i = 0; i < m.num_links(); ++i)
    EXPECT_TRUE((X_WP * X0[i]).isApprox(X1[i], 1e-12)) << m.links()[i].name;
}

TEST(LinkPoses, ChainsTheDofsOfATwoDofJointThroughAnIntermediateLink) {
  const HandModel m = Toy();
  ASSERT_EQ(m.num_links(), 5);  // palm, a, b, the intermediate qc1 link, c
  EXPECT_FALSE(m.links()[m.FindLink("qc1")].bone);
  EXPECT_EQ(m.num_bones(), 3);
  EXPECT_EQ(m.num_joints(), 3);
  Eigen::VectorXd q = Eigen::VectorXd::Zero(4);
  q[2] = kPi / 2;  // c's frame: Rx(90) then Ry(qc2)
  q[3] = kPi / 2;
  const auto X = LinkPoses(m, Eigen::Isometry3d::Identity(), q);
  const Eigen::Matrix3d expected =
      (Eigen::AngleAxisd(kPi / 2, Eigen::Vector3d::UnitX()) *
       Eigen::AngleAxisd(kPi / 2, Eigen::Vector3d::UnitY())).toRotationMatrix();
  EXPECT_TRUE(X[m.FindLink("c")].linear().isApprox(expected, 1e-12));
  EXPECT_TRUE(X[m.FindLink("c")].translation().isApprox(Eigen::Vector3d(0, 0.05, 0), 1e-12));
}

TEST(ClampToLimits, ClampsEveryEntryIntoItsRange) {
  const HandModel m = Toy();
  Eigen::VectorXd q(4);
  q << 3.0, -1.0, 0.4, -2.0;
  const Eigen::VectorXd c = ClampToLimits(m, q);
  EXPECT_DOUBLE_EQ(c[0], kPi / 2);
  EXPECT_DOUBLE_EQ(c[1], 0.0);
  EXPECT_DOUBLE_EQ(c[2], 0.4);
  EXPECT_DOUBLE_EQ(c[3], -kPi / 4);
  EXPECT_TRUE(WithinLimits(m, c));
  EXPECT_FALSE(WithinLimits(m, q));
}

TEST(ApplyCouplings, SetsTheCoupledDofToRatioTimesMasterPlusOffsetWithinItsLimits) {
  const HandModel m = Toy();
  Eigen::VectorXd q(4);
  q << 40 * kPi / 180, 0.0, 0.0, 0.0;
  EXPECT_NEAR(ApplyCouplings(m, q)[1], 30 * kPi / 180, 1e-12);  // 0.5 * 40 + 10
  q[0] = 89 * kPi / 180;
  EXPECT_NEAR(ApplyCouplings(m, q)[1], 54.5 * kPi / 180, 1e-12);
  q[0] = -80 * kPi / 180;  // 0.5 * -80 + 10 = -30, clamped to the lower limit 0
  EXPECT_NEAR(ApplyCouplings(m, q)[1], 0.0, 1e-12);
  EXPECT_NEAR(CouplingError(m, ApplyCouplings(m, q)), 0.0, 1e-15);
}

TEST(GripConfiguration, InterpolatesEachFingerOnItsOwn) {
  const HandModel m = Toy();
  const Grip& g = m.GetGrip("Toy Grip");
  const Eigen::VectorXd q = GripConfiguration(m, g, {{"g", 0.5}});
  EXPECT_NEAR(q[0], 0.0, 1e-12);                 // finger f stays open
  EXPECT_NEAR(q[1], 10 * kPi / 180, 1e-12);      // coupled: 0.5 * 0 + 10
  EXPECT_NEAR(q[2], 45 * kPi / 180, 1e-12);      // g half closed
  EXPECT_NEAR(q[3], 20 * kPi / 180, 1e-12);
  const Eigen::VectorXd closed = GripConfiguration(m, g, 1.0);
  EXPECT_NEAR(closed[0], 80 * kPi / 180, 1e-12);
  EXPECT_NEAR(closed[1], 50 * kPi / 180, 1e-12);
  EXPECT_THROW(GripConfiguration(m, g, {{"f", 1.5}}), InputError);
  EXPECT_THROW(GripConfiguration(m, g, {{"thumb", 0.5}}), InputError);
}

TEST(GcpPose, ApproachIsHalfwayBetweenYAndZAndFollowsThePalm) {
  const HandModel m = Toy();
  const Grip& g = m.GetGrip("Toy Grip");
  EXPECT_TRUE(ApproachDirection(g.X_HG).isApprox(Eigen::Vector3d::UnitZ(), 1e-12));
  EXPECT_TRUE(g.X_HG.linear().col(0).isApprox(Eigen::Vector3d::UnitX(), 1e-12));
  EXPECT_NEAR(g.X_HG.linear().determinant(), 1.0, 1e-12);
  Eigen::Isometry3d X_WP = Eigen::Isometry3d::Identity();
  X_WP.translation() = Eigen::Vector3d(0, 0, 1);
  EXPECT_TRUE(GcpPose(g, X_WP).translation().isApprox(Eigen::Vector3d(0.15, 0, 1.02), 1e-12));
}

TEST(LinkPoses, RejectsAJointVectorOfTheWrongSize) {
  const HandModel m = Toy();
  EXPECT_THROW(LinkPoses(m, Eigen::Isometry3d::Identity(), Eigen::VectorXd::Zero(3)), InputError);
}

}  // namespace
}  // namespace graspsim::hand
