#pragma once
// Basic geometry of a triangle mesh: normals, areas, bounds. Pure functions, no repair.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

#include "sim/triangle_mesh.h"

namespace graspsim::sim {

/// Axis-aligned bounds of the vertices, in the mesh frame (m). min > max when the mesh is empty.
struct Aabb {
  Eigen::Vector3d min{Eigen::Vector3d::Constant(1e300)};
  Eigen::Vector3d max{Eigen::Vector3d::Constant(-1e300)};
  Eigen::Vector3d center() const { return 0.5 * (min + max); }
  Eigen::Vector3d extent() const { return max - min; }
  bool valid() const { return (min.array() <= max.array()).all(); }
};

/// Bounds of all vertices of the mesh.
Aabb Bounds(const TriangleMesh& mesh);

/// Cross product (b - a) x (c - a) of triangle t: its direction is the winding normal, its
/// length twice the area (m^2).
Eigen::Vector3d TriangleAreaVector(const TriangleMesh& mesh, int t);

/// Unit winding normal of every triangle (zero vector for a degenerate triangle).
std::vector<Eigen::Vector3d> TriangleNormals(const TriangleMesh& mesh);

/// Area-weighted unit normal at every vertex from the triangles' winding (zero where no
/// non-degenerate triangle uses the vertex). Outward once the mesh has been oriented outward.
std::vector<Eigen::Vector3d> VertexNormals(const TriangleMesh& mesh);

/// Total surface area (m^2).
double SurfaceArea(const TriangleMesh& mesh);

/// The rotation of least angle taking direction a onto direction b (both non-zero, of any
/// length); a half turn for opposite directions. Eigen's Quaternion::FromTwoVectors, compiled
/// here once: its fallback for opposite directions instantiates a JacobiSVD, which cost each
/// file that used it about 4 s of compile under the sanitizers.
Eigen::Matrix3d RotationBetween(const Eigen::Vector3d& a, const Eigen::Vector3d& b);

}  // namespace graspsim::sim
