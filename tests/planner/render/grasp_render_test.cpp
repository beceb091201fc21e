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
  const std::size_t one = GraspScene(request, right, g).meshes.size();
  HandPair pair;
  pair.second.joints = Eigen::VectorXd::Zero(left.num_dofs());
  pair.second.p_WH = Eigen::Vector3d(0.5, 0, 0);
  g.pair = pair;
  EXPECT_EQ(GraspScene(request, right, g).meshes.size(), one) << "no second hand model given";
  sim::RenderScene hand_only;
  AddHandToScene(hand_only, left, pair.second.joints, pair.second.X_WH());
  const sim::RenderScene both = GraspScene(request, right, g, &left);
  ASSERT_EQ(both.meshes.size(), one + hand_only.meshes.size());
  // the second hand's meshes sit where its palm is
  EXPECT_TRUE(both.meshes.back().X_WM.isApprox(hand_only.meshes.back().X_WM));
}

}  // namespace
}  // namespace graspsim::planner
