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

// the best grasps of the first five groups (at least `at_least` groups) differ pairwise by more
// than the group distance
void ExpectDistinctGroups(const std::string& file, RankBy rank_by, int grasps, int at_least) {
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
  ASSERT_GE(static_cast<int>(leaders.size()), at_least) << file << ": too few groups";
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
  ExpectDistinctGroups("cylinder.yaml", RankBy::kEpsilon, 400, 5);
  ExpectDistinctGroups("cylinder.yaml", RankBy::kNatural, 400, 5);
}

// The CEM box's obstacles and path leave two windows of rolls (measured: 2 groups in 300, 600
// and 1500 samples at 40 mm, 3 at 20 mm): its groups, however few, are distinct.
TEST(DistinctGrasps, TheGroupsOfTheCemBoxSceneDifferPairwiseByMoreThanTheDistance) {
  ExpectDistinctGroups("cem_box.yaml", RankBy::kEpsilon, 600, 2);
  ExpectDistinctGroups("cem_box.yaml", RankBy::kNatural, 600, 2);
}

}  // namespace
}  // namespace graspsim::planner
