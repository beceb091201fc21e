// The skin encloses every point of every link shape in every grip, open and closed, of both
// hands (the fast suite checks one closed grip).
#include <gtest/gtest.h>

#include "hand/hand_skin.h"
#include "tests/hand/skin_test_support.h"

namespace graspsim::hand {
namespace {

TEST(HandSkin, EnclosesEveryPointOfEveryLinkShapeInEveryGrip) {
  for (const Side side : {Side::kRight, Side::kLeft}) {
    const HandModel hand = BuiltInHand("human", side);
    for (const Grip& grip : hand.grips()) {
      for (const Eigen::VectorXd& q : {grip.q_open, grip.q_closed}) {
        const sim::TriangleMesh skin = HandSkin(hand, testing::SomePalmPose(), q);
        const std::vector<Eigen::Vector3d> points =
            testing::ShapeSurfacePoints(hand, testing::SomePalmPose(), q);
        ASSERT_GT(points.size(), 200u);
        int outside = 0;
        for (const Eigen::Vector3d& p : points) outside += testing::WindingNumber(skin, p) < 0.5;
        EXPECT_EQ(outside, 0) << grip.name << (side == Side::kLeft ? " (left)" : "") << ": of "
                              << points.size() << " points";
      }
    }
  }
}

}  // namespace
}  // namespace graspsim::hand
