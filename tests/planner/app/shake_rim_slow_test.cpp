// The links mode on the shipped cylinder scene: the human hand's Spherical Grip from the top of a
// 70 x 150 mm cylinder (0.3 kg) puts the fingertips on the top face's rim, a sharp edge. A rigid
// fingertip rolls over an edge under any moment; the skin's patch resists rolling
// (planner::ShakeParams::patch_rolling, contact_patch_radius_m), as a soft fingertip's does,
// where each trial squeezes for its own load; the grip for the whole test holds them either way.
#include <gtest/gtest.h>

#include <iostream>
#include <string>
#include <vector>

#include "planner/app/app.h"
#include "planner/plan.h"
#include "planner/shake/shake.h"

namespace graspsim::app {
namespace {

TEST(ShakeLinksScene, FingertipsOnTheCylindersRimHoldByTheirPatchesResistanceToRolling) {
  planner::SceneSpec scene =
      planner::LoadScene(std::string(GRASPSIM_SOURCE_DIR) + "/scenes/cylinder.yaml");
  const SceneMeshes meshes = PrepareSceneMeshes(scene);
  const hand::HandModel hand = SceneHand(scene);
  planner::PlanRequest r = ScenePlanRequest(scene, meshes, hand);
  r.settings.threads = 2;
  const planner::PlanResult plan = planner::Plan(r, hand);
  std::vector<planner::GraspResult> best;
  for (const planner::GraspResult& g : plan.grasps)
    if (g.usable() && best.size() < 4) best.push_back(g);
  ASSERT_EQ(best.size(), 4u) << "the plan found too few usable grasps";
  const planner::ShakePart part = SceneShakePart(scene, meshes, r.X_WP);
  planner::ShakeParams p = scene.shake.params;
  p.mode = planner::ShakeMode::kExactLinks;
  p.timestep_s = planner::kLinksTimestep;
  p.solver_iterations = planner::kLinksSolverIterations;
  // each trial squeezed for its own load by the grip rule (session 14's grip): the rolling
  // decides
  p.task_grip = false;
  p.least_force_grip = false;
  int held = 0, held_rigid = 0;
  for (const planner::ShakeReport& rep : planner::ShakeGrasps(hand, best, part, p, 2)) {
    held += rep.outcome.passed;
    // the squeeze their loads need is within the fingers' strength: not what decides it
    EXPECT_EQ(rep.outcome.strength_limited_trials, 0) << rep.outcome.verdict;
    std::cout << "rolling resisted: " << rep.outcome.verdict << "\n";
  }
  p.patch_rolling = false;
  for (const planner::ShakeReport& rep : planner::ShakeGrasps(hand, best, part, p, 2)) {
    held_rigid += rep.outcome.passed;
    std::cout << "rolling free: " << rep.outcome.verdict << "\n";
  }
  // measured: 4 of 4 with the patch's rolling resistance, 1 of 4 without (the others turn
  // 10 deg out over the rim in the -y trial)
  EXPECT_GE(held, 3);
  EXPECT_LE(held_rigid, held - 2);
  // the default grip, set for the whole test (every trial squeezes as hard as the hardest
  // needs, ShakeParams::task_grip) holds them even on rigid fingertips, measured: 4 of 4
  p.task_grip = true;
  p.least_force_grip = true;
  int held_task = 0;
  for (const planner::ShakeReport& rep : planner::ShakeGrasps(hand, best, part, p, 2)) {
    held_task += rep.outcome.passed;
    std::cout << "rolling free, the task's grip: " << rep.outcome.verdict << "\n";
  }
  EXPECT_GE(held_task, 3);
}

}  // namespace
}  // namespace graspsim::app
