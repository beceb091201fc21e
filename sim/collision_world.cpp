#include "sim/collision_world.h"

#include <BulletCollision/BroadphaseCollision/btQuantizedBvh.h>
#include <BulletCollision/CollisionShapes/btOptimizedBvh.h>
#include <btBulletCollisionCommon.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "sim/bullet_convert.h"
#include "sim/collision_mesh_impl.h"
#include "sim/error.h"
#include "sim/pose_check.h"
#include "sim/mesh_geometry.h"
#include "sim/primitive_distance.h"

namespace graspsim::sim {
namespace {

using Eigen::Isometry3d;
using Eigen::Matrix3d;
using Eigen::Vector3d;

constexpr double kInf = std::numeric_limits<double>::infinity();

// Bullet's quantized BVH keeps 21 bits of triangle index per mesh part (the rest is the part):
// larger meshes are split into parts of this many triangles.
constexpr int kPartTriangles = (1 << (31 - MAX_NUM_PARTS_IN_BITS)) - 1;

// Bullet pads every BVH leaf box to at least 2 "units" per axis and quantizes with a margin of 1
// unit, both sized for metre-scale games: the BVH is built in millimetres (a mesh-interface
// scaling of 1000) so that its boxes stay within micrometres of the triangles; the reference
// mode scales it back with btScaledBvhTriangleMeshShape.
constexpr double kBvhUnitsPerMetre = 1000.0;

static_assert(sizeof(Vector3d) == 3 * sizeof(double), "Bullet reads the vertices in place");
static_assert(sizeof(Eigen::Vector3i) == 3 * sizeof(int), "Bullet reads the indices in place");


void CheckFinite(const Isometry3d& X, const char* what) {
  if (!X.matrix().allFinite()) {
    throw InputError(std::string(what) + " should be finite (was not)");
  }
}

// The core of a swept-sphere primitive (segment or rectangle) expressed in a mesh frame M,
// with bounds used to prune the BVH walk.
struct Core {
  double radius = 0;
  bool is_segment = true;
  std::array<Vector3d, 4> vertices_M;  // segment ends (2) or rectangle corners (4)
  int num_vertices = 2;
  double half_x = 0, half_y = 0;  // rectangle
  Matrix3d R_RM;                  // rectangle frame R from M
  Vector3d p_RM;
  Isometry3d X_MS;
  Vector3d box_min, box_max;  // axis-aligned bounds of the core in M
  Vector3d center_M;          // centre of the core in M
  // the core as a zonotope centre_M + sum_k t_k generators[k], |t_k| <= 1, and the unit axes
  // (besides M's own) that separate it from an axis-aligned box when anything does
  std::array<Vector3d, 2> generators;
  int num_generators = 1;
  std::array<Vector3d, 7> axes;
  int num_axes = 0;
  // a segment within `midline_offset` of every core point (the segment itself, or the
  // rectangle's long mid-line), for an exact segment-box bound
  Vector3d midline0_M, midline1_M;
  double midline_offset = 0;
};

Core MakeCore(const ConvexShape& shape, const Isometry3d& X_MS) {
  Core core;
  core.X_MS = X_MS;
  if (const auto* capsule = std::get_if<Capsule>(&shape)) {
    core.radius = capsule->radius();
    core.is_segment = true;
    core.num_vertices = 2;
    const double h = capsule->half_length();
    core.vertices_M[0] = X_MS * Vector3d(0, 0, -h);
    core.vertices_M[1] = X_MS * Vector3d(0, 0, h);
  } else {
    const auto& rss = std::get<Rss>(shape);
    core.radius = rss.radius();
    core.is_segment = false;
    core.num_vertices = 4;
    core.half_x = rss.half_x();
    core.half_y = rss.half_y();
    const double hx = core.half_x, hy = core.half_y;
    core.vertices_M[0] = X_MS * Vector3d(-hx, -hy, 0);
    core.vertices_M[1] = X_MS * Vector3d(hx, -hy, 0);
    core.vertices_M[2] = X_MS * Vector3d(hx, hy, 0);
    core.vertices_M[3] = X_MS * Vector3d(-hx, hy, 0);
    core.R_RM = X_MS.linear().transpose();
    core.p_RM = -(core.R_RM * X_MS.translation());
  }
  core.center_M = X_MS.translation();
  if (core.is_segment) {
    core.generators[0] = X_MS.linear().col(2) * std::get<Capsule>(shape).half_length();
    core.num_generators = 1;
  } else {
    core.generators[0] = X_MS.linear().col(0) * core.half_x;
    core.generators[1] = X_MS.linear().col(1) * core.half_y;
    core.num_generators = 2;
    core.axes[core.num_axes++] = X_MS.linear().col(2);
  }
  // edge-edge axes: a core edge direction crossed with a box edge direction
  for (int k = 0; k < core.num_generators; ++k) {
    const Vector3d d = X_MS.linear().col(k == 0 && core.is_segment ? 2 : k);
    for (int i = 0; i < 3; ++i) {
      const Vector3d axis = d.cross(Vector3d::Unit(i));
      const double n = axis.norm();
      if (n > 1e-6) core.axes[core.num_axes++] = axis / n;
    }
  }
  if (core.is_segment) {
    core.midline0_M = core.vertices_M[0];
    core.midline1_M = core.vertices_M[1];
  } else {
    const bool along_x = core.half_x >= core.half_y;
    const Vector3d g = along_x ? core.generators[0] : core.generators[1];
    core.midline0_M = core.center_M - g;
    core.midline1_M = core.center_M + g;
    core.midline_offset = along_x ? core.half_y : core.half_x;
  }
  core.box_min = core.box_max = core.vertices_M[0];
  for (int i = 1; i < core.num_vertices; ++i) {
    core.box_min = core.box_min.cwiseMin(core.vertices_M[i]);
    core.box_max = core.box_max.cwiseMax(core.vertices_M[i]);
  }
  return core;
}

// exact closest points between the core (p) and triangle (a, b, c) (q), all in M
ClosestPoints CoreTriangleClosest(const Core& core, const Vector3d& a, const Vector3d& b,
                                  const Vector3d& c) {
  if (core.is_segment) {
    return SegmentTriangleClosest(core.vertices_M[0], core.vertices_M[1], a, b, c);
  }
  const ClosestPoints r =
      RectangleTriangleClosest(core.half_x, core.half_y, core.R_RM * a + core.p_RM,
                               core.R_RM * b + core.p_RM, core.R_RM * c + core.p_RM);
  const Matrix3d& R_MR = core.X_MS.linear();
  const Vector3d& p_MR = core.X_MS.translation();
  return {R_MR * r.p + p_MR, R_MR * r.q + p_MR, r.distance};
}

// Lower bound of the distance between the core and anything inside box [lo, hi] (M): exact for a
// segment; for a rectangle the largest of its long mid-line's distance less its short half
// extent, the gap between its bounds and the box, and the gaps between their projections on the
// separating-axis candidates.
double CoreBoxLowerBound(const Core& core, const Vector3d& lo, const Vector3d& hi) {
  const double midline =
      SegmentBoxDistance(core.midline0_M, core.midline1_M, lo, hi) - core.midline_offset;
  if (core.is_segment) return midline;  // exact
  const Vector3d gap = (lo - core.box_max).cwiseMax(core.box_min - hi).cwiseMax(0.0);
  const Vector3d centre = 0.5 * (lo + hi);
  const Vector3d half = 0.5 * (hi - lo);
  const Vector3d offset = centre - core.center_M;
  double best = std::max(gap.norm(), midline);
  for (int a = 0; a < core.num_axes; ++a) {
    const Vector3d& axis = core.axes[a];
    double width = axis.cwiseAbs().dot(half);
    for (int k = 0; k < core.num_generators; ++k) width += std::abs(axis.dot(core.generators[k]));
    best = std::max(best, std::abs(axis.dot(offset)) - width);
  }
  return best;
}

// lower bound of the distance between the core and a ball (centre c_M, radius) in M
double CoreSphereLowerBound(const Core& core, const Vector3d& c_M, double radius) {
  const ClosestPoints cp = SegmentSegmentClosest(core.midline0_M, core.midline1_M, c_M, c_M);
  return cp.distance - core.midline_offset - radius;
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// CollisionMesh


std::shared_ptr<const CollisionMesh> CollisionMesh::Build(const TriangleMesh& mesh) {
  if (mesh.empty()) {
    std::ostringstream s;
    s << "collision mesh should have at least one triangle (was " << mesh.num_triangles()
      << " triangles and " << mesh.num_vertices() << " vertices)";
    throw InputError(s.str());
  }
  for (int i = 0; i < mesh.num_vertices(); ++i) {
    if (!mesh.vertices[i].allFinite()) {
      std::ostringstream s;
      s << "collision mesh vertex " << i << " should have finite coordinates (was "
        << mesh.vertices[i].transpose() << ")";
      throw InputError(s.str());
    }
  }
  for (int t = 0; t < mesh.num_triangles(); ++t) {
    const Eigen::Vector3i& tri = mesh.triangles[t];
    if ((tri.array() < 0).any() || (tri.array() >= mesh.num_vertices()).any()) {
      std::ostringstream s;
      s << "collision mesh triangle " << t << " should index vertices 0.."
        << mesh.num_vertices() - 1 << " (was " << tri.transpose() << ")";
      throw InputError(s.str());
    }
  }

  auto impl = std::make_unique<Impl>();
  impl->mesh = mesh;
  impl->normals = TriangleNormals(impl->mesh);
  impl->spheres.reserve(mesh.triangles.size());
  for (const Eigen::Vector3i& tri : impl->mesh.triangles) {
    const Vector3d& a = impl->mesh.vertices[tri[0]];
    const Vector3d& b = impl->mesh.vertices[tri[1]];
    const Vector3d& c = impl->mesh.vertices[tri[2]];
    const Vector3d centroid = (a + b + c) / 3.0;
    const double radius =
        std::sqrt(std::max({(a - centroid).squaredNorm(), (b - centroid).squaredNorm(),
                            (c - centroid).squaredNorm()}));
    impl->spheres.emplace_back(centroid.x(), centroid.y(), centroid.z(), radius);
  }
  impl->arrays = std::make_unique<btTriangleIndexVertexArray>();
  const int num_triangles = impl->mesh.num_triangles();
  for (int first = 0; first < num_triangles; first += kPartTriangles) {
    btIndexedMesh part;
    part.m_numTriangles = std::min(kPartTriangles, num_triangles - first);
    part.m_triangleIndexBase =
        reinterpret_cast<const unsigned char*>(impl->mesh.triangles[first].data());
    part.m_triangleIndexStride = static_cast<int>(sizeof(Eigen::Vector3i));
    part.m_numVertices = impl->mesh.num_vertices();
    part.m_vertexBase = reinterpret_cast<const unsigned char*>(impl->mesh.vertices[0].data());
    part.m_vertexStride = static_cast<int>(sizeof(Vector3d));
    part.m_vertexType = PHY_DOUBLE;
    impl->arrays->addIndexedMesh(part, PHY_INTEGER);
  }
  impl->arrays->setScaling(btVector3(kBvhUnitsPerMetre, kBvhUnitsPerMetre, kBvhUnitsPerMetre));
  impl->bvh_shape = std::make_unique<btBvhTriangleMeshShape>(impl->arrays.get(),
                                                             /*useQuantizedAabbCompression=*/true);
  impl->bvh_shape->setMargin(0);  // the mesh is exactly its triangles
  const double metres_per_unit = 1.0 / kBvhUnitsPerMetre;
  impl->shape = std::make_unique<btScaledBvhTriangleMeshShape>(
      impl->bvh_shape.get(), btVector3(metres_per_unit, metres_per_unit, metres_per_unit));
  impl->shape->setMargin(0);
  btOptimizedBvh* bvh = impl->bvh_shape->getOptimizedBvh();
  if (bvh == nullptr || !bvh->isQuantized()) {
    throw std::logic_error("Bullet did not build a quantized BVH for the collision mesh");
  }
  impl->nodes = &bvh->getQuantizedNodeArray()[0];
  const unsigned short zero[3] = {0, 0, 0};
  const unsigned short one[3] = {1, 1, 1};
  const Vector3d origin = ToEigen(bvh->unQuantize(zero));
  impl->bvh_origin = origin * metres_per_unit;
  impl->bvh_cell = (ToEigen(bvh->unQuantize(one)) - origin) * metres_per_unit;
  return std::shared_ptr<const CollisionMesh>(new CollisionMesh(std::move(impl)));
}

CollisionMesh::CollisionMesh(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
CollisionMesh::~CollisionMesh() = default;
const TriangleMesh& CollisionMesh::mesh() const { return impl_->mesh; }

namespace {

// Depth-first walk of the mesh's quantized BVH, nearer child first, skipping every node whose
// bounds are provably farther than `limit` (signed distance of the swept shape, m) and calling
// visit(triangle) for each remaining leaf; visit returns false to stop the walk. `limit` is
// re-read after every visit, so a closest-point search can tighten it as it goes.
template <class Visit>
void WalkBvh(const CollisionMesh::Impl& m, const Core& core, const double& limit, Visit&& visit) {
  const btQuantizedBvhNode* nodes = m.nodes;
  // a node whose core distance is 0 may hold a triangle the core crosses (any depth): never skip
  auto skip = [&](double lb) { return lb > 0.0 && lb - core.radius > limit; };
  auto lower_bound = [&](int i) {
    const btQuantizedBvhNode& n = nodes[i];
    const Vector3d lo = m.bvh_origin + m.bvh_cell.cwiseProduct(Vector3d(n.m_quantizedAabbMin[0],
                                                                        n.m_quantizedAabbMin[1],
                                                                        n.m_quantizedAabbMin[2]));
    const Vector3d hi = m.bvh_origin + m.bvh_cell.cwiseProduct(Vector3d(n.m_quantizedAabbMax[0],
                                                                        n.m_quantizedAabbMax[1],
                                                                        n.m_quantizedAabbMax[2]));
    // the cheap gap between bounds first: enough to skip most far nodes
    const double gap = (lo - core.box_max).cwiseMax(core.box_min - hi).cwiseMax(0.0).norm();
    if (skip(gap)) return gap;
    return CoreBoxLowerBound(core, lo, hi);
  };

  struct Entry {
    int node;
    double lb;
  };
  // the tree is balanced to within 1/3 : 2/3 at every split, so its depth is below 60
  std::array<Entry, 128> stack;
  int top = 0;
  const double root_lb = lower_bound(0);
  if (skip(root_lb)) return;
  stack[top++] = {0, root_lb};
  while (top > 0) {
    const Entry e = stack[--top];
    if (skip(e.lb)) continue;
    const btQuantizedBvhNode& n = nodes[e.node];
    if (n.isLeafNode()) {
      const int triangle = n.getPartId() * kPartTriangles + n.getTriangleIndex();
      const Eigen::Vector4d& sphere = m.spheres[triangle];
      if (skip(CoreSphereLowerBound(core, sphere.head<3>(), sphere[3]))) continue;
      if (!visit(triangle)) return;
      continue;
    }
    const int left = e.node + 1;
    const int right = left + (nodes[left].isLeafNode() ? 1 : nodes[left].getEscapeIndex());
    const double lb_left = lower_bound(left);
    const double lb_right = lower_bound(right);
    if (top + 2 > static_cast<int>(stack.size())) {
      throw std::logic_error("collision mesh BVH deeper than expected");
    }
    // push the farther child first so that the nearer one is visited first
    const bool left_first = lb_left <= lb_right;
    const Entry near{left_first ? left : right, left_first ? lb_left : lb_right};
    const Entry far{left_first ? right : left, left_first ? lb_right : lb_left};
    if (!skip(far.lb)) stack[top++] = far;
    if (!skip(near.lb)) stack[top++] = near;
  }
}

// Signed distance and contact of the swept core against triangle t of the mesh (frame M).
SweptTriangleContact CoreTriangleContact(const CollisionMesh::Impl& m, const Core& core, int t,
                                         const ClosestPoints& cp) {
  return SweptTriangleSignedDistance(cp, core.radius, m.normals[t], core.vertices_M.data(),
                                     core.num_vertices);
}

// the signed distance only (cheap unless the core touches the triangle)
double CoreTriangleSignedDistance(const CollisionMesh::Impl& m, const Core& core, int t,
                                  const ClosestPoints& cp) {
  if (cp.distance > 0.0) return cp.distance - core.radius;
  return CoreTriangleContact(m, core, t, cp).distance;
}

// Bullet's reference answer: every contact point contactPairTest reports below a threshold.
struct ReferenceResult : btCollisionWorld::ContactResultCallback {
  double limit = 0;  // keep points with distance <= limit
  bool found = false;
  double distance = kInf;
  Vector3d p_WS, p_WM, n_W;  // Bullet's points and its normal on the mesh (mesh -> shape)
  int part = 0;
  int index = -1;

  btScalar addSingleResult(btManifoldPoint& cp, const btCollisionObjectWrapper*, int, int,
                           const btCollisionObjectWrapper*, int part_id1, int index1) override {
    const double d = cp.getDistance();
    if (d <= limit && d < distance) {
      found = true;
      distance = d;
      p_WS = ToEigen(cp.getPositionWorldOnA());
      p_WM = ToEigen(cp.getPositionWorldOnB());
      n_W = ToEigen(cp.m_normalWorldOnB);
      part = part_id1;
      index = index1;
    }
    return 0;
  }
};

// the Bullet shape that is exactly the primitive (its core plus a margin equal to the radius)
struct BulletShape {
  std::unique_ptr<btConvexShape> shape;
  explicit BulletShape(const ConvexShape& s) : shape(MakeBulletShape(s)) {}
};

}  // namespace

// ---------------------------------------------------------------------------------------------
// CollisionWorld

struct CollisionWorld::Impl {
  struct Entry {
    std::shared_ptr<const CollisionMesh> mesh;
    Isometry3d X_WM;
    Isometry3d X_MW;
    std::unique_ptr<btCollisionObject> object;  // reference mode only
  };

  QueryMode mode;
  std::vector<Entry> meshes;
  // Bullet's machinery for the reference mode, in creation order (destroyed in reverse)
  std::unique_ptr<btDefaultCollisionConfiguration> configuration;
  std::unique_ptr<btCollisionDispatcher> dispatcher;
  std::unique_ptr<btDbvtBroadphase> broadphase;
  std::unique_ptr<btCollisionWorld> world;

  const Entry& at(int index) const {
    if (index < 0 || index >= static_cast<int>(meshes.size())) {
      std::ostringstream s;
      s << "collision world mesh index should be in 0.." << static_cast<int>(meshes.size()) - 1
        << " (was " << index << ")";
      throw InputError(s.str());
    }
    return meshes[index];
  }

  // contactPairTest between the primitive and mesh `index`, keeping points with distance <= limit
  ReferenceResult Reference(const ConvexShape& shape, const Isometry3d& X_WS, int index,
                            double limit) const {
    const Entry& e = at(index);
    BulletShape bullet(shape);
    btCollisionObject query;
    query.setCollisionShape(bullet.shape.get());
    query.setWorldTransform(ToBt(X_WS));
    ReferenceResult result;
    result.limit = limit;
    result.m_closestDistanceThreshold = std::clamp(limit, 0.0, 1e6);
    world->contactPairTest(&query, e.object.get(), result);
    return result;
  }
};

CollisionWorld::CollisionWorld(QueryMode mode) : impl_(std::make_unique<Impl>()) {
  impl_->mode = mode;
  if (mode == QueryMode::kReference) {
    impl_->configuration = std::make_unique<btDefaultCollisionConfiguration>();
    impl_->dispatcher = std::make_unique<btCollisionDispatcher>(impl_->configuration.get());
    impl_->broadphase = std::make_unique<btDbvtBroadphase>();
    impl_->world = std::make_unique<btCollisionWorld>(
        impl_->dispatcher.get(), impl_->broadphase.get(), impl_->configuration.get());
  }
}

CollisionWorld::~CollisionWorld() = default;

int CollisionWorld::AddMesh(std::shared_ptr<const CollisionMesh> mesh, const Isometry3d& X_WM) {
  if (!mesh) throw InputError("collision world mesh should not be null (was null)");
  CheckPose(X_WM, "collision mesh pose X_WM");
  Impl::Entry e;
  e.X_WM = X_WM;
  e.X_MW = X_WM.inverse(Eigen::Isometry);
  if (impl_->mode == QueryMode::kReference) {
    e.object = std::make_unique<btCollisionObject>();
    // Bullet's API takes a mutable shape but only reads a static mesh shape
    e.object->setCollisionShape(
        const_cast<btScaledBvhTriangleMeshShape*>(mesh->impl().shape.get()));
    e.object->setWorldTransform(ToBt(X_WM));
  }
  e.mesh = std::move(mesh);
  impl_->meshes.push_back(std::move(e));
  return static_cast<int>(impl_->meshes.size()) - 1;
}

void CollisionWorld::SetMeshPose(int index, const Isometry3d& X_WM) {
  impl_->at(index);
  CheckPose(X_WM, "collision mesh pose X_WM");
  Impl::Entry& e = impl_->meshes[index];
  e.X_WM = X_WM;
  e.X_MW = X_WM.inverse(Eigen::Isometry);
  if (e.object) e.object->setWorldTransform(ToBt(X_WM));
}

const Isometry3d& CollisionWorld::mesh_pose(int index) const { return impl_->at(index).X_WM; }

int CollisionWorld::num_meshes() const { return static_cast<int>(impl_->meshes.size()); }

QueryMode CollisionWorld::mode() const { return impl_->mode; }

bool CollisionWorld::Intersects(const ConvexShape& shape, const Isometry3d& X_WS, int index,
                                double margin) const {
  const Impl::Entry& e = impl_->at(index);
  CheckFinite(X_WS, "shape pose X_WS");
  if (std::isnan(margin)) throw InputError("Intersects margin should be a number (was NaN)");
  if (impl_->mode == QueryMode::kReference) {
    return impl_->Reference(shape, X_WS, index, margin).found;
  }
  const CollisionMesh::Impl& m = e.mesh->impl();
  const Core core = MakeCore(shape, e.X_MW * X_WS);
  bool hit = false;
  WalkBvh(m, core, margin, [&](int t) {
    const Eigen::Vector3i& tri = m.mesh.triangles[t];
    const ClosestPoints cp = CoreTriangleClosest(core, m.mesh.vertices[tri[0]],
                                                 m.mesh.vertices[tri[1]], m.mesh.vertices[tri[2]]);
    hit = CoreTriangleSignedDistance(m, core, t, cp) <= margin;
    return !hit;
  });
  return hit;
}

std::optional<ShapeMeshContact> CollisionWorld::Closest(const ConvexShape& shape,
                                                        const Isometry3d& X_WS, int index,
                                                        double max_distance) const {
  const Impl::Entry& e = impl_->at(index);
  CheckFinite(X_WS, "shape pose X_WS");
  if (std::isnan(max_distance)) {
    throw InputError("Closest max_distance should be a number (was NaN)");
  }
  const CollisionMesh::Impl& m = e.mesh->impl();
  if (impl_->mode == QueryMode::kReference) {
    // Bullet's threshold is inclusive; Closest's is strict
    ReferenceResult r = impl_->Reference(shape, X_WS, index, max_distance);
    if (!r.found || !(r.distance < max_distance)) return std::nullopt;
    ShapeMeshContact c;
    c.p_WS = r.p_WS;
    c.p_WM = r.p_WM;
    c.distance = r.distance;
    c.triangle = r.part * kPartTriangles + r.index;
    const Vector3d n_W = e.X_WM.linear() * m.normals[c.triangle];
    if (n_W.squaredNorm() == 0.0) {
      c.n_W = r.n_W;
    } else {
      c.n_W = n_W.dot(r.n_W) < -1e-9 ? Vector3d(-n_W) : n_W;
    }
    c.n_push_W = r.n_W;
    return c;
  }

  const Core core = MakeCore(shape, e.X_MW * X_WS);
  double best = max_distance;
  int best_triangle = -1;
  ClosestPoints best_cp{};
  WalkBvh(m, core, best, [&](int t) {
    const Eigen::Vector3i& tri = m.mesh.triangles[t];
    const ClosestPoints cp = CoreTriangleClosest(core, m.mesh.vertices[tri[0]],
                                                 m.mesh.vertices[tri[1]], m.mesh.vertices[tri[2]]);
    const double d = CoreTriangleSignedDistance(m, core, t, cp);
    if (d < best) {
      best = d;
      best_triangle = t;
      best_cp = cp;
    }
    return true;
  });
  if (best_triangle < 0) return std::nullopt;
  const SweptTriangleContact c_M = CoreTriangleContact(m, core, best_triangle, best_cp);
  ShapeMeshContact c;
  c.p_WM = e.X_WM * c_M.p_T;
  c.p_WS = e.X_WM * c_M.p_S;
  c.n_W = e.X_WM.linear() * c_M.n;
  // the core's offset from the triangle is the push direction while it is clear of the mesh;
  // below a micrometre (the core touching the triangle) its direction is noise
  const Vector3d d_M = best_cp.p - best_cp.q;
  const double gap = d_M.norm();
  c.n_push_W = gap > 1e-6 ? Vector3d(e.X_WM.linear() * (d_M / gap)) : c.n_W;
  c.distance = c_M.distance;
  c.triangle = best_triangle;
  return c;
}

// ---------------------------------------------------------------------------------------------
// ShapeDistance

namespace {

double Radius(const ConvexShape& s) {
  return std::visit([](const auto& p) { return p.radius(); }, s);
}

// core-core distance (m) of two primitives
double CoreDistance(const Capsule& a, const Isometry3d& X_WA, const Capsule& b,
                    const Isometry3d& X_WB) {
  return SegmentSegmentClosest(
             X_WA * Vector3d(0, 0, -a.half_length()), X_WA * Vector3d(0, 0, a.half_length()),
             X_WB * Vector3d(0, 0, -b.half_length()), X_WB * Vector3d(0, 0, b.half_length()))
      .distance;
}

double CoreDistance(const Capsule& a, const Isometry3d& X_WA, const Rss& b,
                    const Isometry3d& X_WB) {
  const Isometry3d X_BA = X_WB.inverse(Eigen::Isometry) * X_WA;
  return SegmentRectangleClosest(X_BA * Vector3d(0, 0, -a.half_length()),
                                 X_BA * Vector3d(0, 0, a.half_length()), b.half_x(), b.half_y())
      .distance;
}

double CoreDistance(const Rss& a, const Isometry3d& X_WA, const Capsule& b,
                    const Isometry3d& X_WB) {
  return CoreDistance(b, X_WB, a, X_WA);
}

double CoreDistance(const Rss& a, const Isometry3d& X_WA, const Rss& b, const Isometry3d& X_WB) {
  const Isometry3d X_AB = X_WA.inverse(Eigen::Isometry) * X_WB;
  return RectangleRectangleClosest(a.half_x(), a.half_y(), X_AB.linear(), X_AB.translation(),
                                   b.half_x(), b.half_y())
      .distance;
}

}  // namespace

double ShapeDistance(const ConvexShape& a, const Isometry3d& X_WA, const ConvexShape& b,
                     const Isometry3d& X_WB) {
  CheckFinite(X_WA, "shape pose X_WA");
  CheckFinite(X_WB, "shape pose X_WB");
  const double core = std::visit(
      [&](const auto& sa, const auto& sb) { return CoreDistance(sa, X_WA, sb, X_WB); }, a, b);
  return core - Radius(a) - Radius(b);
}

}  // namespace graspsim::sim
