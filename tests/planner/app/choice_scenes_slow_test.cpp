// Distinct grasps on the shipped scenes: the best grasps of the first five groups differ
// pairwise by more than the group distance (planner/grouping.h), ranked by epsilon or by
// human-likeness.
#include <gtest/gtest.h>

#include <iostream>

#include "planner/app/app.h"
#include "planner/grouping.h"
#include "planner/plan.h"
#include "planner/scene/scene.h"

namespace graspsim::planner {
namespace {

const std::string kScenes = std::string(GRASPSIM_SOURCE_DIR) + "/scenes/";

void ExpectFiveDistinctGroups(const std::string& file, RankBy rank_by, int grasps) {
  const SceneSpec scene = LoadScene(kScenes + file);
  const app::SceneMeshes meshes = app::PrepareSceneMeshes(scene);
  const hand::HandModel hand = app::SceneHand(scene);
  PlanRequest request = app::ScenePlanRequest(scene, meshes, hand);
  request.settings.grasps = grasps;
  request.settings.threads = 2;
  request.settings.rank_by = rank_by;
  const PlanResult result = Plan(request, hand);
  std::cout << file << " by " << ToString(rank_by) << ":\n"
            << FormatSummary(result.summary) << FormatBestOfGroups(result.grasps, 5);
  const std::vector<int> leaders = GroupLeaders(result.grasps, 5);
  ASSERT_EQ(leaders.size(), 5u) << file << ": fewer than five groups of usable grasps";
  const double distance = request.settings.group_distance;
  for (std::size_t a = 0; a < leaders.size(); ++a) {
    EXPECT_TRUE(result.grasps[leaders[a]].usable());
    for (std::size_t b = a + 1; b < leaders.size(); ++b)
      EXPECT_GT(GraspDistance(result.grasps[leaders[a]], result.grasps[leaders[b]],
                              hand.size().length_m),
                distance)
          << file << ": groups " << a + 1 << " and " << b + 1;
  }
}

TEST(DistinctGrasps, TheFirstFiveGroupsOfTheCylinderSceneDifferPairwiseByMoreThanTheDistance) {
  ExpectFiveDistinctGroups("cylinder.yaml", RankBy::kEpsilon, 400);
  ExpectFiveDistinctGroups("cylinder.yaml", RankBy::kNatural, 400);
}

TEST(DistinctGrasps, TheFirstFiveGroupsOfTheCemBoxSceneDifferPairwiseByMoreThanTheDistance) {
  ExpectFiveDistinctGroups("cem_box.yaml", RankBy::kEpsilon, 600);
  ExpectFiveDistinctGroups("cem_box.yaml", RankBy::kNatural, 600);
}

}  // namespace
}  // namespace graspsim::planner
