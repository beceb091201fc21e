// Marching tetrahedra: a sampled sphere becomes a closed, outward-wound mesh on the sphere, two
// touching blobs stay edge-manifold, and malformed grids are refused with their sizes.
#include "sim/iso_surface.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <numbers>

#include "sim/error.h"
#include "sim/mesh_topology.h"

namespace graspsim::sim {
namespace {

using Eigen::Vector3d;

ScalarGrid Sample(const std::function<double(const Vector3d&)>& f, const Vector3d& lo, double cell,
                  int n) {
  ScalarGrid grid;
  grid.origin = lo;
  grid.cell = cell;
  grid.size = Eigen::Vector3i::Constant(n);
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) grid.values.push_back(f(grid.point(i, j, k)));
  return grid;
}

double SignedVolume(const TriangleMesh& m) {
  double v = 0;
  for (const auto& t : m.triangles)
    v += m.vertices[t[0]].dot(m.vertices[t[1]].cross(m.vertices[t[2]])) / 6;
  return v;
}

TEST(IsoSurface, OfASampledSphereIsClosedOutwardAndOnTheSphere) {
  const double r = 0.3;
  const ScalarGrid grid = Sample([&](const Vector3d& p) { return p.norm() - r; },
                                 Vector3d::Constant(-0.5), 0.05, 21);
  const TriangleMesh mesh = IsoSurface(grid, 0.0);
  const MeshTopology topology = AnalyzeTopology(mesh);
  EXPECT_TRUE(topology.closed());
  EXPECT_EQ(topology.components, 1);
  // linear interpolation of an exact distance field puts every vertex within the chord error
  for (const Vector3d& v : mesh.vertices) EXPECT_NEAR(v.norm(), r, 0.05 * 0.05 / r);
  const double ball = 4.0 / 3.0 * std::numbers::pi * r * r * r;
  EXPECT_NEAR(SignedVolume(mesh), ball, 0.03 * ball);  // > 0: wound outward
}

TEST(IsoSurface, FollowsTheLevelAndTheSideThatIsInside) {
  const ScalarGrid grid = Sample([](const Vector3d& p) { return p.norm(); },
                                 Vector3d::Constant(-0.5), 0.05, 21);
  const TriangleMesh small = IsoSurface(grid, 0.2), large = IsoSurface(grid, 0.35);
  EXPECT_GT(SignedVolume(large), 4 * SignedVolume(small));
  EXPECT_GT(SignedVolume(small), 0);
  // the complement (inside = larger values) winds the other way
  ScalarGrid negated = grid;
  for (double& v : negated.values) v = -v;
  const TriangleMesh inverted = IsoSurface(negated, -0.2);
  EXPECT_NEAR(SignedVolume(inverted), -SignedVolume(small), 1e-12);
}

TEST(IsoSurface, KeepsTwoBlobsThatTouchAtACornerEdgeManifold) {
  // two balls meeting at one point: the ambiguous cells in between must not share edges badly
  const ScalarGrid grid = Sample(
      [](const Vector3d& p) {
        return std::min((p - Vector3d::Constant(-0.17)).norm(), (p - Vector3d::Constant(0.17)).norm()) -
               0.29;
      },
      Vector3d::Constant(-0.6), 0.04, 31);
  const MeshTopology topology = AnalyzeTopology(IsoSurface(grid, 0.0));
  EXPECT_TRUE(topology.closed());
  EXPECT_EQ(topology.non_manifold_edges, 0);
}

TEST(IsoSurface, IsEmptyWhenNothingIsInsideAndOpenWhenTheBoundaryIs) {
  const ScalarGrid outside = Sample([](const Vector3d&) { return 1.0; }, Vector3d::Zero(), 0.1, 4);
  EXPECT_TRUE(IsoSurface(outside, 0.0).empty());
  // a half space cut by the grid: the boundary samples below the plane are inside
  const ScalarGrid half = Sample([](const Vector3d& p) { return p.z() - 0.15; }, Vector3d::Zero(), 0.1, 4);
  EXPECT_GT(AnalyzeTopology(IsoSurface(half, 0.0)).boundary_edges, 0);
}

TEST(IsoSurface, RefusesAGridWhoseValuesDoNotMatchItsSize) {
  ScalarGrid grid;
  grid.size = Eigen::Vector3i(3, 3, 3);
  grid.cell = 0.1;
  grid.values.assign(26, 0.0);
  try {
    IsoSurface(grid, 0.0);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("26 values"), std::string::npos) << e.what();
  }
  grid.values.assign(27, 0.0);
  grid.cell = 0;
  EXPECT_THROW(IsoSurface(grid, 0.0), InputError);
}

}  // namespace
}  // namespace graspsim::sim
