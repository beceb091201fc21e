// In every grip, open and closed, of both hands the skin is closed and wound outward and encloses
// every point of every link shape (the fast suite checks one grip).
#include <gtest/gtest.h>

#include "hand/hand_skin.h"
#include "sim/mesh_topology.h"
#include "tests/hand/skin_test_support.h"

namespace graspsim::hand {
namespace {

TEST(HandSkin, IsClosedAndWoundOutwardInEveryGripOfBothHands) {
  for (const Side side : {Side::kRight, Side::kLeft}) {
    const HandModel hand = BuiltInHand("human", side);
    for (const Grip& grip : hand.grips()) {
      for (const Eigen::VectorXd& q : {grip.q_open, grip.q_closed}) {
        const sim::TriangleMesh skin = HandSkin(hand, testing::SomePalmPose(), q);
        const sim::MeshTopology topology = sim::AnalyzeTopology(skin);
        EXPECT_TRUE(topology.closed()) << grip.name << ": " << topology.boundary_edges
                                       << " open, " << topology.non_manifold_edges
                                       << " non-manifold, " << topology.orientation_conflicts
                                       << " conflicting edges";
        EXPECT_GT(testing::SignedVolume(skin), 0) << grip.name;
      }
    }
  }
}

TEST(HandSkin, EnclosesEveryPointOfEveryLinkShapeInEveryGrip) {
  for (const Side side : {Side::kRight, Side::kLeft}) {
    const HandModel hand = BuiltInHand("human", side);
    for (const Grip& grip : hand.grips()) {
      for (const Eigen::VectorXd& q : {grip.q_open, grip.q_closed}) {
        const sim::TriangleMesh skin = HandSkin(hand, testing::SomePalmPose(), q);
        const std::vector<Eigen::Vector3d> points =
            testing::ShapeSurfacePoints(hand, testing::SomePalmPose(), q);
        ASSERT_GT(points.size(), 200u);
        const testing::InsideMesh inside(skin);
        int outside = 0;
        for (const Eigen::Vector3d& p : points) outside += !inside(p);
        EXPECT_EQ(outside, 0) << grip.name << (side == Side::kLeft ? " (left)" : "") << ": of "
                              << points.size() << " points";
      }
    }
  }
}

}  // namespace
}  // namespace graspsim::hand
