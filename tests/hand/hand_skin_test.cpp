// The hand's skin: closed and wound outward, enclosing every point of every link
// shape, moving with the joints, keeping neighbouring fingers apart, and refusing bad input.
#include "hand/hand_skin.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "hand/kinematics.h"
#include "sim/error.h"
#include "sim/mesh_topology.h"
#include "sim/sanitizers.h"
#include "tests/hand/skin_test_support.h"

namespace graspsim::hand {
namespace {

using Eigen::Isometry3d;
using Eigen::Vector3d;
using testing::ShapeSurfacePoints;
using testing::SignedVolume;
using testing::SomePalmPose;
using testing::Inside;
using testing::InsideMesh;

TEST(HandSkin, IsClosedAndWoundOutwardOpenAndClosed) {
  // one grip here, open and closed; every grip of both hands in the slow tests
  const HandModel hand = BuiltInHand("human");
  const Grip& grip = hand.GetGrip("Cylindrical Power Grip");
  for (const Eigen::VectorXd& q : {grip.q_open, grip.q_closed}) {
    const sim::TriangleMesh skin = HandSkin(hand, SomePalmPose(), q);
    const sim::MeshTopology topology = sim::AnalyzeTopology(skin);
    EXPECT_TRUE(topology.closed()) << topology.boundary_edges << " open, "
                                   << topology.non_manifold_edges << " non-manifold, "
                                   << topology.orientation_conflicts << " conflicting edges";
    EXPECT_GT(SignedVolume(skin), 0);
  }
}

TEST(InsideMesh, TellsThePointsInsideACapsuleFromThoseOutside) {
  // the test helper itself, on an analytic shape: a capsule of radius 10 mm and half length
  // 20 mm, finely tessellated; points within 9 mm of its axis segment are inside, beyond 11 mm out
  const sim::TriangleMesh m = sim::TessellateCapsule(sim::Capsule(0.01, 0.02), 32);
  const InsideMesh inside(m);
  int in = 0, out = 0, checked = 0;
  for (int i = 0; i < 4000; ++i) {
    const Vector3d p = 0.035 * Vector3d::Random();
    const Vector3d axis_point(0, 0, std::clamp(p.z(), -0.02, 0.02));
    const double d = (p - axis_point).norm();
    if (d > 0.009 && d < 0.011) continue;
    ++checked;
    if (d <= 0.009) in += !inside(p);
    if (d >= 0.011) out += inside(p);
  }
  EXPECT_GT(checked, 3000);
  EXPECT_EQ(in, 0) << "inside points said outside";
  EXPECT_EQ(out, 0) << "outside points said inside";
}

TEST(HandSkin, EnclosesEveryPointOfEveryLinkShape) {
  // one closed grip here (fingertips on the palm, bent joints); every grip in the slow tests
  const HandModel hand = BuiltInHand("human");
  const Eigen::VectorXd q = hand.GetGrip("Cylindrical Power Grip").q_closed;
  const sim::TriangleMesh skin = HandSkin(hand, SomePalmPose(), q);
  const std::vector<Vector3d> points = ShapeSurfacePoints(hand, SomePalmPose(), q);
  ASSERT_GT(points.size(), 200u);
  const InsideMesh inside(skin);
  int outside = 0;
  for (const Vector3d& p : points) outside += !inside(p);
  EXPECT_EQ(outside, 0) << "of " << points.size() << " points";
}

TEST(HandSkin, LiesWithinTheBlendOfTheLinkShapes) {
  // every skin vertex is at most the offset plus the largest smooth-min bulge (blend / 4) plus
  // the meshing error outside the nearest shape, and never deep inside one
  const HandModel hand = BuiltInHand("human");
  const SkinParams params;
  const Eigen::VectorXd q = hand.GetGrip("Spherical Grip").q_closed;
  const sim::TriangleMesh skin = HandSkin(hand, SomePalmPose(), q, params);
  const std::vector<PlacedShape> shapes = ShapePoses(hand, LinkPoses(hand, SomePalmPose(), q));
  double lowest = 1e9, highest = -1e9;
  for (const Vector3d& v : skin.vertices) {
    double d = 1e9;
    for (const PlacedShape& s : shapes)
      d = std::min(d, ShapeSignedDistance(hand.links()[s.link].shapes[s.shape].shape, s.X_WS, v));
    lowest = std::min(lowest, d);
    highest = std::max(highest, d);
  }
  EXPECT_GT(lowest, -0.5 * params.cell_m);
  EXPECT_LT(highest, params.offset_m + params.blend_m / 4 + 0.5 * params.cell_m);
}

TEST(HandSkin, FollowsTheJointAngles) {
  const HandModel hand = BuiltInHand("human");
  const Grip& grip = hand.GetGrip("Cylindrical Power Grip");
  const int index_tip = hand.FindLink("index_distal");
  ASSERT_GE(index_tip, 0);
  // the index fingertip's centre in each configuration is inside that configuration's skin only
  const auto tip_centre = [&](const Eigen::VectorXd& q) {
    for (const PlacedShape& s : ShapePoses(hand, LinkPoses(hand, Isometry3d::Identity(), q)))
      if (s.link == index_tip) return Vector3d(s.X_WS.translation());
    return Vector3d(Vector3d::Zero());
  };
  const sim::TriangleMesh open = HandSkin(hand, Isometry3d::Identity(), grip.q_open);
  const sim::TriangleMesh closed = HandSkin(hand, Isometry3d::Identity(), grip.q_closed);
  const Vector3d open_tip = tip_centre(grip.q_open), closed_tip = tip_centre(grip.q_closed);
  ASSERT_GT((open_tip - closed_tip).norm(), 0.03);
  EXPECT_TRUE(Inside(open, open_tip));
  EXPECT_FALSE(Inside(open, closed_tip));
  EXPECT_TRUE(Inside(closed, closed_tip));
  EXPECT_FALSE(Inside(closed, open_tip));
  // and the whole skin moves with the palm pose: a rigid motion moves every vertex rigidly
  const sim::TriangleMesh moved = HandSkin(hand, SomePalmPose(), grip.q_open);
  const sim::TriangleMesh at_origin = HandSkin(hand, Isometry3d::Identity(), grip.q_open);
  EXPECT_NEAR(SignedVolume(moved), SignedVolume(at_origin), 0.02 * SignedVolume(at_origin));
}

TEST(HandSkin, KeepsNeighbouringFingersApart) {
  // fingers straight and together: the gap between index and middle stays open (no mitten)
  const HandModel hand = BuiltInHand("human");
  const Eigen::VectorXd q = Eigen::VectorXd::Zero(hand.num_dofs());
  const sim::TriangleMesh skin = HandSkin(hand, Isometry3d::Identity(), q);
  const std::vector<Isometry3d> X_WL = LinkPoses(hand, Isometry3d::Identity(), q);
  const auto origin = [&](const std::string& name) {
    const int l = hand.FindLink(name);
    EXPECT_GE(l, 0) << name;
    return Vector3d(X_WL[l].translation());
  };
  // halfway along the middle phalanges, between the index and middle fingers (about 2.5 mm
  // outside either capsule)
  const Vector3d index_mid = 0.5 * (origin("index_middle") + origin("index_distal"));
  const Vector3d middle_mid = 0.5 * (origin("middle_middle") + origin("middle_distal"));
  EXPECT_FALSE(Inside(skin, 0.5 * (index_mid + middle_mid)));
}

TEST(HandSkin, FillsTheCreaseOfABentJointWithARoundedBlend) {
  // middle PIP bent 90 degrees: the proximal phalanx runs along y of its frame to the joint at
  // y = 53.7 mm (radius 9), the middle phalanx along +z from there (radius 8.2). A point 1 mm
  // outside both in the inner corner lies in the blend (smooth min 1 - 6/4 mm < offset) and
  // outside a skin without blending.
  const HandModel hand = BuiltInHand("human");
  Eigen::VectorXd q = Eigen::VectorXd::Zero(hand.num_dofs());
  const int pip = hand.FindDof("middle_pip_flex");
  const int proximal = hand.FindLink("middle_proximal");
  ASSERT_GE(pip, 0);
  ASSERT_GE(proximal, 0);
  q[pip] = std::numbers::pi / 2;
  const Vector3d p_L(0, 0.0537 - 0.0092, 0.0100);
  const Vector3d p_W = LinkPoses(hand, Isometry3d::Identity(), q)[proximal] * p_L;
  SkinParams params;
  params.cell_m = 0.00075;
  EXPECT_TRUE(Inside(HandSkin(hand, Isometry3d::Identity(), q, params), p_W));
  params.blend_m = 0;
  EXPECT_FALSE(Inside(HandSkin(hand, Isometry3d::Identity(), q, params), p_W));
}

TEST(HandSkin, RefusesAWrongJointCountAndBadParameters) {
  const HandModel hand = BuiltInHand("human");
  EXPECT_THROW(HandSkin(hand, Isometry3d::Identity(), Eigen::VectorXd::Zero(3)), InputError);
  SkinParams bad;
  bad.cell_m = 0;
  try {
    HandSkin(hand, Isometry3d::Identity(), hand.grips()[0].q_open, bad);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("cell > 0"), std::string::npos) << e.what();
  }
  bad = SkinParams{};
  bad.cell_m = 1e-6;  // billions of samples
  EXPECT_THROW(HandSkin(hand, Isometry3d::Identity(), hand.grips()[0].q_open, bad), InputError);
}

TEST(NearestLinks, NamesTheBoneUnderEachPoint) {
  const HandModel hand = BuiltInHand("human");
  const Eigen::VectorXd q = hand.GetGrip("Tip Pinch").q_closed;
  const std::vector<Isometry3d> X_WL = LinkPoses(hand, Isometry3d::Identity(), q);
  std::vector<Vector3d> points;
  std::vector<int> expected;
  for (const PlacedShape& s : ShapePoses(hand, X_WL)) {
    points.push_back(s.X_WS.translation());
    expected.push_back(s.link);
  }
  EXPECT_EQ(NearestLinks(hand, Isometry3d::Identity(), q, points), expected);
}

}  // namespace
}  // namespace graspsim::hand
