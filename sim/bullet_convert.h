#pragma once
// Private to sim/ (never included by a public header): Eigen <-> Bullet conversions and the
// Bullet shape of a hand-link primitive, shared by the collision and the dynamics worlds.
// Bullet is double precision here (BT_USE_DOUBLE_PRECISION), so btScalar is double.

#include <btBulletCollisionCommon.h>

#include <Eigen/Geometry>
#include <memory>
#include <variant>

#include "sim/shapes.h"

namespace graspsim::sim {

inline btVector3 ToBt(const Eigen::Vector3d& v) { return btVector3(v.x(), v.y(), v.z()); }
inline Eigen::Vector3d ToEigen(const btVector3& v) { return Eigen::Vector3d(v.x(), v.y(), v.z()); }

inline btTransform ToBt(const Eigen::Isometry3d& X) {
  const Eigen::Matrix3d& R = X.linear();
  const btMatrix3x3 basis(R(0, 0), R(0, 1), R(0, 2), R(1, 0), R(1, 1), R(1, 2), R(2, 0), R(2, 1),
                          R(2, 2));
  return btTransform(basis, ToBt(X.translation()));
}

inline Eigen::Isometry3d ToEigen(const btTransform& t) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  const btMatrix3x3& m = t.getBasis();
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) X.linear()(r, c) = m[r][c];
  X.translation() = ToEigen(t.getOrigin());
  return X;
}

/// The exact Bullet shape of a capsule (btCapsuleShapeZ, margin = radius: its core is the
/// segment) or an RSS (four equal spheres, margin = radius: its core is the rectangle).
inline std::unique_ptr<btConvexShape> MakeBulletShape(const std::variant<Capsule, Rss>& s) {
  if (const auto* capsule = std::get_if<Capsule>(&s)) {
    return std::make_unique<btCapsuleShapeZ>(capsule->radius(), 2 * capsule->half_length());
  }
  const auto& rss = std::get<Rss>(s);
  const double hx = rss.half_x(), hy = rss.half_y(), r = rss.radius();
  const btVector3 centres[4] = {btVector3(-hx, -hy, 0), btVector3(hx, -hy, 0),
                                btVector3(hx, hy, 0), btVector3(-hx, hy, 0)};
  const btScalar radii[4] = {r, r, r, r};
  auto multi = std::make_unique<btMultiSphereShape>(centres, radii, 4);
  // btMultiSphereShape shrinks each sphere by the margin and GJK adds it back: with the default
  // 4 cm margin a finger-sized RSS would be wrong; margin = radius makes the core the rectangle
  multi->setMargin(r);
  multi->recalcLocalAabb();
  return multi;
}

}  // namespace graspsim::sim
