// Fast evaluation == reference evaluation on a few hundred random grasps of 3 to 12 contacts
// (8 edges): the benchmark's sets, so the speed it reports is for identical answers.

#include <gtest/gtest.h>

#include "planner/quality/quality.h"
#include "tests/planner/quality/random_contacts.h"

namespace graspsim::planner {
namespace {

TEST(EvaluateGrasp, MatchesTheReferenceOnThreeHundredRandomGraspsInEveryMode) {
  const QualityParams params = testing::RandomGraspParams();
  QualityParams with_volume = params;
  with_volume.need_volume = true;
  QualityParams ranking = params;
  ranking.exact_nonclosure_epsilon = false;
  double max_difference = 0.0;
  int closure = 0;
  for (int i = 0; i < 300; ++i) {
    const std::vector<Contact> contacts = testing::RandomGrasp(i);
    const GraspQuality reference = EvaluateGraspReference(contacts, params);
    const GraspQuality fast = EvaluateGrasp(contacts, params);
    const GraspQuality full = EvaluateGrasp(contacts, with_volume);
    const GraspQuality ranked = EvaluateGrasp(contacts, ranking);
    closure += reference.force_closure;
    max_difference = std::max(max_difference, std::abs(fast.epsilon - reference.epsilon));
    EXPECT_NEAR(fast.epsilon, reference.epsilon, 1e-9) << "grasp " << i;
    EXPECT_NEAR(full.epsilon, reference.epsilon, 1e-9) << "grasp " << i;
    EXPECT_NEAR(full.volume, reference.volume, 1e-9 * reference.volume) << "grasp " << i;
    EXPECT_EQ(fast.force_closure, reference.force_closure) << "grasp " << i;
    EXPECT_EQ(full.force_closure, reference.force_closure) << "grasp " << i;
    EXPECT_EQ(ranked.force_closure, reference.force_closure) << "grasp " << i;
    if (reference.force_closure) {
      EXPECT_NEAR(ranked.epsilon, reference.epsilon, 1e-9) << "grasp " << i;
    } else {
      EXPECT_GE(ranked.epsilon, reference.epsilon - 1e-12) << "grasp " << i;
      EXPECT_LE(ranked.epsilon, kForceClosureTolerance) << "grasp " << i;
    }
  }
  RecordProperty("force_closure_grasps", closure);
  RecordProperty("max_epsilon_difference", std::to_string(max_difference));
  EXPECT_GT(closure, 100);
  EXPECT_LT(closure, 290);
}

}  // namespace
}  // namespace graspsim::planner
