// Cost of the pictures' human hand: hand::HandSkin (smooth union of the link shapes, marching
// tetrahedra) per hand at several grid cells, and a whole grasp picture (skin, chosen view,
// 800 x 600 at supersample 2) against the old one (link shapes, fixed view). One thread.

#include <benchmark/benchmark.h>

#include "hand/hand_skin.h"
#include "planner/render/grasp_render.h"
#include "tests/planner/test_meshes.h"

namespace {

using graspsim::hand::HandModel;

const HandModel& Hand() {
  static const HandModel hand = graspsim::hand::BuiltInHand("human");
  return hand;
}

// arg 0: grid cell in tenths of a millimetre; arg 1: grip index (closed)
void BM_HandSkin(benchmark::State& state) {
  graspsim::hand::SkinParams params;
  params.cell_m = state.range(0) * 1e-4;
  const graspsim::hand::Grip& grip = Hand().grips()[state.range(1)];
  int triangles = 0;
  for (auto _ : state) {
    const graspsim::sim::TriangleMesh skin =
        graspsim::hand::HandSkin(Hand(), Eigen::Isometry3d::Identity(), grip.q_closed, params);
    triangles = skin.num_triangles();
    benchmark::DoNotOptimize(skin.vertices.data());
  }
  state.counters["triangles"] = triangles;
  state.SetLabel(grip.name);
}
BENCHMARK(BM_HandSkin)
    ->ArgsProduct({{10, 15, 20}, {0, 6}})
    ->Unit(benchmark::kMillisecond);

// arg 0: 1 = skin and chosen view (the new pictures), 0 = links and the fixed iso view
void BM_GraspPicture(benchmark::State& state) {
  graspsim::planner::PlanRequest request;
  request.part_mesh_P = graspsim::planner::testing::Bottle(64);
  graspsim::planner::GraspResult grasp;
  grasp.joints = Hand().GetGrip("Cylindrical Power Grip").q_closed;
  grasp.p_WH = Eigen::Vector3d(0.09, 0, 0.08);
  grasp.q_WH = Eigen::Quaterniond(Eigen::AngleAxisd(-1.5708, Eigen::Vector3d::UnitY()));
  grasp.contacts = {{Eigen::Vector3d(0.035, 0, 0.08), -Eigen::Vector3d::UnitX(), "palm"},
                    {Eigen::Vector3d(-0.02, 0.028, 0.09), Eigen::Vector3d(0.6, -0.8, 0), "index"},
                    {Eigen::Vector3d(-0.02, -0.028, 0.07), Eigen::Vector3d(0.6, 0.8, 0), "thumb"}};
  grasp.quality.mu = 0.5;
  graspsim::planner::GraspPictureOptions options;
  options.hand = state.range(0) ? graspsim::planner::HandLook::kSkin
                                : graspsim::planner::HandLook::kLinks;
  options.choose_view = state.range(0) != 0;
  graspsim::sim::Renderer renderer(800, 600, 2);
  for (auto _ : state) {
    const graspsim::sim::Image image = graspsim::planner::RenderGrasp(
        renderer, request, Hand(), grasp, -Eigen::Vector3d::UnitX(), options);
    benchmark::DoNotOptimize(image.bytes().data());
  }
  state.SetLabel(state.range(0) ? "skin, chosen view" : "links, fixed view");
}
BENCHMARK(BM_GraspPicture)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
