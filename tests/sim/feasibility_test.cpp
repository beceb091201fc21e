// Feasibility colouring: analytic distances and clearances, path minima, flawed meshes,
// determinism, suggestions, and the PLY encoding.

#include "sim/feasibility.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>
#include <map>
#include <set>

#include "sim/error.h"
#include "sim/mesh_geometry.h"
#include "sim/ply_writer.h"

namespace graspsim::sim {
namespace {

using Eigen::Isometry3d;
using Eigen::Vector3d;
using Eigen::Vector3i;

// A square of side 2*half in the plane z = 0 of its frame, normal +z, as two triangles.
TriangleMesh Square(double half) {
  TriangleMesh m;
  m.vertices = {{-half, -half, 0}, {half, -half, 0}, {half, half, 0}, {-half, half, 0}};
  m.triangles = {{0, 1, 2}, {0, 2, 3}};
  return m;
}

// A grid of (n+1)^2 vertices over [0, size]^2 in z = 0, normal +z.
TriangleMesh Grid(int n, double size) {
  TriangleMesh m;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) m.vertices.emplace_back(size * i / n, size * j / n, 0);
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      const int a = j * (n + 1) + i;
      m.triangles.emplace_back(a, a + 1, a + n + 2);
      m.triangles.emplace_back(a, a + n + 2, a + n + 1);
    }
  }
  return m;
}

// A latitude-longitude sphere of radius r about c, outward winding.
TriangleMesh Sphere(const Vector3d& c, double r, int rings, int segments) {
  TriangleMesh m;
  m.vertices.push_back(c + Vector3d(0, 0, r));
  for (int i = 1; i < rings; ++i) {
    const double th = M_PI * i / rings;
    for (int j = 0; j < segments; ++j) {
      const double ph = 2 * M_PI * j / segments;
      m.vertices.push_back(
          c + r * Vector3d(std::sin(th) * std::cos(ph), std::sin(th) * std::sin(ph), std::cos(th)));
    }
  }
  m.vertices.push_back(c + Vector3d(0, 0, -r));
  const int south = m.num_vertices() - 1;
  auto ring = [&](int i, int j) { return 1 + (i - 1) * segments + (j % segments); };
  for (int j = 0; j < segments; ++j) m.triangles.emplace_back(0, ring(1, j), ring(1, j + 1));
  for (int i = 1; i + 1 < rings; ++i) {
    for (int j = 0; j < segments; ++j) {
      m.triangles.emplace_back(ring(i, j), ring(i + 1, j), ring(i + 1, j + 1));
      m.triangles.emplace_back(ring(i, j), ring(i + 1, j + 1), ring(i, j + 1));
    }
  }
  for (int j = 0; j < segments; ++j)
    m.triangles.emplace_back(south, ring(rings - 1, j + 1), ring(rings - 1, j));
  return m;
}

TriangleMesh PointsOnly(const std::vector<Vector3d>& points) {
  TriangleMesh m;
  m.vertices = points;
  return m;
}

Isometry3d Pose(const Vector3d& p, const Eigen::AngleAxisd& r = Eigen::AngleAxisd::Identity()) {
  Isometry3d X = Isometry3d::Identity();
  X.linear() = r.toRotationMatrix();
  X.translation() = p;
  return X;
}

// A cluttered scene around a unit sphere: a floor, a wall, a post, a second sphere.
std::vector<Obstacle> Clutter() {
  std::vector<Obstacle> obs;
  obs.push_back({Grid(30, 4.0), Pose({-2, -2, -1.3})});
  obs.push_back({Grid(30, 3.0), Pose({1.6, -1.5, -1.5}, Eigen::AngleAxisd(-M_PI / 2, Vector3d::UnitY()))});
  obs.push_back({Sphere({0, 0, 0}, 0.1, 8, 12), Pose({-0.2, 1.25, 0.3})});
  obs.push_back({Sphere({0, 0, 0}, 0.4, 10, 16), Pose({-1.2, -0.9, 0.5})});
  return obs;
}

std::vector<Isometry3d> Path() {
  std::vector<Isometry3d> path;
  for (int k = 0; k < 5; ++k) {
    path.push_back(Pose({0.05 * k, -0.03 * k, 0.02 * k},
                        Eigen::AngleAxisd(0.1 * k, Vector3d(1, 2, 3).normalized())));
  }
  return path;
}

// A lower bound on the distance from the segment p + s d, s in [0, len], to the triangles of an
// obstacle whose indices are in `which` (each triangle replaced by its bounding sphere).
double DistanceToTriangles(const Obstacle& o, const std::vector<int>& which, const Vector3d& p,
                           const Vector3d& d = Vector3d::Zero(), double len = 0) {
  double best = 1e300;
  for (int t : which) {
    const Vector3i& f = o.mesh.triangles[t];
    // sample densely enough for a lower bound: distance to the triangle's bounding sphere
    const Vector3d a = o.X_WB * o.mesh.vertices[f[0]], b = o.X_WB * o.mesh.vertices[f[1]],
                   c = o.X_WB * o.mesh.vertices[f[2]];
    const Vector3d m = (a + b + c) / 3;
    const double r = std::max({(a - m).norm(), (b - m).norm(), (c - m).norm()});
    const double s = std::clamp((m - p).dot(d), 0.0, len);
    best = std::min(best, std::max(0.0, (p + s * d - m).norm() - r));
  }
  return best;
}

// ---- PSD -----------------------------------------------------------------------------------

TEST(PointwiseShortestDistance, EqualsAnalyticDistanceToOneTriangleInEveryRegion) {
  Obstacle tri;
  tri.mesh.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  tri.mesh.triangles = {{0, 1, 2}};
  const std::vector<Vector3d> points = {
      {0.2, 0.2, 0.5},    // above the interior: the height
      {0.5, -0.3, 0.4},   // beside edge ab
      {0.8, 0.8, 0.1},    // beside edge bc (closest point (0.5, 0.5, 0))
      {-0.3, 0.4, -0.2},  // beside edge ca
      {-0.3, -0.4, 0.0},  // beyond vertex a
      {1.3, -0.4, 0.0},   // beyond vertex b
      {0.0, 1.5, 1.2},    // beyond vertex c
  };
  const std::vector<double> expected = {
      0.5, 0.5, std::sqrt(0.09 + 0.09 + 0.01), std::sqrt(0.09 + 0.04), 0.5, 0.5,
      std::sqrt(0.25 + 1.44)};
  FeasibilityParams params;
  params.range = 10;
  const std::vector<double> psd =
      PointwiseShortestDistance(PointsOnly(points), {Isometry3d::Identity()}, {tri}, params);
  ASSERT_EQ(psd.size(), points.size());
  for (size_t i = 0; i < points.size(); ++i) EXPECT_NEAR(psd[i], expected[i], 1e-12) << i;
}

TEST(PointwiseShortestDistance, EqualsDistanceToALargeTiltedPlane) {
  const Eigen::AngleAxisd tilt(0.4, Vector3d(1, -1, 0.5).normalized());
  const Obstacle plane{Square(100), Pose({0.3, -0.2, 0.1}, tilt)};
  const Vector3d n_W = tilt * Vector3d::UnitZ();
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<Vector3d> points;
  for (int i = 0; i < 200; ++i) points.emplace_back(u(rng), u(rng), u(rng));
  const Isometry3d X_WP = Pose({0.1, 0.2, -0.3}, Eigen::AngleAxisd(1.0, Vector3d::UnitX()));
  FeasibilityParams params;
  params.range = 10;
  const std::vector<double> psd = PointwiseShortestDistance(PointsOnly(points), {X_WP}, {plane}, params);
  for (size_t i = 0; i < points.size(); ++i) {
    const double d = std::abs(n_W.dot(X_WP * points[i] - plane.X_WB.translation()));
    EXPECT_NEAR(psd[i], d, 1e-12) << i;
  }
}

TEST(PointwiseShortestDistance, IsCappedAtTheRangeAndIsTheRangeWithoutObstacles) {
  const Obstacle plane{Square(1), Isometry3d::Identity()};
  FeasibilityParams params;
  params.range = 0.25;
  const TriangleMesh part = PointsOnly({{0, 0, 0.1}, {0, 0, 0.3}, {0, 0, -0.25}});
  EXPECT_THAT(PointwiseShortestDistance(part, {Isometry3d::Identity()}, {plane}, params),
              testing::ElementsAre(testing::DoubleNear(0.1, 1e-15), 0.25, 0.25));
  EXPECT_THAT(PointwiseShortestDistance(part, {Isometry3d::Identity()}, {}, params),
              testing::ElementsAre(0.25, 0.25, 0.25));
}

// ---- EC ------------------------------------------------------------------------------------

// A small patch facing +x at the origin of the part frame (all vertex normals +x).
TriangleMesh PatchFacingX() {
  TriangleMesh m = Grid(4, 0.1);
  for (Vector3d& p : m.vertices) p = Vector3d(0, p.x() - 0.05, p.y() - 0.05);
  return m;
}

TEST(EnvironmentClearance, EqualsTheDistanceToAWallTheNormalPointsAt) {
  const TriangleMesh part = PatchFacingX();
  for (const Vector3d& n : VertexNormals(part)) ASSERT_NEAR(n.x(), 1.0, 1e-12);
  for (double d : {0.01, 0.137, 0.9}) {
    const Obstacle wall{Square(50), Pose({d, 0, 0}, Eigen::AngleAxisd(M_PI / 2, Vector3d::UnitY()))};
    const std::vector<double> ec = EnvironmentClearance(part, {Isometry3d::Identity()}, {wall});
    for (double v : ec) EXPECT_NEAR(v, d, 1e-12);
    // the same after moving part and wall together
    const Isometry3d X = Pose({1, 2, 3}, Eigen::AngleAxisd(0.7, Vector3d(1, 1, 0).normalized()));
    const Obstacle moved{wall.mesh, X * wall.X_WB};
    for (double v : EnvironmentClearance(part, {X}, {moved})) EXPECT_NEAR(v, d, 1e-9);
  }
}

TEST(EnvironmentClearance, IsTheRangeWhenTheNormalPointsAwayOrNothingIsThere) {
  const TriangleMesh part = PatchFacingX();
  const Obstacle behind{Square(50), Pose({-0.2, 0, 0}, Eigen::AngleAxisd(M_PI / 2, Vector3d::UnitY()))};
  FeasibilityParams params;
  params.range = 0.75;
  for (double v : EnvironmentClearance(part, {Isometry3d::Identity()}, {behind}, params)) {
    EXPECT_EQ(v, 0.75);
  }
  const Obstacle far{Square(50), Pose({0.8, 0, 0}, Eigen::AngleAxisd(M_PI / 2, Vector3d::UnitY()))};
  for (double v : EnvironmentClearance(part, {Isometry3d::Identity()}, {far}, params)) {
    EXPECT_EQ(v, 0.75);
  }
}

TEST(EnvironmentClearance, IsNanForAVertexWithoutANormal) {
  TriangleMesh part = PatchFacingX();
  part.vertices.emplace_back(0, 0, 0);  // used by no triangle
  const Obstacle wall{Square(50), Pose({0.3, 0, 0}, Eigen::AngleAxisd(M_PI / 2, Vector3d::UnitY()))};
  const std::vector<double> ec = EnvironmentClearance(part, {Isometry3d::Identity()}, {wall});
  EXPECT_TRUE(std::isnan(ec.back()));
  EXPECT_NEAR(ec.front(), 0.3, 1e-12);
}

TEST(SelfClearance, IsTheGapForFacingPlatesOfOnePartAndTheRangeOnTheirBacks) {
  // one part of two parallel squares a gap d apart, the lower facing up (+z), the upper down
  for (double d : {0.02, 0.1}) {
    TriangleMesh part = Square(0.05);
    const int n = part.num_vertices();
    for (int v = 0; v < n; ++v) part.vertices.push_back(part.vertices[v] + Vector3d(0, 0, d));
    part.triangles.push_back({n + 0, n + 2, n + 1});  // the upper square wound downwards
    part.triangles.push_back({n + 0, n + 3, n + 2});
    const std::vector<double> self = SelfClearance(part, VertexNormals(part));
    for (double v : self) EXPECT_NEAR(v, d, 1e-9);
    // turned outwards, each plate sees nothing of the other: the range
    for (Vector3i& t : part.triangles) std::swap(t[1], t[2]);
    FeasibilityParams params;
    params.range = 0.5;
    for (double v : SelfClearance(part, VertexNormals(part), params)) EXPECT_EQ(v, 0.5);
  }
}

TEST(SelfClearance, IsTheRangeEverywhereOnAClosedConvexPart) {
  const TriangleMesh ball = Sphere(Vector3d(0.3, -0.2, 0.1), 0.04, 12, 24);
  FeasibilityParams params;
  params.range = 0.25;
  for (double v : SelfClearance(ball, VertexNormals(ball), params)) EXPECT_EQ(v, 0.25);
}

TEST(EnvironmentClearanceCone, EqualsTheSingleRayAgainstAPerpendicularInfiniteWall) {
  // every rim ray meets the wall at d / cos(alpha) > d, so the central ray decides
  const TriangleMesh part = PatchFacingX();
  const Obstacle wall{Square(50), Pose({0.2, 0, 0}, Eigen::AngleAxisd(M_PI / 2, Vector3d::UnitY()))};
  FeasibilityParams single, cone;
  cone.cone_half_angle = 30 * M_PI / 180;
  cone.cone_rays = 12;
  const std::vector<double> a = EnvironmentClearance(part, {Isometry3d::Identity()}, {wall}, single);
  const std::vector<double> b = EnvironmentClearance(part, {Isometry3d::Identity()}, {wall}, cone);
  EXPECT_EQ(a, b);
}

TEST(EnvironmentClearanceCone, ReachesATiltedWallAlongTheRayClosestToItsNormal) {
  // wall normal m at beta = 40 deg from the vertex normal, perpendicular distance h: the normal
  // ray travels h / cos(beta); the best rim ray (angle beta - alpha to m) h / cos(beta - alpha)
  const double beta = 40 * M_PI / 180, alpha = 15 * M_PI / 180, h = 0.1;
  const Eigen::AngleAxisd tilt(-beta, Vector3d::UnitZ());
  const Vector3d m_W = tilt * Vector3d::UnitX();
  Obstacle wall{Square(50), Isometry3d::Identity()};
  wall.X_WB.linear() = (tilt * Eigen::AngleAxisd(M_PI / 2, Vector3d::UnitY())).toRotationMatrix();
  wall.X_WB.translation() = h * m_W;
  const TriangleMesh part = PointsOnly({Vector3d::Zero()});
  const std::vector<Vector3d> n_P = {Vector3d::UnitX()};
  FeasibilityParams single, cone;
  cone.cone_half_angle = alpha;
  cone.cone_rays = 64;
  const double s = EnvironmentClearance(part, n_P, {Isometry3d::Identity()}, {wall}, single)[0];
  const double c = EnvironmentClearance(part, n_P, {Isometry3d::Identity()}, {wall}, cone)[0];
  EXPECT_NEAR(s, h / std::cos(beta), 1e-12);
  EXPECT_GE(c, h / std::cos(beta - alpha) - 1e-12);
  EXPECT_LE(c, h / std::cos(beta - alpha) * 1.002);  // 64 azimuths: within 0.2 % of the best
}

TEST(EnvironmentClearanceCone, NeverExceedsTheSingleRayAndSeesAPostBesideTheNormal) {
  const TriangleMesh part = Sphere({0, 0, 0}, 1, 12, 24);
  const std::vector<Obstacle> obstacles = Clutter();
  FeasibilityParams single, cone;
  single.range = cone.range = 2.0;
  cone.cone_half_angle = 20 * M_PI / 180;
  cone.cone_rays = 8;
  const std::vector<double> a = EnvironmentClearance(part, Path(), obstacles, single);
  const std::vector<double> b = EnvironmentClearance(part, Path(), obstacles, cone);
  int smaller = 0;
  for (size_t v = 0; v < a.size(); ++v) {
    EXPECT_LE(b[v], a[v]) << v;
    smaller += b[v] < a[v] - 1e-6;
  }
  EXPECT_GT(smaller, 0);  // the post and the small sphere are missed by some normal rays only
}

TEST(Feasibility, ShortestDistanceMarksAnEdgeBesideALeverRedThatClearanceLeavesFree) {
  // Figure 2 of the paper in miniature: a plate facing +z with a bar running beside (not above)
  // one of its edges, 2 cm out and 1 cm up. PSD sees the bar from the edge; the normals miss it.
  const TriangleMesh plate = Grid(20, 0.2);
  TriangleMesh bar = Sphere({0, 0, 0}, 1, 8, 12);
  for (Vector3d& p : bar.vertices) p = Vector3d(0.1 + 0.15 * p.x(), -0.02 + 0.004 * p.y(), 0.01 + 0.004 * p.z());
  FeasibilityParams params;
  params.range = 0.3;
  const std::vector<double> psd = PointwiseShortestDistance(plate, {Isometry3d::Identity()}, {{bar, Isometry3d::Identity()}}, params);
  const std::vector<double> ec = EnvironmentClearance(plate, {Isometry3d::Identity()}, {{bar, Isometry3d::Identity()}}, params);
  const double red = 0.025, blue = 0.06;
  int edge = 0, interior = 0;
  for (int v = 0; v < plate.num_vertices(); ++v) {
    const Vector3d& p = plate.vertices[v];
    EXPECT_EQ(ec[v], 0.3) << v;  // every normal ray passes the bar
    if (p.y() == 0 && p.x() > 0.04 && p.x() < 0.16) {
      ++edge;
      EXPECT_LE(psd[v], red) << v;
    }
    if (p.y() > 0.1) {
      ++interior;
      EXPECT_GE(psd[v], blue) << v;
    }
  }
  EXPECT_GT(edge, 5);
  EXPECT_GT(interior, 100);
}

TEST(Feasibility, ClearanceIsNeverBelowTheShortestDistance) {
  // every ray hit is an obstacle point, which is no nearer than the nearest one
  const TriangleMesh part = Sphere({0, 0, 0}, 1, 12, 24);
  const std::vector<Obstacle> obstacles = Clutter();
  FeasibilityParams params;
  params.range = 2.0;
  const std::vector<double> psd = PointwiseShortestDistance(part, Path(), obstacles, params);
  for (double cone : {0.0, 0.3}) {
    params.cone_half_angle = cone;
    const std::vector<double> ec = EnvironmentClearance(part, Path(), obstacles, params);
    for (size_t v = 0; v < ec.size(); ++v) EXPECT_GE(ec[v], psd[v] - 1e-12) << v;
  }
}

// ---- paths, flaws, threads, backends -----------------------------------------------------

TEST(Feasibility, MinimumOverAPathIsTheMinimumOfThePerPoseValues) {
  const TriangleMesh part = Sphere({0, 0, 0}, 1, 12, 24);
  const std::vector<Obstacle> obstacles = Clutter();
  for (FeasibilityMethod method :
       {FeasibilityMethod::kPointwiseShortestDistance, FeasibilityMethod::kEnvironmentClearance}) {
    FeasibilityParams params;
    params.method = method;
    params.range = 2.0;
    params.cone_half_angle = 0.2;
    const std::vector<Isometry3d> path = Path();
    const std::vector<double> whole = ComputeFeasibility(part, path, obstacles, params);
    std::vector<double> expected(part.vertices.size(), 1e300);
    for (const Isometry3d& X : path) {
      const std::vector<double> one = ComputeFeasibility(part, {X}, obstacles, params);
      for (size_t v = 0; v < one.size(); ++v) expected[v] = std::min(expected[v], one[v]);
    }
    EXPECT_EQ(whole, expected) << FeasibilityMethodName(method);
  }
}

TEST(Feasibility, CrackedAndFlippedObstaclesGiveTheSameValuesAwayFromTheCrack) {
  const TriangleMesh part = Sphere({0, 0, 0}, 1, 12, 24);
  const std::vector<Obstacle> intact = Clutter();
  std::vector<Obstacle> cracked = intact;
  // the wall (obstacle 1) loses a band of triangles, the floor (obstacle 0) has every third
  // triangle flipped and some removed
  std::vector<int> removed_wall, removed_floor;
  {
    TriangleMesh& m = cracked[1].mesh;
    std::vector<Vector3i> kept;
    for (int t = 0; t < m.num_triangles(); ++t) {
      const double y = m.vertices[m.triangles[t][0]].y();
      if (y > 1.2 && y < 1.5) {
        removed_wall.push_back(t);
      } else {
        kept.push_back(m.triangles[t]);
      }
    }
    m.triangles = kept;
  }
  {
    TriangleMesh& m = cracked[0].mesh;
    std::vector<Vector3i> kept;
    for (int t = 0; t < m.num_triangles(); ++t) {
      Vector3i f = m.triangles[t];
      if (t % 97 == 5) { removed_floor.push_back(t); continue; }
      if (t % 3 == 0) std::swap(f[1], f[2]);
      kept.push_back(f);
    }
    m.triangles = kept;
  }
  FeasibilityParams params;
  params.range = 2.0;
  const std::vector<Isometry3d> path = {Isometry3d::Identity()};
  for (FeasibilityMethod method :
       {FeasibilityMethod::kPointwiseShortestDistance, FeasibilityMethod::kEnvironmentClearance}) {
    params.method = method;
    const std::vector<double> a = ComputeFeasibility(part, path, intact, params);
    const std::vector<double> b = ComputeFeasibility(part, path, cracked, params);
    int compared = 0, differ = 0;
    const std::vector<Vector3d> n_P = VertexNormals(part);
    for (int v = 0; v < part.num_vertices(); ++v) {
      const Vector3d& p = part.vertices[v];
      // away from the crack: PSD, every removed triangle is farther than the intact value;
      // EC, no removed triangle comes near the intact ray
      const bool psd = method == FeasibilityMethod::kPointwiseShortestDistance;
      const Vector3d d = psd ? Vector3d::Zero() : n_P[v];
      const double reach = psd ? 0.0 : a[v];
      const double crack = std::min(DistanceToTriangles(intact[1], removed_wall, p, d, reach),
                                    DistanceToTriangles(intact[0], removed_floor, p, d, reach));
      if (crack > (psd ? a[v] : 0.0) + 1e-9) {
        ++compared;
        EXPECT_EQ(a[v], b[v]) << FeasibilityMethodName(method) << " vertex " << v;
      } else {
        differ += a[v] != b[v];
      }
    }
    EXPECT_GT(compared, part.num_vertices() / 2) << FeasibilityMethodName(method);
    EXPECT_GT(differ, 0) << FeasibilityMethodName(method);  // the crack does show near it
  }
}

TEST(Feasibility, CrackedPartGivesTheSameValuesAwayFromTheCrack) {
  const TriangleMesh intact = Sphere({0, 0, 0}, 1, 12, 24);
  TriangleMesh cracked = intact;
  std::set<int> near_crack;
  std::vector<Vector3i> kept;
  for (int t = 0; t < intact.num_triangles(); ++t) {
    const Vector3i& f = intact.triangles[t];
    if (t % 11 == 3) {
      for (int k = 0; k < 3; ++k) near_crack.insert(f[k]);
    } else {
      kept.push_back(f);
    }
  }
  cracked.triangles = kept;
  const std::vector<Obstacle> obstacles = Clutter();
  FeasibilityParams params;
  params.range = 2.0;
  for (FeasibilityMethod method :
       {FeasibilityMethod::kPointwiseShortestDistance, FeasibilityMethod::kEnvironmentClearance}) {
    params.method = method;
    const std::vector<double> a = ComputeFeasibility(intact, Path(), obstacles, params);
    const std::vector<double> b = ComputeFeasibility(cracked, Path(), obstacles, params);
    for (int v = 0; v < intact.num_vertices(); ++v) {
      // PSD never looks at the part's triangles; EC only through the normals at the crack
      if (method == FeasibilityMethod::kPointwiseShortestDistance || !near_crack.count(v)) {
        EXPECT_EQ(a[v], b[v]) << FeasibilityMethodName(method) << " vertex " << v;
      }
    }
  }
}

TEST(Feasibility, IsBitwiseIndependentOfTheThreadCount) {
  const TriangleMesh part = Sphere({0, 0, 0}, 1, 16, 32);
  const std::vector<Obstacle> obstacles = Clutter();
  for (FeasibilityMethod method :
       {FeasibilityMethod::kPointwiseShortestDistance, FeasibilityMethod::kEnvironmentClearance}) {
    FeasibilityParams params;
    params.method = method;
    params.cone_half_angle = 0.3;
    params.threads = 1;
    const std::vector<double> one = ComputeFeasibility(part, Path(), obstacles, params);
    for (int threads : {2, 3, 0}) {
      params.threads = threads;
      const std::vector<double> many = ComputeFeasibility(part, Path(), obstacles, params);
      ASSERT_EQ(one.size(), many.size());
      EXPECT_EQ(0, std::memcmp(one.data(), many.data(), one.size() * sizeof(double)))
          << FeasibilityMethodName(method) << " threads " << threads;
    }
  }
}

TEST(EnvironmentClearance, EmbreeAgreesWithTheBulletReference) {
  const TriangleMesh part = Sphere({0, 0, 0}, 1, 10, 20);
  const std::vector<Obstacle> obstacles = Clutter();
  FeasibilityParams fast, reference;
  fast.range = reference.range = 2.0;
  fast.cone_half_angle = reference.cone_half_angle = 0.25;
  reference.backend = RayBackend::kBulletReference;
  const std::vector<double> a = EnvironmentClearance(part, Path(), obstacles, fast);
  const std::vector<double> b = EnvironmentClearance(part, Path(), obstacles, reference);
  int hits = 0;
  for (size_t v = 0; v < a.size(); ++v) {
    EXPECT_NEAR(a[v], b[v], 1e-9) << v;
    hits += a[v] < 2.0;
  }
  EXPECT_GT(hits, 10);
}

TEST(Feasibility, RejectsBadInputWithAMessage) {
  const TriangleMesh part = PatchFacingX();
  FeasibilityParams params;
  EXPECT_THAT([&] { PointwiseShortestDistance(part, {}, {}, params); },
              testing::ThrowsMessage<InputError>(testing::HasSubstr("path has no poses (was 0")));
  params.range = -1;
  EXPECT_THAT([&] { PointwiseShortestDistance(part, {Isometry3d::Identity()}, {}, params); },
              testing::ThrowsMessage<InputError>(testing::HasSubstr("range must be positive and finite (was -1")));
  params = {};
  params.cone_half_angle = 0.1;
  params.cone_rays = 2;
  EXPECT_THAT([&] { EnvironmentClearance(part, {Isometry3d::Identity()}, {}, params); },
              testing::ThrowsMessage<InputError>(testing::HasSubstr("too few cone rays (was 2")));
  Obstacle bad{Square(1), Isometry3d::Identity()};
  bad.mesh.triangles.emplace_back(0, 1, 7);
  EXPECT_THAT([&] { PointwiseShortestDistance(part, {Isometry3d::Identity()}, {bad}); },
              testing::ThrowsMessage<InputError>(testing::HasSubstr(
                  "obstacle 0: triangle 2 has vertex index 7 (expected 0..3)")));
  EXPECT_THAT([&] { EnvironmentClearance(part, {Vector3d::UnitX()}, {Isometry3d::Identity()}, {}); },
              testing::ThrowsMessage<InputError>(testing::HasSubstr("wrong number of vertex normals")));
  EXPECT_THAT([] { ParseFeasibilityMethod("ec"); },
              testing::ThrowsMessage<InputError>(testing::HasSubstr("(was 'ec', expected psd or clearance)")));
}

TEST(SubdivideLongEdges, BoundsEveryEdgeAndKeepsAreaWindingAndTheOriginalVertices) {
  TriangleMesh mesh = Sphere({0, 0, 0}, 1, 6, 8);
  mesh.vertices.emplace_back(5, 0, 0);  // a long sliver sharing an edge with nothing
  mesh.vertices.emplace_back(5, 3, 0);
  mesh.vertices.emplace_back(5.1, 0, 0);
  mesh.triangles.emplace_back(mesh.num_vertices() - 3, mesh.num_vertices() - 1,
                              mesh.num_vertices() - 2);
  const TriangleMesh fine = SubdivideLongEdges(mesh, 0.2);
  ASSERT_GT(fine.num_triangles(), 4 * mesh.num_triangles());
  for (int v = 0; v < mesh.num_vertices(); ++v) EXPECT_EQ(fine.vertices[v], mesh.vertices[v]);
  for (int t = 0; t < fine.num_triangles(); ++t) {
    for (int k = 0; k < 3; ++k) {
      EXPECT_LE((fine.vertices[fine.triangles[t][k]] - fine.vertices[fine.triangles[t][(k + 1) % 3]]).norm(), 0.2 + 1e-12);
    }
  }
  EXPECT_NEAR(SurfaceArea(fine), SurfaceArea(mesh), 1e-9);
  // every new triangle's winding agrees with the outward normal of the sphere (or +-z sliver)
  for (int t = 0; t < fine.num_triangles(); ++t) {
    const Vector3i& f = fine.triangles[t];
    const Vector3d c = (fine.vertices[f[0]] + fine.vertices[f[1]] + fine.vertices[f[2]]) / 3;
    const Vector3d n = TriangleAreaVector(fine, t);
    if (c.x() < 4) {
      EXPECT_GT(n.dot(c), 0) << t;
    } else {
      EXPECT_GT(n.z(), 0) << t;
    }
  }
  // no new cracks: every edge of the refined sphere is shared by two triangles
  std::map<std::pair<int, int>, int> uses;
  for (const Vector3i& f : fine.triangles) {
    for (int k = 0; k < 3; ++k) {
      ++uses[{std::min(f[k], f[(k + 1) % 3]), std::max(f[k], f[(k + 1) % 3])}];
    }
  }
  for (const auto& [e, n] : uses) {
    if (fine.vertices[e.first].x() < 4) {
      EXPECT_EQ(n, 2) << e.first << "-" << e.second;
    }
  }
}

// ---- suggestions, PLY -----------------------------------------------------------

TEST(SuggestApproachPoints, ReturnsTheCentresOfTheLargestQualifyingPatchesFirst) {
  const TriangleMesh part = Grid(20, 1.0);  // vertices every 5 cm
  std::vector<double> values(part.vertices.size(), 0.0);
  for (int v = 0; v < part.num_vertices(); ++v) {
    const Vector3d& p = part.vertices[v];
    if (p.x() < 0.42) values[v] = 1.0;                     // a wide band on the left
    if (p.x() > 0.78 && p.y() > 0.48 && p.y() < 0.72) values[v] = 0.5;  // a small block
    if (p.x() > 0.58 && p.x() < 0.62 && p.y() < 0.02) values[v] = 2.0;  // a lone vertex
  }
  const std::vector<Vector3d> n_P = VertexNormals(part);
  const auto s = SuggestApproachPoints(part, n_P, values, 0.4, 10);
  ASSERT_EQ(s.size(), 3u);
  EXPECT_GT(s[0].area, s[1].area);
  EXPECT_GT(s[1].area, s[2].area);
  EXPECT_NEAR(s[0].p_P.x(), 0.2, 1e-12);  // band x in [0, 0.4]: centre column
  EXPECT_NEAR(s[0].p_P.y(), 0.5, 1e-12);
  EXPECT_NEAR(s[1].p_P.y(), 0.6, 1e-12);
  EXPECT_EQ(s[1].min_value, 0.5);
  EXPECT_EQ(s[2].num_vertices, 1);
  EXPECT_NEAR(s[0].n_P.z(), 1.0, 1e-12);
  // qualifying patches cover part of the surface only
  EXPECT_LT(s[0].area + s[1].area + s[2].area, SurfaceArea(part));
  EXPECT_EQ(SuggestApproachPoints(part, n_P, values, 0.4, 1).size(), 1u);
  EXPECT_TRUE(SuggestApproachPoints(part, n_P, values, 3.0, 10).empty());
}

TEST(EncodePly, WritesAHeaderAndBinaryRecordsThatReadBack) {
  TriangleMesh mesh = Square(1);
  PlyVertexData data;
  data.normals = VertexNormals(mesh);
  for (int v = 0; v < 4; ++v) data.colors.emplace_back(255 - 80 * v, 10 * v, 80 * v);
  data.scalar_name = "clearance";
  data.scalar = {0.0, 0.25, 0.5, 1.0};
  const std::string ply = EncodePly(mesh, data, "scene x.yaml");
  const size_t end = ply.find("end_header\n");
  ASSERT_NE(end, std::string::npos);
  const std::string header = ply.substr(0, end);
  EXPECT_THAT(header, testing::StartsWith("ply\nformat binary_little_endian 1.0\n"));
  EXPECT_THAT(header, testing::HasSubstr("element vertex 4\n"));
  EXPECT_THAT(header, testing::HasSubstr("property uchar red\n"));
  EXPECT_THAT(header, testing::HasSubstr("property float clearance\nproperty float quality\n"));
  EXPECT_THAT(header, testing::HasSubstr("element face 2\nproperty list uchar int vertex_indices\n"));
  const size_t body = end + std::strlen("end_header\n");
  const size_t stride = 12 + 12 + 3 + 8;
  ASSERT_EQ(ply.size(), body + 4 * stride + 2 * 13);
  for (int v = 0; v < 4; ++v) {
    float x, s;
    std::memcpy(&x, ply.data() + body + v * stride, 4);
    std::memcpy(&s, ply.data() + body + v * stride + 27, 4);
    EXPECT_EQ(x, static_cast<float>(mesh.vertices[v].x()));
    EXPECT_EQ(s, static_cast<float>(data.scalar[v]));
    EXPECT_EQ(static_cast<unsigned char>(ply[body + v * stride + 24]), data.colors[v][0]);
  }
  const char* face = ply.data() + body + 4 * stride + 13;
  int idx[3];
  std::memcpy(idx, face + 1, 12);
  EXPECT_EQ(face[0], 3);
  EXPECT_EQ(Vector3i(idx[0], idx[1], idx[2]), mesh.triangles[1]);

  data.scalar.pop_back();
  EXPECT_THAT([&] { EncodePly(mesh, data); },
              testing::ThrowsMessage<InputError>(testing::HasSubstr("vertex scalars (was 3, expected 4)")));
}

}  // namespace
}  // namespace graspsim::sim
