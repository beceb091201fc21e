// sim/primitive_mesh_algorithm.h (private to sim/): the analytic contacts of a capsule or an RSS
// on a triangle mesh against those of Bullet's own convex-concave algorithm (GJK per triangle).
#include "sim/primitive_mesh_algorithm.h"

#include <btBulletCollisionCommon.h>

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <memory>
#include <optional>
#include <random>
#include <variant>
#include <vector>

#include "sim/bullet_convert.h"
#include "sim/collision_mesh_impl.h"
#include "sim/collision_world.h"
#include "sim/primitive_distance.h"
#include "sim/shapes.h"
#include "sim/triangle_mesh.h"
#include "tests/sim/mesh_test_shapes.h"

namespace graspsim::sim {
namespace {

using Eigen::Isometry3d;
using Eigen::Vector3d;

// A collision world holding the floor and one primitive, with the analytic algorithm or
// Bullet's own.
class Pair {
 public:
  Pair(const CollisionMesh& floor, const std::variant<Capsule, Rss>& primitive, bool analytic)
      : dispatcher_(&config_), world_(&dispatcher_, &broadphase_, &config_) {
    if (analytic) algorithms_.emplace(dispatcher_, config_);
    mesh_.setCollisionShape(floor.impl().shape.get());
    shape_ = MakeBulletShape(primitive);
    primitive_.setCollisionShape(shape_.get());
    world_.addCollisionObject(&mesh_);
    world_.addCollisionObject(&primitive_);
  }

  // Moves the primitive to X_WS and runs the collision detection once; `fresh`: with a new
  // manifold (the pair's old points dropped), else the manifold keeps and refreshes them.
  void Detect(const Isometry3d& X_WS, bool fresh) {
    if (fresh) {
      world_.removeCollisionObject(&primitive_);
      world_.addCollisionObject(&primitive_);
    }
    primitive_.setWorldTransform(ToBt(X_WS));
    world_.updateAabbs();
    world_.performDiscreteCollisionDetection();
  }

  // The pair's contact threshold: its manifold keeps no point farther apart (as Bullet sets it).
  double Threshold() const {
    return std::min(shape_->getContactBreakingThreshold(gContactBreakingThreshold),
                    mesh_.getCollisionShape()->getContactBreakingThreshold(gContactBreakingThreshold));
  }

  // The deepest point of the pair's manifold (none without contacts): (distance, point on the
  // floor, normal from the floor to the primitive), world frame.
  struct Point {
    double distance;
    Vector3d on_floor, normal;
  };
  std::optional<Point> Deepest() const {
    std::optional<Point> deepest;
    for (int m = 0; m < dispatcher_.getNumManifolds(); ++m) {
      const btPersistentManifold* manifold = dispatcher_.getManifoldByIndexInternal(m);
      const bool floor_is_b = manifold->getBody1() == &mesh_;
      for (int i = 0; i < manifold->getNumContacts(); ++i) {
        const btManifoldPoint& p = manifold->getContactPoint(i);
        if (deepest && p.getDistance() >= deepest->distance) continue;
        const Vector3d n = ToEigen(p.m_normalWorldOnB);
        deepest = Point{p.getDistance(),
                        ToEigen(floor_is_b ? p.getPositionWorldOnB() : p.getPositionWorldOnA()),
                        floor_is_b ? n : Vector3d(-n)};
      }
    }
    return deepest;
  }

 private:
  btDefaultCollisionConfiguration config_;
  btCollisionDispatcher dispatcher_;
  std::optional<PrimitiveMeshAlgorithms> algorithms_;
  btDbvtBroadphase broadphase_;
  btCollisionWorld world_;
  btCollisionObject mesh_, primitive_;
  std::unique_ptr<btConvexShape> shape_;
};

// Random poses of a primitive whose lowest point is between 1 mm below the floor's mean plane
// and 3 mm above it (the waves are 2 mm high: some poses touch crests only, some sink into
// troughs, the core always clear of the floor).
std::vector<Isometry3d> Poses(const std::variant<Capsule, Rss>& primitive, int count,
                              unsigned seed) {
  std::vector<Vector3d> core;
  double radius;
  if (const auto* capsule = std::get_if<Capsule>(&primitive)) {
    core = {Vector3d(0, 0, -capsule->half_length()), Vector3d(0, 0, capsule->half_length())};
    radius = capsule->radius();
  } else {
    const auto& rss = std::get<Rss>(primitive);
    for (int sx : {-1, 1})
      for (int sy : {-1, 1}) core.emplace_back(sx * rss.half_x(), sy * rss.half_y(), 0);
    radius = rss.radius();
  }
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<Isometry3d> poses;
  while (static_cast<int>(poses.size()) < count) {
    Isometry3d X = Isometry3d::Identity();
    const Vector3d axis(u(rng), u(rng), u(rng));
    if (axis.norm() < 0.1) continue;
    X.linear() = Eigen::AngleAxisd(3.14159 * u(rng), axis.normalized()).toRotationMatrix();
    double lowest = 1;
    for (const Vector3d& v : core) lowest = std::min(lowest, (X.linear() * v).z());
    const double gap = 0.001 + 0.002 * u(rng);
    X.translation() = Vector3d(0.05 * u(rng), 0.05 * u(rng), radius + gap - lowest);
    poses.push_back(X);
  }
  return poses;
}

// The exact deepest point of `primitive` at X_WS on `floor` over all its triangles, by brute force.
std::optional<Pair::Point> ExactDeepest(const TriangleMesh& floor,
                                        const std::variant<Capsule, Rss>& primitive,
                                        const Isometry3d& X_WS, double threshold) {
  std::optional<Pair::Point> deepest;
  for (const auto& t : floor.triangles) {
    const Vector3d a = X_WS.inverse() * floor.vertices[t[0]], b = X_WS.inverse() * floor.vertices[t[1]],
                   c = X_WS.inverse() * floor.vertices[t[2]];
    ClosestPoints cp;
    double radius;
    if (const auto* capsule = std::get_if<Capsule>(&primitive)) {
      const Vector3d e(0, 0, capsule->half_length());
      cp = SegmentTriangleClosest(-e, e, a, b, c);
      radius = capsule->radius();
    } else {
      const auto& rss = std::get<Rss>(primitive);
      cp = RectangleTriangleClosest(rss.half_x(), rss.half_y(), a, b, c);
      radius = rss.radius();
    }
    const double d = cp.distance - radius;
    if (d > threshold || (deepest && d >= deepest->distance)) continue;
    deepest = Pair::Point{d, X_WS * cp.q, X_WS.linear() * (cp.p - cp.q) / cp.distance};
  }
  return deepest;
}

// The manifold of the analytic algorithm holds the exact deepest contact (Bullet's keeps the
// deepest of what GJK gives in the mesh's order: a shallower neighbour that comes later replaces
// it, on the wavy floor in about 45% of the poses, by up to 76 um; so it is never deeper).
void ExpectTheExactDeepestContact(const std::variant<Capsule, Rss>& primitive, unsigned seed) {
  const TriangleMesh mesh = testing::WavyFloor();
  const auto floor = CollisionMesh::Build(mesh);
  Pair fast(*floor, primitive, true), reference(*floor, primitive, false);
  const double threshold = fast.Threshold();
  ASSERT_GT(threshold, 1e-5);
  int touching = 0;
  for (const Isometry3d& X_WS : Poses(primitive, 150, seed)) {
    fast.Detect(X_WS, true);
    reference.Detect(X_WS, true);
    const auto f = fast.Deepest(), r = reference.Deepest();
    const auto e = ExactDeepest(mesh, primitive, X_WS, threshold);
    ASSERT_EQ(f.has_value(), e.has_value());
    ASSERT_EQ(f.has_value(), r.has_value());
    if (!f) continue;
    ++touching;
    EXPECT_NEAR(f->distance, e->distance, 1e-12);
    EXPECT_LT((f->on_floor - e->on_floor).norm(), 1e-12);
    EXPECT_LT((f->normal - e->normal).norm(), 1e-9);
    EXPECT_LE(f->distance, r->distance + 1e-12);
  }
  EXPECT_GT(touching, 50);  // most poses touch the floor
}

TEST(PrimitiveMeshAlgorithm, ACapsulesManifoldHoldsItsExactDeepestContactOnAWavyMesh) {
  ExpectTheExactDeepestContact(Capsule(0.01, 0.02), 7);
}

TEST(PrimitiveMeshAlgorithm, AnRsssManifoldHoldsItsExactDeepestContactOnAWavyMesh) {
  ExpectTheExactDeepestContact(Rss(0.005, 0.02, 0.01), 8);
}

TEST(PrimitiveMeshAlgorithm, ContactsKeptOverATinyMoveStayWithinTheirErrorBound) {
  // a move of 8 um (under the 10 um after which contacts are made again) keeps the manifold's
  // points and refreshes them; their depth is then off the fresh contact's by under
  // move^2 / (2 x radius of curvature) plus the move times the normal's turn: well under 0.1 um
  const TriangleMesh mesh = testing::WavyFloor();
  const auto floor = CollisionMesh::Build(mesh);
  const Capsule capsule(0.008, 0.02);
  Pair kept(*floor, capsule, true);
  int compared = 0;
  for (const Isometry3d& X_WS : Poses(capsule, 100, 9)) {
    kept.Detect(X_WS, true);
    Isometry3d moved = X_WS;
    moved.translation() += Vector3d(0.6, 0, -0.8) * 8e-6;
    kept.Detect(moved, false);
    const auto k = kept.Deepest();
    const auto e = ExactDeepest(mesh, capsule, moved, kept.Threshold());
    if (!k || !e) continue;
    ++compared;
    EXPECT_NEAR(k->distance, e->distance, 1e-7);
  }
  EXPECT_GT(compared, 30);
}

}  // namespace
}  // namespace graspsim::sim
