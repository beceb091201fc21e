#pragma once
// Private to sim/: the convex hull of a dynamic body prepared once (PrepareHull) and its Bullet
// shape. Bullet's btConvexHullShape finds a support point by a dot product with every vertex, so
// GJK against the hull of a 20k-triangle part costs ~10k products per query; this shape climbs
// the hull's vertex graph from the best vertex of a precomputed table of directions (a few
// products), exact for a convex polytope: a vertex with no better neighbour is the support.

#include <btBulletCollisionCommon.h>

#include <Eigen/Core>
#include <array>
#include <memory>
#include <vector>

#include "sim/dynamics_world.h"

namespace graspsim::sim {

// A face plane of a hull in the body frame: n . p = offset, n outward unit.
struct HullPlane {
  Eigen::Vector3d n;
  double offset;
};

struct PreparedHull {
  double margin = 0;
  std::vector<btVector3> vertices;           // the hull shrunk by the margin
  std::vector<std::vector<int>> neighbours;  // of each vertex along the hull's edges
  std::vector<HullPlane> planes;             // faces of the points' own hull
  std::vector<int> start;                    // best vertex per cube-map cell (StartCell)
  btVector3 lo, hi;                          // bounds of `vertices`
};

/// Bullet's view of a prepared hull (shared, not copied), collision margin = the hull's.
class HullSupportShape : public btConvexInternalAabbCachingShape {
 public:
  explicit HullSupportShape(std::shared_ptr<const PreparedHull> hull);
  btVector3 localGetSupportingVertexWithoutMargin(const btVector3& d) const override;
  void batchedUnitVectorGetSupportingVertexWithoutMargin(const btVector3* d, btVector3* out,
                                                         int n) const override;
  void calculateLocalInertia(btScalar mass, btVector3& inertia) const override;
  const char* getName() const override { return "graspsim hull"; }

 private:
  std::shared_ptr<const PreparedHull> hull_;
};

}  // namespace graspsim::sim
