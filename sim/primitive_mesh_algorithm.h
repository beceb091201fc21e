#pragma once
// Private to sim/: a Bullet collision algorithm for a hand primitive (a capsule or an RSS, as
// MakeBulletShape builds them) against a triangle mesh, in place of Bullet's convex-concave
// algorithm (GJK per triangle of the primitive's bounding box), for the shake test's speed.
// - Each primitive-mesh pair keeps the triangles within the cutoff + 1 mm of its core, and walks
//   the BVH again only once the core has moved more than 1 mm since.
// - Its contacts are those GJK would make, one per triangle within the manifold's contact
//   threshold, from the exact closest-point kernels of sim/primitive_distance.h: exact where GJK
//   stops micrometres off. They reach the manifold deepest last, so it always holds the deepest
//   contact (in the mesh's order Bullet's loses it to a shallower neighbour coming later).
// - They are made again only once the core has moved 10 um relative to the mesh; until then the
//   manifold refreshes its points from the bodies' poses, as it does for the points GJK made in
//   earlier steps (the error bound is in primitive_mesh_algorithm.cpp).
// - A triangle the core itself touches (a radius deep) goes to GJK and EPA.
// tests/sim/primitive_mesh_algorithm_test.cpp checks the manifold against the exact deepest
// contact, and DynamicsWorld's tests the motion against Bullet's own algorithm.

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
