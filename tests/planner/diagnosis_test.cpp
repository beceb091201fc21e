// Tests of the early diagnosis (planner/diagnosis.h) and of Plan stopping with it.
#include "planner/diagnosis.h"

#include <gtest/gtest.h>

#include "planner/plan.h"
#include "tests/planner/test_meshes.h"

namespace graspsim::planner {
namespace {

using Eigen::Isometry3d;
using Eigen::Vector3d;
using ::testing::HasSubstr;

GraspResult Rejected(int id, const std::string& reason) {
  GraspResult g;
  g.id = id;
  g.rejection = reason;
  return g;
}

TEST(DiagnoseRejections, NamesTheObstacleAndWhatToChangeWhenEveryStartPoseCollides) {
  std::vector<GraspResult> first;
  for (int i = 0; i < 500; ++i)
    first.push_back(Rejected(i, "collides with obstacle table at the start of the approach"));
  const auto d = DiagnoseRejections(first, "Closed Hand");
  ASSERT_TRUE(d);
  EXPECT_EQ(*d,
            "the open Closed Hand collides with 'table' at the start pose for every roll tried "
            "(first 500 samples): approach from farther from 'table', tilt the approach, or pick "
            "a smaller grip");
}

TEST(DiagnoseRejections, SaysNothingWhenOneGraspIsUsableOrTheReasonsDiffer) {
  std::vector<GraspResult> first(10, Rejected(0, "no contact"));
  EXPECT_TRUE(DiagnoseRejections(first, "Tip Pinch"));
  first[4].rejection.clear();
  EXPECT_FALSE(DiagnoseRejections(first, "Tip Pinch"));
  first[4].rejection = "collides with obstacle wall";
  EXPECT_FALSE(DiagnoseRejections(first, "Tip Pinch"));
  EXPECT_FALSE(DiagnoseRejections({}, "Tip Pinch"));
}

TEST(DiagnoseRejections, CountsPathPosesAndForceClosureDetailsAsOneReason) {
  EXPECT_EQ(RejectionKind("collides with obstacle shelf at path pose 5"),
            "collides with obstacle shelf along the assembly path");
  EXPECT_EQ(RejectionKind("not force closure: rank 5 < 6"), "not force closure");
  const std::vector<GraspResult> first = {
      Rejected(0, "collides with obstacle shelf at path pose 5"),
      Rejected(1, "collides with obstacle shelf at path pose 2")};
  const auto d = DiagnoseRejections(first, "Spherical Grip");
  ASSERT_TRUE(d);
  EXPECT_THAT(*d, HasSubstr("hits 'shelf' along the assembly path"));
}

PlanRequest BoxOnTable(const hand::HandModel& hand) {
  (void)hand;
  PlanRequest r;
  // a kettle-sized box standing on a table whose top is at z = 0
  r.part_mesh_P = testing::Box(0.1, 0.1, 0.1, Vector3d(0, 0, 0.1));
  r.obstacles.push_back({"table", testing::Box(1.0, 1.0, 0.02, Vector3d(0, 0, -0.02)),
                         Isometry3d::Identity()});
  r.grip = "Closed Hand";
  r.settings.grasps = 3000;
  r.quality.torque_origin = Vector3d(0, 0, 0.1);
  r.quality.torque_scale = 0.17;
  return r;
}

TEST(Plan, StopsEarlyWithADiagnosisWhenTheTableBlocksEveryStartPose) {
  const hand::HandModel hand = hand::BuiltInHand("human");
  PlanRequest r = BoxOnTable(hand);
  // from the side, 1 cm above the table: the open hand reaches below the table top
  r.approach.point_W = Vector3d(0.12, 0, 0.01);
  r.settings.threads = 2;
  const PlanResult result = Plan(r, hand);
  EXPECT_EQ(result.summary.samples, 500);
  EXPECT_EQ(result.summary.usable, 0);
  EXPECT_THAT(result.summary.diagnosis,
              HasSubstr("the open Closed Hand collides with 'table' at the start pose for every "
                        "roll tried (first 500 samples)"));
  // the same request with diagnosis off runs every sample
  r.settings.diagnose_after = 0;
  r.settings.grasps = 600;
  const PlanResult all = Plan(r, hand);
  EXPECT_EQ(all.summary.samples, 600);
  EXPECT_TRUE(all.summary.diagnosis.empty());
}

TEST(Plan, StopsBeforeSamplingWhenTheApproachPointIsOffThePart) {
  const hand::HandModel hand = hand::BuiltInHand("human");
  PlanRequest r = BoxOnTable(hand);
  r.approach.point_W = Vector3d(0.5, 0, 0.1);  // 40 cm from the box's side
  const PlanResult result = Plan(r, hand);
  EXPECT_EQ(result.summary.samples, 0);
  EXPECT_THAT(result.summary.diagnosis, HasSubstr("400 mm from the part's surface"));
}

TEST(DiagnoseRequest, FindsAPartFarTooSmallOrFarTooLargeForTheHand) {
  const hand::HandModel hand = hand::BuiltInHand("human");
  PlanRequest r;
  r.part_mesh_P = testing::Box(0.001, 0.001, 0.001);
  r.approach.point_W = Vector3d(0, 0, 0.01);
  ApproachLine line = ResolveApproach(r.approach, r.part_mesh_P, r.X_WP);
  auto d = DiagnoseRequest(r, hand, line);
  ASSERT_TRUE(d);
  EXPECT_THAT(*d, HasSubstr("far too small"));
  // the middle of a 1 m wide face
  r.part_mesh_P = testing::Box(0.5, 0.5, 0.5);
  r.approach.point_W = Vector3d(0, 0, 0.52);
  line = ResolveApproach(r.approach, r.part_mesh_P, r.X_WP);
  d = DiagnoseRequest(r, hand, line);
  ASSERT_TRUE(d);
  EXPECT_THAT(*d, HasSubstr("far too large"));
  // near its edge there is something to hold
  r.approach.point_W = Vector3d(0.45, 0, 0.52);
  line = ResolveApproach(r.approach, r.part_mesh_P, r.X_WP);
  EXPECT_FALSE(DiagnoseRequest(r, hand, line));
  // a handle-sized box is fine
  r.part_mesh_P = testing::Box(0.015, 0.015, 0.06);
  r.approach.point_W = Vector3d(0.05, 0, 0);
  line = ResolveApproach(r.approach, r.part_mesh_P, r.X_WP);
  EXPECT_FALSE(DiagnoseRequest(r, hand, line));
}

}  // namespace
}  // namespace graspsim::planner
