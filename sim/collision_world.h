#pragma once
// Collision queries between hand-link primitives (capsules, RSS) and static triangle meshes
// (the part, obstacles), backed by Bullet in double precision. No Bullet type appears here.
//
// A CollisionMesh is immutable once built and may be shared by many worlds (one world per
// thread: Debian's Bullet is not thread-safe, but read-only mesh shapes are).
//
// Meshes are surfaces: a primitive entirely inside a closed mesh, touching no triangle, is not
// reported (a planner that steps in from outside always meets the surface first).

#include <Eigen/Geometry>
#include <memory>
#include <optional>
#include <variant>
#include <vector>

#include "sim/shapes.h"
#include "sim/triangle_mesh.h"

namespace graspsim::sim {

/// A convex hand-link primitive.
using ConvexShape = std::variant<Capsule, Rss>;

/// A triangle mesh with its bounding-volume hierarchy, built once, read-only afterwards.
class CollisionMesh {
 public:
  /// Builds the BVH of the mesh (vertices in the mesh frame M). Throws InputError on an empty
  /// mesh or non-finite coordinates.
  static std::shared_ptr<const CollisionMesh> Build(const TriangleMesh& mesh);
  ~CollisionMesh();
  const TriangleMesh& mesh() const;
  struct Impl;
  const Impl& impl() const { return *impl_; }

 private:
  explicit CollisionMesh(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

/// The nearest (or deepest) point pair between a primitive and a mesh.
struct ShapeMeshContact {
  Eigen::Vector3d p_WM;  ///< point on the mesh surface, world frame (m)
  Eigen::Vector3d p_WS;  ///< point on the primitive's surface, world frame (m)
  Eigen::Vector3d n_W;   ///< unit normal of the mesh triangle at p_WM, pointing from mesh to shape:
                         ///< the winding normal, flipped when the shape's core (segment or
                         ///< rectangle) lies behind the triangle's plane (for an outward-oriented
                         ///< mesh touched from outside: the outward surface normal)
  Eigen::Vector3d n_push_W;  ///< unit direction along which the mesh pushes the shape, world
                             ///< frame: from p_WM to the nearest point of the shape's core
                             ///< while the core is clear of the mesh, as a contact solver pushes
                             ///< (n_W inside a face; at an edge or vertex it lies in that
                             ///< feature's cone of face normals, set by where the core is); n_W
                             ///< once the core touches the triangle
  double distance;       ///< signed separation (m): negative = penetration. Exact while the core
                         ///< is clear of the mesh (penetration < radius); once the core touches a
                         ///< triangle, an estimate (-(radius + the shortest push of the core off
                         ///< the triangle's plane)) whose sign is still exact
  int triangle;          ///< index of the mesh triangle that holds p_WM
};

/// Which algorithm answers shape-mesh queries: Bullet's contactPairTest (reference: GJK/EPA on
/// every triangle in a loose box; its GJK may stop up to ~4e-5 m short on degenerate simplices) or
/// a nearest-first, early-exit walk of Bullet's quantized BVH with the exact primitive-triangle
/// kernels of sim/primitive_distance.h (fast).
enum class QueryMode { kFast, kReference };

/// A world of static meshes placed by poses, queried with primitives at given poses.
class CollisionWorld {
 public:
  explicit CollisionWorld(QueryMode mode = QueryMode::kFast);
  ~CollisionWorld();
  CollisionWorld(const CollisionWorld&) = delete;
  CollisionWorld& operator=(const CollisionWorld&) = delete;

  /// Adds a mesh at pose X_WM; returns its index (0, 1, ...). Throws InputError on a null mesh or
  /// a pose that is not a finite rotation and translation.
  int AddMesh(std::shared_ptr<const CollisionMesh> mesh, const Eigen::Isometry3d& X_WM);
  /// Moves mesh `index` to pose X_WM.
  void SetMeshPose(int index, const Eigen::Isometry3d& X_WM);
  const Eigen::Isometry3d& mesh_pose(int index) const;
  int num_meshes() const;

  /// True when the primitive at X_WS comes within `margin` (m) of mesh `index`: signed distance
  /// <= margin (margin 0: touches or penetrates; a negative margin asks for a penetration deeper
  /// than -margin). The fast mode stops at the first such triangle. Throws InputError on a bad
  /// index, a non-finite pose or a NaN margin.
  bool Intersects(const ConvexShape& shape, const Eigen::Isometry3d& X_WS, int index,
                  double margin = 0.0) const;

  /// The closest point pair between the primitive and mesh `index` if their signed distance is
  /// below max_distance (m, may be infinite); the deepest pair when they penetrate. Ties go to the
  /// first triangle met, deterministically. Throws like Intersects.
  std::optional<ShapeMeshContact> Closest(const ConvexShape& shape, const Eigen::Isometry3d& X_WS,
                                          int index, double max_distance) const;

  QueryMode mode() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Signed distance (m) between two primitives at poses X_WA and X_WB (negative = penetration),
/// exact from segment/rectangle kernels while their cores are apart; -(sum of radii) once the
/// cores touch. Throws InputError on a non-finite pose.
double ShapeDistance(const ConvexShape& a, const Eigen::Isometry3d& X_WA, const ConvexShape& b,
                     const Eigen::Isometry3d& X_WB);

}  // namespace graspsim::sim
