#include "sim/collision_world.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <thread>

#include "sim/error.h"
#include "sim/primitive_distance.h"

namespace graspsim::sim {
namespace {

using Eigen::Isometry3d;
using Eigen::Vector3d;

// A UV sphere of the given radius centred on the origin, outward winding: 2 * slices * (stacks-1)
// triangles. Its faceted surface lies between radius * cos(max half angle) and radius.
TriangleMesh UvSphere(double radius, int slices, int stacks) {
  TriangleMesh m;
  m.vertices.push_back({0, 0, radius});
  for (int i = 1; i < stacks; ++i) {
    const double theta = M_PI * i / stacks;
    for (int j = 0; j < slices; ++j) {
      const double phi = 2 * M_PI * j / slices;
      m.vertices.push_back(radius * Vector3d(std::sin(theta) * std::cos(phi),
                                             std::sin(theta) * std::sin(phi), std::cos(theta)));
    }
  }
  m.vertices.push_back({0, 0, -radius});
  const int bottom = m.num_vertices() - 1;
  auto ring = [&](int i, int j) { return 1 + (i - 1) * slices + (j % slices); };
  for (int j = 0; j < slices; ++j) m.triangles.push_back({0, ring(1, j), ring(1, j + 1)});
  for (int i = 1; i + 1 < stacks; ++i) {
    for (int j = 0; j < slices; ++j) {
      m.triangles.push_back({ring(i, j), ring(i + 1, j), ring(i + 1, j + 1)});
      m.triangles.push_back({ring(i, j), ring(i + 1, j + 1), ring(i, j + 1)});
    }
  }
  for (int j = 0; j < slices; ++j) {
    m.triangles.push_back({bottom, ring(stacks - 1, j + 1), ring(stacks - 1, j)});
  }
  return m;
}

// The box [-h, h] (per axis), each face split into n x n squares of two triangles, outward.
TriangleMesh SubdividedBox(const Vector3d& h, int n) {
  TriangleMesh m;
  for (int axis = 0; axis < 3; ++axis) {
    for (const double side : {-1.0, 1.0}) {
      const int u = (axis + 1) % 3, v = (axis + 2) % 3;
      const int base = m.num_vertices();
      for (int i = 0; i <= n; ++i) {
        for (int j = 0; j <= n; ++j) {
          Vector3d p;
          p[axis] = side * h[axis];
          p[u] = -h[u] + 2 * h[u] * i / n;
          p[v] = -h[v] + 2 * h[v] * j / n;
          m.vertices.push_back(p);
        }
      }
      auto id = [&](int i, int j) { return base + i * (n + 1) + j; };
      for (int i = 0; i < n; ++i) {
        for (int j = 0; j < n; ++j) {
          // (u, v, axis) is right-handed: counter-clockwise in (u, v) faces +axis
          if (side > 0) {
            m.triangles.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
            m.triangles.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
          } else {
            m.triangles.push_back({id(i, j), id(i + 1, j + 1), id(i + 1, j)});
            m.triangles.push_back({id(i, j), id(i, j + 1), id(i + 1, j + 1)});
          }
        }
      }
    }
  }
  return m;
}

Isometry3d Pose(const Vector3d& p, const Eigen::Quaterniond& q = Eigen::Quaterniond::Identity()) {
  Isometry3d X = Isometry3d::Identity();
  X.linear() = q.normalized().toRotationMatrix();
  X.translation() = p;
  return X;
}

Isometry3d Translation(double x, double y, double z) { return Pose(Vector3d(x, y, z)); }

// ---- analytic cases on a box

class BoxWorld : public ::testing::TestWithParam<QueryMode> {
 protected:
  // the box [-0.1, 0.1] x [-0.05, 0.05] x [-0.02, 0.02]
  std::shared_ptr<const CollisionMesh> box_ =
      CollisionMesh::Build(SubdividedBox(Vector3d(0.1, 0.05, 0.02), 4));
};

TEST_P(BoxWorld, CapsuleAboveTheTopFaceIsItsGapAway) {
  CollisionWorld world(GetParam());
  const int box = world.AddMesh(box_, Isometry3d::Identity());
  const Capsule capsule(0.01, 0.03);
  // lying flat along x, 5 mm above the top face (z = 0.02): its axis at 0.02 + 0.005 + 0.01
  const Isometry3d X_WS = Pose({0.01, 0.005, 0.035},
                               Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 2, Vector3d::UnitY())));
  const auto c = world.Closest(capsule, X_WS, box, 0.1);
  ASSERT_TRUE(c.has_value());
  EXPECT_NEAR(c->distance, 0.005, 1e-9);
  EXPECT_NEAR(c->p_WM.z(), 0.02, 1e-9);
  EXPECT_NEAR(c->p_WS.z(), 0.025, 1e-9);
  EXPECT_NEAR((c->n_W - Vector3d::UnitZ()).norm(), 0, 1e-9);
  EXPECT_FALSE(world.Intersects(capsule, X_WS, box));
  EXPECT_FALSE(world.Intersects(capsule, X_WS, box, 0.005 - 1e-7));
  EXPECT_TRUE(world.Intersects(capsule, X_WS, box, 0.005 + 1e-7));
  // nothing closer than 4 mm
  EXPECT_FALSE(world.Closest(capsule, X_WS, box, 0.004).has_value());
}

TEST_P(BoxWorld, RssFaceToFaceWithTheSideIsItsGapAway) {
  CollisionWorld world(GetParam());
  const int box = world.AddMesh(box_, Isometry3d::Identity());
  const Rss rss(0.004, 0.015, 0.01);
  // the RSS's rectangle parallel to the face x = 0.1, 3 mm + radius away
  const Isometry3d X_WS = Pose({0.1 + 0.004 + 0.003, 0.01, 0.0},
                               Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 2, Vector3d::UnitY())));
  const auto c = world.Closest(rss, X_WS, box, 0.1);
  ASSERT_TRUE(c.has_value());
  EXPECT_NEAR(c->distance, 0.003, 1e-9);
  EXPECT_NEAR(c->p_WM.x(), 0.1, 1e-9);
  EXPECT_NEAR((c->n_W - Vector3d::UnitX()).norm(), 0, 1e-9);
}

TEST_P(BoxWorld, PushDirectionAtAnEdgeOrCornerPointsFromItToTheCore) {
  CollisionWorld world(GetParam());
  const int box = world.AddMesh(box_, Isometry3d::Identity());
  const Capsule capsule(0.01, 0.03);
  // a capsule parallel to the edge x = 0.1, z = 0.02 (along y), its axis 4 mm + radius from the
  // edge at angle a from the top face's normal: the face normals are +z and +x, the push is the
  // direction from the edge to the axis, whatever a
  const Eigen::Quaterniond along_y(Eigen::AngleAxisd(M_PI / 2, Vector3d::UnitX()));
  for (const double a : {10.0, 30.0, 45.0, 70.0, 85.0}) {
    const Vector3d u(std::sin(a * M_PI / 180), 0, std::cos(a * M_PI / 180));
    const Vector3d edge(0.1, 0.01, 0.02);
    const auto c = world.Closest(capsule, Pose(edge + (0.01 + 0.004) * u, along_y), box, 0.1);
    ASSERT_TRUE(c.has_value()) << a;
    EXPECT_NEAR(c->distance, 0.004, 1e-6) << a;
    EXPECT_NEAR((c->n_push_W - u).norm(), 0, 1e-6) << a;
    EXPECT_NEAR(c->n_push_W.dot(c->p_WS - c->p_WM), c->distance, 1e-6) << a;
    // the triangle's own normal is one of the two faces'
    EXPECT_NEAR(std::max(c->n_W.dot(Vector3d::UnitX()), c->n_W.dot(Vector3d::UnitZ())), 1, 1e-9);
  }
  // at the corner (0.1, 0.05, 0.02), a sphere-like capsule end straight out along (1, 1, 1)
  const Vector3d u = Vector3d(1, 1, 1).normalized();
  const Isometry3d X_WS = Pose(Vector3d(0.1, 0.05, 0.02) + (0.01 + 0.002) * u + 0.03 * u,
                               Eigen::Quaterniond::FromTwoVectors(Vector3d::UnitZ(), u));
  const auto c = world.Closest(capsule, X_WS, box, 0.1);
  ASSERT_TRUE(c.has_value());
  EXPECT_NEAR(c->distance, 0.002, 1e-6);
  EXPECT_NEAR((c->n_push_W - u).norm(), 0, 1e-6);
  // inside a face the push is the face's normal
  const auto f = world.Closest(capsule, Pose({0.01, 0.005, 0.035},
                                             Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 2, Vector3d::UnitY()))),
                               box, 0.1);
  ASSERT_TRUE(f.has_value());
  EXPECT_NEAR((f->n_push_W - Vector3d::UnitZ()).norm(), 0, 1e-9);
}

TEST_P(BoxWorld, SignOfTheDistanceFlipsJustAtContact) {
  // probing just below and just above touching, as FCL's tests probe a tolerance
  CollisionWorld world(GetParam());
  const int box = world.AddMesh(box_, Isometry3d::Identity());
  const Capsule capsule(0.01, 0.02);  // upright above the top face
  for (const double gap : {-1e-7, 1e-7}) {
    const Isometry3d X_WS = Translation(0.03, -0.02, 0.02 + 0.03 + gap);
    EXPECT_EQ(world.Intersects(capsule, X_WS, box), gap < 0) << gap;
    const auto c = world.Closest(capsule, X_WS, box, 0.01);
    ASSERT_TRUE(c.has_value());
    EXPECT_NEAR(c->distance, gap, 1e-10);
  }
}

TEST_P(BoxWorld, PenetratingCapsuleIntersectsWithNegativeDistance) {
  CollisionWorld world(GetParam());
  const int box = world.AddMesh(box_, Isometry3d::Identity());
  const Capsule capsule(0.01, 0.02);
  // 4 mm deep into the top face, core still outside
  const auto shallow = world.Closest(capsule, Translation(0, 0, 0.02 + 0.03 - 0.004), box, 0.01);
  ASSERT_TRUE(shallow.has_value());
  EXPECT_NEAR(shallow->distance, -0.004, 1e-9);
  // core through the top face: deeper than the radius
  const Isometry3d through = Translation(0.02, 0.01, 0.02 + 0.005);
  EXPECT_TRUE(world.Intersects(capsule, through, box));
  const auto deep = world.Closest(capsule, through, box, 0.01);
  ASSERT_TRUE(deep.has_value());
  // the fast depth pushes the core out along the face normal (0.015 + radius); Bullet's EPA
  // may find a shorter sideways way off one triangle: both are penetrations
  EXPECT_LT(deep->distance, GetParam() == QueryMode::kFast ? -0.0249 : 0.0);
}

TEST_P(BoxWorld, MovingTheMeshMovesTheAnswers) {
  CollisionWorld world(GetParam());
  const int box = world.AddMesh(box_, Isometry3d::Identity());
  const Capsule capsule(0.01, 0.02);
  const Isometry3d X_WS = Translation(0, 0, 0.02 + 0.03 + 0.002);
  EXPECT_FALSE(world.Intersects(capsule, X_WS, box));
  world.SetMeshPose(box, Translation(0, 0, 0.003));
  EXPECT_TRUE(world.mesh_pose(box).isApprox(Translation(0, 0, 0.003)));
  EXPECT_TRUE(world.Intersects(capsule, X_WS, box));
  // turned a quarter about x, the box's y half extent (0.05) now points up
  world.SetMeshPose(
      box, Pose({0, 0, 0}, Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 2, Vector3d::UnitX()))));
  const auto c = world.Closest(capsule, Translation(0, 0, 0.05 + 0.03 + 0.002), box, 0.1);
  ASSERT_TRUE(c.has_value());
  EXPECT_NEAR(c->distance, 0.002, 1e-9);
  EXPECT_NEAR((c->n_W - Vector3d::UnitZ()).norm(), 0, 1e-9);
}

TEST_P(BoxWorld, EachMeshIsQueriedOnItsOwn) {
  CollisionWorld world(GetParam());
  const int near = world.AddMesh(box_, Isometry3d::Identity());
  const int far = world.AddMesh(box_, Translation(1, 0, 0));
  EXPECT_EQ(world.num_meshes(), 2);
  const Capsule capsule(0.01, 0.02);
  const Isometry3d X_WS = Translation(0, 0, 0.045);
  EXPECT_TRUE(world.Intersects(capsule, X_WS, near));
  EXPECT_FALSE(world.Intersects(capsule, X_WS, far));
  EXPECT_FALSE(world.Closest(capsule, X_WS, far, 0.5).has_value());
}

TEST_P(BoxWorld, BadIndicesAndPosesThrowInputError) {
  CollisionWorld world(GetParam());
  const Capsule capsule(0.01, 0.02);
  EXPECT_THAT([&] { world.Intersects(capsule, Isometry3d::Identity(), 0); },
              ::testing::ThrowsMessage<InputError>(::testing::HasSubstr("was 0")));
  const int box = world.AddMesh(box_, Isometry3d::Identity());
  EXPECT_THROW(world.SetMeshPose(3, Isometry3d::Identity()), InputError);
  Isometry3d sheared = Isometry3d::Identity();
  sheared.linear()(0, 1) = 0.5;
  EXPECT_THROW(world.SetMeshPose(box, sheared), InputError);
  Isometry3d nan = Isometry3d::Identity();
  nan.translation().x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(world.AddMesh(box_, nan), InputError);
  EXPECT_THROW(world.Intersects(capsule, nan, box), InputError);
  EXPECT_THROW(
      world.Closest(capsule, Isometry3d::Identity(), box, std::numeric_limits<double>::quiet_NaN()),
      InputError);
  EXPECT_THROW(world.AddMesh(nullptr, Isometry3d::Identity()), InputError);
}

INSTANTIATE_TEST_SUITE_P(BothModes, BoxWorld,
                         ::testing::Values(QueryMode::kFast, QueryMode::kReference),
                         [](const auto& info) {
                           return info.param == QueryMode::kFast ? "Fast" : "Reference";
                         });

// ---- bad meshes

TEST(CollisionMesh, EmptyMeshThrowsInputError) {
  EXPECT_THAT([] { CollisionMesh::Build(TriangleMesh{}); },
              ::testing::ThrowsMessage<InputError>(::testing::HasSubstr("at least one triangle")));
}

TEST(CollisionMesh, NonFiniteVertexThrowsInputErrorNamingIt) {
  TriangleMesh m = SubdividedBox(Vector3d(1, 1, 1), 1);
  m.vertices[5].y() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THAT([&] { CollisionMesh::Build(m); },
              ::testing::ThrowsMessage<InputError>(::testing::HasSubstr("vertex 5")));
}

TEST(CollisionMesh, OutOfRangeTriangleIndexThrowsInputErrorNamingIt) {
  TriangleMesh m = SubdividedBox(Vector3d(1, 1, 1), 1);
  m.triangles[3].z() = m.num_vertices();
  EXPECT_THAT([&] { CollisionMesh::Build(m); },
              ::testing::ThrowsMessage<InputError>(::testing::HasSubstr("triangle 3")));
}

TEST(CollisionMesh, KeepsItsOwnCopyOfTheMesh) {
  TriangleMesh m = SubdividedBox(Vector3d(1, 1, 1), 1);
  const auto mesh = CollisionMesh::Build(m);
  m.vertices.clear();
  EXPECT_EQ(mesh->mesh().num_triangles(), 12);
  CollisionWorld world;
  const int i = world.AddMesh(mesh, Isometry3d::Identity());
  EXPECT_TRUE(world.Intersects(Capsule(0.1, 0.1), Translation(0, 0, 1.15), i));
}

// ---- fast against reference on random poses

struct Sample {
  ConvexShape shape;
  Isometry3d X_WS;
};

// primitives of finger size at random orientations, centred from inside the surface to 2 cm out
std::vector<Sample> RandomSamples(int count, unsigned seed, double surface_radius) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  std::uniform_real_distribution<double> unit(0, 1);
  std::vector<Sample> samples;
  for (int i = 0; i < count; ++i) {
    const Vector3d dir = Vector3d(u(rng), u(rng), u(rng)).normalized();
    const double r = 0.004 + 0.008 * unit(rng);
    const double offset = -0.5 * r + (0.02 + 1.5 * r) * unit(rng);
    const Eigen::Quaterniond q(u(rng), u(rng), u(rng), u(rng));
    const Vector3d p = dir * (surface_radius + r + offset);
    if (i % 2 == 0) {
      samples.push_back({Capsule(r, 0.02 * unit(rng)), Pose(p, q)});
    } else {
      samples.push_back({Rss(r, 0.015 * unit(rng), 0.008 * unit(rng)), Pose(p, q)});
    }
  }
  return samples;
}

// distance (m) from point p_W to the core (segment or rectangle) of a primitive at X_WS
double DistanceToCore(const ConvexShape& shape, const Isometry3d& X_WS, const Vector3d& p_W) {
  const Vector3d p_S = X_WS.inverse() * p_W;
  if (const auto* c = std::get_if<Capsule>(&shape)) {
    return SegmentSegmentClosest(p_S, p_S, Vector3d(0, 0, -c->half_length()),
                                 Vector3d(0, 0, c->half_length()))
        .distance;
  }
  const auto& rss = std::get<Rss>(shape);
  return SegmentRectangleClosest(p_S, p_S, rss.half_x(), rss.half_y()).distance;
}

void ExpectFastMatchesReference(const std::shared_ptr<const CollisionMesh>& mesh,
                                const Isometry3d& X_WM, const std::vector<Sample>& samples) {
  CollisionWorld fast(QueryMode::kFast);
  CollisionWorld reference(QueryMode::kReference);
  fast.AddMesh(mesh, X_WM);
  reference.AddMesh(mesh, X_WM);
  int compared = 0, touching = 0, within_1um = 0;
  for (size_t i = 0; i < samples.size(); ++i) {
    const Sample& s = samples[i];
    const auto f = fast.Closest(s.shape, s.X_WS, 0, 0.05);
    const auto r = reference.Closest(s.shape, s.X_WS, 0, 0.05);
    ASSERT_EQ(f.has_value(), r.has_value()) << i;
    if (!f) continue;
    const double radius = std::visit([](const auto& p) { return p.radius(); }, s.shape);
    if (f->distance > -radius) {
      // the core is clear of the mesh. The fast distance is exact; Bullet's GJK stops early on
      // degenerate simplices (measured: 3.4e-5 m too far on a 1.5 mm facet) but its distance is
      // always realised by a point pair, so it can only be larger
      EXPECT_LE(f->distance, r->distance + 1e-9) << i;
      EXPECT_NEAR(f->distance, r->distance, 1e-4) << i;
      if (std::abs(f->distance - r->distance) <= 1e-6) ++within_1um;
      ++compared;
      // the fast pair realises the distance, on the reported triangle and on the shape's surface
      EXPECT_NEAR((f->p_WS - f->p_WM).norm(), std::abs(f->distance), 1e-9) << i;
      const auto& tri = mesh->mesh().triangles[f->triangle];
      const auto& v = mesh->mesh().vertices;
      EXPECT_NEAR(
          PointTriangleClosest(X_WM.inverse() * f->p_WM, v[tri[0]], v[tri[1]], v[tri[2]]).distance,
          0, 1e-9)
          << i;
      EXPECT_NEAR(DistanceToCore(s.shape, s.X_WS, f->p_WS), radius, 1e-9) << i;
      // on the same triangle, away from the core lying in its plane, the normals are the same
      const Vector3d n_W = X_WM.linear() * (v[tri[1]] - v[tri[0]]).cross(v[tri[2]] - v[tri[0]]);
      const Vector3d dir = (f->p_WS - f->p_WM).normalized() * (f->distance > 0 ? 1 : -1);
      // the push direction is the pair's direction, Bullet's GJK normal to its accuracy (GJK
      // stops early: measured up to 0.025 rad off on the sphere's facets)
      if (f->distance > 1e-4) {
        EXPECT_NEAR((f->n_push_W - dir).norm(), 0, 1e-6) << i;
        EXPECT_NEAR((f->n_push_W - r->n_push_W).norm(), 0, 5e-2) << i;
      }
      if (f->triangle == r->triangle && std::abs(n_W.normalized().dot(dir)) > 1e-3) {
        EXPECT_NEAR((f->n_W - r->n_W).norm(), 0, 1e-9) << i;
        EXPECT_GT(f->n_W.dot(dir), 0) << i;
      }
    } else {
      // the core touches the mesh: depths are estimates, only the sign is exact
      EXPECT_LT(r->distance, 0) << i;
    }
    if (f->distance < 0) ++touching;
    EXPECT_NEAR(f->n_W.norm(), 1, 1e-12);
    EXPECT_NEAR(f->n_push_W.norm(), 1, 1e-12);
    for (const double margin : {0.0, 0.002}) {
      const bool hit = fast.Intersects(s.shape, s.X_WS, 0, margin);
      // exact against the fast distance, and against Bullet away from its GJK error
      if (std::abs(f->distance - margin) > 1e-9) {
        EXPECT_EQ(hit, f->distance <= margin) << i << " margin " << margin;
      }
      if (std::abs(f->distance - margin) > 1e-4) {
        EXPECT_EQ(hit, reference.Intersects(s.shape, s.X_WS, 0, margin))
            << i << " margin " << margin << " distance " << f->distance;
      }
    }
  }
  // almost all separated cases agree to 1 um, and the samples exercise both separated and
  // penetrating cases
  EXPECT_GE(within_1um, compared * 9 / 10);
  EXPECT_GT(compared, static_cast<int>(samples.size()) / 2);
  EXPECT_GT(touching, static_cast<int>(samples.size()) / 10);
}

TEST(CollisionWorld, FastAgreesWithReferenceNearASphereMesh) {
  const auto sphere = CollisionMesh::Build(UvSphere(0.05, 48, 24));
  const Isometry3d X_WM = Translation(0.1, -0.2, 0.3);
  std::vector<Sample> samples = RandomSamples(150, 1, 0.05);
  for (auto& s : samples) s.X_WS = X_WM * s.X_WS;
  ExpectFastMatchesReference(sphere, X_WM, samples);
}

TEST(CollisionWorld, FastAgreesWithReferenceNearABoxMesh) {
  // a cube of half size 0.04 with long thin and well-shaped triangles, rotated
  const auto box = CollisionMesh::Build(SubdividedBox(Vector3d(0.04, 0.04, 0.04), 3));
  const Isometry3d X_WM =
      Pose({0, 0.1, 0}, Eigen::Quaterniond(Eigen::AngleAxisd(0.4, Vector3d(1, 2, 3).normalized())));
  std::vector<Sample> samples = RandomSamples(200, 2, 0.045);
  for (auto& s : samples) s.X_WS = X_WM * s.X_WS;
  ExpectFastMatchesReference(box, X_WM, samples);
}

TEST(CollisionWorld, ClosestNormalOfASphereMeshPointsOutwards) {
  const auto sphere = CollisionMesh::Build(UvSphere(0.05, 64, 32));
  CollisionWorld world;
  world.AddMesh(sphere, Isometry3d::Identity());
  for (const auto& s : RandomSamples(50, 3, 0.05)) {
    const auto c = world.Closest(s.shape, s.X_WS, 0, 0.05);
    ASSERT_TRUE(c.has_value());
    // a facet normal of a 64 x 32 UV sphere is within ~6 degrees of the radial direction
    EXPECT_GT(c->n_W.dot(c->p_WM.normalized()), std::cos(6 * M_PI / 180));
  }
}

// ---- primitive pairs

TEST(ShapeDistance, ParallelCapsulesAreTheirAxisGapMinusRadiiApart) {
  const Capsule a(0.01, 0.05), b(0.02, 0.03);
  EXPECT_NEAR(ShapeDistance(a, Translation(0, 0, 0), b, Translation(0.05, 0, 0.02)), 0.02, 1e-15);
}

TEST(ShapeDistance, CrossingCapsuleAxesPenetrateByTheSumOfRadii) {
  const Capsule a(0.01, 0.05);
  const Isometry3d X_WB =
      Pose({0, 0, 0}, Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 2, Vector3d::UnitX())));
  EXPECT_NEAR(ShapeDistance(a, Isometry3d::Identity(), a, X_WB), -0.02, 1e-15);
}

TEST(ShapeDistance, CapsuleOverAnRssFaceIsTheGapMinusRadii) {
  const Capsule a(0.005, 0.01);
  const Rss b(0.003, 0.02, 0.01);
  // capsule lying along x, 1 cm above the RSS's rectangle
  const Isometry3d X_WA = Pose({0.005, 0.002, 0.01},
                               Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 2, Vector3d::UnitY())));
  EXPECT_NEAR(ShapeDistance(a, X_WA, b, Isometry3d::Identity()), 0.01 - 0.008, 1e-15);
  EXPECT_NEAR(ShapeDistance(b, Isometry3d::Identity(), a, X_WA), 0.01 - 0.008, 1e-15);
}

TEST(ShapeDistance, RssBesideAnRssEdgeIsTheEdgeGapMinusRadii) {
  const Rss a(0.002, 0.02, 0.01), b(0.003, 0.01, 0.01);
  // b coplanar with a, beyond a's edge x = 0.02 by 5 mm
  EXPECT_NEAR(ShapeDistance(a, Isometry3d::Identity(), b, Translation(0.035, 0.004, 0)),
              0.005 - 0.005, 1e-15);
  EXPECT_NEAR(ShapeDistance(a, Isometry3d::Identity(), b, Translation(0.04, 0.004, 0)),
              0.01 - 0.005, 1e-15);
}

// ---- threads

TEST(CollisionWorld, WorldsInManyThreadsSharingOneMeshGiveTheSingleThreadedAnswers) {
  const auto sphere = CollisionMesh::Build(UvSphere(0.05, 40, 20));
  const std::vector<Sample> samples = RandomSamples(100, 4, 0.05);
  auto run = [&](QueryMode mode, std::vector<double>& out) {
    CollisionWorld world(mode);
    world.AddMesh(sphere, Isometry3d::Identity());
    for (const auto& s : samples) {
      const auto c = world.Closest(s.shape, s.X_WS, 0, 0.05);
      out.push_back(c ? c->distance : 1.0);
      out.push_back(world.Intersects(s.shape, s.X_WS, 0, 0.001) ? 1.0 : 0.0);
    }
  };
  for (const QueryMode mode : {QueryMode::kFast, QueryMode::kReference}) {
    std::vector<double> expected;
    run(mode, expected);
    std::vector<std::vector<double>> results(3);
    std::vector<std::thread> threads;
    for (auto& r : results) threads.emplace_back([&, mode] { run(mode, r); });
    for (auto& t : threads) t.join();
    for (const auto& r : results) EXPECT_EQ(r, expected);
  }
}

}  // namespace
}  // namespace graspsim::sim
