#include "sim/hull_support_shape.h"

#include <BulletCollision/CollisionShapes/btCollisionMargin.h>
#include <LinearMath/btConvexHullComputer.h>

#include <cmath>
#include <sstream>

#include "sim/bullet_convert.h"
#include "sim/error.h"

namespace graspsim::sim {
namespace {

using Eigen::Vector3d;

// Cells per side of each face of the cube map of start vertices.
constexpr int kCells = 8;

// The cube-map cell of direction d (any length, not zero).
int StartCell(const btVector3& d) {
  const int axis = d.closestAxis();  // largest |component|
  const double m = d[axis];
  const int u = (axis + 1) % 3, v = (axis + 2) % 3;
  const auto cell = [&](double x) {
    const int c = static_cast<int>((x / std::abs(m) + 1) * 0.5 * kCells);
    return c < 0 ? 0 : (c >= kCells ? kCells - 1 : c);
  };
  return ((2 * axis + (m < 0)) * kCells + cell(d[u])) * kCells + cell(d[v]);
}

// Index of the vertex of largest d . v, by brute force (the first on ties).
int BruteSupport(const std::vector<btVector3>& vertices, const btVector3& d) {
  int best = 0;
  double top = -INFINITY;
  for (int i = 0; i < static_cast<int>(vertices.size()); ++i) {
    const double x = vertices[i].dot(d);
    if (x > top) {
      top = x;
      best = i;
    }
  }
  return best;
}

std::vector<HullPlane> HullPlanes(const std::vector<Vector3d>& points) {
  btConvexHullComputer hull;
  hull.compute(points.data()->data(), 3 * sizeof(double), static_cast<int>(points.size()), 0, 0);
  std::vector<HullPlane> planes;
  for (int f = 0; f < hull.faces.size(); ++f) {
    const btConvexHullComputer::Edge* first = &hull.edges[hull.faces[f]];
    const btConvexHullComputer::Edge* e = first;
    std::vector<Vector3d> loop;
    do {
      loop.push_back(ToEigen(hull.vertices[e->getTargetVertex()]));
      e = e->getNextEdgeOfFace();
    } while (e != first && loop.size() < 10000);
    // Newell's normal of the face loop
    Vector3d n = Vector3d::Zero(), c = Vector3d::Zero();
    for (std::size_t i = 0; i < loop.size(); ++i) {
      n += loop[i].cross(loop[(i + 1) % loop.size()]);
      c += loop[i];
    }
    if (n.norm() < 1e-18) continue;
    n.normalize();
    c /= static_cast<double>(loop.size());
    planes.push_back({n, n.dot(c)});
  }
  return planes;
}

}  // namespace

std::shared_ptr<const PreparedHull> PrepareHull(const std::vector<Vector3d>& points_B,
                                                double margin_m) {
  if (points_B.size() < 4) {
    std::ostringstream s;
    s << "body hull should have at least 4 points (was " << points_B.size() << ")";
    throw InputError(s.str());
  }
  for (const Vector3d& v : points_B)
    if (!v.allFinite()) throw InputError("body hull point should be finite (was not)");
  if (!(std::isfinite(margin_m) && margin_m >= 0))
    throw InputError("body hull margin should be a number of m >= 0 (was not)");
  // the hull shrunk by the margin, so that Bullet's hull + margin is the points' own hull
  btConvexHullComputer shrunk;
  shrunk.compute(points_B.data()->data(), 3 * sizeof(double), static_cast<int>(points_B.size()),
                 margin_m, 0.25);
  if (shrunk.vertices.size() < 4)
    throw InputError("body hull should enclose a volume (its points are flat)");
  auto h = std::make_shared<PreparedHull>();
  h->margin = margin_m;
  for (int i = 0; i < shrunk.vertices.size(); ++i) h->vertices.push_back(shrunk.vertices[i]);
  h->neighbours.resize(h->vertices.size());
  for (int e = 0; e < shrunk.edges.size(); ++e)
    h->neighbours[shrunk.edges[e].getSourceVertex()].push_back(shrunk.edges[e].getTargetVertex());
  h->planes = HullPlanes(points_B);
  h->lo = h->hi = h->vertices.front();
  for (const btVector3& v : h->vertices) {
    h->lo.setMin(v);
    h->hi.setMax(v);
  }
  // the start of each cell: the support of the cell's central direction
  h->start.resize(6 * kCells * kCells);
  for (int axis = 0; axis < 3; ++axis)
    for (int sign = 0; sign < 2; ++sign)
      for (int a = 0; a < kCells; ++a)
        for (int b = 0; b < kCells; ++b) {
          btVector3 d(0, 0, 0);
          d[axis] = sign ? -1 : 1;
          d[(axis + 1) % 3] = (a + 0.5) / kCells * 2 - 1;
          d[(axis + 2) % 3] = (b + 0.5) / kCells * 2 - 1;
          h->start[((2 * axis + sign) * kCells + a) * kCells + b] = BruteSupport(h->vertices, d);
        }
  return h;
}

HullSupportShape::HullSupportShape(std::shared_ptr<const PreparedHull> hull)
    : hull_(std::move(hull)) {
  m_shapeType = CUSTOM_CONVEX_SHAPE_TYPE;
  setMargin(hull_->margin);
  // the cached bounds of the btConvexHullShape it replaces, which were computed before its margin
  // was set: the vertices' bounds grown by Bullet's default margin (they set when pairs form and
  // the contact threshold, so the same bounds give the same contacts)
  const btVector3 m(CONVEX_DISTANCE_MARGIN, CONVEX_DISTANCE_MARGIN, CONVEX_DISTANCE_MARGIN);
  setCachedLocalAabb(hull_->lo - m, hull_->hi + m);
}

btVector3 HullSupportShape::localGetSupportingVertexWithoutMargin(const btVector3& d) const {
  const std::vector<btVector3>& v = hull_->vertices;
  if (d.length2() == 0) return v.front();
  // climb: a vertex with no neighbour further along d is the support of the convex hull
  int at = hull_->start[StartCell(d)];
  double top = v[at].dot(d);
  for (bool moved = true; moved;) {
    moved = false;
    for (int n : hull_->neighbours[at]) {
      const double x = v[n].dot(d);
      if (x > top) {
        top = x;
        at = n;
        moved = true;
      }
    }
  }
  return v[at];
}

void HullSupportShape::batchedUnitVectorGetSupportingVertexWithoutMargin(const btVector3* d,
                                                                         btVector3* out,
                                                                         int n) const {
  for (int i = 0; i < n; ++i) out[i] = localGetSupportingVertexWithoutMargin(d[i]);
}

void HullSupportShape::calculateLocalInertia(btScalar mass, btVector3& inertia) const {
  // the box of the bounds (bodies get their inertia from the caller; Bullet asks only for this)
  const btVector3 e = hull_->hi - hull_->lo;
  inertia = btVector3(e.y() * e.y() + e.z() * e.z(), e.x() * e.x() + e.z() * e.z(),
                      e.x() * e.x() + e.y() * e.y()) *
            (mass / 12);
}

}  // namespace graspsim::sim
