#include "sim/primitive_mesh_algorithm.h"

#include <BulletCollision/CollisionDispatch/btCollisionDispatcher.h>
#include <BulletCollision/CollisionDispatch/btConvexConcaveCollisionAlgorithm.h>
#include <BulletCollision/CollisionDispatch/btManifoldResult.h>
#include <BulletCollision/CollisionShapes/btCapsuleShape.h>
#include <BulletCollision/CollisionShapes/btConcaveShape.h>
#include <BulletCollision/CollisionShapes/btMultiSphereShape.h>
#include <LinearMath/btPoolAllocator.h>

#include <algorithm>
#include <cmath>
#include <new>
#include <vector>

#include "sim/bullet_convert.h"
#include "sim/primitive_distance.h"

namespace graspsim::sim {
namespace {

using Eigen::Vector3d;

// How far (m) a primitive's core may move from where its cache of nearby triangles was filled
// before the cache is filled again: the hand moves far less than this in most steps of a shake.
constexpr double kCacheReach_m = 1e-3;

// The primitive's core (a segment or a rectangle) and radius in its own frame S, read from its
// Bullet shape; kind kNone for any other shape (then every triangle goes to GJK).
struct Core {
  enum Kind { kNone, kSegment, kRectangle } kind = kNone;
  Vector3d p0_S = Vector3d::Zero(), p1_S = Vector3d::Zero();  // segment ends
  double half_x = 0, half_y = 0;                              // rectangle in z = 0 of S
  double radius = 0;
};

Core ReadCore(const btCollisionShape& shape) {
  Core c;
  if (shape.getShapeType() == CAPSULE_SHAPE_PROXYTYPE) {
    const auto& capsule = static_cast<const btCapsuleShape&>(shape);
    Vector3d e = Vector3d::Zero();
    e[capsule.getUpAxis()] = capsule.getHalfHeight();
    c.kind = Core::kSegment;
    c.p0_S = -e;
    c.p1_S = e;
    c.radius = capsule.getRadius();
  } else if (shape.getShapeType() == MULTI_SPHERE_SHAPE_PROXYTYPE) {
    // MakeBulletShape's RSS: four equal spheres at (-+hx, -+hy, 0), margin = radius
    const auto& multi = static_cast<const btMultiSphereShape&>(shape);
    if (multi.getSphereCount() != 4) return c;
    const double r = multi.getSphereRadius(0);
    const double hx = std::abs(multi.getSpherePosition(1).x());
    const double hy = std::abs(multi.getSpherePosition(2).y());
    const double sx[4] = {-1, 1, 1, -1}, sy[4] = {-1, -1, 1, 1};
    for (int i = 0; i < 4; ++i) {
      const btVector3& p = multi.getSpherePosition(i);
      if (multi.getSphereRadius(i) != r || p.x() != sx[i] * hx || p.y() != sy[i] * hy ||
          p.z() != 0)
        return c;
    }
    if (multi.getMargin() != r) return c;
    c.kind = Core::kRectangle;
    c.half_x = hx;
    c.half_y = hy;
    c.radius = r;
  }
  return c;
}

// Bullet's triangle callback, skipping the triangles farther from the core than `cutoff` (set
// for each pass by Begin). The tests run in the mesh's frame M (the core is placed there once
// per pass), cheapest first; a rectangle's exact test runs in its own frame S.
class CullingTriangleCallback : public btConvexTriangleCallback {
 public:
  using btConvexTriangleCallback::btConvexTriangleCallback;

  // The core of `convex` placed in the mesh's frame M for this pass.
  void Begin(const btCollisionObjectWrapper& convex, const btCollisionObjectWrapper& mesh,
             double mesh_margin) {
    core_ = ReadCore(*convex.getCollisionShape());
    if (core_.kind == Core::kNone) return;
    X_SM_ = ToEigen(convex.getWorldTransform().inverse() * mesh.getWorldTransform());
    const Eigen::Isometry3d X_MS = X_SM_.inverse(Eigen::Isometry);
    if (core_.kind == Core::kSegment) {
      vertices_M_[0] = X_MS * core_.p0_S;
      vertices_M_[1] = X_MS * core_.p1_S;
      num_vertices_ = 2;
    } else {
      const double hx = core_.half_x, hy = core_.half_y;
      vertices_M_[0] = X_MS * Vector3d(-hx, -hy, 0);
      vertices_M_[1] = X_MS * Vector3d(hx, -hy, 0);
      vertices_M_[2] = X_MS * Vector3d(hx, hy, 0);
      vertices_M_[3] = X_MS * Vector3d(-hx, hy, 0);
      num_vertices_ = 4;
    }
    cutoff_ = core_.radius + mesh_margin + m_manifoldPtr->getContactBreakingThreshold() +
              kCullSlack_m;
  }

  // Whether this pass can use the cache of triangles near the core (a primitive's core).
  bool Cacheable() const { return core_.kind != Core::kNone; }

  // Whether the cache holds every triangle that can be within the cutoff of the core now: the
  // cache holds those within cutoff + kCacheReach_m of the core where it was filled, and no
  // point of the (rigid) core has moved farther than its farthest vertex.
  bool CacheCovers() const {
    if (!cache_filled_ || cache_cutoff_ != cutoff_) return false;
    for (int i = 0; i < num_vertices_; ++i)
      if ((vertices_M_[i] - cache_vertices_M_[i]).squaredNorm() > kCacheReach_m * kCacheReach_m)
        return false;
    return true;
  }

  // Refills the cache from the mesh: call processAllTriangles with this callback over the box
  // [lo, hi] between Fill and Filled. The box holds every point within cutoff + kCacheReach_m of
  // the core (the box of its vertices, grown by that), so every triangle the cache needs.
  void Fill(btVector3& lo, btVector3& hi) {
    Eigen::AlignedBox3d box;
    for (int i = 0; i < num_vertices_; ++i) box.extend(vertices_M_[i]);
    const Vector3d grow = Vector3d::Constant(cutoff_ + kCacheReach_m);
    lo = ToBt(Vector3d(box.min() - grow));
    hi = ToBt(Vector3d(box.max() + grow));
    cache_.clear();
    filling_ = true;
  }
  void Filled() {
    filling_ = false;
    cache_filled_ = true;
    cache_cutoff_ = cutoff_;
    std::copy(vertices_M_, vertices_M_ + num_vertices_, cache_vertices_M_);
  }

  // The pass over the cached triangles, in the mesh's order (the BVH reports its leaves in one
  // order whatever the box), so GJK sees the same triangles in the same order as from the mesh.
  void ProcessCache() {
    for (CachedTriangle& t : cache_) {
      if (Culled(ToEigen(t.v[0]), ToEigen(t.v[1]), ToEigen(t.v[2]), cutoff_)) continue;
      btVector3 v[3] = {t.v[0], t.v[1], t.v[2]};
      btConvexTriangleCallback::processTriangle(v, t.part, t.index);
    }
  }

  void processTriangle(btVector3* triangle, int part, int index) override {
    if (filling_) {
      if (!Culled(ToEigen(triangle[0]), ToEigen(triangle[1]), ToEigen(triangle[2]),
                  cutoff_ + kCacheReach_m))
        cache_.push_back({{triangle[0], triangle[1], triangle[2]}, part, index});
      return;
    }
    // not filling: a shape without a core (Cacheable() false), every triangle to GJK
    btConvexTriangleCallback::processTriangle(triangle, part, index);
  }

 private:
  struct CachedTriangle {
    btVector3 v[3];
    int part, index;
  };

  // Whether triangle (a, b, c) (frame M) lies farther than `cutoff` from the core.
  bool Culled(const Vector3d& a, const Vector3d& b, const Vector3d& c, double cutoff) const {
    // the centroid g bounds the triangle's distance from the core both ways: the triangle holds
    // g (distance <= |g - core|) and lies within rho of it (distance >= |g - core| - rho), so
    // only a triangle between the two bounds needs more
    const Vector3d g = (a + b + c) / 3;
    const double g_core = CoreDistance(g);
    if (g_core <= cutoff) return false;
    const double rho2 =
        std::max({(a - g).squaredNorm(), (b - g).squaredNorm(), (c - g).squaredNorm()});
    if ((g_core - cutoff) * (g_core - cutoff) > rho2) return true;
    if (FarFromPlane(a, b, c, cutoff)) return true;
    if (core_.kind == Core::kSegment)
      return SegmentTriangleClosest(vertices_M_[0], vertices_M_[1], a, b, c).distance > cutoff;
    const Vector3d a_S = X_SM_ * a, b_S = X_SM_ * b, c_S = X_SM_ * c;
    // the whole triangle beyond the slab |z| <= cutoff: cheaper than the exact distance
    if ((a_S.z() > cutoff && b_S.z() > cutoff && c_S.z() > cutoff) ||
        (a_S.z() < -cutoff && b_S.z() < -cutoff && c_S.z() < -cutoff))
      return true;
    return RectangleTriangleClosest(core_.half_x, core_.half_y, a_S, b_S, c_S).distance > cutoff;
  }

  // Distance (m) of point x_M from the core.
  double CoreDistance(const Vector3d& x_M) const {
    if (core_.kind == Core::kRectangle)
      return PointRectangleClosest(X_SM_ * x_M, core_.half_x, core_.half_y).distance;
    return PointSegmentClosest(x_M, vertices_M_[0], vertices_M_[1]).distance;
  }

  // Whether every core vertex lies beyond the cutoff on one side of the triangle's plane (the
  // plane holds the triangle, so the core is farther from it than that).
  bool FarFromPlane(const Vector3d& a, const Vector3d& b, const Vector3d& c,
                    double cutoff) const {
    const Vector3d n = (b - a).cross(c - a);
    const double len = n.norm();
    if (!(len > 0)) return false;
    const double reach = cutoff * len;  // distances scaled by |n|
    double lo = n.dot(vertices_M_[0] - a), hi = lo;
    for (int i = 1; i < num_vertices_; ++i) {
      const double side = n.dot(vertices_M_[i] - a);
      lo = std::min(lo, side);
      hi = std::max(hi, side);
    }
    return lo > reach || hi < -reach;
  }

  Core core_;
  Eigen::Isometry3d X_SM_ = Eigen::Isometry3d::Identity();
  Vector3d vertices_M_[4];  // the core's segment ends or rectangle corners, frame M
  int num_vertices_ = 0;
  double cutoff_ = 0;
  // the triangles near the core (in the mesh's order, frame M), where the core was when filled
  std::vector<CachedTriangle> cache_;
  Vector3d cache_vertices_M_[4];
  double cache_cutoff_ = 0;
  bool cache_filled_ = false, filling_ = false;
};

// btConvexConcaveCollisionAlgorithm::processCollision (Bullet 3.24) with the culling callback.
class PrimitiveMeshAlgorithm : public btActivatingCollisionAlgorithm {
 public:
  PrimitiveMeshAlgorithm(const btCollisionAlgorithmConstructionInfo& ci,
                         const btCollisionObjectWrapper* body0, const btCollisionObjectWrapper* body1,
                         bool swapped)
      : btActivatingCollisionAlgorithm(ci, body0, body1),
        callback_(ci.m_dispatcher1, body0, body1, swapped),
        swapped_(swapped) {}

  void processCollision(const btCollisionObjectWrapper* body0,
                        const btCollisionObjectWrapper* body1, const btDispatcherInfo& info,
                        btManifoldResult* out) override {
    const btCollisionObjectWrapper* convex = swapped_ ? body1 : body0;
    const btCollisionObjectWrapper* mesh = swapped_ ? body0 : body1;
    if (!mesh->getCollisionShape()->isConcave() || !convex->getCollisionShape()->isConvex())
      return;
    const auto* concave = static_cast<const btConcaveShape*>(mesh->getCollisionShape());
    out->setPersistentManifold(callback_.m_manifoldPtr);
    callback_.setTimeStepAndCounters(concave->getMargin(), info, convex, mesh, out);
    callback_.m_manifoldPtr->setBodies(convex->getCollisionObject(), mesh->getCollisionObject());
    callback_.Begin(*convex, *mesh, concave->getMargin());
    if (callback_.Cacheable()) {
      if (!callback_.CacheCovers()) {
        btVector3 lo, hi;
        callback_.Fill(lo, hi);
        concave->processAllTriangles(&callback_, lo, hi);
        callback_.Filled();
      }
      callback_.ProcessCache();
    } else {
      concave->processAllTriangles(&callback_, callback_.getAabbMin(), callback_.getAabbMax());
    }
    out->refreshContactPoints();
    callback_.clearWrapperData();
  }

  btScalar calculateTimeOfImpact(btCollisionObject*, btCollisionObject*, const btDispatcherInfo&,
                                 btManifoldResult*) override {
    return 1;  // no continuous collision detection in these worlds
  }

  void getAllContactManifolds(btManifoldArray& manifolds) override {
    if (callback_.m_manifoldPtr) manifolds.push_back(callback_.m_manifoldPtr);
  }

 private:
  CullingTriangleCallback callback_;
  bool swapped_;
};

struct CreateFunc : public btCollisionAlgorithmCreateFunc {
  CreateFunc(bool swapped_order, int pool_block) : pool_element_size(pool_block) {
    m_swapped = swapped_order;
  }
  btCollisionAlgorithm* CreateCollisionAlgorithm(btCollisionAlgorithmConstructionInfo& ci,
                                                 const btCollisionObjectWrapper* body0,
                                                 const btCollisionObjectWrapper* body1) override {
    // the dispatcher's pool hands out blocks of its largest built-in algorithm; a larger one
    // comes from the heap (freeCollisionAlgorithm tells them apart)
    const int size = sizeof(PrimitiveMeshAlgorithm);
    void* mem = size <= pool_element_size ? ci.m_dispatcher1->allocateCollisionAlgorithm(size)
                                          : btAlignedAlloc(size, 16);
    return new (mem) PrimitiveMeshAlgorithm(ci, body0, body1, m_swapped);
  }
  int pool_element_size;
};

}  // namespace

PrimitiveMeshAlgorithms::PrimitiveMeshAlgorithms(btCollisionDispatcher& dispatcher,
                                                 btCollisionConfiguration& config) {
  const int block = config.getCollisionAlgorithmPool()->getElementSize();
  forward_ = std::make_unique<CreateFunc>(false, block);
  swapped_ = std::make_unique<CreateFunc>(true, block);
  for (int primitive : {CAPSULE_SHAPE_PROXYTYPE, MULTI_SPHERE_SHAPE_PROXYTYPE}) {
    dispatcher.registerCollisionCreateFunc(primitive, SCALED_TRIANGLE_MESH_SHAPE_PROXYTYPE,
                                           forward_.get());
    dispatcher.registerCollisionCreateFunc(SCALED_TRIANGLE_MESH_SHAPE_PROXYTYPE, primitive,
                                           swapped_.get());
  }
}

PrimitiveMeshAlgorithms::~PrimitiveMeshAlgorithms() = default;

}  // namespace graspsim::sim
