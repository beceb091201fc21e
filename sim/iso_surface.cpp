#include "sim/iso_surface.h"

#include <array>
#include <sstream>

#include "sim/error.h"

namespace graspsim::sim {
namespace {

using Eigen::Vector3d;
using Eigen::Vector3i;

// Corner offsets of the six tetrahedra of a cube (Kuhn's split): one per order in which the
// path from corner (0,0,0) to (1,1,1) steps along x, y and z. Every edge of every tetrahedron
// steps by a 0/1 vector, so an edge is named by its lower end and the 3-bit mask of its step.
struct Tetrahedron {
  std::array<Vector3i, 4> corners;
};

std::array<Tetrahedron, 6> KuhnTetrahedra() {
  const int orders[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
  std::array<Tetrahedron, 6> tets;
  for (int t = 0; t < 6; ++t) {
    Vector3i c = Vector3i::Zero();
    tets[t].corners[0] = c;
    for (int s = 0; s < 3; ++s) {
      c[orders[t][s]] += 1;
      tets[t].corners[s + 1] = c;
    }
    // positive orientation: det(c1 - c0, c2 - c0, c3 - c0) > 0 (swap two corners otherwise)
    Eigen::Matrix3d m;
    for (int s = 0; s < 3; ++s) m.col(s) = (tets[t].corners[s + 1] - tets[t].corners[0]).cast<double>();
    if (m.determinant() < 0) std::swap(tets[t].corners[2], tets[t].corners[3]);
  }
  return tets;
}

// (i, j, k, l) as a permutation of 0..3 is even
bool Even(int i, int j, int k, int l) {
  const int p[4] = {i, j, k, l};
  int inversions = 0;
  for (int a = 0; a < 4; ++a)
    for (int b = a + 1; b < 4; ++b) inversions += p[a] > p[b];
  return inversions % 2 == 0;
}

class Extractor {
 public:
  Extractor(const ScalarGrid& grid, double level)
      : grid_(grid), level_(level), edge_vertex_(7 * grid.values.size(), -1) {}

  void Run() {
    const std::array<Tetrahedron, 6> tets = KuhnTetrahedra();
    const Vector3i& n = grid_.size;
    for (int k = 0; k + 1 < n.z(); ++k) {
      for (int j = 0; j + 1 < n.y(); ++j) {
        for (int i = 0; i + 1 < n.x(); ++i) {
          // cubes wholly inside or outside have no surface
          int inside = 0;
          for (int c = 0; c < 8; ++c)
            inside += Inside(Vector3i(i + (c & 1), j + ((c >> 1) & 1), k + ((c >> 2) & 1)));
          if (inside == 0 || inside == 8) continue;
          for (const Tetrahedron& t : tets) {
            std::array<Vector3i, 4> p;
            for (int c = 0; c < 4; ++c) p[c] = Vector3i(i, j, k) + t.corners[c];
            March(p);
          }
        }
      }
    }
  }

  TriangleMesh mesh;

 private:
  int Index(const Vector3i& p) const { return grid_.index(p.x(), p.y(), p.z()); }
  bool Inside(const Vector3i& p) const { return grid_.values[Index(p)] < level_; }

  // the vertex on the grid edge between a and b (b - a a 0/1 step in either direction)
  int EdgeVertex(Vector3i a, Vector3i b) {
    if ((b - a).minCoeff() < 0) std::swap(a, b);
    const Vector3i step = b - a;
    const int mask = step.x() | (step.y() << 1) | (step.z() << 2);
    int& slot = edge_vertex_[7 * static_cast<std::size_t>(Index(a)) + mask - 1];
    if (slot < 0) {
      const double fa = grid_.values[Index(a)], fb = grid_.values[Index(b)];
      const double t = (level_ - fa) / (fb - fa);
      const Vector3d pa = grid_.point(a.x(), a.y(), a.z()), pb = grid_.point(b.x(), b.y(), b.z());
      slot = mesh.num_vertices();
      mesh.vertices.push_back(pa + t * (pb - pa));
    }
    return slot;
  }

  // triangles of one positively oriented tetrahedron, normals towards its outside corners
  void March(const std::array<Vector3i, 4>& p) {
    int in[4], out[4], num_in = 0, num_out = 0;
    for (int c = 0; c < 4; ++c) (Inside(p[c]) ? in[num_in++] : out[num_out++]) = c;
    if (num_in == 0 || num_out == 0) return;
    if (num_in == 1 || num_out == 1) {
      // the lone corner a and the other three in an even order (a, b, c, d): the triangle on
      // edges ab, ac, ad faces away from a
      const int a = num_in == 1 ? in[0] : out[0];
      int rest[3], r = 0;
      for (int c = 0; c < 4; ++c)
        if (c != a) rest[r++] = c;
      if (!Even(a, rest[0], rest[1], rest[2])) std::swap(rest[1], rest[2]);
      const int v0 = EdgeVertex(p[a], p[rest[0]]);
      int v1 = EdgeVertex(p[a], p[rest[1]]);
      int v2 = EdgeVertex(p[a], p[rest[2]]);
      if (num_out == 1) std::swap(v1, v2);  // the lone corner is outside: face towards it
      mesh.triangles.emplace_back(v0, v1, v2);
      return;
    }
    // two inside (a, b), two outside (c, d), (a, b, c, d) even: the quad ac, ad, bd, bc faces
    // towards c and d
    const int a = in[0], b = in[1];
    int c = out[0], d = out[1];
    if (!Even(a, b, c, d)) std::swap(c, d);
    const int ac = EdgeVertex(p[a], p[c]), ad = EdgeVertex(p[a], p[d]);
    const int bd = EdgeVertex(p[b], p[d]), bc = EdgeVertex(p[b], p[c]);
    mesh.triangles.emplace_back(ac, ad, bd);
    mesh.triangles.emplace_back(ac, bd, bc);
  }

  const ScalarGrid& grid_;
  double level_;
  std::vector<int> edge_vertex_;  // per sample and step mask 1..7: vertex index or -1
};

}  // namespace

TriangleMesh IsoSurface(const ScalarGrid& grid, double level) {
  if (!(grid.cell > 0) || (grid.size.array() < 2).any() ||
      static_cast<long long>(grid.values.size()) !=
          static_cast<long long>(grid.size.x()) * grid.size.y() * grid.size.z()) {
    std::ostringstream s;
    s << "iso-surface grid should have a cell > 0, at least 2 samples a side and one value per "
         "sample (was cell "
      << grid.cell << ", size " << grid.size.transpose() << ", " << grid.values.size()
      << " values)";
    throw InputError(s.str());
  }
  Extractor extractor(grid, level);
  extractor.Run();
  return std::move(extractor.mesh);
}

}  // namespace graspsim::sim
