#include "sim/ply_writer.h"

#include <bit>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include "sim/error.h"

namespace graspsim::sim {
namespace {

static_assert(std::endian::native == std::endian::little, "binary PLY writer assumes little endian");

template <typename T>
void Put(std::string* out, T value) {
  char bytes[sizeof(T)];
  std::memcpy(bytes, &value, sizeof(T));
  out->append(bytes, sizeof(T));
}

bool IsIdentifier(const std::string& s) {
  if (s.empty()) return false;
  for (char c : s) {
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_')) return false;
  }
  return true;
}

void CheckSize(size_t got, size_t want, const std::string& what) {
  if (got != 0 && got != want) {
    throw InputError("PLY: wrong number of vertex " + what + " (was " + std::to_string(got) +
                     ", expected " + std::to_string(want) + ")");
  }
}

}  // namespace

std::string EncodePly(const TriangleMesh& mesh, const PlyVertexData& data,
                      const std::string& comment) {
  const size_t n = mesh.vertices.size();
  CheckSize(data.normals.size(), n, "normals");
  CheckSize(data.colors.size(), n, "colours");
  CheckSize(data.scalar.size(), n, "scalars");
  const bool has_scalar = !data.scalar.empty();
  if (has_scalar && (!IsIdentifier(data.scalar_name) || data.scalar_name == "quality")) {
    throw InputError("PLY: bad scalar property name (was '" + data.scalar_name +
                     "', expected letters, digits and _ other than 'quality')");
  }
  for (size_t t = 0; t < mesh.triangles.size(); ++t) {
    for (int k = 0; k < 3; ++k) {
      const int i = mesh.triangles[t][k];
      if (i < 0 || static_cast<size_t>(i) >= n) {
        throw InputError("PLY: triangle " + std::to_string(t) + " has vertex index " +
                         std::to_string(i) + " (expected 0.." + std::to_string(n - 1) + ")");
      }
    }
  }

  std::ostringstream h;
  h << "ply\nformat binary_little_endian 1.0\ncomment written by graspsim\n";
  if (!comment.empty()) {
    std::string c = comment;
    for (char& ch : c)
      if (ch == '\n' || ch == '\r') ch = ' ';
    h << "comment " << c << "\n";
  }
  h << "element vertex " << n << "\nproperty float x\nproperty float y\nproperty float z\n";
  if (!data.normals.empty()) h << "property float nx\nproperty float ny\nproperty float nz\n";
  if (!data.colors.empty()) {
    h << "property uchar red\nproperty uchar green\nproperty uchar blue\n";
  }
  if (has_scalar) h << "property float " << data.scalar_name << "\nproperty float quality\n";
  h << "element face " << mesh.triangles.size() << "\nproperty list uchar int vertex_indices\n"
    << "end_header\n";

  std::string out = h.str();
  size_t stride = 12 + (data.normals.empty() ? 0 : 12) + (data.colors.empty() ? 0 : 3) +
                  (has_scalar ? 8 : 0);
  out.reserve(out.size() + n * stride + mesh.triangles.size() * 13);
  for (size_t v = 0; v < n; ++v) {
    for (int k = 0; k < 3; ++k) Put(&out, static_cast<float>(mesh.vertices[v][k]));
    if (!data.normals.empty())
      for (int k = 0; k < 3; ++k) Put(&out, static_cast<float>(data.normals[v][k]));
    if (!data.colors.empty())
      for (int k = 0; k < 3; ++k) Put(&out, data.colors[v][k]);
    if (has_scalar) {
      Put(&out, static_cast<float>(data.scalar[v]));
      Put(&out, static_cast<float>(data.scalar[v]));
    }
  }
  for (const Eigen::Vector3i& f : mesh.triangles) {
    Put(&out, static_cast<unsigned char>(3));
    for (int k = 0; k < 3; ++k) Put(&out, static_cast<int>(f[k]));
  }
  return out;
}

}  // namespace graspsim::sim
