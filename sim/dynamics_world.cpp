#include "sim/dynamics_world.h"

#include <BulletDynamics/ConstraintSolver/btGeneric6DofSpring2Constraint.h>
#include <LinearMath/btConvexHullComputer.h>
#include <btBulletDynamicsCommon.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "sim/bullet_convert.h"
#include "sim/collision_mesh_impl.h"
#include "sim/error.h"
#include "sim/primitive_distance.h"

namespace graspsim::sim {
namespace {

using Eigen::Isometry3d;
using Eigen::Matrix3d;
using Eigen::Vector3d;

void CheckRigid(const Isometry3d& X, const char* what) {
  const bool finite = X.matrix().allFinite();
  const double error =
      finite ? (X.linear().transpose() * X.linear() - Matrix3d::Identity()).norm() : INFINITY;
  if (!finite || error > 1e-6 || X.linear().determinant() < 0) {
    std::ostringstream s;
    s << what << " should be a finite rotation and translation (was a matrix with rotation error "
      << error << ")";
    throw InputError(s.str());
  }
}

// A face plane of a hull in the body frame: n . p = offset, n outward unit.
struct Plane {
  Vector3d n;
  double offset;
};

std::vector<Plane> HullPlanes(const std::vector<Vector3d>& points) {
  btConvexHullComputer hull;
  hull.compute(points.data()->data(), 3 * sizeof(double), static_cast<int>(points.size()), 0, 0);
  std::vector<Plane> planes;
  for (int f = 0; f < hull.faces.size(); ++f) {
    const btConvexHullComputer::Edge* first = &hull.edges[hull.faces[f]];
    const btConvexHullComputer::Edge* e = first;
    std::vector<Vector3d> loop;
    do {
      loop.push_back(ToEigen(hull.vertices[e->getTargetVertex()]));
      e = e->getNextEdgeOfFace();
    } while (e != first && loop.size() < 10000);
    // Newell's normal of the face loop
    Vector3d n = Vector3d::Zero(), c = Vector3d::Zero();
    for (std::size_t i = 0; i < loop.size(); ++i) {
      n += loop[i].cross(loop[(i + 1) % loop.size()]);
      c += loop[i];
    }
    if (n.norm() < 1e-18) continue;
    n.normalize();
    c /= static_cast<double>(loop.size());
    planes.push_back({n, n.dot(c)});
  }
  return planes;
}

}  // namespace

struct DynamicsWorld::Impl {
  struct Body {
    std::unique_ptr<btCollisionShape> shape;
    btCollisionShape* shape_view = nullptr;  // shape, or a shared static mesh shape
    std::vector<std::unique_ptr<btCollisionShape>> children;
    std::unique_ptr<btRigidBody> body;
    std::shared_ptr<const CollisionMesh> mesh;  // static mesh bodies
    Isometry3d X_WM = Isometry3d::Identity();
    std::vector<Plane> planes;                   // hull bodies, body frame
    Vector3d torque_W = Vector3d::Zero();        // external torque applied every step
  };
  struct Joint {
    std::unique_ptr<btGeneric6DofSpring2Constraint> constraint;
    std::array<std::optional<JointAxis::Drive>, 3> drives;  // angular axes
  };

  DynamicsParams params;
  // declared in creation order: destroyed in reverse (bodies and joints before the world)
  btDefaultCollisionConfiguration config;
  btCollisionDispatcher dispatcher{&config};
  btDbvtBroadphase broadphase;
  btSequentialImpulseConstraintSolver solver;
  btDiscreteDynamicsWorld world{&dispatcher, &broadphase, &solver, &config};
  std::vector<Body> bodies;
  std::vector<Joint> joints;
  double time = 0;

  ~Impl() {
    for (Joint& j : joints) world.removeConstraint(j.constraint.get());
    for (Body& b : bodies) world.removeRigidBody(b.body.get());
  }

  const Body& at(int index, const char* what) const {
    if (index < 0 || index >= static_cast<int>(bodies.size())) {
      std::ostringstream s;
      s << what << " should be a body index in 0.." << static_cast<int>(bodies.size()) - 1
        << " (was " << index << ")";
      throw InputError(s.str());
    }
    return bodies[index];
  }

  int Add(Body b, double mass, const Vector3d& inertia, const Isometry3d& X_WB, double friction,
          int group, int mask) {
    if (!b.shape_view) b.shape_view = b.shape.get();
    btRigidBody::btRigidBodyConstructionInfo ci(mass, nullptr, b.shape_view, ToBt(inertia));
    ci.m_startWorldTransform = ToBt(X_WB);
    ci.m_restitution = 0;
    ci.m_friction = friction;
    ci.m_rollingFriction = 0;
    ci.m_linearDamping = 0;
    ci.m_angularDamping = 0;
    b.body = std::make_unique<btRigidBody>(ci);
    b.body->setActivationState(DISABLE_DEACTIVATION);
    b.body->setFlags(b.body->getFlags() | BT_DISABLE_WORLD_GRAVITY);
    const int index = static_cast<int>(bodies.size());
    b.body->setUserIndex(index);
    world.addRigidBody(b.body.get(), group, mask);
    b.body->setGravity(btVector3(0, 0, 0));
    bodies.push_back(std::move(b));
    return index;
  }
};

DynamicsWorld::DynamicsWorld(const DynamicsParams& params) : impl_(std::make_unique<Impl>()) {
  if (!(std::isfinite(params.timestep_s) && params.timestep_s > 0)) {
    std::ostringstream s;
    s << "dynamics time step should be a positive number of seconds (was " << params.timestep_s
      << ")";
    throw InputError(s.str());
  }
  if (params.solver_iterations < 1) {
    std::ostringstream s;
    s << "dynamics solver iterations should be at least 1 (was " << params.solver_iterations
      << ")";
    throw InputError(s.str());
  }
  impl_->params = params;
  impl_->world.setGravity(btVector3(0, 0, 0));
  btContactSolverInfo& info = impl_->world.getSolverInfo();
  info.m_numIterations = params.solver_iterations;
  info.m_splitImpulse = 1;
  // two friction directions per contact, cached between steps: with one, a squeezed body creeps
  // tangentially at centimetres per second although the friction cone holds it
  info.m_solverMode |= SOLVER_USE_2_FRICTION_DIRECTIONS | SOLVER_ENABLE_FRICTION_DIRECTION_CACHING;
}

DynamicsWorld::~DynamicsWorld() = default;

int DynamicsWorld::AddBody(const BodyParams& p) {
  if (!(std::isfinite(p.mass) && p.mass >= 0)) {
    std::ostringstream s;
    s << "body mass should be a number of kg >= 0 (was " << p.mass << ")";
    throw InputError(s.str());
  }
  if (p.mass > 0 && !(p.inertia_B.allFinite() && (p.inertia_B.array() > 0).all())) {
    std::ostringstream s;
    s << "body principal moments of inertia should be positive (were "
      << p.inertia_B.transpose() << ")";
    throw InputError(s.str());
  }
  if (!(std::isfinite(p.friction) && p.friction >= 0)) {
    std::ostringstream s;
    s << "body friction should be a number >= 0 (was " << p.friction << ")";
    throw InputError(s.str());
  }
  CheckRigid(p.X_WB, "body pose X_WB");
  Impl::Body b;
  if (!p.hull_B.empty()) {
    if (p.hull_B.size() < 4) {
      std::ostringstream s;
      s << "body hull should have at least 4 points (was " << p.hull_B.size() << ")";
      throw InputError(s.str());
    }
    for (const Vector3d& v : p.hull_B)
      if (!v.allFinite()) throw InputError("body hull point should be finite (was not)");
    // the hull shrunk by the margin, so that Bullet's hull + margin is the points' own hull
    btConvexHullComputer shrunk;
    shrunk.compute(p.hull_B.data()->data(), 3 * sizeof(double), static_cast<int>(p.hull_B.size()),
                   p.hull_margin_m, 0.25);
    if (shrunk.vertices.size() < 4) {
      throw InputError("body hull should enclose a volume (its points are flat)");
    }
    auto hull = std::make_unique<btConvexHullShape>();
    for (int i = 0; i < shrunk.vertices.size(); ++i) hull->addPoint(shrunk.vertices[i], false);
    hull->recalcLocalAabb();
    hull->setMargin(p.hull_margin_m);
    b.planes = HullPlanes(p.hull_B);
    b.shape = std::move(hull);
  } else {
    if (p.shapes.empty()) throw InputError("body should have a shape or a hull (had neither)");
    auto compound = std::make_unique<btCompoundShape>();
    for (const BodyShape& s : p.shapes) {
      CheckRigid(s.X_BS, "body shape pose X_BS");
      b.children.push_back(MakeBulletShape(s.shape));
      compound->addChildShape(ToBt(s.X_BS), b.children.back().get());
    }
    b.shape = std::move(compound);
  }
  return impl_->Add(std::move(b), p.mass, p.inertia_B, p.X_WB, p.friction, p.group, p.mask);
}

int DynamicsWorld::AddStaticMesh(std::shared_ptr<const CollisionMesh> mesh,
                                 const Isometry3d& X_WM, double friction, int group, int mask) {
  if (!mesh) throw InputError("static mesh should not be null (was null)");
  CheckRigid(X_WM, "static mesh pose X_WM");
  Impl::Body b;
  // the mesh's BVH in metres, shared read-only by every world (Bullet's API takes a mutable
  // shape but only reads a static mesh shape); it has no margin: the surface is the triangles
  b.shape_view = const_cast<btScaledBvhTriangleMeshShape*>(mesh->impl().shape.get());
  b.mesh = std::move(mesh);
  b.X_WM = X_WM;
  return impl_->Add(std::move(b), 0, Vector3d::Zero(), X_WM, friction, group, mask);
}

int DynamicsWorld::AddJoint(const JointParams& p) {
  const Impl::Body& child = impl_->at(p.child, "joint child");
  if (p.parent != -1) impl_->at(p.parent, "joint parent");
  if (p.parent == p.child) throw InputError("joint parent and child should differ (were equal)");
  CheckRigid(p.X_WJ, "joint frame X_WJ");
  const btTransform X_WJ = ToBt(p.X_WJ);
  btRigidBody& b = *child.body;
  const btTransform in_child = b.getCenterOfMassTransform().inverse() * X_WJ;
  Impl::Joint j;
  if (p.parent == -1) {
    j.constraint = std::make_unique<btGeneric6DofSpring2Constraint>(b, in_child);
  } else {
    btRigidBody& a = *impl_->bodies[p.parent].body;
    const btTransform in_parent = a.getCenterOfMassTransform().inverse() * X_WJ;
    j.constraint = std::make_unique<btGeneric6DofSpring2Constraint>(a, b, in_parent, in_child);
  }
  btGeneric6DofSpring2Constraint& c = *j.constraint;
  const double child_mass = b.getInvMass() > 0 ? 1 / b.getInvMass() : 1;
  for (int axis = 0; axis < 6; ++axis) {
    const JointAxis& ax = p.axes[axis];
    if (!(std::isfinite(ax.lower) && std::isfinite(ax.upper) && std::isfinite(ax.stiffness) &&
          ax.stiffness >= 0 && std::isfinite(ax.damping_ratio) && ax.damping_ratio >= 0)) {
      std::ostringstream s;
      s << "joint axis " << axis << " should have finite limits and a stiffness and damping >= 0";
      throw InputError(s.str());
    }
    c.setLimit(axis, ax.lower, ax.upper);
    if (ax.stiffness > 0) {
      c.enableSpring(axis, true);
      c.setStiffness(axis, ax.stiffness, false);
      c.setDamping(axis, 2 * ax.damping_ratio * std::sqrt(ax.stiffness * child_mass), true);
      c.setEquilibriumPoint(axis, ax.equilibrium);
    }
    if (ax.drive) {
      if (axis < 3) throw InputError("joint drive should drive an angular axis 3-5 (was linear)");
      const JointAxis::Drive& d = *ax.drive;
      if (!(std::isfinite(d.target) && std::isfinite(d.feedforward) && d.stiffness > 0 &&
            d.max_effort >= 0 && std::isfinite(d.stiffness) && std::isfinite(d.max_effort) &&
            d.time_constant_s > 0)) {
        throw InputError("joint drive should have a finite target and feed-forward, a positive "
                         "stiffness and time constant, and a max effort >= 0");
      }
      c.enableMotor(axis, true);
      c.setServo(axis, false);
      c.setTargetVelocity(axis, 0);
      c.setMaxMotorForce(axis, 0);
      j.drives[axis - 3] = d;
    }
  }
  impl_->world.addConstraint(&c, /*disableCollisionsBetweenLinkedBodies=*/true);
  impl_->joints.push_back(std::move(j));
  return static_cast<int>(impl_->joints.size()) - 1;
}

void DynamicsWorld::SetBodyAcceleration(int index, const Vector3d& a_W) {
  impl_->at(index, "accelerated body");
  if (!a_W.allFinite()) throw InputError("body acceleration should be finite (was not)");
  impl_->bodies[index].body->setGravity(ToBt(a_W));
}

void DynamicsWorld::SetBodyTorque(int index, const Vector3d& tau_W) {
  impl_->at(index, "body given a torque");
  if (!tau_W.allFinite()) throw InputError("body torque should be finite (was not)");
  impl_->bodies[index].torque_W = tau_W;
}

double DynamicsWorld::BodyMass(int index) const {
  const btRigidBody& b = *impl_->at(index, "body").body;
  return b.getInvMass() > 0 ? 1 / b.getInvMass() : 0;
}

void DynamicsWorld::Step() {
  for (Impl::Body& b : impl_->bodies)
    if (!b.torque_W.isZero()) b.body->applyTorque(ToBt(b.torque_W));
  // joint drives: the torque of each driven axis, applied through Bullet's motor
  for (Impl::Joint& j : impl_->joints) {
    bool any = false;
    for (const auto& d : j.drives) any = any || d.has_value();
    if (!any) continue;
    j.constraint->calculateTransforms();
    for (int k = 0; k < 3; ++k) {
      if (!j.drives[k]) continue;
      const JointAxis::Drive& d = *j.drives[k];
      // Bullet's angle and motor velocity are the parent's turn relative to the child: negated,
      // so that positive is the child's turn about +x, +y, +z of J
      const double angle = -j.constraint->getAngle(k);
      const double tau = std::clamp(d.feedforward + d.stiffness * (d.target - angle),
                                    -d.max_effort, d.max_effort);
      j.constraint->setTargetVelocity(3 + k, -tau / (d.stiffness * d.time_constant_s));
      j.constraint->setMaxMotorForce(3 + k, std::abs(tau));
    }
  }
  const double dt = impl_->params.timestep_s;
  impl_->world.stepSimulation(dt, 0, dt);
  impl_->time += dt;
}

Isometry3d DynamicsWorld::BodyPose(int index) const {
  return ToEigen(impl_->at(index, "body").body->getCenterOfMassTransform());
}

Vector3d DynamicsWorld::BodyVelocity(int index) const {
  return ToEigen(impl_->at(index, "body").body->getLinearVelocity());
}

double DynamicsWorld::JointPosition(int joint, int axis) const {
  if (joint < 0 || joint >= static_cast<int>(impl_->joints.size()) || axis < 0 || axis > 5) {
    std::ostringstream s;
    s << "joint position should name a joint in 0.." << impl_->joints.size() << " and an axis "
      << "0..5 (was " << joint << ", " << axis << ")";
    throw InputError(s.str());
  }
  btGeneric6DofSpring2Constraint& c = *impl_->joints[joint].constraint;
  c.calculateTransforms();
  return axis < 3 ? c.getRelativePivotPosition(axis) : -c.getAngle(axis - 3);
}

std::vector<std::pair<int, int>> DynamicsWorld::TouchingPairs(double max_distance) const {
  std::vector<std::pair<int, int>> out;
  btDispatcher& d = impl_->dispatcher;
  for (int m = 0; m < d.getNumManifolds(); ++m) {
    const btPersistentManifold* pm = d.getManifoldByIndexInternal(m);
    bool touching = false;
    for (int c = 0; c < pm->getNumContacts(); ++c)
      touching = touching || pm->getContactPoint(c).getDistance() < max_distance;
    if (!touching) continue;
    int a = pm->getBody0()->getUserIndex(), b = pm->getBody1()->getUserIndex();
    if (a > b) std::swap(a, b);
    out.emplace_back(a, b);
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

double DynamicsWorld::SurfaceDistance(int index, const Vector3d& p_W) const {
  const Impl::Body& b = impl_->at(index, "surface body");
  if (b.mesh) {
    const TriangleMesh& m = b.mesh->mesh();
    const Vector3d p_M = b.X_WM.inverse(Eigen::Isometry) * p_W;
    double best = std::numeric_limits<double>::infinity();
    for (const Eigen::Vector3i& t : m.triangles) {
      const ClosestPoints c =
          PointTriangleClosest(p_M, m.vertices[t[0]], m.vertices[t[1]], m.vertices[t[2]]);
      best = std::min(best, c.distance);
    }
    return best;
  }
  if (!b.planes.empty()) {
    const Vector3d p_B = ToEigen(b.body->getCenterOfMassTransform().inverse() * ToBt(p_W));
    double d = -std::numeric_limits<double>::infinity();
    for (const Plane& pl : b.planes) d = std::max(d, pl.n.dot(p_B) - pl.offset);
    return d;
  }
  throw InputError("surface distance should be asked of a static mesh or a hull body (was "
                   "neither)");
}

int DynamicsWorld::num_bodies() const { return static_cast<int>(impl_->bodies.size()); }

double DynamicsWorld::time_s() const { return impl_->time; }

}  // namespace graspsim::sim
