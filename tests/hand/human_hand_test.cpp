// The built-in human hand: counts, grips (limits, self-collision, GCP convention, the fingertips
// each grip brings together), mirroring and scaling.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "hand/hand_model.h"
#include "hand/kinematics.h"
#include "hand/self_collision.h"
#include "sim/error.h"

namespace graspsim::hand {
namespace {

const std::vector<std::string> kGrips = {
    "Chuck Grip",         "Closed Hand",        "Cylindrical Power Grip",
    "Diagonal Power Grip", "Lateral Pinch",     "Parallel Extension",
    "Prismatic 4F Pinch", "Spherical Grip",     "Tip Pinch"};

const HandModel& Right() {
  static const HandModel m = BuiltInHand("human", Side::kRight);
  return m;
}

// the centre of the fingertip pad: near the distal end of the distal capsule, on its palmar side
Eigen::Vector3d Tip(const HandModel& m, const std::vector<Eigen::Isometry3d>& X,
                    const std::string& finger) {
  const int l = m.FindLink(finger + "_distal");
  const LinkShape& s = m.links()[l].shapes.at(0);
  const auto& c = std::get<sim::Capsule>(s.shape);
  return X[l] * (s.X_LS * Eigen::Vector3d(0, 0, c.half_length()));
}

TEST(HumanHand, Has19Bones19JointsAnd32Dofs) {
  const HandModel& m = Right();
  EXPECT_EQ(m.num_bones(), 19);
  EXPECT_EQ(m.num_joints(), 19);
  EXPECT_EQ(m.num_dofs(), 32);
  EXPECT_EQ(m.fingers(), (std::vector<std::string>{"thumb", "index", "middle", "ring", "little"}));
  int capsules = 0, rss = 0;
  for (const Link& l : m.links())
    for (const LinkShape& s : l.shapes) (std::holds_alternative<sim::Capsule>(s.shape) ? capsules : rss)++;
  EXPECT_EQ(capsules, 14);  // the phalanges
  EXPECT_EQ(rss, 6);        // palm + 5 metacarpals
}

TEST(HumanHand, HasTheNineGripTypesOfThePaper) {
  std::vector<std::string> names;
  for (const Grip& g : Right().grips()) names.push_back(g.name);
  std::sort(names.begin(), names.end());
  EXPECT_EQ(names, kGrips);
}

TEST(HumanHand, EveryGripIsWithinLimitsCoupledAndClosesEveryFingerOnce) {
  const HandModel& m = Right();
  for (const Grip& g : m.grips()) {
    EXPECT_TRUE(WithinLimits(m, g.q_open)) << g.name;
    EXPECT_TRUE(WithinLimits(m, g.q_closed)) << g.name;
    EXPECT_LT(CouplingError(m, g.q_open), 1e-9) << g.name;
    EXPECT_LT(CouplingError(m, g.q_closed), 1e-9) << g.name;
    std::set<std::string> order(g.finger_order.begin(), g.finger_order.end());
    EXPECT_EQ(order.size(), 5u) << g.name;
  }
}

TEST(HumanHand, EveryGripIsFreeOfSelfCollisionWhenOpenAndWhenClosed) {
  const HandModel& m = Right();
  for (const Grip& g : m.grips())
    for (double t : {0.0, 0.5, 1.0}) {
      const auto pairs = SelfCollisions(m, GripConfiguration(m, g, t), 0.0);
      for (const LinkPair& p : pairs)
        ADD_FAILURE() << g.name << " t=" << t << ": " << m.links()[p.link_a].name << " - "
                      << m.links()[p.link_b].name << " " << p.distance * 1000 << " mm";
    }
}

TEST(HumanHand, SelfCollisionIsDetectedWhenTheThumbIsDrivenThroughTheFingers) {
  const HandModel& m = Right();
  Eigen::VectorXd q = m.GetGrip("Closed Hand").q_closed;
  q[m.FindDof("thumb_cmc_abd")] = 0;
  q[m.FindDof("thumb_cmc_flex")] = 60 * M_PI / 180;
  EXPECT_FALSE(SelfCollisions(m, q, 0.0).empty());
}

// Property: the approach vector a = (y+z)/sqrt2 of the GCP frame points from the hand into the
// grasp region: it leaves the palm through its front (a . z_P > 0, never through the back of
// the hand), and the GCP origin lies at least 15 mm ahead of the palm centre along a.
TEST(HumanHand, ApproachPointsFromThePalmTowardTheGraspCentre) {
  for (const Grip& g : Right().grips()) {
    const Eigen::Vector3d a = ApproachDirection(g.X_HG);
    const Eigen::Vector3d p = g.X_HG.translation();
    EXPECT_NEAR(a.norm(), 1.0, 1e-12);
    EXPECT_GT(a.z(), 0.5) << g.name;
    EXPECT_GT(a.dot(p), 0.015) << g.name;
    EXPECT_NEAR(g.X_HG.linear().determinant(), 1.0, 1e-9);
  }
}

TEST(HumanHand, TipPinchBringsThumbAndIndexTipsTogether) {
  const HandModel& m = Right();
  const Grip& g = m.GetGrip("Tip Pinch");
  const auto open = LinkPoses(m, Eigen::Isometry3d::Identity(), g.q_open);
  const auto closed = LinkPoses(m, Eigen::Isometry3d::Identity(), g.q_closed);
  EXPECT_LT((Tip(m, closed, "thumb") - Tip(m, closed, "index")).norm(), 0.02);
  EXPECT_GT((Tip(m, open, "thumb") - Tip(m, open, "index")).norm(), 0.05);  // opens around it
  EXPECT_LT((0.5 * (Tip(m, closed, "thumb") + Tip(m, closed, "index")) - g.X_HG.translation()).norm(), 0.02);
}

TEST(HumanHand, ChuckGripBringsThumbIndexAndMiddleTipsTogether) {
  const HandModel& m = Right();
  const auto X = LinkPoses(m, Eigen::Isometry3d::Identity(), m.GetGrip("Chuck Grip").q_closed);
  EXPECT_LT((Tip(m, X, "thumb") - Tip(m, X, "index")).norm(), 0.03);
  EXPECT_LT((Tip(m, X, "thumb") - Tip(m, X, "middle")).norm(), 0.035);
}

TEST(HumanHand, ClosedHandCurlsTheFingertipsBackToThePalm) {
  const HandModel& m = Right();
  const auto X = LinkPoses(m, Eigen::Isometry3d::Identity(), m.GetGrip("Closed Hand").q_closed);
  for (const std::string f : {"index", "middle", "ring", "little"}) {
    const Eigen::Vector3d p = Tip(m, X, f);
    EXPECT_LT(p.y(), 0.045) << f;  // back behind the MCP row (y ~ 30-41 mm)
    EXPECT_LT(p.z(), 0.045) << f;  // within a thin rod's width of the palm
  }
}

TEST(HumanHand, PowerGripsCloseTheFingersAroundTheGcp) {
  const HandModel& m = Right();
  for (const std::string name : {"Cylindrical Power Grip", "Spherical Grip", "Diagonal Power Grip"}) {
    const Grip& g = m.GetGrip(name);
    const auto open = LinkPoses(m, Eigen::Isometry3d::Identity(), g.q_open);
    const auto closed = LinkPoses(m, Eigen::Isometry3d::Identity(), g.q_closed);
    double sum_open = 0, sum_closed = 0;
    for (const std::string f : {"index", "middle", "ring", "little"}) {
      const double d_open = (Tip(m, open, f) - g.X_HG.translation()).norm();
      const double d_closed = (Tip(m, closed, f) - g.X_HG.translation()).norm();
      sum_open += d_open / 4;
      sum_closed += d_closed / 4;
      EXPECT_LT(d_closed, 0.08) << name << " " << f;
    }
    EXPECT_LT(sum_closed, sum_open - 0.015) << name;
  }
}

// Property: interpolating open -> closed sweeps the digits toward the grasped point: the mean
// distance of the five fingertips to the GCP origin shrinks by at least 1 cm, and the thumb tip
// never ends farther from the GCP than it started.
TEST(HumanHand, EveryGripClosesTowardItsGcp) {
  const HandModel& m = Right();
  for (const Grip& g : m.grips()) {
    const auto open = LinkPoses(m, Eigen::Isometry3d::Identity(), g.q_open);
    const auto closed = LinkPoses(m, Eigen::Isometry3d::Identity(), g.q_closed);
    double mean_open = 0, mean_closed = 0;
    for (const std::string& f : m.fingers()) {
      mean_open += (Tip(m, open, f) - g.X_HG.translation()).norm() / 5;
      mean_closed += (Tip(m, closed, f) - g.X_HG.translation()).norm() / 5;
    }
    EXPECT_LT(mean_closed, mean_open - 0.01) << g.name;
    EXPECT_LE((Tip(m, closed, "thumb") - g.X_HG.translation()).norm(),
              (Tip(m, open, "thumb") - g.X_HG.translation()).norm() + 1e-9) << g.name;
  }
}

TEST(HumanHand, LeftHandIsTheMirrorImageOfTheRightHand) {
  const HandModel& r = Right();
  const HandModel l = BuiltInHand("human", Side::kLeft);
  EXPECT_EQ(l.side(), Side::kLeft);
  const Eigen::Matrix3d M = Eigen::Vector3d(-1, 1, 1).asDiagonal();
  for (const Grip& g : r.grips()) {
    const auto Xr = LinkPoses(r, Eigen::Isometry3d::Identity(), g.q_closed);
    const auto Xl = LinkPoses(l, Eigen::Isometry3d::Identity(), l.GetGrip(g.name).q_closed);
    for (int i = 0; i < r.num_links(); ++i) {
      EXPECT_TRUE(Xl[i].translation().isApprox(M * Xr[i].translation(), 1e-12)) << r.links()[i].name;
      EXPECT_TRUE(Xl[i].linear().isApprox(M * Xr[i].linear() * M, 1e-12));
    }
    EXPECT_TRUE(l.GetGrip(g.name).X_HG.translation().isApprox(M * g.X_HG.translation(), 1e-12));
    EXPECT_TRUE(ApproachDirection(l.GetGrip(g.name).X_HG).isApprox(M * ApproachDirection(g.X_HG), 1e-12));
    EXPECT_TRUE(SelfCollisions(l, g.q_closed, 0.0).empty()) << g.name;
  }
  // flexion still curls toward the palm (+z) in the left hand
  Eigen::VectorXd q = Eigen::VectorXd::Zero(l.num_dofs());
  q[l.FindDof("index_mcp_flex")] = M_PI / 2;
  const auto X = LinkPoses(l, Eigen::Isometry3d::Identity(), q);
  EXPECT_GT(Tip(l, X, "index").z(), 0.05);
  EXPECT_LT(Tip(l, X, "thumb").x(), 0.0);  // the thumb is on -x
}

TEST(HumanHand, UniformScalingScalesEveryLinkOriginDistance) {
  const HandModel& r = Right();
  const double k = 0.85;
  const HandModel s = BuiltInHand("human", Side::kRight,
                                  HandSize{r.size().length_m * k, r.size().breadth_m * k});
  const Grip& g = r.GetGrip("Spherical Grip");
  const auto Xr = LinkPoses(r, Eigen::Isometry3d::Identity(), g.q_closed);
  const auto Xs = LinkPoses(s, Eigen::Isometry3d::Identity(), g.q_closed);
  for (int i = 0; i < r.num_links(); ++i)
    for (int j = i + 1; j < r.num_links(); ++j)
      EXPECT_NEAR((Xs[i].translation() - Xs[j].translation()).norm(),
                  k * (Xr[i].translation() - Xr[j].translation()).norm(), 1e-12);
  EXPECT_NEAR(std::get<sim::Capsule>(s.links()[s.FindLink("index_distal")].shapes[0].shape).radius(),
              k * std::get<sim::Capsule>(r.links()[r.FindLink("index_distal")].shapes[0].shape).radius(),
              1e-12);
}

TEST(HumanHand, LengthAndBreadthScaleIndependently) {
  const HandModel& r = Right();
  const HandSize small{0.166, 0.072};  // ~5th-percentile female (ANSUR II)
  const HandModel s = BuiltInHand("human", Side::kRight, small);
  const double kl = small.length_m / r.size().length_m, kb = small.breadth_m / r.size().breadth_m;
  EXPECT_NEAR(s.size().length_m, 0.166, 1e-12);
  const Eigen::VectorXd q0 = Eigen::VectorXd::Zero(r.num_dofs());
  const auto Xr = LinkPoses(r, Eigen::Isometry3d::Identity(), q0);
  const auto Xs = LinkPoses(s, Eigen::Isometry3d::Identity(), q0);
  // phalanx lengths along the finger scale with hand length; MCP spacing across with breadth
  for (const std::string f : {"index", "middle", "ring", "little"}) {
    const int a = r.FindLink(f + "_proximal"), b = r.FindLink(f + "_middle");
    EXPECT_NEAR((Xs[b].translation() - Xs[a].translation()).norm(),
                kl * (Xr[b].translation() - Xr[a].translation()).norm(), 1e-12);
  }
  // joints on the palm (CMCs) move with (breadth, length, breadth) in the palm frame
  for (int j = 0; j < r.num_dofs(); ++j) {
    if (r.dofs()[j].parent_link != 0) continue;
    const Eigen::Vector3d p = r.dofs()[j].X_LJ.translation();
    EXPECT_TRUE(s.dofs()[j].X_LJ.translation().isApprox(Eigen::Vector3d(kb * p.x(), kl * p.y(), kb * p.z()), 1e-12));
  }
  for (const Grip& g : s.grips()) EXPECT_TRUE(SelfCollisions(s, g.q_closed, 0.0).empty()) << g.name;
}

TEST(HumanHand, UnknownBuiltInHandsAndBadSizesAreInputErrors) {
  EXPECT_THROW(BuiltInHand("robot"), InputError);
  EXPECT_THROW(BuiltInHand("human", Side::kRight, HandSize{-0.1, 0.08}), InputError);
  EXPECT_THROW(Right().GetGrip("Power Grip"), InputError);
}

}  // namespace
}  // namespace graspsim::hand

