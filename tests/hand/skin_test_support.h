#pragma once
// Checks of closed meshes against the hand's link shapes, shared by the skin tests.

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numeric>
#include <optional>
#include <variant>
#include <vector>

#include "hand/hand_model.h"
#include "hand/kinematics.h"
#include "sim/ray_grid.h"
#include "sim/shape_tessellation.h"
#include "sim/triangle_mesh.h"

namespace graspsim::hand::testing {

using Eigen::Isometry3d;
using Eigen::Vector3d;

// Whether points lie inside the closed mesh m: the parity of the triangles crossed by a ray from
// p along +x, or +y or +z when that ray grazes an edge or a vertex (where parity is unreliable).
// The triangles each ray can cross come from a grid across its axis (sim::ParallelRays), built
// once: the slow tests ask this of thousands of points against skins of 40k triangles (18 s when
// every query tested every triangle).
class InsideMesh {
 public:
  explicit InsideMesh(const sim::TriangleMesh& m)
      : m_(m), rays_{sim::ParallelRays(m, Vector3d::UnitX()), sim::ParallelRays(m, Vector3d::UnitY()),
                     sim::ParallelRays(m, Vector3d::UnitZ())} {}

  bool operator()(const Vector3d& p) const {
    for (int axis = 0; axis < 3; ++axis) {
      if (const std::optional<bool> in = Parity(m_, p, axis, rays_[axis].Candidates(p))) return *in;
    }
    ADD_FAILURE() << "every axis ray from (" << p.transpose() << ") grazes an edge";
    return false;
  }

  /// The parity of the crossings of the ray from p along +axis with the given triangles of m
  /// (odd: inside), or nullopt when the ray grazes an edge or a vertex of one of them.
  template <class Triangles>
  static std::optional<bool> Parity(const sim::TriangleMesh& m, const Vector3d& p, int axis,
                                    const Triangles& triangles) {
    const int u = (axis + 1) % 3, v = (axis + 2) % 3;
    int crossings = 0;
    for (const int t : triangles) {
      const Vector3d& a = m.vertices[m.triangles[t][0]];
      const Vector3d& b = m.vertices[m.triangles[t][1]];
      const Vector3d& c = m.vertices[m.triangles[t][2]];
      if (std::max({a[axis], b[axis], c[axis]}) < p[axis]) continue;
      if (std::min({a[u], b[u], c[u]}) > p[u] || std::max({a[u], b[u], c[u]}) < p[u]) continue;
      if (std::min({a[v], b[v], c[v]}) > p[v] || std::max({a[v], b[v], c[v]}) < p[v]) continue;
      // signed areas of p with each edge, projected along the ray
      const auto area = [&](const Vector3d& x, const Vector3d& y) {
        return (y[u] - x[u]) * (p[v] - x[v]) - (y[v] - x[v]) * (p[u] - x[u]);
      };
      const double wa = area(b, c), wb = area(c, a), wc = area(a, b);
      const double scale = (b - a).cwiseAbs().maxCoeff() * (c - a).cwiseAbs().maxCoeff();
      const double eps = 1e-12 * scale;
      if (std::abs(wa + wb + wc) <= eps) continue;  // edge-on to the ray: its neighbours decide
      if (std::abs(wa) <= eps || std::abs(wb) <= eps || std::abs(wc) <= eps) {
        if ((wa >= -eps && wb >= -eps && wc >= -eps) || (wa <= eps && wb <= eps && wc <= eps))
          return std::nullopt;
        continue;
      }
      if ((wa > 0) != (wb > 0) || (wb > 0) != (wc > 0)) continue;
      const double hit = (wa * a[axis] + wb * b[axis] + wc * c[axis]) / (wa + wb + wc);
      crossings += hit > p[axis];
    }
    return crossings % 2 == 1;
  }

 private:
  const sim::TriangleMesh& m_;
  sim::ParallelRays rays_[3];
};

// One query, testing every triangle (for many points on one mesh keep an InsideMesh: its grids
// are built once).
inline bool Inside(const sim::TriangleMesh& m, const Vector3d& p) {
  std::vector<int> every(m.triangles.size());  // (not std::views::iota: clang 14 cannot use
  std::iota(every.begin(), every.end(), 0);      // libstdc++ 12's ranges)
  for (int axis = 0; axis < 3; ++axis) {
    if (const std::optional<bool> in = InsideMesh::Parity(m, p, axis, every)) return *in;
  }
  ADD_FAILURE() << "every axis ray from (" << p.transpose() << ") grazes an edge";
  return false;
}

inline double SignedVolume(const sim::TriangleMesh& m) {
  double v = 0;
  for (const auto& t : m.triangles)
    v += m.vertices[t[0]].dot(m.vertices[t[1]].cross(m.vertices[t[2]])) / 6;
  return v;
}

// points on the surface of every link shape (tessellation vertices lie exactly on it) and the
// shapes' centres, world frame
inline std::vector<Vector3d> ShapeSurfacePoints(const HandModel& hand, const Isometry3d& X_WH,
                                         const Eigen::VectorXd& q) {
  std::vector<Vector3d> points;
  for (const PlacedShape& s : ShapePoses(hand, LinkPoses(hand, X_WH, q))) {
    const sim::ConvexShape& shape = hand.links()[s.link].shapes[s.shape].shape;
    const sim::TriangleMesh surface = std::holds_alternative<sim::Capsule>(shape)
                                          ? sim::TessellateCapsule(std::get<sim::Capsule>(shape), 8)
                                          : sim::TessellateRss(std::get<sim::Rss>(shape), 8);
    for (const Vector3d& v : surface.vertices) points.push_back(s.X_WS * v);
    points.push_back(s.X_WS.translation());
  }
  return points;
}

inline Isometry3d SomePalmPose() {
  Isometry3d X_WH = Isometry3d::Identity();
  X_WH.linear() = Eigen::AngleAxisd(0.7, Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  X_WH.translation() = Vector3d(0.3, -0.2, 0.5);
  return X_WH;
}

}  // namespace graspsim::hand::testing
