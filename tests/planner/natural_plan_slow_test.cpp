// Whole plans with the human hand on generated handles, ranked by human-likeness
// (rank_by natural, palm-seating approach): the best grasp is a power grasp a person would make.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include "hand/hand_model.h"
#include "hand/kinematics.h"
#include "planner/grouping.h"
#include "planner/natural.h"
#include "planner/plan.h"
#include "tests/planner/test_meshes.h"

namespace graspsim::planner {
namespace {

using Eigen::Vector3d;

struct Handle {
  const char* name;
  sim::TriangleMesh mesh;  // handle axis along z of the part frame
  double grasp_z;          // height of the approach point on the handle
  double top;              // height of the part
};

PlanRequest HandleRequest(const Handle& h) {
  PlanRequest r;
  r.part_mesh_P = h.mesh;
  r.grip = "Cylindrical Power Grip";
  r.approach.point_W = Vector3d(0.1, 0, h.grasp_z);  // from the side, across the handle
  r.settings.grasps = 400;
  r.settings.threads = 2;
  r.settings.rank_by = RankBy::kNatural;
  r.p_PCm = Vector3d(0, 0, 0.5 * h.top);
  r.quality.torque_origin = r.p_PCm;
  r.quality.torque_scale = 0.5 * h.top + 0.03;
  return r;
}

// Angle (deg) between the fingers' flexion plane and the plane perpendicular to the handle
// axis z: the angle between the mean flexion axis and z.
double FlexionPlaneTiltDeg(const hand::HandModel& hand, const GraspResult& g) {
  const Vector3d axis = FlexionAxis(hand, hand::LinkPoses(hand, g.X_WH(), g.joints));
  return std::acos(std::min(1.0, std::abs(axis.z()))) * 180 / M_PI;
}

TEST(NaturalRanking, PutsAPalmSeatedWrapAcrossTheHandleFirstOnHammerScrewdriverAndBottle) {
  const hand::HandModel hand = hand::BuiltInHand("human");
  const std::vector<Handle> handles = {{"T hammer", testing::THammer(), 0.12, 0.315},
                                       {"screwdriver", testing::Screwdriver(), 0.055, 0.25},
                                       {"bottle", testing::Bottle(), 0.08, 0.24}};
  for (const Handle& h : handles) {
    const PlanResult result = Plan(HandleRequest(h), hand);
    std::cout << h.name << ":\n" << FormatSummary(result.summary);
    ASSERT_FALSE(result.grasps.empty()) << h.name;
    const GraspResult& best = result.grasps.front();
    ASSERT_TRUE(best.usable()) << h.name << ": " << best.rejection;
    ASSERT_TRUE(best.natural) << h.name;
    std::cout << "  best natural " << best.natural->score << " palm gap " << 1000 * best.palm_gap
              << " mm, flexion plane tilt " << FlexionPlaneTiltDeg(hand, best) << " deg, epsilon "
              << best.epsilon << "\n";
    EXPECT_LE(best.palm_gap, 2e-3) << h.name;
    EXPECT_LE(FlexionPlaneTiltDeg(hand, best), 20.0) << h.name;
    EXPECT_TRUE(best.force_closure) << h.name;
  }
}

TEST(SeatPalm, BringsThePalmOntoTheBottleWhereTheFirstContactApproachStopsShort) {
  const hand::HandModel hand = hand::BuiltInHand("human");
  const Handle bottle{"bottle", testing::Bottle(), 0.08, 0.24};
  PlanRequest r = HandleRequest(bottle);
  r.settings.grasps = 60;
  const PlanResult seated = Plan(r, hand);
  r.settings.approach_mode = ApproachMode::kFirstContact;
  const PlanResult first = Plan(r, hand);
  const auto palm_share = [](const PlanResult& p) {
    int touching = 0, usable = 0;
    for (const GraspResult& g : p.grasps) {
      if (!g.usable()) continue;
      ++usable;
      touching += g.palm_gap <= 2e-3;
    }
    return usable ? static_cast<double>(touching) / usable : 0.0;
  };
  ASSERT_GT(seated.summary.usable, 0);
  ASSERT_GT(first.summary.usable, 0);
  std::cout << "palm touching: seated " << palm_share(seated) << ", first contact "
            << palm_share(first) << "\n";
  EXPECT_GT(palm_share(seated), 0.5);
  EXPECT_LT(palm_share(first), palm_share(seated));
}

TEST(Plan, GivesTheSameGroupsAndScoresWhateverTheThreadCount) {
  const hand::HandModel hand = hand::BuiltInHand("human");
  PlanRequest r = HandleRequest({"bottle", testing::Bottle(), 0.08, 0.24});
  r.settings.grasps = 700;  // two rounds: the second samples near the first's good rolls
  r.settings.threads = 1;
  const PlanResult one = Plan(r, hand);
  r.settings.threads = 3;
  const PlanResult three = Plan(r, hand);
  ASSERT_EQ(one.grasps.size(), three.grasps.size());
  ASSERT_GT(one.summary.groups, 1);
  for (std::size_t i = 0; i < one.grasps.size(); ++i) {
    EXPECT_EQ(one.grasps[i].id, three.grasps[i].id);
    EXPECT_EQ(one.grasps[i].roll, three.grasps[i].roll);
    EXPECT_EQ(one.grasps[i].group, three.grasps[i].group);
    EXPECT_EQ(one.grasps[i].natural.has_value(), three.grasps[i].natural.has_value());
    if (one.grasps[i].natural) {
      EXPECT_EQ(one.grasps[i].natural->score, three.grasps[i].natural->score);
    }
  }
}

}  // namespace
}  // namespace graspsim::planner
