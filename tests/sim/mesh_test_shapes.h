#pragma once
// Analytic test meshes (outward-wound) and writers of small mesh files, shared by the mesh tests.

#include <unistd.h>

#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>

#include "sim/triangle_mesh.h"

namespace graspsim::sim::testing {

/// Axis-aligned box [lo, hi], 8 vertices, 12 outward triangles.
inline TriangleMesh Box(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  TriangleMesh m;
  for (int i = 0; i < 8; ++i) {
    m.vertices.emplace_back((i & 1) ? hi.x() : lo.x(), (i & 2) ? hi.y() : lo.y(),
                            (i & 4) ? hi.z() : lo.z());
  }
  m.triangles = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6},   // z = lo, z = hi
                 {0, 1, 4}, {1, 5, 4}, {2, 6, 3}, {3, 6, 7},   // y = lo, y = hi
                 {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};  // x = lo, x = hi
  return m;
}

/// A 20 cm square floor of 60 x 60 x 2 triangles in z ~ 0 with 2 mm waves (curved every way,
/// edges at every angle), winding +z: a fine mesh for contact tests.
inline TriangleMesh WavyFloor() {
  TriangleMesh m;
  const int n = 60;
  for (int i = 0; i <= n; ++i)
    for (int j = 0; j <= n; ++j) {
      const double x = -0.1 + 0.2 * i / n, y = -0.1 + 0.2 * j / n;
      m.vertices.emplace_back(x, y, 0.002 * std::sin(90 * x) * std::cos(70 * y));
    }
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const int a = i * (n + 1) + j, b = a + n + 1;
      m.triangles.push_back({a, b, b + 1});
      m.triangles.push_back({a, b + 1, a + 1});
    }
  return m;
}

inline TriangleMesh UnitCube() { return Box(Eigen::Vector3d::Zero(), Eigen::Vector3d::Ones()); }

/// UV sphere of radius r about c with `stacks` rings and `slices` segments, outward.
inline TriangleMesh UvSphere(double r, int stacks, int slices,
                             const Eigen::Vector3d& c = Eigen::Vector3d::Zero()) {
  TriangleMesh m;
  m.vertices.push_back(c + Eigen::Vector3d(0, 0, r));
  for (int i = 1; i < stacks; ++i) {
    const double theta = std::numbers::pi * i / stacks;
    for (int j = 0; j < slices; ++j) {
      const double phi = 2 * std::numbers::pi * j / slices;
      m.vertices.push_back(c + r * Eigen::Vector3d(std::sin(theta) * std::cos(phi),
                                                   std::sin(theta) * std::sin(phi),
                                                   std::cos(theta)));
    }
  }
  m.vertices.push_back(c + Eigen::Vector3d(0, 0, -r));
  const int south = static_cast<int>(m.vertices.size()) - 1;
  auto ring = [&](int i, int j) { return 1 + (i - 1) * slices + (j % slices); };
  for (int j = 0; j < slices; ++j) m.triangles.emplace_back(0, ring(1, j), ring(1, j + 1));
  for (int i = 1; i + 1 < stacks; ++i) {
    for (int j = 0; j < slices; ++j) {
      m.triangles.emplace_back(ring(i, j), ring(i + 1, j), ring(i + 1, j + 1));
      m.triangles.emplace_back(ring(i, j), ring(i + 1, j + 1), ring(i, j + 1));
    }
  }
  for (int j = 0; j < slices; ++j) {
    m.triangles.emplace_back(south, ring(stacks - 1, j + 1), ring(stacks - 1, j));
  }
  return m;
}

/// Concatenation of two meshes (no welding).
inline TriangleMesh Merge(const TriangleMesh& a, const TriangleMesh& b) {
  TriangleMesh m = a;
  const int base = a.num_vertices();
  m.vertices.insert(m.vertices.end(), b.vertices.begin(), b.vertices.end());
  for (const Eigen::Vector3i& t : b.triangles)
    m.triangles.push_back(t + Eigen::Vector3i::Constant(base));
  return m;
}

/// Every triangle with its own three vertices (what STL files hold).
inline TriangleMesh Soup(const TriangleMesh& mesh) {
  TriangleMesh m;
  for (const Eigen::Vector3i& t : mesh.triangles) {
    const int base = m.num_vertices();
    for (int k = 0; k < 3; ++k) m.vertices.push_back(mesh.vertices[t[k]]);
    m.triangles.emplace_back(base, base + 1, base + 2);
  }
  return m;
}

inline void Flip(TriangleMesh& m, int t) { std::swap(m.triangles[t][1], m.triangles[t][2]); }

/// A fresh empty folder under the system temporary directory, removed on destruction.
class TempDir {
 public:
  TempDir() {
    std::string pattern =
        (std::filesystem::temp_directory_path() / "graspsim_mesh_XXXXXX").string();
    path_ = mkdtemp(pattern.data());
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  std::string File(const std::string& name) const { return (path_ / name).string(); }
  std::string path() const { return path_.string(); }
  /// Writes `bytes` to the file `name` and returns its path.
  std::string Write(const std::string& name, const std::string& bytes) const {
    const std::string p = File(name);
    std::ofstream(p, std::ios::binary) << bytes;
    return p;
  }

 private:
  std::filesystem::path path_;
};

inline Eigen::Vector3d Normal(const TriangleMesh& m, const Eigen::Vector3i& t) {
  return (m.vertices[t[1]] - m.vertices[t[0]])
      .cross(m.vertices[t[2]] - m.vertices[t[0]])
      .normalized();
}

inline std::string StlAscii(const TriangleMesh& m) {
  std::string s = "solid test\n";
  for (const Eigen::Vector3i& t : m.triangles) {
    const Eigen::Vector3d n = Normal(m, t);
    s += "facet normal " + std::to_string(n.x()) + " " + std::to_string(n.y()) + " " +
         std::to_string(n.z()) + "\n outer loop\n";
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d& p = m.vertices[t[k]];
      s += "  vertex " + std::to_string(p.x()) + " " + std::to_string(p.y()) + " " +
           std::to_string(p.z()) + "\n";
    }
    s += " endloop\nendfacet\n";
  }
  return s + "endsolid test\n";
}

inline std::string StlBinary(const TriangleMesh& m) {
  std::string s(80, ' ');
  s.replace(0, 6, "binary");
  auto put = [&](const void* data, std::size_t n) { s.append(static_cast<const char*>(data), n); };
  const std::uint32_t count = static_cast<std::uint32_t>(m.triangles.size());
  put(&count, 4);
  for (const Eigen::Vector3i& t : m.triangles) {
    const Eigen::Vector3d n = Normal(m, t);
    float f[12];
    for (int k = 0; k < 3; ++k) f[k] = static_cast<float>(n[k]);
    for (int c = 0; c < 3; ++c) {
      for (int k = 0; k < 3; ++k) f[3 + 3 * c + k] = static_cast<float>(m.vertices[t[c]][k]);
    }
    put(f, sizeof f);
    const std::uint16_t attribute = 0;
    put(&attribute, 2);
  }
  return s;
}

inline std::string Obj(const TriangleMesh& m) {
  std::string s = "# test\no part\n";
  for (const Eigen::Vector3d& p : m.vertices) {
    s += "v " + std::to_string(p.x()) + " " + std::to_string(p.y()) + " " + std::to_string(p.z()) +
         "\n";
  }
  for (const Eigen::Vector3i& t : m.triangles) {
    s += "f " + std::to_string(t[0] + 1) + " " + std::to_string(t[1] + 1) + " " +
         std::to_string(t[2] + 1) + "\n";
  }
  return s;
}

inline std::string Ply(const TriangleMesh& m) {
  std::string s = "ply\nformat ascii 1.0\nelement vertex " + std::to_string(m.num_vertices()) +
                  "\nproperty float x\nproperty float y\nproperty float z\nelement face " +
                  std::to_string(m.num_triangles()) +
                  "\nproperty list uchar int vertex_indices\nend_header\n";
  for (const Eigen::Vector3d& p : m.vertices) {
    s += std::to_string(p.x()) + " " + std::to_string(p.y()) + " " + std::to_string(p.z()) + "\n";
  }
  for (const Eigen::Vector3i& t : m.triangles) {
    s += "3 " + std::to_string(t[0]) + " " + std::to_string(t[1]) + " " + std::to_string(t[2]) +
         "\n";
  }
  return s;
}

inline std::string Off(const TriangleMesh& m) {
  std::string s =
      "OFF\n" + std::to_string(m.num_vertices()) + " " + std::to_string(m.num_triangles()) + " 0\n";
  for (const Eigen::Vector3d& p : m.vertices) {
    s += std::to_string(p.x()) + " " + std::to_string(p.y()) + " " + std::to_string(p.z()) + "\n";
  }
  for (const Eigen::Vector3i& t : m.triangles) {
    s += "3 " + std::to_string(t[0]) + " " + std::to_string(t[1]) + " " + std::to_string(t[2]) +
         "\n";
  }
  return s;
}

}  // namespace graspsim::sim::testing
