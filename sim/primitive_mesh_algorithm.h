#pragma once
// Private to sim/: a Bullet collision algorithm for a hand primitive (a capsule or an RSS, as
// MakeBulletShape builds them) against a triangle mesh. It is Bullet's convex-concave algorithm
// with one filter: a triangle whose exact distance to the primitive (sim/primitive_distance.h)
// is larger than the manifold's contact threshold plus kCullSlack_m never reaches GJK, since
// GJK would add no contact for it. The contacts are those of Bullet's own algorithm; only the
// cost of the far triangles of the primitive's bounding box is saved. Each primitive-mesh pair
// keeps the triangles within the cutoff + 1 mm of its core, in the mesh's order, and walks the
// BVH again only once the core has moved more than 1 mm since: GJK sees the same triangles in
// the same order as from the mesh (DynamicsWorld.PrimitivesOnAFineMeshMoveBitwiseAsWithBulletsOwnAlgorithm).

#include <memory>

class btCollisionAlgorithmCreateFunc;
class btCollisionDispatcher;
class btCollisionConfiguration;

namespace graspsim::sim {

/// Slack (m) above the manifold's contact threshold before a triangle is skipped: far more than
/// GJK's error, far less than a mesh's triangles are apart.
inline constexpr double kCullSlack_m = 1e-4;

/// Registers the algorithm for capsules and multi-sphere shapes against scaled BVH triangle
/// meshes (both orders) in `dispatcher` (whose algorithm pool is `config`'s) and owns its create
/// functions: declare it after the dispatcher and before the world that steps with them.
class PrimitiveMeshAlgorithms {
 public:
  PrimitiveMeshAlgorithms(btCollisionDispatcher& dispatcher, btCollisionConfiguration& config);
  ~PrimitiveMeshAlgorithms();
  PrimitiveMeshAlgorithms(const PrimitiveMeshAlgorithms&) = delete;
  PrimitiveMeshAlgorithms& operator=(const PrimitiveMeshAlgorithms&) = delete;

 private:
  std::unique_ptr<btCollisionAlgorithmCreateFunc> forward_, swapped_;
};

}  // namespace graspsim::sim
