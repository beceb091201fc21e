#pragma once
// Checks of closed meshes against the hand's link shapes, shared by the skin tests.

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <variant>
#include <vector>

#include "hand/hand_model.h"
#include "hand/kinematics.h"
#include "sim/shape_tessellation.h"
#include "sim/triangle_mesh.h"

namespace graspsim::hand::testing {

using Eigen::Isometry3d;
using Eigen::Vector3d;

// Whether points lie inside the closed mesh m: the parity of the triangles crossed by a ray from
// p along +x, or +y or +z when that ray grazes an edge or a vertex (where parity is unreliable).
// For each ray axis the triangles are binned once by their bounds across it, on a square grid of
// about one triangle per cell, so a query tests only the few triangles of its cell (the slow tests
// ask it of thousands of points against skins of 40k triangles: 18 s without the grid).
class InsideMesh {
 public:
  /// side: the grid's cells per side (0: about one triangle per cell; 1: every triangle in one
  /// cell, the cheapest to build for a single query)
  explicit InsideMesh(const sim::TriangleMesh& m, int side = 0) : m_(m) {
    Eigen::AlignedBox3d box;
    for (const Vector3d& v : m.vertices) box.extend(v);
    if (side <= 0) side = std::max(1, static_cast<int>(std::sqrt(static_cast<double>(m.triangles.size()))));
    for (int axis = 0; axis < 3; ++axis) {
      Grid& g = grids_[axis];
      const int u = (axis + 1) % 3, v = (axis + 2) % 3;
      g.n = side;
      g.lo = {box.min()[u], box.min()[v]};
      const Eigen::Vector2d span(box.max()[u] - g.lo[0], box.max()[v] - g.lo[1]);
      g.inv_cell = {side / std::max(span[0], 1e-300), side / std::max(span[1], 1e-300)};
      g.cells.assign(static_cast<std::size_t>(side) * side, {});
      for (int t = 0; t < static_cast<int>(m.triangles.size()); ++t) {
        Eigen::Vector2d tlo(INFINITY, INFINITY), thi(-INFINITY, -INFINITY);
        for (int k = 0; k < 3; ++k) {
          const Vector3d& x = m.vertices[m.triangles[t][k]];
          tlo = tlo.cwiseMin(Eigen::Vector2d(x[u], x[v]));
          thi = thi.cwiseMax(Eigen::Vector2d(x[u], x[v]));
        }
        const Eigen::Vector2i a = g.Cell(tlo), b = g.Cell(thi);
        for (int i = a[0]; i <= b[0]; ++i)
          for (int j = a[1]; j <= b[1]; ++j) g.cells[static_cast<std::size_t>(i) * side + j].push_back(t);
      }
    }
  }

  bool operator()(const Vector3d& p) const {
    for (int axis = 0; axis < 3; ++axis) {
      const int u = (axis + 1) % 3, v = (axis + 2) % 3;
      const Grid& g = grids_[axis];
      const Eigen::Vector2d q(p[u], p[v]);
      const Eigen::Vector2d rel = (q - g.lo).cwiseProduct(g.inv_cell);
      if ((rel.array() < 0).any() || (rel.array() > g.n).any()) return false;  // outside the bounds
      const Eigen::Vector2i c = g.Cell(q);
      int crossings = 0;
      bool grazed = false;
      for (const int t : g.cells[static_cast<std::size_t>(c[0]) * g.n + c[1]]) {
        const Vector3d& a = m_.vertices[m_.triangles[t][0]];
        const Vector3d& b = m_.vertices[m_.triangles[t][1]];
        const Vector3d& cc = m_.vertices[m_.triangles[t][2]];
        if (std::max({a[axis], b[axis], cc[axis]}) < p[axis]) continue;
        if (std::min({a[u], b[u], cc[u]}) > p[u] || std::max({a[u], b[u], cc[u]}) < p[u]) continue;
        if (std::min({a[v], b[v], cc[v]}) > p[v] || std::max({a[v], b[v], cc[v]}) < p[v]) continue;
        // signed areas of p with each edge, projected along the ray
        const auto area = [&](const Vector3d& x, const Vector3d& y) {
          return (y[u] - x[u]) * (p[v] - x[v]) - (y[v] - x[v]) * (p[u] - x[u]);
        };
        const double wa = area(b, cc), wb = area(cc, a), wc = area(a, b);
        const double scale = (b - a).cwiseAbs().maxCoeff() * (cc - a).cwiseAbs().maxCoeff();
        const double eps = 1e-12 * scale;
        if (std::abs(wa + wb + wc) <= eps) continue;  // edge-on to the ray: its neighbours decide
        if (std::abs(wa) <= eps || std::abs(wb) <= eps || std::abs(wc) <= eps) {
          if ((wa >= -eps && wb >= -eps && wc >= -eps) || (wa <= eps && wb <= eps && wc <= eps)) {
            grazed = true;
            break;
          }
          continue;
        }
        if ((wa > 0) != (wb > 0) || (wb > 0) != (wc > 0)) continue;
        const double hit = (wa * a[axis] + wb * b[axis] + wc * cc[axis]) / (wa + wb + wc);
        crossings += hit > p[axis];
      }
      if (!grazed) return crossings % 2 == 1;
    }
    ADD_FAILURE() << "every axis ray from (" << p.transpose() << ") grazes an edge";
    return false;
  }

 private:
  struct Grid {
    int n = 1;
    Eigen::Vector2d lo, inv_cell;
    std::vector<std::vector<int>> cells;  // row-major n x n, triangle indices
    Eigen::Vector2i Cell(const Eigen::Vector2d& q) const {
      const Eigen::Vector2d rel = (q - lo).cwiseProduct(inv_cell);
      return {std::clamp(static_cast<int>(rel[0]), 0, n - 1), std::clamp(static_cast<int>(rel[1]), 0, n - 1)};
    }
  };
  const sim::TriangleMesh& m_;
  Grid grids_[3];
};

// One query (for many points on one mesh keep an InsideMesh: its grid is built once).
inline bool Inside(const sim::TriangleMesh& m, const Vector3d& p) { return InsideMesh(m, 1)(p); }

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
