#pragma once
// The user's approach (paper, "Grasp Planning"): a picked point snapped to the part surface, the
// approach direction opposite the outward surface normal there (optionally tilted by rotating the
// arrow's tip around the point, or given explicitly), and the initial hand pose for a roll angle.

#include <Eigen/Geometry>
#include <optional>
#include <vector>

#include "sim/triangle_mesh.h"

namespace graspsim::planner {

/// The point of a mesh nearest to a query point, with the outward unit normal there.
struct SurfacePoint {
  Eigen::Vector3d p_W;  ///< nearest point on the surface, world frame (m)
  Eigen::Vector3d n_W;  ///< outward unit normal at p_W (on an edge or vertex: the mean of the
                        ///< normals of the triangles sharing the nearest point)
  int triangle = -1;    ///< a triangle holding p_W
  double distance = 0;  ///< |p_W - query| (m)
};

/// The nearest point of `mesh_M` (outward-oriented, placed at X_WM) to p_WQ. Brute force over the
/// triangles, exact. Throws InputError on a mesh without a non-degenerate triangle.
SurfacePoint NearestSurfacePoint(const sim::TriangleMesh& mesh_M, const Eigen::Isometry3d& X_WM,
                                 const Eigen::Vector3d& p_WQ);

/// A deterministic unit vector perpendicular to the unit vector d (continuous except where d
/// changes which world axis it is least aligned with).
Eigen::Vector3d UnitPerpendicular(const Eigen::Vector3d& d);

/// How the user sets the approach: the picked point, and either a tilt of the arrow or an
/// explicit direction (the scene file's `approach`, in the world frame).
struct ApproachRequest {
  Eigen::Vector3d point_W = Eigen::Vector3d::Zero();  ///< picked point (m), snapped to the surface
  /// Tilt of the arrow (rad), rotating its tip around the snapped point: first by tilt(0) about
  /// the part frame's x axis, then by tilt(1) about its y axis (d' = Ry Rx d in the part frame).
  Eigen::Vector2d tilt = Eigen::Vector2d::Zero();
  /// Explicit approach direction, world frame (any length > 0); replaces normal and tilt.
  std::optional<Eigen::Vector3d> direction_W;
};

/// The resolved approach: the line the Grasp Center Point travels along.
struct ApproachLine {
  Eigen::Vector3d p_W;  ///< snapped surface point the line passes through (m)
  Eigen::Vector3d n_W;  ///< outward unit surface normal at p_W
  Eigen::Vector3d d_W;  ///< unit approach direction (into the part)
};

/// Snaps the picked point (mesh placed at X_WM, the part frame) and computes the approach
/// direction. Throws InputError when the point, tilt or direction is not finite, the direction is
/// zero, or the (tilted or explicit) direction points out of the part at the snapped point
/// (d . n >= 0).
ApproachLine ResolveApproach(const ApproachRequest& request, const sim::TriangleMesh& mesh_M,
                             const Eigen::Isometry3d& X_WM);

/// Orientation R_WG of the Grasp Center Point frame G for approach direction d_W (unit) and roll
/// angle `roll` (rad) about d_W: the unit vector (y+z)/sqrt(2) of G maps onto d_W; roll 0 puts
/// G's x axis along d_W x UnitPerpendicular(d_W).
Eigen::Matrix3d GcpRotation(const Eigen::Vector3d& d_W, double roll);

/// How far (m) the part extends against the approach direction beyond the plane through p_W
/// normal to d_W: max(0, max over vertices v of (p_W - v) . d_W).
double PartHeightAgainst(const sim::TriangleMesh& mesh_M, const Eigen::Isometry3d& X_WM,
                         const Eigen::Vector3d& p_W, const Eigen::Vector3d& d_W);

/// Distance (m) along the unit direction d_W from o_W to the first triangle of the mesh the ray
/// hits (either side), or nullopt when it hits none.
std::optional<double> RayCast(const sim::TriangleMesh& mesh_M, const Eigen::Isometry3d& X_WM,
                              const Eigen::Vector3d& o_W, const Eigen::Vector3d& d_W);

}  // namespace graspsim::planner
