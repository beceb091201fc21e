#include "sim/feasibility.h"
#include "sim/primitive_distance.h"

#include <embree3/rtcore.h>
#include <tbb/task_arena.h>

#include <BulletCollision/CollisionShapes/btBvhTriangleMeshShape.h>
#include <BulletCollision/CollisionShapes/btTriangleIndexVertexArray.h>
#include <BulletCollision/NarrowPhaseCollision/btRaycastCallback.h>
#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <numeric>
#include <sstream>

#include "sim/error.h"
#include "sim/mesh_geometry.h"
#include "sim/parallel.h"

namespace graspsim::sim {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Relative slack added to every float query bound (Embree's BVH and rays are single precision)
// so that a candidate the exact double test would accept is never culled.
constexpr double kFloatSlack = 1e-5;

// Neighbouring vertices of one suggestion patch have normals within this angle (rad): a patch
// is one face of the part, not its top and underside joined over a rim.
constexpr double kPatchMaxNormalTurn = 30 * M_PI / 180;

std::string Str(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

void ValidateMesh(const TriangleMesh& mesh, const std::string& what) {
  for (int v = 0; v < mesh.num_vertices(); ++v) {
    if (!mesh.vertices[v].allFinite()) {
      throw InputError(what + ": vertex " + std::to_string(v) +
                       " has a non-finite coordinate (expected finite numbers)");
    }
  }
  for (int t = 0; t < mesh.num_triangles(); ++t) {
    for (int k = 0; k < 3; ++k) {
      const int i = mesh.triangles[t][k];
      if (i < 0 || i >= mesh.num_vertices()) {
        throw InputError(what + ": triangle " + std::to_string(t) + " has vertex index " +
                         std::to_string(i) + " (expected 0.." +
                         std::to_string(mesh.num_vertices() - 1) + ")");
      }
    }
  }
}

void ValidateObstacles(const std::vector<Obstacle>& obstacles) {
  for (size_t i = 0; i < obstacles.size(); ++i) {
    if (!obstacles[i].X_WB.matrix().allFinite()) {
      throw InputError("feasibility: obstacle " + std::to_string(i) +
                       " has a non-finite pose (expected finite numbers)");
    }
    ValidateMesh(obstacles[i].mesh, "feasibility: obstacle " + std::to_string(i));
  }
}

void ValidateInputs(const TriangleMesh& part, const std::vector<Eigen::Isometry3d>& X_WP_path,
                    const FeasibilityParams& params) {
  if (X_WP_path.empty()) {
    throw InputError("feasibility: the part path has no poses (was 0, expected at least 1)");
  }
  for (size_t k = 0; k < X_WP_path.size(); ++k) {
    if (!X_WP_path[k].matrix().allFinite()) {
      throw InputError("feasibility: part pose " + std::to_string(k) +
                       " has a non-finite entry (expected finite numbers)");
    }
  }
  if (!(params.range > 0) || !std::isfinite(params.range)) {
    throw InputError("feasibility: range must be positive and finite (was " + Str(params.range) +
                     " m, expected > 0)");
  }
  if (!(params.cone_half_angle >= 0 && params.cone_half_angle < M_PI / 2)) {
    throw InputError("feasibility: cone half-angle out of range (was " +
                     Str(params.cone_half_angle) + " rad, expected in [0, pi/2))");
  }
  if (params.cone_half_angle > 0 && params.cone_rays < 3) {
    throw InputError("feasibility: too few cone rays (was " + std::to_string(params.cone_rays) +
                     ", expected >= 3)");
  }
  if (params.threads < 0) {
    throw InputError("feasibility: threads must not be negative (was " +
                     std::to_string(params.threads) + ", expected >= 0; 0 = all)");
  }
  ValidateMesh(part, "feasibility: part");
}

// Obstacles in world coordinates, double precision: the exact geometry every float query
// result is refined against.
struct WorldObstacle {
  std::vector<Eigen::Vector3d> p_W;
  std::vector<Eigen::Vector3i> triangles;
};

std::vector<WorldObstacle> ToWorld(const std::vector<Obstacle>& obstacles) {
  std::vector<WorldObstacle> out;
  out.reserve(obstacles.size());
  for (const Obstacle& o : obstacles) {
    WorldObstacle w;
    w.p_W.reserve(o.mesh.vertices.size());
    for (const Eigen::Vector3d& p_B : o.mesh.vertices) w.p_W.push_back(o.X_WB * p_B);
    w.triangles = o.mesh.triangles;
    out.push_back(std::move(w));
  }
  return out;
}

// Largest absolute coordinate: the scale of float rounding errors.
double CoordinateScale(const std::vector<WorldObstacle>& world) {
  double s = 0;
  for (const WorldObstacle& w : world)
    for (const Eigen::Vector3d& p : w.p_W) s = std::max(s, p.cwiseAbs().maxCoeff());
  return s;
}


// Exact (double) ray parameter at which o + t d meets the plane of triangle tri; `fallback`
// when the ray grazes the plane.
double RefineHit(const WorldObstacle& w, int tri, const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                 double fallback) {
  const Eigen::Vector3i& f = w.triangles[tri];
  const Eigen::Vector3d& a = w.p_W[f[0]];
  const Eigen::Vector3d n = (w.p_W[f[1]] - a).cross(w.p_W[f[2]] - a);
  const double denom = n.dot(d);
  if (!(std::abs(denom) > 1e-9 * n.norm())) return std::max(0.0, fallback);
  return std::max(0.0, n.dot(a - o) / denom);
}

// ---- Embree ------------------------------------------------------------------------------

struct DeviceDeleter {
  void operator()(RTCDevice d) const { rtcReleaseDevice(d); }
};
struct SceneDeleter {
  void operator()(RTCScene s) const { rtcReleaseScene(s); }
};

void CheckDevice(RTCDevice device, const char* what) {
  const RTCError e = rtcGetDeviceError(device);
  if (e != RTC_ERROR_NONE) {
    throw std::runtime_error(std::string("feasibility: Embree failed to ") + what + " (error " +
                             std::to_string(static_cast<int>(e)) + ")");
  }
}

// One Embree scene of all obstacles in world coordinates (geometry id = obstacle index),
// built once and queried for every pose of the path.
class EmbreeScene {
 public:
  explicit EmbreeScene(const std::vector<WorldObstacle>& world) : world_(world) {
    // the BVH is built on the calling thread's task arena (Embree uses TBB)
    device_.reset(rtcNewDevice(nullptr));
    if (!device_) throw std::runtime_error("feasibility: cannot create an Embree device");
    scene_.reset(rtcNewScene(device_.get()));
    rtcSetSceneFlags(scene_.get(), RTC_SCENE_FLAG_ROBUST);
    rtcSetSceneBuildQuality(scene_.get(), RTC_BUILD_QUALITY_MEDIUM);
    for (size_t i = 0; i < world.size(); ++i) {
      const WorldObstacle& w = world[i];
      if (w.triangles.empty()) continue;
      RTCGeometry g = rtcNewGeometry(device_.get(), RTC_GEOMETRY_TYPE_TRIANGLE);
      auto* vb = static_cast<float*>(rtcSetNewGeometryBuffer(
          g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), w.p_W.size()));
      auto* ib = static_cast<unsigned*>(rtcSetNewGeometryBuffer(
          g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned),
          w.triangles.size()));
      CheckDevice(device_.get(), "allocate obstacle buffers");
      for (size_t v = 0; v < w.p_W.size(); ++v)
        for (int k = 0; k < 3; ++k) vb[3 * v + k] = static_cast<float>(w.p_W[v][k]);
      for (size_t t = 0; t < w.triangles.size(); ++t)
        for (int k = 0; k < 3; ++k) ib[3 * t + k] = static_cast<unsigned>(w.triangles[t][k]);
      rtcCommitGeometry(g);
      rtcAttachGeometryByID(scene_.get(), g, static_cast<unsigned>(i));
      rtcReleaseGeometry(g);
    }
    rtcCommitScene(scene_.get());
    CheckDevice(device_.get(), "build the obstacle scene");
    scale_ = CoordinateScale(world);
  }

  // Distance from p_W to the nearest obstacle point if below bound, else bound.
  // Sets *c_W to that nearest point when one was found below the bound.
  double ClosestDistance(const Eigen::Vector3d& p_W, double bound, Eigen::Vector3d* c_W) const {
    PointQuery q{this, p_W, bound * bound, Slack(p_W), false, Eigen::Vector3d::Zero()};
    RTCPointQuery query;
    query.x = static_cast<float>(p_W.x());
    query.y = static_cast<float>(p_W.y());
    query.z = static_cast<float>(p_W.z());
    query.time = 0;
    query.radius = static_cast<float>(bound + q.slack);
    RTCPointQueryContext context;
    rtcInitPointQueryContext(&context);
    rtcPointQuery(scene_.get(), &query, &context, &PointQueryCallback, &q);
    if (!q.found) return bound;
    *c_W = q.closest;
    return std::min(bound, std::sqrt(q.best2));
  }

  // Distance along unit d from o to the first obstacle hit if below bound, else bound.
  double CastRay(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double bound) const {
    RTCRayHit rh;
    rh.ray.org_x = static_cast<float>(o.x());
    rh.ray.org_y = static_cast<float>(o.y());
    rh.ray.org_z = static_cast<float>(o.z());
    rh.ray.dir_x = static_cast<float>(d.x());
    rh.ray.dir_y = static_cast<float>(d.y());
    rh.ray.dir_z = static_cast<float>(d.z());
    rh.ray.tnear = 0.0f;
    rh.ray.tfar = static_cast<float>(bound * (1 + kFloatSlack) + Slack(o));
    rh.ray.time = 0.0f;
    rh.ray.mask = 0xFFFFFFFFu;
    rh.ray.id = 0;
    rh.ray.flags = 0;
    rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    rh.hit.primID = RTC_INVALID_GEOMETRY_ID;
    rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    rtcIntersect1(scene_.get(), &context, &rh);
    if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return bound;
    const double t =
        RefineHit(world_[rh.hit.geomID], static_cast<int>(rh.hit.primID), o, d, rh.ray.tfar);
    return std::min(t, bound);
  }

 private:
  struct PointQuery {
    const EmbreeScene* scene;
    Eigen::Vector3d p_W;
    double best2;
    double slack;
    bool found;
    Eigen::Vector3d closest;
  };

  double Slack(const Eigen::Vector3d& p) const {
    return kFloatSlack * (scale_ + p.cwiseAbs().maxCoeff()) + 1e-12;
  }

  static bool PointQueryCallback(RTCPointQueryFunctionArguments* args) {
    auto* q = static_cast<PointQuery*>(args->userPtr);
    const WorldObstacle& w = q->scene->world_[args->geomID];
    const Eigen::Vector3i& f = w.triangles[args->primID];
    const Eigen::Vector3d c = PointTriangleClosest(q->p_W, w.p_W[f[0]], w.p_W[f[1]], w.p_W[f[2]]).q;
    const double d2 = (c - q->p_W).squaredNorm();
    if (!(d2 < q->best2)) return false;
    q->best2 = d2;
    q->found = true;
    q->closest = c;
    const float r = static_cast<float>(std::sqrt(d2) * (1 + kFloatSlack) + q->slack);
    if (r < args->query->radius) {
      args->query->radius = r;
      return true;
    }
    return false;
  }

  const std::vector<WorldObstacle>& world_;
  std::unique_ptr<RTCDeviceTy, DeviceDeleter> device_;
  std::unique_ptr<RTCSceneTy, SceneDeleter> scene_;
  double scale_{0};
};

// ---- Bullet (reference ray caster) -------------------------------------------------------

class BulletScene {
 public:
  explicit BulletScene(const std::vector<WorldObstacle>& world) : world_(world) {
    for (size_t i = 0; i < world.size(); ++i) {
      const WorldObstacle& w = world[i];
      if (w.triangles.empty()) continue;
      Entry e;
      e.index = static_cast<int>(i);
      e.vertices.reserve(3 * w.p_W.size());
      for (const Eigen::Vector3d& p : w.p_W) e.vertices.insert(e.vertices.end(), {p.x(), p.y(), p.z()});
      e.indices.reserve(3 * w.triangles.size());
      for (const Eigen::Vector3i& t : w.triangles)
        for (int k = 0; k < 3; ++k) e.indices.push_back(t[k]);
      btIndexedMesh im;
      im.m_numTriangles = static_cast<int>(w.triangles.size());
      im.m_triangleIndexBase = reinterpret_cast<const unsigned char*>(e.indices.data());
      im.m_triangleIndexStride = 3 * sizeof(int);
      im.m_numVertices = static_cast<int>(w.p_W.size());
      im.m_vertexBase = reinterpret_cast<const unsigned char*>(e.vertices.data());
      im.m_vertexStride = 3 * sizeof(double);
      im.m_vertexType = PHY_DOUBLE;
      e.array = std::make_unique<btTriangleIndexVertexArray>();
      e.array->addIndexedMesh(im, PHY_INTEGER);
      e.shape = std::make_unique<btBvhTriangleMeshShape>(e.array.get(), true, true);
      entries_.push_back(std::move(e));
    }
  }

  double CastRay(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double bound) const {
    const double reach = bound * (1 + kFloatSlack) + 1e-12;
    const btVector3 from(o.x(), o.y(), o.z());
    const Eigen::Vector3d end = o + reach * d;
    const btVector3 to(end.x(), end.y(), end.z());
    double best = bound;
    for (const Entry& e : entries_) {
      ClosestHit hit(from, to);
      e.shape->performRaycast(&hit, from, to);
      if (hit.triangle < 0) continue;
      const double t = RefineHit(world_[e.index], hit.triangle, o, d, hit.m_hitFraction * reach);
      best = std::min(best, t);
    }
    return best;
  }

 private:
  struct ClosestHit : btTriangleRaycastCallback {
    ClosestHit(const btVector3& from, const btVector3& to) : btTriangleRaycastCallback(from, to) {}
    btScalar reportHit(const btVector3&, btScalar fraction, int, int triangle_index) override {
      triangle = triangle_index;
      return fraction;
    }
    int triangle{-1};
  };
  struct Entry {
    int index{0};
    std::vector<double> vertices;
    std::vector<int> indices;
    std::unique_ptr<btTriangleIndexVertexArray> array;
    std::unique_ptr<btBvhTriangleMeshShape> shape;
  };
  const std::vector<WorldObstacle>& world_;
  std::vector<Entry> entries_;
};

// Runs body(begin, end) over [0, n) in fixed blocks of kBlock indices on `threads` workers
// (0 = all; sim::ParallelBlocks). The blocks do not depend on the schedule, so neither does the
// result.
constexpr int kBlock = 64;
void ParallelFor(int n, int threads, const std::function<void(int, int)>& body) {
  ParallelBlocks(n, kBlock, threads, body);
}

// Unit directions of the EC rays about unit n: n itself, then `rays` on the cone's rim.
void ConeDirections(const Eigen::Vector3d& n, double half_angle, int rays,
                    std::vector<Eigen::Vector3d>* dirs) {
  dirs->clear();
  dirs->push_back(n);
  if (half_angle <= 0) return;
  int axis = 0;
  n.cwiseAbs().minCoeff(&axis);
  const Eigen::Vector3d t1 = n.cross(Eigen::Vector3d::Unit(axis)).normalized();
  const Eigen::Vector3d t2 = n.cross(t1);
  const double c = std::cos(half_angle), s = std::sin(half_angle);
  for (int k = 0; k < rays; ++k) {
    const double phi = 2 * M_PI * k / rays;
    dirs->push_back((c * n + s * (std::cos(phi) * t1 + std::sin(phi) * t2)).normalized());
  }
}

// Throws unless there is one normal per part vertex.
void CheckNormalCount(const TriangleMesh& part, const std::vector<Eigen::Vector3d>& n_P) {
  if (n_P.size() != part.vertices.size()) {
    throw InputError("feasibility: wrong number of vertex normals (was " +
                     std::to_string(n_P.size()) + ", expected " +
                     std::to_string(part.vertices.size()) + ")");
  }
}

template <typename Caster>
std::vector<double> ClearanceWith(const Caster& caster, const TriangleMesh& part,
                                  const std::vector<Eigen::Vector3d>& n_P,
                                  const std::vector<Eigen::Isometry3d>& X_WP_path,
                                  const FeasibilityParams& params) {
  std::vector<double> out(part.vertices.size(), params.range);
  ParallelFor(part.num_vertices(), params.threads, [&](int begin, int end) {
    std::vector<Eigen::Vector3d> dirs;
    for (int v = begin; v < end; ++v) {
      const double len = n_P[v].norm();
      if (!(len > 0) || !std::isfinite(len)) {
        out[v] = kNaN;
        continue;
      }
      const Eigen::Vector3d n = n_P[v] / len;
      double best = params.range;
      for (const Eigen::Isometry3d& X_WP : X_WP_path) {
        const Eigen::Vector3d p_W = X_WP * part.vertices[v];
        ConeDirections(X_WP.linear() * n, params.cone_half_angle,
                       params.cone_half_angle > 0 ? params.cone_rays : 0, &dirs);
        for (const Eigen::Vector3d& d : dirs) best = std::min(best, caster.CastRay(p_W, d, best));
        if (best == 0) break;
      }
      out[v] = best;
    }
  });
  return out;
}

}  // namespace

std::string FeasibilityMethodName(FeasibilityMethod method) {
  return method == FeasibilityMethod::kPointwiseShortestDistance ? "psd" : "clearance";
}

FeasibilityMethod ParseFeasibilityMethod(const std::string& name) {
  if (name == "psd") return FeasibilityMethod::kPointwiseShortestDistance;
  if (name == "clearance") return FeasibilityMethod::kEnvironmentClearance;
  throw InputError("unknown feasibility method (was '" + name + "', expected psd or clearance)");
}

struct FeasibilityScene::Impl {
  std::vector<WorldObstacle> world;
  std::unique_ptr<EmbreeScene> embree;
  mutable std::once_flag bullet_once;
  mutable std::unique_ptr<BulletScene> bullet;
};

FeasibilityScene::FeasibilityScene(const std::vector<Obstacle>& obstacles, int threads)
    : impl_(std::make_unique<Impl>()) {
  ValidateObstacles(obstacles);
  if (threads < 0) {
    throw InputError("feasibility: threads must not be negative (was " + std::to_string(threads) +
                     ", expected >= 0; 0 = all)");
  }
  impl_->world = ToWorld(obstacles);
  tbb::task_arena arena(threads > 0 ? threads : tbb::task_arena::automatic);
  arena.execute([&] { impl_->embree = std::make_unique<EmbreeScene>(impl_->world); });
}

FeasibilityScene::~FeasibilityScene() = default;

int FeasibilityScene::num_triangles() const {
  int n = 0;
  for (const WorldObstacle& w : impl_->world) n += static_cast<int>(w.triangles.size());
  return n;
}

std::vector<double> FeasibilityScene::PointwiseShortestDistance(
    const TriangleMesh& part, const std::vector<Eigen::Isometry3d>& X_WP_path,
    const FeasibilityParams& params) const {
  ValidateInputs(part, X_WP_path, params);
  const EmbreeScene& scene = *impl_->embree;
  std::vector<double> out(part.vertices.size(), params.range);
  ParallelFor(part.num_vertices(), params.threads, [&](int begin, int end) {
    Eigen::Vector3d nearest_W = Eigen::Vector3d::Zero();
    bool have_nearest = false;
    for (int v = begin; v < end; ++v) {
      // A known obstacle point c_W bounds the path minimum: min over poses of |X_WP p_v - c_W|.
      // It is the previous vertex's nearest point (a tight bound on a smooth mesh), or for the
      // first vertex of a block the hits of rays along the six axes. The true minimum lies
      // below the bound, so the result does not depend on it.
      double bound = params.range;
      auto bound_by = [&](const Eigen::Vector3d& c_W) {
        for (const Eigen::Isometry3d& X_WP : X_WP_path) {
          bound = std::min(bound, (X_WP * part.vertices[v] - c_W).norm());
        }
      };
      if (v > begin && have_nearest) {
        bound_by(nearest_W);
      } else if (v == begin) {
        for (const Eigen::Isometry3d& X_WP : X_WP_path) {
          const Eigen::Vector3d p_W = X_WP * part.vertices[v];
          for (int axis = 0; axis < 6; ++axis) {
            const Eigen::Vector3d d = (axis < 3 ? 1.0 : -1.0) * Eigen::Vector3d::Unit(axis % 3);
            const double t = scene.CastRay(p_W, d, bound);
            if (t < bound) bound_by(p_W + t * d);
          }
        }
      }
      double best = std::min(params.range, bound * (1 + kFloatSlack) + 1e-12);
      have_nearest = false;
      for (const Eigen::Isometry3d& X_WP : X_WP_path) {
        Eigen::Vector3d c_W;
        const double d = scene.ClosestDistance(X_WP * part.vertices[v], best, &c_W);
        if (d < best) {
          best = d;
          nearest_W = c_W;
          have_nearest = true;
        }
        if (best == 0) break;
      }
      out[v] = best;
    }
  });
  return out;
}

std::vector<double> FeasibilityScene::EnvironmentClearance(
    const TriangleMesh& part, const std::vector<Eigen::Vector3d>& n_P,
    const std::vector<Eigen::Isometry3d>& X_WP_path, const FeasibilityParams& params) const {
  ValidateInputs(part, X_WP_path, params);
  CheckNormalCount(part, n_P);
  if (params.backend == RayBackend::kBulletReference) {
    std::call_once(impl_->bullet_once,
                   [&] { impl_->bullet = std::make_unique<BulletScene>(impl_->world); });
    return ClearanceWith(*impl_->bullet, part, n_P, X_WP_path, params);
  }
  return ClearanceWith(*impl_->embree, part, n_P, X_WP_path, params);
}

std::vector<double> FeasibilityScene::Compute(const TriangleMesh& part,
                                              const std::vector<Eigen::Isometry3d>& X_WP_path,
                                              const FeasibilityParams& params) const {
  if (params.method == FeasibilityMethod::kPointwiseShortestDistance) {
    return PointwiseShortestDistance(part, X_WP_path, params);
  }
  return EnvironmentClearance(part, VertexNormals(part), X_WP_path, params);
}

std::vector<double> SelfClearance(const TriangleMesh& part, const std::vector<Eigen::Vector3d>& n_P,
                                  const FeasibilityParams& params) {
  CheckNormalCount(part, n_P);
  // probe points just off the surface along the normal, cast against the part itself
  const double offset = 1e-6 * std::max(Bounds(part).extent().norm(), 1e-9);
  TriangleMesh probes = part;
  for (int v = 0; v < part.num_vertices(); ++v) {
    const double len = n_P[v].norm();
    if (len > 0 && std::isfinite(len)) probes.vertices[v] += offset * n_P[v] / len;
  }
  const FeasibilityScene self({Obstacle{part, Eigen::Isometry3d::Identity()}}, params.threads);
  std::vector<double> out =
      self.EnvironmentClearance(probes, n_P, {Eigen::Isometry3d::Identity()}, params);
  for (double& d : out) {
    if (std::isfinite(d) && d < params.range) d = std::min(params.range, d + offset);
  }
  return out;
}

std::vector<double> PointwiseShortestDistance(const TriangleMesh& part,
                                              const std::vector<Eigen::Isometry3d>& X_WP_path,
                                              const std::vector<Obstacle>& obstacles,
                                              const FeasibilityParams& params) {
  ValidateInputs(part, X_WP_path, params);
  return FeasibilityScene(obstacles, params.threads).PointwiseShortestDistance(part, X_WP_path, params);
}

std::vector<double> EnvironmentClearance(const TriangleMesh& part,
                                         const std::vector<Eigen::Vector3d>& n_P,
                                         const std::vector<Eigen::Isometry3d>& X_WP_path,
                                         const std::vector<Obstacle>& obstacles,
                                         const FeasibilityParams& params) {
  ValidateInputs(part, X_WP_path, params);
  return FeasibilityScene(obstacles, params.threads)
      .EnvironmentClearance(part, n_P, X_WP_path, params);
}

std::vector<double> EnvironmentClearance(const TriangleMesh& part,
                                         const std::vector<Eigen::Isometry3d>& X_WP_path,
                                         const std::vector<Obstacle>& obstacles,
                                         const FeasibilityParams& params) {
  return EnvironmentClearance(part, VertexNormals(part), X_WP_path, obstacles, params);
}

std::vector<double> ComputeFeasibility(const TriangleMesh& part,
                                       const std::vector<Eigen::Isometry3d>& X_WP_path,
                                       const std::vector<Obstacle>& obstacles,
                                       const FeasibilityParams& params) {
  ValidateInputs(part, X_WP_path, params);
  return FeasibilityScene(obstacles, params.threads).Compute(part, X_WP_path, params);
}

TriangleMesh SubdivideLongEdges(const TriangleMesh& mesh, double max_edge) {
  if (!(max_edge > 0) || !std::isfinite(max_edge)) {
    throw InputError("subdivide: the longest edge must be positive (was " + Str(max_edge) +
                     " m, expected > 0)");
  }
  ValidateMesh(mesh, "subdivide: mesh");
  TriangleMesh out = mesh;
  const double max2 = max_edge * max_edge;
  for (;;) {
    // midpoints of the long edges, numbered in the order the triangles meet them
    std::map<std::pair<int, int>, int> midpoint;
    auto key = [](int i, int j) { return std::make_pair(std::min(i, j), std::max(i, j)); };
    for (const Eigen::Vector3i& f : out.triangles) {
      for (int k = 0; k < 3; ++k) {
        const int i = f[k], j = f[(k + 1) % 3];
        if ((out.vertices[i] - out.vertices[j]).squaredNorm() > max2 &&
            midpoint.emplace(key(i, j), -1).second) {
          midpoint[key(i, j)] = out.num_vertices();
          out.vertices.push_back(0.5 * (out.vertices[i] + out.vertices[j]));
        }
      }
    }
    if (midpoint.empty()) return out;
    std::vector<Eigen::Vector3i> triangles;
    triangles.reserve(2 * out.triangles.size());
    for (const Eigen::Vector3i& f : out.triangles) {
      int m[3];
      int splits = 0;
      for (int k = 0; k < 3; ++k) {
        const auto it = midpoint.find(key(f[k], f[(k + 1) % 3]));
        m[k] = it == midpoint.end() ? -1 : it->second;  // m[k] on edge f[k] -> f[k+1]
        splits += m[k] >= 0;
      }
      if (splits == 0) {
        triangles.push_back(f);
      } else if (splits == 3) {
        triangles.emplace_back(f[0], m[0], m[2]);
        triangles.emplace_back(m[0], f[1], m[1]);
        triangles.emplace_back(m[2], m[1], f[2]);
        triangles.emplace_back(m[0], m[1], m[2]);
      } else if (splits == 1) {
        int r = 0;  // rotate so that the split edge is a -> b
        while (m[r] < 0) ++r;
        const int a = f[r], b = f[(r + 1) % 3], c = f[(r + 2) % 3];
        triangles.emplace_back(a, m[r], c);
        triangles.emplace_back(m[r], b, c);
      } else {
        int r = 0;  // rotate so that the unsplit edge is c -> a
        while (m[(r + 2) % 3] >= 0) ++r;
        const int a = f[r], b = f[(r + 1) % 3], c = f[(r + 2) % 3];
        const int mab = m[r], mbc = m[(r + 1) % 3];
        triangles.emplace_back(mab, b, mbc);
        // the quad a, mab, mbc, c along its shorter diagonal
        if ((out.vertices[a] - out.vertices[mbc]).squaredNorm() <=
            (out.vertices[mab] - out.vertices[c]).squaredNorm()) {
          triangles.emplace_back(a, mab, mbc);
          triangles.emplace_back(a, mbc, c);
        } else {
          triangles.emplace_back(a, mab, c);
          triangles.emplace_back(mab, mbc, c);
        }
      }
    }
    out.triangles = std::move(triangles);
  }
}

std::vector<ApproachSuggestion> SuggestApproachPoints(const TriangleMesh& part,
                                                      const std::vector<Eigen::Vector3d>& n_P,
                                                      const std::vector<double>& values,
                                                      double threshold, int max_count) {
  ValidateMesh(part, "suggestions: part");
  const int n = part.num_vertices();
  if (static_cast<int>(values.size()) != n || static_cast<int>(n_P.size()) != n) {
    throw InputError("suggestions: values and normals must have one entry per vertex (were " +
                     std::to_string(values.size()) + " and " + std::to_string(n_P.size()) +
                     ", expected " + std::to_string(n) + ")");
  }
  auto ok = [&](int v) { return values[v] >= threshold; };  // false for NaN
  std::vector<Eigen::Vector3d> unit(n, Eigen::Vector3d::Zero());
  for (int v = 0; v < n; ++v) {
    if (n_P[v].norm() > 0) unit[v] = n_P[v].normalized();
  }
  const double cos_turn = std::cos(kPatchMaxNormalTurn);
  // an edge joins two vertices of one patch when both qualify and their normals agree
  auto joined = [&](int i, int j) { return ok(i) && ok(j) && unit[i].dot(unit[j]) >= cos_turn; };

  // adjacency (sorted, unique) and a third of each triangle's area per vertex
  std::vector<std::vector<int>> adjacent(n);
  std::vector<double> vertex_area(n, 0.0);
  for (int t = 0; t < part.num_triangles(); ++t) {
    const Eigen::Vector3i& f = part.triangles[t];
    const double a = 0.5 * TriangleAreaVector(part, t).norm() / 3.0;
    for (int k = 0; k < 3; ++k) {
      vertex_area[f[k]] += a;
      adjacent[f[k]].push_back(f[(k + 1) % 3]);
      adjacent[f[k]].push_back(f[(k + 2) % 3]);
    }
  }
  for (std::vector<int>& a : adjacent) {
    std::sort(a.begin(), a.end());
    a.erase(std::unique(a.begin(), a.end()), a.end());
  }

  // patches: connected components of joined edges, labelled in order of their smallest vertex
  std::vector<int> patch_of(n, -1);
  int num_patches = 0;
  std::vector<int> stack;
  for (int seed = 0; seed < n; ++seed) {
    if (!ok(seed) || patch_of[seed] >= 0) continue;
    patch_of[seed] = num_patches;
    stack.assign(1, seed);
    while (!stack.empty()) {
      const int v = stack.back();
      stack.pop_back();
      for (int w : adjacent[v]) {
        if (patch_of[w] < 0 && joined(v, w)) {
          patch_of[w] = num_patches;
          stack.push_back(w);
        }
      }
    }
    ++num_patches;
  }

  // vertices on an open edge (used by one triangle): the surface ends there
  std::vector<std::pair<int, int>> edges;
  edges.reserve(3 * part.triangles.size());
  for (const Eigen::Vector3i& f : part.triangles) {
    for (int k = 0; k < 3; ++k) {
      edges.emplace_back(std::min(f[k], f[(k + 1) % 3]), std::max(f[k], f[(k + 1) % 3]));
    }
  }
  std::sort(edges.begin(), edges.end());
  std::vector<char> on_open_edge(n, 0);
  for (size_t e = 0; e < edges.size();) {
    size_t end = e;
    while (end < edges.size() && edges[end] == edges[e]) ++end;
    if (end - e == 1) on_open_edge[edges[e].first] = on_open_edge[edges[e].second] = 1;
    e = end;
  }

  // depth of every patch vertex: geodesic (edge-path) distance to the patch's rim, the vertices
  // with a neighbour outside the patch or on an open edge (multi-source Dijkstra)
  std::vector<double> depth(n, std::numeric_limits<double>::infinity());
  using Item = std::pair<double, int>;
  std::vector<Item> heap;
  for (int v = 0; v < n; ++v) {
    if (patch_of[v] < 0) continue;
    if (on_open_edge[v]) {
      depth[v] = 0;
      heap.emplace_back(0.0, v);
      continue;
    }
    for (int w : adjacent[v]) {
      if (patch_of[w] != patch_of[v]) {
        depth[v] = 0;
        heap.emplace_back(0.0, v);
        break;
      }
    }
  }
  auto later = [](const Item& a, const Item& b) { return a > b; };
  std::make_heap(heap.begin(), heap.end(), later);
  while (!heap.empty()) {
    std::pop_heap(heap.begin(), heap.end(), later);
    const auto [d, v] = heap.back();
    heap.pop_back();
    if (d > depth[v]) continue;
    for (int w : adjacent[v]) {
      if (patch_of[w] != patch_of[v]) continue;
      const double dw = d + (part.vertices[w] - part.vertices[v]).norm();
      if (dw < depth[w]) {
        depth[w] = dw;
        heap.emplace_back(dw, w);
        std::push_heap(heap.begin(), heap.end(), later);
      }
    }
  }

  struct Patch {
    double area{0};
    Eigen::Vector3d weighted{Eigen::Vector3d::Zero()};
    int count{0};
    double min_value{std::numeric_limits<double>::infinity()};
    int centre{-1};
  };
  std::vector<Patch> patches(num_patches);
  for (int v = 0; v < n; ++v) {
    if (patch_of[v] < 0) continue;
    Patch& p = patches[patch_of[v]];
    p.area += vertex_area[v];
    p.weighted += vertex_area[v] * part.vertices[v];
    p.count += 1;
    p.min_value = std::min(p.min_value, values[v]);
  }
  // the centre: the deepest vertex (farthest from the rim), among equally deep ones (within
  // 1e-9 of the patch's size) the one nearest the area-weighted centroid; a patch without a rim
  // (a whole closed surface) takes the vertex nearest its centroid
  std::vector<double> best_depth(num_patches, -1.0), best_d2(num_patches, 0.0);
  for (int v = 0; v < n; ++v) {
    if (patch_of[v] < 0) continue;
    const int q = patch_of[v];
    Patch& p = patches[q];
    const double dv = std::isfinite(depth[v]) ? depth[v] : 0.0;
    const double d2 = (part.vertices[v] - p.weighted / std::max(p.area, 1e-300)).squaredNorm();
    const double tol = 1e-9 * std::sqrt(p.area);
    if (p.centre < 0 || dv > best_depth[q] + tol ||
        (dv >= best_depth[q] - tol && d2 < best_d2[q])) {
      p.centre = v;
      best_depth[q] = std::max(best_depth[q], dv);
      best_d2[q] = d2;
    }
  }

  std::vector<ApproachSuggestion> out;
  for (const Patch& p : patches) {
    if (!(p.area > 0) || p.centre < 0) continue;
    ApproachSuggestion s;
    s.vertex = p.centre;
    s.p_P = part.vertices[p.centre];
    s.n_P = unit[p.centre];
    s.area = p.area;
    s.num_vertices = p.count;
    s.min_value = p.min_value;
    out.push_back(s);
  }
  std::sort(out.begin(), out.end(), [](const ApproachSuggestion& a, const ApproachSuggestion& b) {
    if (a.area != b.area) return a.area > b.area;
    return a.vertex < b.vertex;
  });
  if (max_count >= 0 && static_cast<int>(out.size()) > max_count) out.resize(max_count);
  return out;
}

}  // namespace graspsim::sim
