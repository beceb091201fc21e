// Whole plans with the built-in human hand on generated parts (the paper's Figure 6 setting).
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include "hand/hand_model.h"
#include "hand/kinematics.h"
#include "planner/plan.h"
#include "sim/collision_world.h"
#include "tests/planner/test_meshes.h"

namespace graspsim::planner {
namespace {

using Eigen::Isometry3d;
using Eigen::Vector3d;

PlanRequest CylinderTop(sim::QueryMode mode, int grasps) {
  PlanRequest r;
  r.part_mesh_P = testing::Cylinder(0.035, 0.12, 48, 4);
  r.grip = "Spherical Grip";
  r.approach.point_W = Vector3d(0.005, 0, 0.2);  // off the axis: see plan_scenes_slow_test
  r.settings.grasps = grasps;
  r.settings.query_mode = mode;
  r.quality.torque_origin = Vector3d(0, 0, 0.06);
  r.quality.torque_scale = std::hypot(0.035, 0.06);
  return r;
}

TEST(HumanHandPlan, SphericalGripOnACylinderTopFindsForceClosureGrasps) {
  const hand::HandModel hand = hand::BuiltInHand("human");
  PlanRequest r = CylinderTop(sim::QueryMode::kFast, 100);
  r.settings.threads = 2;
  const PlanResult result = Plan(r, hand);
  std::cout << FormatSummary(result.summary);
  EXPECT_GE(result.summary.force_closure, 25) << "at least a quarter in force closure";
  const GraspResult& best = result.grasps.front();
  ASSERT_TRUE(best.usable()) << best.rejection;
  // contacts on the cylinder's surface: on the side (r = 0.035) or on a cap (z = 0 or 0.12)
  for (const Contact& c : best.contacts) {
    const double radial = std::hypot(c.p_W.x(), c.p_W.y());
    const double d = std::min({std::abs(radial - 0.035), std::abs(c.p_W.z()), std::abs(c.p_W.z() - 0.12)});
    EXPECT_LT(d, 1e-3) << c.link << " at " << c.p_W.transpose();
  }
  // no link penetrates the part
  sim::CollisionWorld world;
  world.AddMesh(sim::CollisionMesh::Build(r.part_mesh_P), Isometry3d::Identity());
  const auto X_WL = hand::LinkPoses(hand, best.X_WH(), best.joints);
  for (const hand::PlacedShape& ps : hand::ShapePoses(hand, X_WL)) {
    const auto c = world.Closest(hand.links()[ps.link].shapes[ps.shape].shape, ps.X_WS, 0, 1e-3);
    if (c) {
      EXPECT_GT(c->distance, -r.settings.contact_tolerance) << hand.links()[ps.link].name;
    }
  }
}

}  // namespace
}  // namespace graspsim::planner
