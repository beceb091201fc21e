// The feasibility colouring of a shipped scene through the app call every front end uses: the
// paper's tunnel console (Figure 2).
#include <gtest/gtest.h>

#include "planner/app/app.h"

namespace graspsim::app {
namespace {

using Eigen::Vector3d;

TEST(ColorScene, MarksTheTunnelConsoleSideAtTheLeversRedFreesSurfacesAndKeepsTheTopBlue) {
  const planner::SceneSpec scene =
      planner::LoadScene(std::string(GRASPSIM_SOURCE_DIR) + "/scenes/tunnel_console.yaml");
  const SceneMeshes meshes = PrepareSceneMeshes(scene);
  const ColorResult colour = ColorScene(scene, meshes);
  ASSERT_GT(colour.part_P.num_vertices(), meshes.part_P.num_vertices()) << "long edges are split";
  EXPECT_FALSE(colour.suggestions.empty());
  // PSD and the environment's clearance on the refined part, all obstacles and the levers alone
  const sim::TriangleMesh& part = colour.part_P;
  std::vector<sim::Obstacle> obstacles, levers;
  for (const PreparedObstacle& o : meshes.obstacles) {
    obstacles.push_back({o.mesh_B, o.X_WB});
    if (o.name == "gear_stick" || o.name == "handbrake") levers.push_back(obstacles.back());
  }
  ASSERT_EQ(levers.size(), 2u);
  const sim::FeasibilityParams& params = scene.color.params;
  const sim::FeasibilityScene all(obstacles);
  const std::vector<double> psd = all.PointwiseShortestDistance(part, scene.assembly_path, params);
  const std::vector<double> ec = all.EnvironmentClearance(part, colour.n_P, scene.assembly_path, params);
  const std::vector<double> psd_levers =
      sim::FeasibilityScene(levers).PointwiseShortestDistance(part, scene.assembly_path, params);
  const double red = scene.color.red, blue = scene.color.blue;
  int red_by_levers = 0, not_blue = 0, freed = 0, top = 0, top_blue = 0;
  for (int v = 0; v < part.num_vertices(); ++v) {
    ASSERT_GE(ec[v], psd[v] - 1e-12) << v;
    // the scene's colouring is the environment's clearance or the part's own, the nearer
    if (!std::isnan(colour.values[v])) {
      EXPECT_LE(colour.values[v], ec[v] + 1e-12) << v;
    }
    red_by_levers += psd_levers[v] <= red && psd[v] <= red;
    if (psd[v] < blue) {
      ++not_blue;
      freed += ec[v] >= blue;  // PSD penalises it, yet the normal (cone) is free
    }
    if (colour.n_P[v].z() > 0.95 && part.vertices[v].z() > 0.14) {
      ++top;
      top_blue += psd[v] >= blue && ec[v] >= blue;
    }
  }
  EXPECT_GT(red_by_levers, 20);
  EXPECT_GT(freed, not_blue / 10) << freed << " of " << not_blue;
  EXPECT_GT(top, 50);
  EXPECT_GT(top_blue, 0.9 * top);
}

}  // namespace
}  // namespace graspsim::app
