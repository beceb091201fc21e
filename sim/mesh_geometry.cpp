#include "sim/mesh_geometry.h"

namespace graspsim::sim {

Aabb Bounds(const TriangleMesh& mesh) {
  Aabb box;
  for (const Eigen::Vector3d& p : mesh.vertices) {
    box.min = box.min.cwiseMin(p);
    box.max = box.max.cwiseMax(p);
  }
  return box;
}

Eigen::Vector3d TriangleAreaVector(const TriangleMesh& mesh, int t) {
  const Eigen::Vector3i& f = mesh.triangles[t];
  const Eigen::Vector3d& a = mesh.vertices[f[0]];
  return (mesh.vertices[f[1]] - a).cross(mesh.vertices[f[2]] - a);
}

std::vector<Eigen::Vector3d> TriangleNormals(const TriangleMesh& mesh) {
  std::vector<Eigen::Vector3d> normals(mesh.triangles.size(), Eigen::Vector3d::Zero());
  for (int t = 0; t < mesh.num_triangles(); ++t) {
    const Eigen::Vector3d n = TriangleAreaVector(mesh, t);
    const double len = n.norm();
    if (len > 0) normals[t] = n / len;
  }
  return normals;
}

std::vector<Eigen::Vector3d> VertexNormals(const TriangleMesh& mesh) {
  std::vector<Eigen::Vector3d> normals(mesh.vertices.size(), Eigen::Vector3d::Zero());
  for (int t = 0; t < mesh.num_triangles(); ++t) {
    const Eigen::Vector3d n = TriangleAreaVector(mesh, t);
    for (int k = 0; k < 3; ++k) normals[mesh.triangles[t][k]] += n;
  }
  for (Eigen::Vector3d& n : normals) {
    const double len = n.norm();
    if (len > 0) n /= len;
  }
  return normals;
}

double SurfaceArea(const TriangleMesh& mesh) {
  double area = 0;
  for (int t = 0; t < mesh.num_triangles(); ++t) area += 0.5 * TriangleAreaVector(mesh, t).norm();
  return area;
}

Eigen::Matrix3d RotationBetween(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return Eigen::Quaterniond::FromTwoVectors(a, b).toRotationMatrix();
}

}  // namespace graspsim::sim
