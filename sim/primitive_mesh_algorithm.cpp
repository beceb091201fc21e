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
#include <optional>
#include <vector>

#include "sim/bullet_convert.h"
#include "sim/primitive_distance.h"

namespace graspsim::sim {
namespace {

using Eigen::Vector3d;

// How far (m) a primitive's core may move from where its cache of nearby triangles was filled
// before the cache is filled again: the hand moves far less than this in most steps of a shake.
constexpr double kCacheReach_m = 1e-3;

// How far (m) a primitive's core may move relative to the mesh after its contacts were made
// before they are made again; until then Bullet's manifold refreshes its points from the bodies'
// poses (each point stays fixed in both bodies, its depth measured along its normal), as it does
// for every point GJK made in earlier steps. A point so kept is off the exact closest point by
// at most this much sideways, its depth by about (this)^2 / (2 x the radius of curvature) (under
// 0.1 um for 10 um on a finger's 5 mm radius), its normal by (this) / (that radius) (0.1 deg).
// Far less than the manifold's contact threshold, so no surface that could touch the primitive
// after such a move is missing a point: it was within the threshold when the points were made.
constexpr double kContactReach_m = 1e-5;

// Distance (m) of the core from a triangle below which the core-triangle closest points give no
// normal (the primitive is about a radius deep in the triangle): GJK and EPA make that contact.
constexpr double kCoreTouch_m = 1e-7;

// Spread (m) of the core's distances from a triangle's plane under which the core counts as
// parallel to it (CentreOnParallelFace): the centre's depth is then off the exact one by at most
// half of it.
constexpr double kParallel_m = 1e-7;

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

// Bullet's triangle callback, made the contact generator of a primitive's core against a mesh:
// it keeps the triangles near the core (Fill), skips those farther than `cutoff` (set for each
// pass by Begin) and makes the contacts of the rest from their exact closest points
// (ProcessCache). The tests run in the mesh's frame M (the core is placed there once per pass),
// cheapest first; a rectangle's exact test runs in its own frame S.
class CullingTriangleCallback : public btConvexTriangleCallback {
 public:
  using btConvexTriangleCallback::btConvexTriangleCallback;

  // The core of `convex` placed in the mesh's frame M for this pass.
  void Begin(const btCollisionObjectWrapper& convex, const btCollisionObjectWrapper& mesh,
             double mesh_margin) {
    core_ = ReadCore(*convex.getCollisionShape());
    if (core_.kind == Core::kNone) return;
    X_SM_ = ToEigen(convex.getWorldTransform().inverse() * mesh.getWorldTransform());
    X_MS_ = X_SM_.inverse(Eigen::Isometry);
    if (core_.kind == Core::kSegment) {
      vertices_M_[0] = X_MS_ * core_.p0_S;
      vertices_M_[1] = X_MS_ * core_.p1_S;
      num_vertices_ = 2;
    } else {
      const double hx = core_.half_x, hy = core_.half_y;
      vertices_M_[0] = X_MS_ * Vector3d(-hx, -hy, 0);
      vertices_M_[1] = X_MS_ * Vector3d(hx, -hy, 0);
      vertices_M_[2] = X_MS_ * Vector3d(hx, hy, 0);
      vertices_M_[3] = X_MS_ * Vector3d(-hx, hy, 0);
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

  // The pass over the cached triangles: one contact per triangle within the cutoff, as Bullet's
  // GJK would make it (the closest points of the core and the triangle, the normal from the
  // triangle to the core, the depth their distance less the radius and the triangle's margin),
  // but from the exact kernels of sim/primitive_distance.h instead of GJK's iteration (which
  // stops within about 1e-3 of the core's distance: micrometres). They reach the manifold
  // shallowest first: a point replaces an earlier one within the contact threshold of it, so in
  // the mesh's order (Bullet's) the deepest contact is lost whenever a shallower triangle next
  // to it comes later (up to 76 um of depth on a wavy floor, PrimitiveMeshAlgorithm tests);
  // deepest last, it is always kept. Ties keep the mesh's order. Where the core lies flat on a
  // plane of the mesh (a pad on a box's face of two triangles), the triangles' parts make one
  // contact at the centre of the whole flat contact: points at a flat contact's ends are
  // redundant constraints, and Bullet's sequential solver then loads one end only, about which a
  // box held between two pads pivots (ShakeTest.BoxSqueezedWithAmpleFrictionHoldsInAllSixDirections
  // fails so); GJK, too, converges to a point inside the set. A triangle the core itself
  // touches (within kCoreTouch_m: the primitive is a radius deep in it, the closest points give
  // no normal) goes to GJK and EPA, after the others. Remembers where the core was.
  void ProcessCache(const btCollisionObjectWrapper& mesh, double mesh_margin,
                    btManifoldResult& out) {
    const Eigen::Isometry3d X_WM = ToEigen(mesh.getWorldTransform());
    candidates_.clear();
    touched_.clear();
    flats_.clear();
    for (const CachedTriangle& t : cache_) {
      const Vector3d a = ToEigen(t.v[0]), b = ToEigen(t.v[1]), c = ToEigen(t.v[2]);
      std::optional<ClosestPoints> cp = Closest(a, b, c, cutoff_);
      if (!cp) continue;
      if (cp->distance < kCoreTouch_m) {
        touched_.push_back(&t);
        continue;
      }
      const double flat = CentreOnParallelFace(a, b, c, *cp);
      const Vector3d n_M = (cp->p - cp->q) / cp->distance;  // from the triangle to the core
      const double depth = cp->distance - core_.radius - mesh_margin;
      if (flat > 0) {
        // a part of a flat contact: merged with the parts of the same plane
        auto same = std::find_if(flats_.begin(), flats_.end(), [&](const Flat& f) {
          return f.n_M.dot(n_M) > 1 - 1e-12 && std::abs(f.depth - depth) <= kParallel_m;
        });
        if (same == flats_.end()) {
          flats_.push_back({n_M, depth, Vector3d::Zero(), 0, &t});
          same = flats_.end() - 1;
        }
        same->weighted_q += flat * cp->q;
        same->weight += flat;
        continue;
      }
      candidates_.push_back({depth, X_WM.linear() * n_M, X_WM * (cp->q + mesh_margin * n_M), &t});
    }
    for (const Flat& f : flats_) {
      const Vector3d q = f.weighted_q / f.weight;
      candidates_.push_back({f.depth, X_WM.linear() * f.n_M, X_WM * (q + mesh_margin * f.n_M),
                             f.triangle});
    }
    std::stable_sort(candidates_.begin(), candidates_.end(),
                     [](const Candidate& a, const Candidate& b) { return a.depth > b.depth; });
    const bool mesh_is_a = out.getBody0Internal() == mesh.getCollisionObject();
    for (const Candidate& c : candidates_) {
      if (mesh_is_a) out.setShapeIdentifiersA(c.triangle->part, c.triangle->index);
      else out.setShapeIdentifiersB(c.triangle->part, c.triangle->index);
      out.addContactPoint(ToBt(c.n_W), ToBt(c.p_W), c.depth);
    }
    for (const CachedTriangle* t : touched_) {
      btVector3 v[3] = {t->v[0], t->v[1], t->v[2]};
      btConvexTriangleCallback::processTriangle(v, t->part, t->index);
    }
    std::copy(vertices_M_, vertices_M_ + num_vertices_, contact_vertices_M_);
    contacts_made_ = true;
  }

  // Whether the contacts of the last pass still stand for the pair: no point of the core has
  // moved more than kContactReach_m (relative to the mesh) since, and the cutoff is the same.
  // The manifold's points then only need refreshing from the bodies' poses.
  bool ContactsCurrent() const {
    if (!contacts_made_ || cache_cutoff_ != cutoff_) return false;
    for (int i = 0; i < num_vertices_; ++i)
      if ((vertices_M_[i] - contact_vertices_M_[i]).squaredNorm() >
          kContactReach_m * kContactReach_m)
        return false;
    return true;
  }

  void processTriangle(btVector3* triangle, int part, int index) override {
    if (filling_) {
      if (Closest(ToEigen(triangle[0]), ToEigen(triangle[1]), ToEigen(triangle[2]),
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

  // When the core lies parallel to triangle (a, b, c) over its face (a finger's segment or a
  // pad's rectangle flat on it), its closest points form a set, not a point: `cp` (the kernel's
  // pick, at an end of the set) becomes the set's centre, as GJK's iteration converges to, and
  // the set's size (its length or area: m or m^2, at least 1e-15) is returned as the weight of
  // this part of a flat contact (ProcessCache merges the parts of one plane); 0: not parallel,
  // `cp` unchanged. Parallel: the core's vertices within kParallel_m of one plane distance.
  double CentreOnParallelFace(const Vector3d& a, const Vector3d& b, const Vector3d& c,
                              ClosestPoints& cp) {
    const Vector3d n = (b - a).cross(c - a);
    const double n_len = n.norm();
    if (!(n_len > 0)) return 0;
    const Vector3d u = n / n_len;
    double lo = u.dot(vertices_M_[0] - a), hi = lo;
    for (int i = 1; i < num_vertices_; ++i) {
      const double h = u.dot(vertices_M_[i] - a);
      lo = std::min(lo, h);
      hi = std::max(hi, h);
    }
    if (hi - lo > kParallel_m || std::abs(lo) < kCoreTouch_m) return 0;
    // the core's part over the triangle (its vertices projected to the plane, clipped against
    // the triangle's three edges) and that part's centre
    const Vector3d corner[3] = {a, b, c};
    Vector3d centre;
    double measure = 0;
    if (core_.kind == Core::kSegment) {
      const Vector3d p0 = vertices_M_[0] - u * u.dot(vertices_M_[0] - a);
      const Vector3d d = (vertices_M_[1] - u * u.dot(vertices_M_[1] - a)) - p0;
      double t0 = 0, t1 = 1;
      for (int e = 0; e < 3; ++e) {
        const Vector3d inward = u.cross(corner[(e + 1) % 3] - corner[e]);
        const double s0 = inward.dot(p0 - corner[e]), ds = inward.dot(d);
        if (ds == 0) {
          if (s0 < 0) return 0;
        } else if (ds > 0) {
          t0 = std::max(t0, -s0 / ds);
        } else {
          t1 = std::min(t1, -s0 / ds);
        }
      }
      if (t0 > t1) return 0;
      centre = p0 + d * ((t0 + t1) / 2);
      measure = (t1 - t0) * d.norm();
    } else {
      std::vector<Vector3d>& poly = clip_[0];
      std::vector<Vector3d>& next = clip_[1];
      poly.assign(vertices_M_, vertices_M_ + num_vertices_);
      for (Vector3d& v : poly) v -= u * u.dot(v - a);
      for (int e = 0; e < 3 && !poly.empty(); ++e) {
        const Vector3d inward = u.cross(corner[(e + 1) % 3] - corner[e]);
        next.clear();
        for (size_t i = 0; i < poly.size(); ++i) {
          const Vector3d& p = poly[i];
          const Vector3d& q = poly[(i + 1) % poly.size()];
          const double sp = inward.dot(p - corner[e]), sq = inward.dot(q - corner[e]);
          if (sp >= 0) next.push_back(p);
          if ((sp >= 0) != (sq >= 0)) next.push_back(p + (q - p) * (sp / (sp - sq)));
        }
        poly.swap(next);
      }
      if (poly.empty()) return 0;
      // the area centroid (a fan from the first vertex); a sliver's vertex mean
      Vector3d sum = Vector3d::Zero(), mean = Vector3d::Zero();
      double area = 0;
      for (const Vector3d& v : poly) mean += v;
      mean /= static_cast<double>(poly.size());
      for (size_t i = 1; i + 1 < poly.size(); ++i) {
        const double w = u.dot((poly[i] - poly[0]).cross(poly[i + 1] - poly[0]));
        area += w;
        sum += w * (poly[0] + poly[i] + poly[i + 1]) / 3;
      }
      centre = std::abs(area) > 1e-18 ? Vector3d(sum / area) : mean;
      measure = std::abs(area) / 2;
    }
    cp.q = centre;
    cp.p = centre + u * (lo + hi) / 2;
    cp.distance = std::abs(lo + hi) / 2;
    return std::max(measure, 1e-15);
  }

  // The exact closest points (frame M; p on the core, q on the triangle) of the core and
  // triangle (a, b, c) (frame M), or none when it lies farther than `cutoff`; cheap rejections
  // first. The centroid g bounds the triangle's distance from the core both ways: the triangle
  // holds g (distance <= |g - core|) and lies within rho of it (distance >= |g - core| - rho).
  std::optional<ClosestPoints> Closest(const Vector3d& a, const Vector3d& b, const Vector3d& c,
                                       double cutoff) const {
    const Vector3d g = (a + b + c) / 3;
    const double g_core = CoreDistance(g);
    if (g_core > cutoff) {
      const double rho2 =
          std::max({(a - g).squaredNorm(), (b - g).squaredNorm(), (c - g).squaredNorm()});
      if ((g_core - cutoff) * (g_core - cutoff) > rho2) return std::nullopt;
    }
    if (FarFromPlane(a, b, c, cutoff)) return std::nullopt;
    ClosestPoints cp;
    if (core_.kind == Core::kSegment) {
      cp = SegmentTriangleClosest(vertices_M_[0], vertices_M_[1], a, b, c);
    } else {
      const Vector3d a_S = X_SM_ * a, b_S = X_SM_ * b, c_S = X_SM_ * c;
      // the whole triangle beyond the slab |z| <= cutoff: cheaper than the exact distance
      if ((a_S.z() > cutoff && b_S.z() > cutoff && c_S.z() > cutoff) ||
          (a_S.z() < -cutoff && b_S.z() < -cutoff && c_S.z() < -cutoff))
        return std::nullopt;
      cp = RectangleTriangleClosest(core_.half_x, core_.half_y, a_S, b_S, c_S);
      cp.p = X_MS_ * cp.p;
      cp.q = X_MS_ * cp.q;
    }
    if (cp.distance > cutoff) return std::nullopt;
    return cp;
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
  Eigen::Isometry3d X_SM_ = Eigen::Isometry3d::Identity(), X_MS_ = Eigen::Isometry3d::Identity();
  Vector3d vertices_M_[4];  // the core's segment ends or rectangle corners, frame M
  int num_vertices_ = 0;
  double cutoff_ = 0;
  // the triangles near the core (in the mesh's order, frame M), where the core was when filled
  std::vector<CachedTriangle> cache_;
  Vector3d cache_vertices_M_[4];
  double cache_cutoff_ = 0;
  bool cache_filled_ = false, filling_ = false;
  // a pass's contacts (signed depth, normal from the mesh and point on it, world frame) and the
  // triangles the core touches
  struct Candidate {
    double depth;
    Vector3d n_W, p_W;
    const CachedTriangle* triangle;
  };
  std::vector<Candidate> candidates_;
  std::vector<const CachedTriangle*> touched_;
  std::vector<Vector3d> clip_[2];  // CentreOnParallelFace's polygons
  // a flat contact: the parts of the core parallel to triangles of one plane (normal, depth),
  // one contact at their centre (weighted by their sizes), made for the first triangle
  struct Flat {
    Vector3d n_M;
    double depth;
    Vector3d weighted_q;
    double weight;
    const CachedTriangle* triangle;
  };
  std::vector<Flat> flats_;
  // where the core was at the last pass over the cache (ContactsCurrent)
  Vector3d contact_vertices_M_[4];
  bool contacts_made_ = false;
};

// btConvexConcaveCollisionAlgorithm::processCollision (Bullet 3.24) with the callback above: the
// cache of nearby triangles refilled when the core has moved 1 mm, the contacts made again when
// it has moved 10 um (else only refreshed).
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
      if (!callback_.ContactsCurrent()) {
        if (!callback_.CacheCovers()) {
          btVector3 lo, hi;
          callback_.Fill(lo, hi);
          concave->processAllTriangles(&callback_, lo, hi);
          callback_.Filled();
        }
        callback_.ProcessCache(*mesh, concave->getMargin(), *out);
      }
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
