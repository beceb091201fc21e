#include "planner/approach.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "sim/error.h"
#include "sim/mesh_geometry.h"
#include "sim/primitive_distance.h"
#include "sim/ray_grid.h"

namespace graspsim::planner {
namespace {

using Eigen::Vector3d;

std::string Vec(const Vector3d& v) {
  std::ostringstream s;
  s << "(" << v.x() << ", " << v.y() << ", " << v.z() << ")";
  return s.str();
}

}  // namespace

SurfacePoint NearestSurfacePoint(const sim::TriangleMesh& mesh_M, const Eigen::Isometry3d& X_WM,
                                 const Vector3d& p_WQ) {
  const Vector3d p_MQ = X_WM.inverse() * p_WQ;
  const std::vector<Vector3d> normals = sim::TriangleNormals(mesh_M);
  std::vector<double> dist2(mesh_M.triangles.size(), std::numeric_limits<double>::infinity());
  double best = std::numeric_limits<double>::infinity();
  int best_t = -1;
  Vector3d best_p = Vector3d::Zero();
  for (int t = 0; t < mesh_M.num_triangles(); ++t) {
    if (normals[t].isZero()) continue;
    const Eigen::Vector3i& f = mesh_M.triangles[t];
    const Vector3d q = sim::PointTriangleClosest(p_MQ, mesh_M.vertices[f[0]], mesh_M.vertices[f[1]],
                                         mesh_M.vertices[f[2]]).q;
    dist2[t] = (q - p_MQ).squaredNorm();
    if (dist2[t] < best) {
      best = dist2[t];
      best_t = t;
      best_p = q;
    }
  }
  if (best_t < 0)
    throw InputError("nearest surface point: the part mesh has no non-degenerate triangle (was " +
                     std::to_string(mesh_M.num_triangles()) + " triangles, expected at least 1)");
  // triangles sharing the nearest point (an edge or vertex) contribute their normals equally
  const double scale = std::max(1.0, mesh_M.vertices.empty() ? 1.0 : sim::Bounds(mesh_M).extent().norm());
  const double tol = 1e-9 * scale;
  Vector3d n_M = Vector3d::Zero();
  for (int t = 0; t < mesh_M.num_triangles(); ++t) {
    if (std::isfinite(dist2[t]) && std::sqrt(dist2[t]) <= std::sqrt(best) + tol) {
      const Eigen::Vector3i& f = mesh_M.triangles[t];
      const Vector3d q = sim::PointTriangleClosest(p_MQ, mesh_M.vertices[f[0]], mesh_M.vertices[f[1]],
                                           mesh_M.vertices[f[2]]).q;
      if ((q - best_p).norm() <= tol) n_M += normals[t];
    }
  }
  if (n_M.norm() < 1e-12) n_M = normals[best_t];
  SurfacePoint out;
  out.p_W = X_WM * best_p;
  out.n_W = (X_WM.linear() * n_M).normalized();
  out.triangle = best_t;
  out.distance = std::sqrt(best);
  return out;
}

Vector3d UnitPerpendicular(const Vector3d& d) {
  // the world axis least aligned with d, made perpendicular to it
  int axis = 0;
  const Vector3d a = d.cwiseAbs();
  if (a.y() < a[axis]) axis = 1;
  if (a.z() < a[axis]) axis = 2;
  const Vector3d e = Vector3d::Unit(axis);
  return (e - e.dot(d) * d).normalized();
}

ApproachLine ResolveApproach(const ApproachRequest& request, const sim::TriangleMesh& mesh_M,
                             const Eigen::Isometry3d& X_WM) {
  if (!request.point_W.allFinite())
    throw InputError("approach point must be finite (was " + Vec(request.point_W) + ")");
  const SurfacePoint s = NearestSurfacePoint(mesh_M, X_WM, request.point_W);
  ApproachLine line;
  line.p_W = s.p_W;
  line.n_W = s.n_W;
  Vector3d d;
  if (request.direction_W) {
    d = *request.direction_W;
    if (!d.allFinite() || d.norm() < 1e-12)
      throw InputError("approach direction must be finite and non-zero (was " + Vec(d) + ")");
  } else {
    if (!request.tilt.allFinite()) throw InputError("approach tilt must be finite");
    // rotate the arrow's tip about the snapped point, about the part's x then y axis
    const Eigen::Matrix3d R_WM = X_WM.linear();
    const Eigen::Matrix3d R_tilt =
        (Eigen::AngleAxisd(request.tilt(1), Vector3d::UnitY()) *
         Eigen::AngleAxisd(request.tilt(0), Vector3d::UnitX()))
            .toRotationMatrix();
    d = R_WM * (R_tilt * (R_WM.transpose() * -s.n_W));
  }
  line.d_W = d.normalized();
  if (line.d_W.dot(s.n_W) >= -1e-9)
    throw InputError("approach direction " + Vec(line.d_W) +
                     " points out of the part at the snapped point " + Vec(s.p_W) +
                     " (outward normal " + Vec(s.n_W) +
                     "; expected direction . normal < 0, e.g. a tilt below 90 degrees)");
  return line;
}

Eigen::Matrix3d GcpRotation(const Vector3d& d_W, double roll) {
  // orthonormal right-handed bases: in G (a, b, x) with a = (y+z)/sqrt2, b = (z-y)/sqrt2, a x b = x;
  // in W (d, u, d x u), rolled about d
  const double h = std::sqrt(0.5);
  Eigen::Matrix3d B_G;
  B_G.col(0) = Vector3d(0, h, h);
  B_G.col(1) = Vector3d(0, -h, h);
  B_G.col(2) = Vector3d::UnitX();
  const Vector3d d = d_W.normalized();
  const Eigen::AngleAxisd R_roll(roll, d);
  const Vector3d u = R_roll * UnitPerpendicular(d);
  Eigen::Matrix3d B_W;
  B_W.col(0) = d;
  B_W.col(1) = u;
  B_W.col(2) = d.cross(u);
  return B_W * B_G.transpose();
}

double PartHeightAgainst(const sim::TriangleMesh& mesh_M, const Eigen::Isometry3d& X_WM,
                         const Vector3d& p_W, const Vector3d& d_W) {
  double h = 0;
  for (const Vector3d& v_M : mesh_M.vertices) h = std::max(h, (p_W - X_WM * v_M).dot(d_W));
  return h;
}

std::optional<double> RayCast(const sim::TriangleMesh& mesh_M, const Eigen::Isometry3d& X_WM,
                              const Vector3d& o_W, const Vector3d& d_W) {
  // in the mesh frame
  const Vector3d o = X_WM.inverse() * o_W;
  const Vector3d d = X_WM.linear().transpose() * d_W;
  std::optional<double> best;
  for (const Eigen::Vector3i& f : mesh_M.triangles) {
    const std::optional<double> t =
        sim::RayTriangle(o, d, mesh_M.vertices[f[0]], mesh_M.vertices[f[1]], mesh_M.vertices[f[2]]);
    if (t && (!best || *t < *best)) best = t;
  }
  return best;
}

}  // namespace graspsim::planner
