// Pictures of grasps: a two-hand grasp draws both hands.
#include "planner/render/grasp_render.h"

#include <gtest/gtest.h>

#include "hand/hand_model.h"
#include "planner/render/hand_render.h"

namespace graspsim::planner {
namespace {

TEST(GraspScene, DrawsTheSecondHandOfATwoHandGraspWhenItIsGiven) {
  const hand::HandModel right = hand::BuiltInHand("human");
  const hand::HandModel left = hand::BuiltInHand("human", hand::Side::kLeft);
  PlanRequest request;
  request.part_mesh_P.vertices = {{0, 0, 0}, {0.1, 0, 0}, {0, 0.1, 0}};
  request.part_mesh_P.triangles = {{0, 1, 2}};
  GraspResult g;
  g.joints = Eigen::VectorXd::Zero(right.num_dofs());
  // the hand is drawn as its collision primitives: capsules and RSS
  const auto count = [](const sim::RenderScene& r) { return r.capsules.size() + r.rsses.size(); };
  const std::size_t one = count(GraspScene(request, right, g));
  ASSERT_GT(one, 0u);
  HandPair pair;
  pair.second.joints = Eigen::VectorXd::Zero(left.num_dofs());
  pair.second.p_WH = Eigen::Vector3d(0.5, 0, 0);
  g.pair = pair;
  EXPECT_EQ(count(GraspScene(request, right, g)), one) << "no second hand model given";
  sim::RenderScene hand_only;
  AddHandToScene(hand_only, left, pair.second.joints, pair.second.X_WH());
  const sim::RenderScene both = GraspScene(request, right, g, &left);
  ASSERT_EQ(count(both), one + count(hand_only));
  // the second hand's primitives sit where its palm is, half a metre from the first's
  ASSERT_FALSE(hand_only.capsules.empty());
  EXPECT_TRUE(both.capsules.back().X_WS.isApprox(hand_only.capsules.back().X_WS));
  EXPECT_GT(both.capsules.back().X_WS.translation().x(), 0.3);
}

}  // namespace
}  // namespace graspsim::planner
