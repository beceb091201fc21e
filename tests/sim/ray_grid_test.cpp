// The ray-triangle test and the grid of parallel rays: the grid's nearest hit is the brute-force
// one bit for bit, rays aimed exactly at vertices and edges included.
#include "sim/ray_grid.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <random>
#include <vector>

#include "tests/sim/mesh_test_shapes.h"

namespace graspsim::sim {
namespace {

using Eigen::Vector3d;

// the nearest hit over every triangle
std::optional<double> BruteForce(const TriangleMesh& m, const Vector3d& o, const Vector3d& d) {
  std::optional<double> best;
  for (const Eigen::Vector3i& f : m.triangles) {
    const std::optional<double> t = RayTriangle(o, d, m.vertices[f[0]], m.vertices[f[1]], m.vertices[f[2]]);
    if (t && (!best || *t < *best)) best = t;
  }
  return best;
}

TEST(RayTriangle, HitsInsideTheTriangleFromEitherSideAndMissesBesideAndBehind) {
  const Vector3d a(0, 0, 0), b(1, 0, 0), c(0, 1, 0);
  const auto down = RayTriangle(Vector3d(0.2, 0.3, 2), -Vector3d::UnitZ(), a, b, c);
  ASSERT_TRUE(down);
  EXPECT_DOUBLE_EQ(*down, 2);
  EXPECT_TRUE(RayTriangle(Vector3d(0.2, 0.3, -1), Vector3d::UnitZ(), a, b, c));
  EXPECT_FALSE(RayTriangle(Vector3d(0.8, 0.8, 2), -Vector3d::UnitZ(), a, b, c));  // beside
  EXPECT_FALSE(RayTriangle(Vector3d(0.2, 0.3, 2), Vector3d::UnitZ(), a, b, c));   // behind
}

TEST(ParallelRays, GivesTheBruteForceAnswersBitForBitIncludingRaysThroughVerticesAndEdges) {
  // a sphere of 2,400 triangles in a random pose, rays of one direction from random points and
  // from points aimed exactly at vertices and edge midpoints (where the binning's bounds matter)
  TriangleMesh m = testing::UvSphere(0.05, 30, 40);
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(0.7, Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  X.translation() = Vector3d(0.3, -0.2, 0.9);
  for (Vector3d& v : m.vertices) v = X * v;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> uniform(-1, 1);
  int hits = 0, checked = 0;
  for (int dir = 0; dir < 12; ++dir) {
    const Vector3d d = Vector3d(uniform(rng), uniform(rng), uniform(rng)).normalized();
    const ParallelRays rays(m, d);
    std::vector<Vector3d> targets;
    for (int k = 0; k < 200; ++k)
      targets.push_back(X * (0.06 * Vector3d(uniform(rng), uniform(rng), uniform(rng))));
    for (int k = 0; k < 100; ++k) {
      const Eigen::Vector3i& f = m.triangles[(k * 37) % m.triangles.size()];
      targets.push_back(m.vertices[f[0]]);
      targets.push_back(0.5 * (m.vertices[f[1]] + m.vertices[f[2]]));
    }
    for (const Vector3d& target : targets) {
      const Vector3d o = target - 0.2 * d;
      const std::optional<double> slow = BruteForce(m, o, d);
      const std::optional<double> fast = rays.Cast(o);
      ASSERT_EQ(slow.has_value(), fast.has_value()) << "direction " << dir << " from " << o.transpose();
      if (slow) {
        EXPECT_EQ(*slow, *fast);
        ++hits;
      }
      ++checked;
    }
  }
  EXPECT_EQ(checked, 12 * 400);
  EXPECT_GT(hits, 12 * 200);  // every vertex and edge ray, and some of the random ones
  EXPECT_FALSE(ParallelRays(TriangleMesh{}, Vector3d::UnitZ()).Cast(Vector3d::Zero()));
  EXPECT_TRUE(ParallelRays(TriangleMesh{}, Vector3d::UnitZ()).Candidates(Vector3d::Zero()).empty());
}

}  // namespace
}  // namespace graspsim::sim
