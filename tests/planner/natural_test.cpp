// Tests of the human-likeness score (planner/natural.h) with the built-in human hand.
#include "planner/natural.h"

#include <gtest/gtest.h>

#include <cmath>

#include "hand/kinematics.h"
#include "sim/mesh_geometry.h"
#include "tests/planner/test_meshes.h"

namespace graspsim::planner {
namespace {

using Eigen::Isometry3d;
using Eigen::Vector3d;

Contact At(const Vector3d& p, const Vector3d& n, const std::string& link) {
  Contact c;
  c.p_W = p;
  c.n_W = n.normalized();
  c.link = link;
  return c;
}

struct Fixture {
  hand::HandModel hand = hand::BuiltInHand("human");
  sim::TriangleMesh cylinder = testing::Cylinder(0.02, 0.3, 48, 12);
  PartSurface surface{cylinder};
  std::vector<Contact> contacts;
  NaturalInput Input(const std::string& grip_name) {
    NaturalInput in;
    in.hand = &hand;
    in.grip = &hand.GetGrip(grip_name);
    in.q = in.grip->q_closed;
    in.contacts = &contacts;
    in.part = &surface;
    return in;
  }
};

TEST(PartSurface, FindsTheAxisOfACylinderAndNoneOnABall) {
  const PartSurface cylinder(testing::Cylinder(0.02, 0.3, 48, 12));
  const auto [axis, elongation] = cylinder.LocalAxis(Vector3d(0.02, 0, 0.15), 0.05);
  EXPECT_NEAR(std::abs(axis.z()), 1.0, 1e-9);
  EXPECT_GT(elongation, 0.99);
  const PartSurface ball(testing::Sphere(0.05, 48, 24));
  EXPECT_LT(ball.LocalAxis(Vector3d(0.05, 0, 0), 0.2).second, 0.05);
  EXPECT_EQ(ball.LocalAxis(Vector3d(1, 0, 0), 0.1).second, 0.0) << "no surface near the point";
}

TEST(Naturalness, PalmIsOneWithinTwoMillimetresAndZeroFromFifteen) {
  Fixture f;
  NaturalInput in = f.Input("Cylindrical Power Grip");
  for (const auto& [gap, expected] :
       std::vector<std::pair<double, double>>{{0.0, 1.0}, {0.002, 1.0}, {0.0085, 0.5}, {0.015, 0.0}, {0.05, 0.0}}) {
    in.palm_gap = gap;
    const Naturalness n = ScoreNaturalness(in);
    ASSERT_TRUE(n.palm);
    EXPECT_NEAR(*n.palm, expected, 1e-12) << "gap " << gap;
  }
}

TEST(Naturalness, WrapIsHighWhenTheFingersCurlRoundTheAxisAndLowWhenTheyLieAlongIt) {
  Fixture f;
  NaturalInput in = f.Input("Cylindrical Power Grip");
  const Vector3d flex = FlexionAxis(f.hand, hand::LinkPoses(f.hand, in.X_WH, in.q));
  // the contact sits on the cylinder's side, half way up
  const Vector3d p_P(0.02, 0, 0.15);
  f.contacts = {At(Vector3d::Zero(), Vector3d(-1, 0, 0), "index_distal")};
  double wrap[2];
  for (int k = 0; k < 2; ++k) {
    // cylinder axis (part z) along the flexion axis, then across it
    const Vector3d axis_W = k == 0 ? flex : Vector3d(flex.cross(Vector3d::UnitZ()).normalized());
    Isometry3d X_WP = Isometry3d::Identity();
    X_WP.linear() = sim::RotationBetween(Vector3d::UnitZ(), axis_W);
    in.X_WP = X_WP;
    f.contacts[0].p_W = X_WP * p_P;
    wrap[k] = *ScoreNaturalness(in).wrap;
  }
  EXPECT_GT(wrap[0], 0.98);
  EXPECT_LT(wrap[1], 0.05);
}

TEST(Naturalness, ComfortIsOneAtMidRangeAndZeroAtTheLimits) {
  Fixture f;
  NaturalInput in = f.Input("Tip Pinch");
  Eigen::VectorXd mid(f.hand.num_dofs()), low(f.hand.num_dofs());
  for (int j = 0; j < f.hand.num_dofs(); ++j) {
    mid[j] = 0.5 * (f.hand.dofs()[j].lower + f.hand.dofs()[j].upper);
    low[j] = f.hand.dofs()[j].lower;
  }
  in.q = mid;
  EXPECT_NEAR(ScoreNaturalness(in).comfort, 1.0, 1e-12);
  in.q = low;
  EXPECT_NEAR(ScoreNaturalness(in).comfort, 0.0, 1e-12);
}

TEST(Naturalness, ClosureIsOneAtTheGripsClosedConfigurationAndZeroAtItsOpenOne) {
  Fixture f;
  NaturalInput in = f.Input("Spherical Grip");
  in.q = in.grip->q_closed;
  EXPECT_NEAR(ScoreNaturalness(in).closure, 1.0, 1e-12);
  in.q = in.grip->q_open;
  EXPECT_NEAR(ScoreNaturalness(in).closure, 0.0, 1e-12);
}

TEST(Naturalness, OppositionIsOneForAThumbPushingAgainstTheFingersAndZeroBesideThem) {
  Fixture f;
  NaturalInput in = f.Input("Tip Pinch");
  f.contacts = {At(Vector3d(0, 0, 0), Vector3d(1, 0, 0), "thumb_distal"),
                At(Vector3d(0.02, 0, 0), Vector3d(-1, 0, 0), "index_distal")};
  EXPECT_NEAR(ScoreNaturalness(in).opposition, 1.0, 1e-12);
  f.contacts[0].n_W = Vector3d(-1, 0, 0);
  EXPECT_NEAR(ScoreNaturalness(in).opposition, 0.0, 1e-12);
  f.contacts.pop_back();
  EXPECT_EQ(ScoreNaturalness(in).opposition, 0.0) << "no finger contact: no opposition";
}

TEST(Naturalness, ScoresPalmAndWrapForPowerGripsOnlyAndStaysInTheUnitInterval) {
  Fixture f;
  f.contacts = {At(Vector3d(0.02, 0, 0.1), Vector3d(-1, 0, 0), "index_distal"),
                At(Vector3d(-0.02, 0, 0.1), Vector3d(1, 0, 0), "palm")};
  for (const hand::Grip& grip : f.hand.grips()) {
    NaturalInput in = f.Input(grip.name);
    in.palm_gap = 0.004;
    const Naturalness n = ScoreNaturalness(in);
    EXPECT_EQ(n.palm.has_value(), IsPowerGrip(grip.name)) << grip.name;
    EXPECT_EQ(n.wrap.has_value(), IsPowerGrip(grip.name)) << grip.name;
    EXPECT_GT(n.score, 0.0) << grip.name;
    EXPECT_LE(n.score, 1.0) << grip.name;
  }
  EXPECT_TRUE(IsPowerGrip("Closed Hand"));
  EXPECT_FALSE(IsPowerGrip("Parallel Extension"));
}

}  // namespace
}  // namespace graspsim::planner
