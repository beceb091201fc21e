// app::ShakeGrasps in exact mode on several threads: the same outcomes bit for bit as on one.
// Slow: the exact distance kernels run per triangle in every step, and in the sanitizer tree
// (-O1) this one test took 476 s against 8.6 s in Release; TSan checks the shake's threads in
// shake_tests.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "planner/app/app.h"

namespace graspsim::app {
namespace {

const std::string kScenes = std::string(GRASPSIM_SOURCE_DIR) + "/scenes/";

TEST(ShakeGrasps, GivesBitwiseTheSameOutcomesOnOneThreadAsOnThree) {
  planner::SceneSpec scene = planner::LoadScene(kScenes + "cylinder.yaml");
  scene.planner.grasps = 40;
  scene.planner.threads = 2;
  scene.shake.params.mode = planner::ShakeMode::kExactMesh;  // many bodies, several threads
  scene.shake.params.timestep_s = planner::kExactTimestep;
  scene.shake.params.duration_s = 0.05;
  scene.shake.params.oscillation_s = 0.05;
  const SceneMeshes meshes = PrepareSceneMeshes(scene);
  const PlannedScene plan = PlanScene(scene, meshes);
  std::vector<planner::GraspResult> one = plan.result.grasps, three = plan.result.grasps;
  const std::vector<int> a = ShakeGrasps(scene, meshes, plan.hand, plan.request.X_WP, one, 4, 1);
  const std::vector<int> b = ShakeGrasps(scene, meshes, plan.hand, plan.request.X_WP, three, 4, 3);
  ASSERT_EQ(a.size(), 4u) << "the case needs four usable grasps";
  ASSERT_EQ(a, b);
  for (int i : a) {
    ASSERT_TRUE(one[i].shake && three[i].shake) << i;
    EXPECT_EQ(one[i].shake->passed, three[i].shake->passed) << i;
    EXPECT_EQ(one[i].shake->slip_m, three[i].shake->slip_m) << i;  // bitwise
    EXPECT_EQ(one[i].shake->slip_angle_rad, three[i].shake->slip_angle_rad) << i;
    EXPECT_EQ(one[i].shake->worst_time_s, three[i].shake->worst_time_s) << i;
    EXPECT_EQ(one[i].shake->verdict, three[i].shake->verdict) << i;
  }
}

}  // namespace
}  // namespace graspsim::app
