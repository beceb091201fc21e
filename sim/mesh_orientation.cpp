#include "sim/mesh_orientation.h"

#include <embree3/rtcore.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <deque>
#include <limits>
#include <memory>
#include <numbers>
#include <stdexcept>

#include "sim/error.h"
#include "sim/mesh_geometry.h"
#include "sim/parallel.h"
#include "sim/mesh_topology.h"

namespace graspsim::sim {
namespace {

// RAII owners of the Embree device and scene (declared in creation order).
struct EmbreeScene {
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;
  ~EmbreeScene() {
    if (scene != nullptr) rtcReleaseScene(scene);
    if (device != nullptr) rtcReleaseDevice(device);
  }
};

void CheckDevice(RTCDevice device, const char* what) {
  const RTCError error = rtcGetDeviceError(device);
  if (error != RTC_ERROR_NONE) {
    throw std::runtime_error(std::string("Embree failed to ") + what + " (error " +
                             std::to_string(static_cast<int>(error)) + ")");
  }
}

// Builds the ray-tracing scene of the mesh with vertices relative to `o` (single precision).
void BuildScene(const TriangleMesh& mesh, const Eigen::Vector3d& o, EmbreeScene& es) {
  es.device = rtcNewDevice("verbose=0");
  if (es.device == nullptr) throw std::runtime_error("Embree device could not be created");
  es.scene = rtcNewScene(es.device);
  rtcSetSceneFlags(es.scene, RTC_SCENE_FLAG_ROBUST);
  // large meshes: the fast (Morton-code) build; its slower rays matter less than the build
  rtcSetSceneBuildQuality(
      es.scene, mesh.triangles.size() > 500000 ? RTC_BUILD_QUALITY_LOW : RTC_BUILD_QUALITY_MEDIUM);
  RTCGeometry geom = rtcNewGeometry(es.device, RTC_GEOMETRY_TYPE_TRIANGLE);
  auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(
      geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), mesh.vertices.size()));
  auto* idx = static_cast<unsigned*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0,
                                                             RTC_FORMAT_UINT3, 3 * sizeof(unsigned),
                                                             mesh.triangles.size()));
  CheckDevice(es.device, "allocate the mesh buffers");
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    const Eigen::Vector3d p = mesh.vertices[i] - o;
    for (int k = 0; k < 3; ++k) v[3 * i + k] = static_cast<float>(p[k]);
  }
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    for (int k = 0; k < 3; ++k) idx[3 * t + k] = static_cast<unsigned>(mesh.triangles[t][k]);
  }
  rtcCommitGeometry(geom);
  rtcAttachGeometry(es.scene, geom);
  rtcReleaseGeometry(geom);
  rtcCommitScene(es.scene);
  CheckDevice(es.device, "build the ray-tracing scene");
}

// Direction k of n, evenly spread over the unit sphere (Fibonacci lattice).
Eigen::Vector3d FibonacciDirection(int k, int n) {
  const double golden = std::numbers::pi * (3.0 - std::sqrt(5.0));
  const double z = 1.0 - (2.0 * k + 1.0) / n;
  const double r = std::sqrt(std::max(0.0, 1.0 - z * z));
  const double phi = golden * k;
  return {r * std::cos(phi), r * std::sin(phi), z};
}

// Casts the ray grids and counts, per triangle, hits on its front (winding-normal) side and on
// its back side. Counts are integer sums, so the result does not depend on the thread schedule.
// Returns the number of rays cast.
long long CastVotes(const TriangleMesh& mesh, const std::vector<Eigen::Vector3d>& area_vectors,
                    int num_directions, int grid, std::vector<int>& front, std::vector<int>& back) {
  const Aabb box = Bounds(mesh);
  const Eigen::Vector3d o = box.center();
  const double radius = 0.5 * box.extent().norm() * 1.01 + 1e-9;
  EmbreeScene es;
  BuildScene(mesh, o, es);
  const int n = mesh.num_triangles();
  std::unique_ptr<std::atomic<int>[]> f(new std::atomic<int>[n]);
  std::unique_ptr<std::atomic<int>[]> b(new std::atomic<int>[n]);
  for (int t = 0; t < n; ++t) {
    f[t].store(0, std::memory_order_relaxed);
    b[t].store(0, std::memory_order_relaxed);
  }
  std::atomic<long long> rays{0};
  // one block per direction on every worker the program allows (sim::ParallelBlocks)
  ParallelBlocks(num_directions, 1, 0, [&](int k, int) {
    long long cast = 0;
    const Eigen::Vector3d d = FibonacciDirection(k, num_directions);
    // orthonormal frame (u, w) across the direction
    const Eigen::Vector3d helper =
        std::abs(d.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
    const Eigen::Vector3d u = d.cross(helper).normalized();
    const Eigen::Vector3d w = d.cross(u);
    // a per-direction sub-cell shift (golden-ratio sequence) keeps grids from aliasing
    const double shift_u = std::fmod(0.5 + k * 0.6180339887498949, 1.0);
    const double shift_w = std::fmod(0.5 + k * 0.7548776662466927, 1.0);
    const double step = 2.0 * radius / grid;
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
    // rays go in packets of 8 (one AVX register per coordinate)
    constexpr int kPacket = 8;
    RTCRayHit8 packet;
    alignas(32) int valid[kPacket];  // Embree requires the mask aligned to the packet
    int count = 0;
    auto flush = [&] {
      for (int r = count; r < kPacket; ++r) valid[r] = 0;
      rtcIntersect8(valid, es.scene, &context, &packet);
      for (int r = 0; r < count; ++r) {
        if (packet.hit.geomID[r] == RTC_INVALID_GEOMETRY_ID) continue;
        const unsigned t = packet.hit.primID[r];
        if (t >= static_cast<unsigned>(n)) continue;
        // the ray runs against the winding normal: it sees the front side
        if (area_vectors[t].dot(d) < 0) {
          f[t].fetch_add(1, std::memory_order_relaxed);
        } else {
          b[t].fetch_add(1, std::memory_order_relaxed);
        }
      }
      count = 0;
    };
    const float dx = static_cast<float>(d.x()), dy = static_cast<float>(d.y()),
                dz = static_cast<float>(d.z());
    const Eigen::Vector3d back_plane = -2.0 * radius * d;
    for (int i = 0; i < grid; ++i) {
      const double x = -radius + (i + shift_u) * step;
      const Eigen::Vector3d row = back_plane + x * u;
      const double r2 = radius * radius - x * x;
      for (int j = 0; j < grid; ++j) {
        const double y = -radius + (j + shift_w) * step;
        if (y * y > r2) continue;  // misses the bounding sphere
        ++cast;
        packet.ray.org_x[count] = static_cast<float>(row.x() + y * w.x());
        packet.ray.org_y[count] = static_cast<float>(row.y() + y * w.y());
        packet.ray.org_z[count] = static_cast<float>(row.z() + y * w.z());
        packet.ray.dir_x[count] = dx;
        packet.ray.dir_y[count] = dy;
        packet.ray.dir_z[count] = dz;
        packet.ray.tnear[count] = 0.0f;
        packet.ray.tfar[count] = std::numeric_limits<float>::infinity();
        packet.ray.time[count] = 0.0f;
        packet.ray.mask[count] = 0xffffffffu;
        packet.ray.id[count] = static_cast<unsigned>(count);
        packet.ray.flags[count] = 0;
        packet.hit.geomID[count] = RTC_INVALID_GEOMETRY_ID;
        packet.hit.instID[0][count] = RTC_INVALID_GEOMETRY_ID;
        valid[count] = -1;
        if (++count == kPacket) flush();
      }
    }
    if (count > 0) flush();
    rays.fetch_add(cast, std::memory_order_relaxed);
  });
  front.resize(n);
  back.resize(n);
  for (int t = 0; t < n; ++t) {
    front[t] = f[t].load();
    back[t] = b[t].load();
  }
  return rays.load();
}

// A patch or triangle whose front and back hits differ by at most this fraction of its hits is
// seen from both sides alike: visibility does not decide it.
constexpr double kAmbiguous = 0.1;

}  // namespace

OrientationReport OrientOutward(TriangleMesh& mesh, const OrientationOptions& options) {
  OrientationReport report;
  if (options.num_directions < 2 || options.rays_per_side < 0) {
    throw InputError("orientation needs >= 2 directions and >= 0 rays per side (were " +
                     std::to_string(options.num_directions) + " and " +
                     std::to_string(options.rays_per_side) + ")");
  }
  const int n = mesh.num_triangles();
  if (n == 0) return report;
  // ray budget: about 16 rays per triangle over all directions (each triangle is seen from about
  // half of them), at least 64k rays in all and at most 2M (patches vote as a whole, so large
  // meshes need fewer rays per triangle)
  const double budget = std::clamp(16.0 * n, 65536.0, 2097152.0);
  const int grid = options.rays_per_side > 0
                       ? options.rays_per_side
                       : static_cast<int>(std::ceil(
                             std::sqrt(budget / (options.num_directions * std::numbers::pi / 4))));
  std::vector<Eigen::Vector3d> area_vectors(n);
  for (int t = 0; t < n; ++t) area_vectors[t] = TriangleAreaVector(mesh, t);
  std::vector<int> front, back;
  report.rays = CastVotes(mesh, area_vectors, options.num_directions, grid, front, back);
  for (int t = 0; t < n; ++t) report.triangles_seen += (front[t] + back[t] > 0) ? 1 : 0;

  // manifold neighbours: across an edge with exactly two triangles; `consistent` is true when the
  // two run along it in opposite directions (consistent winding)
  struct Neighbour {
    int triangle = -1;
    bool consistent = false;
  };
  std::vector<std::array<Neighbour, 3>> neighbours(n);
  {
    const MeshEdges edges = BuildEdges(mesh);
    std::vector<int> filled(n, 0);
    for (int e = 0; e < edges.num_edges(); ++e) {
      if (edges.num_uses(e) != 2) continue;
      const MeshEdges::Use& a = edges.uses[edges.begin[e]];
      const MeshEdges::Use& b = edges.uses[edges.begin[e] + 1];
      if (a.triangle == b.triangle) continue;
      const bool consistent = a.forward != b.forward;
      if (filled[a.triangle] < 3)
        neighbours[a.triangle][filled[a.triangle]++] = {b.triangle, consistent};
      if (filled[b.triangle] < 3)
        neighbours[b.triangle][filled[b.triangle]++] = {a.triangle, consistent};
    }
  }

  // patches by breadth-first search; parity +1/-1 = winding relative to the patch's first triangle
  std::vector<int> parity(n, 0);
  std::vector<int> sign(n, 1);  // +1 keep, -1 flip
  std::vector<int> members;
  std::deque<int> queue;
  for (int seed = 0; seed < n; ++seed) {
    if (parity[seed] != 0) continue;
    ++report.patches;
    members.clear();
    bool orientable = true;
    parity[seed] = 1;
    queue.push_back(seed);
    while (!queue.empty()) {
      const int t = queue.front();
      queue.pop_front();
      members.push_back(t);
      for (const Neighbour& nb : neighbours[t]) {
        if (nb.triangle < 0) continue;
        const int want = nb.consistent ? parity[t] : -parity[t];
        if (parity[nb.triangle] == 0) {
          parity[nb.triangle] = want;
          queue.push_back(nb.triangle);
        } else if (parity[nb.triangle] != want) {
          orientable = false;
        }
      }
    }
    long long score = 0;
    long long hits = 0;
    for (int t : members) {
      score += static_cast<long long>(parity[t]) * (front[t] - back[t]);
      hits += front[t] + back[t];
    }
    if (hits == 0) {
      ++report.patches_unseen;
      continue;
    }
    if (orientable) {
      // the whole patch turns to the side most hits came from; a patch seen about equally from
      // both sides (a sheet) keeps the winding most of its triangles already have
      int patch_sign = score < 0 ? -1 : 1;
      if (std::abs(score) <= kAmbiguous * hits) {
        ++report.patches_two_sided;
        long long majority = 0;
        for (int t : members) majority += parity[t];
        patch_sign = majority < 0 ? -1 : 1;
      }
      for (int t : members) sign[t] = patch_sign * parity[t];
      continue;
    }
    // non-orientable: seen triangles follow their own hits, the others flood from them
    ++report.non_orientable_patches;
    // `parity` is reused as the state of members: 2 undecided, 3 decided
    for (int t : members) parity[t] = 2;
    for (int t : members) {
      if (std::abs(front[t] - back[t]) > kAmbiguous * (front[t] + back[t])) {
        sign[t] = front[t] > back[t] ? 1 : -1;
        parity[t] = 3;  // decided
        queue.push_back(t);
      }
    }
    while (!queue.empty()) {
      const int t = queue.front();
      queue.pop_front();
      for (const Neighbour& nb : neighbours[t]) {
        if (nb.triangle < 0 || parity[nb.triangle] != 2) continue;
        sign[nb.triangle] = nb.consistent ? sign[t] : -sign[t];
        parity[nb.triangle] = 3;
        queue.push_back(nb.triangle);
      }
    }
  }

  for (int t = 0; t < n; ++t) {
    if (sign[t] < 0) {
      std::swap(mesh.triangles[t][1], mesh.triangles[t][2]);
      ++report.triangles_flipped;
    }
  }
  return report;
}

}  // namespace graspsim::sim
