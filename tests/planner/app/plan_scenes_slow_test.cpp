// Whole plans on the shipped scenes with the built-in human hand: the paper's Figure 6 (the
// Spherical Grip on the cylinder's top) and the CEM box (Cylindrical Power Grip, obstacles and
// an assembly path); determinism across thread counts; fast and reference paths agree.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include "hand/kinematics.h"
#include "planner/plan.h"
#include "planner/scene/scene.h"
#include "planner/app/app.h"
#include "sim/collision_world.h"

namespace graspsim::planner {
namespace {

using Eigen::Vector3d;

const std::string kScenes = std::string(GRASPSIM_SOURCE_DIR) + "/scenes/";

// a shipped scene's request and hand, as every front end builds them (app/app.h)
struct ScenePlan {
  PlanRequest request;
  hand::HandModel hand;
};

ScenePlan PrepareScenePlan(const SceneSpec& scene) {
  const app::SceneMeshes meshes = app::PrepareSceneMeshes(scene);
  hand::HandModel hand = app::SceneHand(scene);
  PlanRequest request = app::ScenePlanRequest(scene, meshes, hand);
  return {std::move(request), std::move(hand)};
}

ScenePlan Cylinder(int grasps) {
  // the scene as shipped: its point is 5 mm off the centre of the top face (at the exact centre
  // every roll gives the same grasp, the cylinder being symmetric about the approach line)
  ScenePlan plan = PrepareScenePlan(LoadScene(kScenes + "cylinder.yaml"));
  plan.request.settings.grasps = grasps;
  plan.request.settings.threads = 2;
  return plan;
}

// smallest signed distance of the hand's shapes to mesh `index` of a world (m)
double HandClearance(const hand::HandModel& hand, const GraspResult& g,
                     const sim::CollisionWorld& world, int index) {
  double best = 1e9;
  const auto X_WL = hand::LinkPoses(hand, g.X_WH(), g.joints);
  for (const hand::PlacedShape& ps : hand::ShapePoses(hand, X_WL)) {
    const auto c = world.Closest(hand.links()[ps.link].shapes[ps.shape].shape, ps.X_WS, index, 0.01);
    if (c) best = std::min(best, c->distance);
  }
  return best;
}

TEST(CylinderScene, SphericalGripOnTheTopIsMostlyForceClosureAndTheBestGraspTouchesWithoutPenetrating) {
  // the paper's first-contact approach (palm seating, the default, trades force closure at
  // random rolls for the palm on the top face: measured 17 of these 60 samples)
  ScenePlan plan = Cylinder(60);
  plan.request.settings.approach_mode = ApproachMode::kFirstContact;
  const PlanResult result = Plan(plan.request, plan.hand);
  std::cout << FormatSummary(result.summary);
  EXPECT_GE(result.summary.force_closure, 30) << "at least half of the samples";
  const GraspResult& best = result.grasps.front();
  ASSERT_TRUE(best.usable()) << best.rejection;
  EXPECT_GE(best.contacts.size(), 4u);
  sim::CollisionWorld world;
  world.AddMesh(sim::CollisionMesh::Build(plan.request.part_mesh_P), plan.request.X_WP);
  for (const Contact& c : best.contacts) {
    // on the part's surface: the point is on the mesh, the normal is the inward face normal
    const Vector3d p_P = plan.request.X_WP.inverse() * c.p_W;
    const double radial = std::hypot(p_P.x(), p_P.y());
    const double off = std::min({std::abs(radial - 0.035), std::abs(p_P.z()), std::abs(p_P.z() - 0.15)});
    EXPECT_LT(off, 2e-3) << c.link << " at " << p_P.transpose();
  }
  const double tol = plan.request.settings.contact_tolerance;
  EXPECT_GT(HandClearance(plan.hand, best, world, 0), -tol);
  EXPECT_LT(HandClearance(plan.hand, best, world, 0), 2 * tol);
}

TEST(CylinderScene, NoFinalHandPenetratesTheTable) {
  const ScenePlan plan = Cylinder(30);
  const PlanResult result = Plan(plan.request, plan.hand);
  sim::CollisionWorld world;
  for (const PlanObstacle& o : plan.request.obstacles)
    world.AddMesh(sim::CollisionMesh::Build(o.mesh_B), o.X_WB);
  ASSERT_GT(world.num_meshes(), 0) << "the scene has a table";
  int checked = 0;
  for (const GraspResult& g : result.grasps) {
    if (!g.usable()) continue;
    ++checked;
    for (int i = 0; i < world.num_meshes(); ++i)
      EXPECT_GT(HandClearance(plan.hand, g, world, i), 0) << "grasp " << g.id;
  }
  EXPECT_GT(checked, 0) << "no usable grasp to check";
}

TEST(CemBoxScene, CylindricalPowerGripFindsUsableGraspsAndChecksEveryPathPose) {
  ScenePlan plan = PrepareScenePlan(LoadScene(kScenes + "cem_box.yaml"));
  plan.request.settings.grasps = 60;
  plan.request.settings.threads = 2;
  const PlanResult result = Plan(plan.request, plan.hand);
  std::cout << FormatSummary(result.summary);
  EXPECT_GE(result.summary.force_closure, 5);
  // the scene is only useful if some force-closure grasps also clear the cavity all along the
  // path (with the cross member at 150 mm above the shelf none did)
  EXPECT_GE(result.summary.usable, 2);
  ASSERT_FALSE(result.grasps.empty());
  EXPECT_TRUE(result.grasps.front().usable()) << result.grasps.front().rejection;
  // no usable grasp's hand touches an obstacle at any pose of the path
  sim::CollisionWorld world;
  for (const PlanObstacle& o : plan.request.obstacles)
    world.AddMesh(sim::CollisionMesh::Build(o.mesh_B), o.X_WB);
  for (const GraspResult& g : result.grasps) {
    if (!g.usable()) {
      EXPECT_FALSE(g.rejection.empty());
      continue;
    }
    for (const Eigen::Isometry3d& X_WP : plan.request.assembly_path) {
      GraspResult moved = g;
      const Eigen::Isometry3d X_WH = X_WP * plan.request.X_WP.inverse() * g.X_WH();
      moved.p_WH = X_WH.translation();
      moved.q_WH = Eigen::Quaterniond(X_WH.linear());
      for (int i = 0; i < world.num_meshes(); ++i)
        EXPECT_GT(HandClearance(plan.hand, moved, world, i), 0) << "grasp " << g.id;
    }
  }
}

TEST(ReferencePath, AgreesWithTheFastPathOnTheSameSamples) {
  ScenePlan plan = Cylinder(1);
  const Planner fast(plan.request, plan.hand);
  plan.request.settings.query_mode = sim::QueryMode::kReference;
  const Planner reference(plan.request, plan.hand);
  Planner::Worker wf = fast.MakeWorker(), wr = reference.MakeWorker();
  int compared = 0;
  for (int i = 0; i < 12; ++i) {
    const GraspResult a = fast.RunSample(wf, i);
    const GraspResult b = reference.RunSample(wr, i);
    EXPECT_NEAR(a.approach_distance, b.approach_distance, 2e-4) << "sample " << i;
    EXPECT_LT((a.joints - b.joints).cwiseAbs().maxCoeff(), 5e-3) << "sample " << i;
    ASSERT_EQ(a.contacts.size(), b.contacts.size()) << "sample " << i;
    for (std::size_t k = 0; k < a.contacts.size(); ++k) {
      EXPECT_EQ(a.contacts[k].link, b.contacts[k].link);
      EXPECT_LT((a.contacts[k].p_W - b.contacts[k].p_W).norm(), 1e-3);
      EXPECT_GT(a.contacts[k].n_W.dot(b.contacts[k].n_W), std::cos(0.05));
    }
    EXPECT_EQ(a.force_closure, b.force_closure) << "sample " << i;
    if (a.force_closure) {
      EXPECT_NEAR(a.epsilon, b.epsilon, 2e-3 + 0.05 * b.epsilon) << "sample " << i;
    }
    ++compared;
  }
  EXPECT_EQ(compared, 12);
}

}  // namespace
}  // namespace graspsim::planner

namespace graspsim::planner {
namespace {

TEST(TunnelConsoleScene, SphericalGripOnTheGrabHandleFindsUsableGrasps) {
  ScenePlan plan = PrepareScenePlan(LoadScene(kScenes + "tunnel_console.yaml"));
  plan.request.settings.grasps = 60;
  plan.request.settings.threads = 2;
  const PlanResult result = Plan(plan.request, plan.hand);
  std::cout << FormatSummary(result.summary);
  EXPECT_GE(result.summary.usable, 1);
  ASSERT_FALSE(result.grasps.empty());
  EXPECT_TRUE(result.grasps.front().usable()) << result.grasps.front().rejection;
}

TEST(CylinderScene, RankingByVolumeOrdersTheUsableGraspsByTheirHullVolume) {
  ScenePlan plan = Cylinder(16);
  plan.request.settings.rank_by = RankBy::kVolume;
  const PlanResult result = Plan(plan.request, plan.hand);
  double previous = 1e300;
  int usable = 0;
  for (const GraspResult& g : result.grasps) {
    if (!g.usable()) break;
    ++usable;
    EXPECT_TRUE(g.volume_computed);
    EXPECT_GT(g.volume, 0);
    EXPECT_LE(g.volume, previous);
    previous = g.volume;
  }
  EXPECT_GT(usable, 0);
}

}  // namespace
}  // namespace graspsim::planner
