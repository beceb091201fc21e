#pragma once
// Generated parts that a convex hull gets wrong, for the shake tests and the agreement study:
// each is a union of closed, outward-wound solids (overlapping where they join), in metres.

#include <cmath>

#include <algorithm>
#include <optional>

#include "planner/plan_request.h"
#include "sim/mass_properties.h"
#include "sim/triangle_mesh.h"
#include "tests/planner/test_meshes.h"

namespace graspsim::planner::testing {

/// Appends mesh b to a.
inline void Append(sim::TriangleMesh& a, const sim::TriangleMesh& b) {
  const int base = a.num_vertices();
  for (const Eigen::Vector3d& v : b.vertices) a.vertices.push_back(v);
  for (const Eigen::Vector3i& t : b.triangles) a.triangles.emplace_back(t + Eigen::Vector3i::Constant(base));
}

/// The mesh moved by X.
inline sim::TriangleMesh Moved(sim::TriangleMesh m, const Eigen::Isometry3d& X) {
  for (Eigen::Vector3d& v : m.vertices) v = X * v;
  return m;
}

/// Torus about the z axis: ring radius R, tube radius r, from angle a0 to a1 about z (a full
/// ring when a1 - a0 = 2 pi; an arc otherwise, its ends capped flat).
inline sim::TriangleMesh Torus(double R, double r, int ring_segments, int tube_segments,
                               double a0 = 0, double a1 = 2 * M_PI) {
  sim::TriangleMesh m;
  const bool full = std::abs(a1 - a0 - 2 * M_PI) < 1e-12;
  const int rings = full ? ring_segments : ring_segments + 1;
  for (int i = 0; i < rings; ++i) {
    const double a = a0 + (a1 - a0) * i / ring_segments;
    for (int j = 0; j < tube_segments; ++j) {
      const double b = 2 * M_PI * j / tube_segments;
      const double rho = R + r * std::cos(b);
      m.vertices.emplace_back(rho * std::cos(a), rho * std::sin(a), r * std::sin(b));
    }
  }
  for (int i = 0; i < ring_segments; ++i) {
    const int i1 = full ? (i + 1) % ring_segments : i + 1;
    for (int j = 0; j < tube_segments; ++j) {
      const int j1 = (j + 1) % tube_segments;
      const int a = i * tube_segments + j, b = i1 * tube_segments + j;
      const int c = i1 * tube_segments + j1, d = i * tube_segments + j1;
      m.triangles.emplace_back(a, b, c);
      m.triangles.emplace_back(a, c, d);
    }
  }
  if (!full) {
    for (int end = 0; end < 2; ++end) {
      const double a = end == 0 ? a0 : a1;
      const int centre = m.num_vertices();
      m.vertices.emplace_back(R * std::cos(a), R * std::sin(a), 0);
      const int ring = end == 0 ? 0 : ring_segments;
      for (int j = 0; j < tube_segments; ++j) {
        const int p = ring * tube_segments + j, q = ring * tube_segments + (j + 1) % tube_segments;
        if (end == 0) m.triangles.emplace_back(centre, q, p);
        else m.triangles.emplace_back(centre, p, q);
      }
    }
  }
  return m;
}

inline Eigen::Isometry3d Pose(const Eigen::Vector3d& p, const Eigen::Matrix3d& R = Eigen::Matrix3d::Identity()) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = R;
  X.translation() = p;
  return X;
}

/// A mug: a cup (outer radius 40 mm, 95 mm tall, 6 mm walls) standing on z = 0, its handle a
/// half torus (ring radius 28 mm, tube radius 7 mm) in the xz plane on the +x side, ends in the
/// wall. The gap between handle and wall (30 mm) fits fingers.
inline sim::TriangleMesh Mug() {
  sim::TriangleMesh m = Cylinder(0.040, 0.006, 64);  // the bottom
  // the wall as 32 staves: boxes around the circle
  for (int i = 0; i < 32; ++i) {
    const double a = 2 * M_PI * i / 32;
    Eigen::Matrix3d R = Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    Append(m, Moved(Box(0.003, 0.0042, 0.0475), Pose(R * Eigen::Vector3d(0.037, 0, 0.0475), R)));
  }
  const Eigen::Matrix3d Rx = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitX()).toRotationMatrix();
  Append(m, Moved(Torus(0.028, 0.007, 24, 16, -M_PI / 2, M_PI / 2),
                  Pose(Eigen::Vector3d(0.036, 0, 0.05), Rx)));
  return m;
}

/// A ring: torus of ring radius 45 mm, tube radius 10 mm, lying in the xy plane.
inline sim::TriangleMesh Ring() { return Torus(0.045, 0.010, 64, 20); }

/// An L-bracket: a 120 x 60 x 8 mm base plate on z = 0 and a 60 x 8 x 80 mm upright plate at
/// its y = 0 edge; the inner corner runs along x at y = 8 mm, z = 8 mm.
inline sim::TriangleMesh LBracket() {
  sim::TriangleMesh m = Box(0.06, 0.03, 0.004, Eigen::Vector3d(0, 0.03, 0.004));
  Append(m, Box(0.06, 0.004, 0.04, Eigen::Vector3d(0, 0.004, 0.04)));
  return m;
}

/// A hollow shell with a rim: an open-topped tray 140 x 100 x 50 mm with 4 mm walls and a
/// 15 mm wide, 4 mm thick rim round its top edge.
inline sim::TriangleMesh Shell() {
  sim::TriangleMesh m = Box(0.07, 0.05, 0.002, Eigen::Vector3d(0, 0, 0.002));
  Append(m, Box(0.002, 0.05, 0.025, Eigen::Vector3d(0.068, 0, 0.025)));
  Append(m, Box(0.002, 0.05, 0.025, Eigen::Vector3d(-0.068, 0, 0.025)));
  Append(m, Box(0.07, 0.002, 0.025, Eigen::Vector3d(0, 0.048, 0.025)));
  Append(m, Box(0.07, 0.002, 0.025, Eigen::Vector3d(0, -0.048, 0.025)));
  Append(m, Box(0.0075, 0.065, 0.002, Eigen::Vector3d(0.0775, 0, 0.048)));
  Append(m, Box(0.0075, 0.065, 0.002, Eigen::Vector3d(-0.0775, 0, 0.048)));
  Append(m, Box(0.07, 0.0075, 0.002, Eigen::Vector3d(0, 0.0575, 0.048)));
  Append(m, Box(0.07, 0.0075, 0.002, Eigen::Vector3d(0, -0.0575, 0.048)));
  return m;
}

/// A T handle: a stem (radius 10 mm, 100 mm tall) on z = 0 under a bar along x (radius 14 mm,
/// 120 mm long) at z = 100 mm.
inline sim::TriangleMesh THandle() {
  sim::TriangleMesh m = Cylinder(0.010, 0.1, 32, 4);
  const Eigen::Matrix3d Ry = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitY()).toRotationMatrix();
  Append(m, Moved(Cylinder(0.014, 0.12, 40, 6), Pose(Eigen::Vector3d(-0.06, 0, 0.1), Ry)));
  return m;
}

/// A plan request for the human hand on `mesh` (part frame = world): the grip, the picked point
/// and an optional explicit approach direction, `samples` samples on 2 threads, the mass, the
/// solid's centre of mass as torque origin and r_max as torque scale.
inline PlanRequest ConcaveRequest(const sim::TriangleMesh& mesh, const std::string& grip,
                                  const Eigen::Vector3d& point_W,
                                  const std::optional<Eigen::Vector3d>& direction_W, double mass,
                                  int samples) {
  PlanRequest r;
  r.part_mesh_O = mesh;
  r.grip = grip;
  r.approach.point_W = point_W;
  r.approach.direction_W = direction_W;
  r.settings.grasps = samples;
  r.settings.threads = 2;
  r.mass = mass;
  r.p_OCm = sim::ComputeMassProperties(mesh, true).center_of_mass;
  r.quality.torque_origin = r.p_OCm;
  double r_max = 0;
  for (const Eigen::Vector3d& v : mesh.vertices) r_max = std::max(r_max, (v - r.p_OCm).norm());
  r.quality.torque_scale = r_max;
  return r;
}

}  // namespace graspsim::planner::testing
