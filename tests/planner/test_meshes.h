#pragma once
// Closed, outward-wound meshes generated for planner tests and benchmarks.

#include <cmath>
#include <utility>
#include <vector>

#include "sim/triangle_mesh.h"

namespace graspsim::planner::testing {

/// Axis-aligned box [-a, a] x [-b, b] x [-c, c] about `center`.
inline sim::TriangleMesh Box(double a, double b, double c,
                             const Eigen::Vector3d& center = Eigen::Vector3d::Zero()) {
  sim::TriangleMesh m;
  for (int i = 0; i < 8; ++i)
    m.vertices.push_back(center +
                         Eigen::Vector3d((i & 1) ? a : -a, (i & 2) ? b : -b, (i & 4) ? c : -c));
  const int f[12][3] = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                        {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  for (const auto& t : f) m.triangles.emplace_back(t[0], t[1], t[2]);
  return m;
}

/// A closed surface of revolution about z: the profile (radius, z) from bottom to top (radii
/// > 0; a step in radius at one z gives an annulus), `segments` around, flat caps at both ends.
inline sim::TriangleMesh Revolved(const std::vector<std::pair<double, double>>& profile,
                                  int segments) {
  sim::TriangleMesh m;
  const int rings = static_cast<int>(profile.size());
  for (const auto& [r, z] : profile)
    for (int i = 0; i < segments; ++i) {
      const double a = 2 * M_PI * i / segments;
      m.vertices.emplace_back(r * std::cos(a), r * std::sin(a), z);
    }
  const int bottom = m.num_vertices();
  m.vertices.emplace_back(0, 0, profile.front().second);
  m.vertices.emplace_back(0, 0, profile.back().second);
  const int top = bottom + 1;
  for (int k = 0; k + 1 < rings; ++k)
    for (int i = 0; i < segments; ++i) {
      const int j = (i + 1) % segments;
      const int a = k * segments + i, b = k * segments + j;
      const int c = (k + 1) * segments + i, d = (k + 1) * segments + j;
      m.triangles.emplace_back(a, b, d);
      m.triangles.emplace_back(a, d, c);
    }
  for (int i = 0; i < segments; ++i) {
    const int j = (i + 1) % segments;
    m.triangles.emplace_back(bottom, j, i);
    m.triangles.emplace_back(top, (rings - 1) * segments + i, (rings - 1) * segments + j);
  }
  return m;
}

/// Cylinder of radius r along z from z = 0 to z = h: `segments` around, `rings` along the side
/// (2 * segments * rings side triangles and 2 * segments in the caps).
inline sim::TriangleMesh Cylinder(double r, double h, int segments, int rings = 1) {
  std::vector<std::pair<double, double>> profile;
  for (int k = 0; k <= rings; ++k) profile.emplace_back(r, h * k / rings);
  return Revolved(profile, segments);
}

/// UV sphere of radius r about the origin: 2 * segments * (stacks - 1) triangles.
inline sim::TriangleMesh Sphere(double r, int segments, int stacks) {
  sim::TriangleMesh m;
  m.vertices.emplace_back(0, 0, -r);
  for (int k = 1; k < stacks; ++k) {
    const double phi = -M_PI / 2 + M_PI * k / stacks;
    for (int i = 0; i < segments; ++i) {
      const double a = 2 * M_PI * i / segments;
      m.vertices.emplace_back(r * std::cos(phi) * std::cos(a), r * std::cos(phi) * std::sin(a),
                              r * std::sin(phi));
    }
  }
  m.vertices.emplace_back(0, 0, r);
  const int north = m.num_vertices() - 1;
  const auto ring = [&](int k, int i) { return 1 + (k - 1) * segments + (i % segments); };
  for (int i = 0; i < segments; ++i) m.triangles.emplace_back(0, ring(1, i + 1), ring(1, i));
  for (int k = 1; k < stacks - 1; ++k)
    for (int i = 0; i < segments; ++i) {
      m.triangles.emplace_back(ring(k, i), ring(k, i + 1), ring(k + 1, i + 1));
      m.triangles.emplace_back(ring(k, i), ring(k + 1, i + 1), ring(k + 1, i));
    }
  for (int i = 0; i < segments; ++i)
    m.triangles.emplace_back(north, ring(stacks - 1, i), ring(stacks - 1, i + 1));
  return m;
}

/// A bottle standing on z = 0: body radius 35 mm up to 160 mm, a shoulder to a 14 mm neck at
/// 200 mm, neck to 240 mm.
inline sim::TriangleMesh Bottle(int segments = 48) {
  return Revolved({{0.035, 0.0}, {0.035, 0.04}, {0.035, 0.08}, {0.035, 0.12}, {0.035, 0.16},
                   {0.026, 0.18}, {0.014, 0.2}, {0.014, 0.24}},
                  segments);
}

/// A large screwdriver along z: handle radius 19 mm (38 mm across) from 0 to 110 mm, shaft
/// radius 4 mm to 250 mm.
inline sim::TriangleMesh Screwdriver(int segments = 40) {
  return Revolved({{0.019, 0.0}, {0.019, 0.055}, {0.019, 0.11}, {0.004, 0.11}, {0.004, 0.25}},
                  segments);
}

/// A hammer-like T: a handle of radius 17 mm (34 mm across, a club hammer's) along z from 0 to
/// 300 mm and a head (a box 120 x 30 x 30 mm across x) at its top; two overlapping closed shells.
inline sim::TriangleMesh THammer(int segments = 40) {
  sim::TriangleMesh m = Revolved({{0.017, 0.0}, {0.017, 0.1}, {0.017, 0.2}, {0.017, 0.3}}, segments);
  const sim::TriangleMesh head = Box(0.06, 0.015, 0.015, Eigen::Vector3d(0, 0, 0.3));
  const int base = m.num_vertices();
  for (const auto& v : head.vertices) m.vertices.push_back(v);
  for (const auto& t : head.triangles) m.triangles.emplace_back(t[0] + base, t[1] + base, t[2] + base);
  return m;
}

}  // namespace graspsim::planner::testing
