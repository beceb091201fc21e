#include "sim/dynamics_world.h"

#include <BulletDynamics/ConstraintSolver/btGeneric6DofSpring2Constraint.h>
#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyConstraintSolver.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>
#include <BulletDynamics/Featherstone/btMultiBodyJointMotor.h>
#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>
#include <btBulletDynamicsCommon.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "sim/bullet_convert.h"
#include "sim/collision_mesh_impl.h"
#include "sim/error.h"
#include "sim/hull_support_shape.h"
#include "sim/pose_check.h"
#include "sim/primitive_distance.h"
#include "sim/primitive_mesh_algorithm.h"

namespace graspsim::sim {
namespace {

using Eigen::Isometry3d;
using Eigen::Matrix3d;
using Eigen::Vector3d;


// Torque of a drive at angle q (see JointAxis::Drive) and the motor velocity that applies it.
struct DriveCommand {
  double torque, velocity;
};
DriveCommand Command(const JointAxis::Drive& d, double angle) {
  const double tau =
      std::clamp(d.feedforward + d.stiffness * (d.target - angle), -d.max_effort, d.max_effort);
  return {tau, tau / (d.stiffness * d.time_constant_s)};
}

void CheckDrive(const JointAxis::Drive& d) {
  if (!(std::isfinite(d.target) && std::isfinite(d.feedforward) && d.stiffness > 0 &&
        d.max_effort >= 0 && std::isfinite(d.stiffness) && std::isfinite(d.max_effort) &&
        d.time_constant_s > 0)) {
    throw InputError("joint drive should have a finite target and feed-forward, a positive "
                     "stiffness and time constant, and a max effort >= 0");
  }
}

// Throws InputError unless the friction, spinning and rolling friction of `what` are numbers >= 0.
void CheckFrictions(const char* what, double friction, double spinning, double rolling) {
  for (const double f : {friction, spinning, rolling}) {
    if (std::isfinite(f) && f >= 0) continue;
    std::ostringstream s;
    s << what << " friction, spinning and rolling friction should be numbers >= 0 (were "
      << friction << ", " << spinning << ", " << rolling << ")";
    throw InputError(s.str());
  }
}

// The compound of a body's primitives (children owned by `children`).
std::unique_ptr<btCompoundShape> Compound(const std::vector<BodyShape>& shapes,
                                          std::vector<std::unique_ptr<btCollisionShape>>& children) {
  auto compound = std::make_unique<btCompoundShape>();
  for (const BodyShape& s : shapes) {
    CheckPose(s.X_BS, "body shape pose X_BS");
    children.push_back(MakeBulletShape(s.shape));
    compound->addChildShape(ToBt(s.X_BS), children.back().get());
  }
  return compound;
}

btQuaternion ToBtQuaternion(const Matrix3d& R) {
  const Eigen::Quaterniond q(R);
  return btQuaternion(q.x(), q.y(), q.z(), q.w());
}

}  // namespace

struct DynamicsWorld::Impl {
  struct Body {
    std::unique_ptr<btCollisionShape> shape;
    btCollisionShape* shape_view = nullptr;  // shape, or a shared static mesh shape
    std::vector<std::unique_ptr<btCollisionShape>> children;
    std::unique_ptr<btRigidBody> body;
    // an articulation's base (link -1) or link: its multibody, and its collider if it has shapes
    btMultiBody* multibody = nullptr;
    int link = -1;
    std::unique_ptr<btMultiBodyLinkCollider> collider;
    double mass = 0;
    Vector3d accel_W = Vector3d::Zero();  // articulation parts: applied as a force every step
    std::shared_ptr<const CollisionMesh> mesh;  // static mesh bodies
    Isometry3d X_WM = Isometry3d::Identity();
    std::shared_ptr<const PreparedHull> hull;   // hull bodies
    Vector3d torque_W = Vector3d::Zero();        // external torque applied every step
  };
  struct Joint {
    std::unique_ptr<btGeneric6DofSpring2Constraint> constraint;
    std::array<std::optional<JointAxis::Drive>, 6> drives;  // by axis (0-2 linear, 3-5 angular)
  };
  struct Motor {
    std::unique_ptr<btMultiBodyJointMotor> motor;
    JointAxis::Drive drive;
  };
  struct Articulation {
    std::unique_ptr<btMultiBody> multibody;
    std::vector<Motor> motors;
  };

  DynamicsParams params;
  // declared in creation order: destroyed in reverse (bodies and joints before the world)
  btDefaultCollisionConfiguration config;
  btCollisionDispatcher dispatcher{&config};
  // hand primitives against the exact part mesh: far triangles skipped before GJK
  std::optional<PrimitiveMeshAlgorithms> primitive_mesh;
  btDbvtBroadphase broadphase;
  btMultiBodyConstraintSolver solver;
  btMultiBodyDynamicsWorld world{&dispatcher, &broadphase, &solver, &config};
  // this world's anchor for joints to the world (parent -1), never added to the world. Bullet's
  // own btTypedConstraint::getFixedBody() is one static body for the whole program: adding a
  // constraint appends to its constraint list, a data race when worlds are built on several
  // threads (TSan caught it in the two-hand shake)
  btRigidBody ground{0, nullptr, nullptr};
  std::vector<Body> bodies;
  std::vector<Joint> joints;
  std::vector<Articulation> articulations;
  double time = 0;
  // scratch of btMultiBody::forwardKinematics
  btAlignedObjectArray<btQuaternion> scratch_q;
  btAlignedObjectArray<btVector3> scratch_v;

  ~Impl() {
    for (Joint& j : joints) world.removeConstraint(j.constraint.get());
    for (Articulation& a : articulations)
      for (Motor& m : a.motors) world.removeMultiBodyConstraint(m.motor.get());
    for (Body& b : bodies) {
      if (b.body) world.removeRigidBody(b.body.get());
      if (b.collider) world.removeCollisionObject(b.collider.get());
    }
    for (Articulation& a : articulations) world.removeMultiBody(a.multibody.get());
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
          double spinning_friction, int group, int mask, double rolling_friction = 0) {
    if (!b.shape_view) b.shape_view = b.shape.get();
    btRigidBody::btRigidBodyConstructionInfo ci(mass, nullptr, b.shape_view, ToBt(inertia));
    ci.m_startWorldTransform = ToBt(X_WB);
    ci.m_restitution = 0;
    ci.m_friction = friction;
    ci.m_rollingFriction = rolling_friction;
    ci.m_spinningFriction = spinning_friction;
    ci.m_linearDamping = 0;
    ci.m_angularDamping = 0;
    b.body = std::make_unique<btRigidBody>(ci);
    b.body->setActivationState(DISABLE_DEACTIVATION);
    b.body->setFlags(b.body->getFlags() | BT_DISABLE_WORLD_GRAVITY);
    const int index = static_cast<int>(bodies.size());
    b.body->setUserIndex(index);
    world.addRigidBody(b.body.get(), group, mask);
    b.body->setGravity(btVector3(0, 0, 0));
    b.mass = mass;
    bodies.push_back(std::move(b));
    return index;
  }

  // The pose of an articulation part (its cached transform after the last forward kinematics).
  static btTransform PartPose(const Body& b) {
    return b.link < 0 ? b.multibody->getBaseWorldTransform()
                      : b.multibody->getLink(b.link).m_cachedWorldTransform;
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
  if (!params.reference_collision) impl_->primitive_mesh.emplace(impl_->dispatcher, impl_->config);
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
  CheckFrictions("body", p.friction, p.spinning_friction, p.rolling_friction);
  CheckPose(p.X_WB, "body pose X_WB");
  Impl::Body b;
  if (p.hull) {
    b.hull = p.hull;
    if (impl_->params.reference_collision) {
      auto hull = std::make_unique<btConvexHullShape>();
      for (const btVector3& v : b.hull->vertices) hull->addPoint(v, false);
      hull->recalcLocalAabb();
      hull->setMargin(b.hull->margin);
      b.shape = std::move(hull);
    } else {
      b.shape = std::make_unique<HullSupportShape>(b.hull);
    }
  } else {
    if (p.shapes.empty()) throw InputError("body should have a shape or a hull (had neither)");
    b.shape = Compound(p.shapes, b.children);
  }
  return impl_->Add(std::move(b), p.mass, p.inertia_B, p.X_WB, p.friction, p.spinning_friction,
                    p.group, p.mask, p.rolling_friction);
}

int DynamicsWorld::AddStaticMesh(std::shared_ptr<const CollisionMesh> mesh,
                                 const Isometry3d& X_WM, double friction, int group, int mask,
                                 double spinning_friction, double rolling_friction) {
  if (!mesh) throw InputError("static mesh should not be null (was null)");
  CheckPose(X_WM, "static mesh pose X_WM");
  CheckFrictions("static mesh", friction, spinning_friction, rolling_friction);
  Impl::Body b;
  // the mesh's BVH in metres, shared read-only by every world (Bullet's API takes a mutable
  // shape but only reads a static mesh shape); it has no margin: the surface is the triangles
  b.shape_view = const_cast<btScaledBvhTriangleMeshShape*>(mesh->impl().shape.get());
  b.mesh = std::move(mesh);
  b.X_WM = X_WM;
  return impl_->Add(std::move(b), 0, Vector3d::Zero(), X_WM, friction, spinning_friction, group,
                    mask, rolling_friction);
}

int DynamicsWorld::AddJoint(const JointParams& p) {
  const Impl::Body& child = impl_->at(p.child, "joint child");
  if (p.parent != -1 && impl_->at(p.parent, "joint parent").multibody)
    throw InputError("joint parent should be a rigid body (was part of an articulation)");
  if (child.multibody)
    throw InputError("joint child should be a rigid body (was part of an articulation)");
  if (p.parent == p.child) throw InputError("joint parent and child should differ (were equal)");
  CheckPose(p.X_WJ, "joint frame X_WJ");
  const btTransform X_WJ = ToBt(p.X_WJ);
  btRigidBody& b = *child.body;
  const btTransform in_child = b.getCenterOfMassTransform().inverse() * X_WJ;
  Impl::Joint j;
  if (p.parent == -1) {
    j.constraint =
        std::make_unique<btGeneric6DofSpring2Constraint>(impl_->ground, b, X_WJ, in_child);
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
      const JointAxis::Drive& d = *ax.drive;
      CheckDrive(d);
      c.enableMotor(axis, true);
      c.setServo(axis, false);
      c.setTargetVelocity(axis, 0);
      c.setMaxMotorForce(axis, 0);
      j.drives[axis] = d;
    }
  }
  impl_->world.addConstraint(&c, /*disableCollisionsBetweenLinkedBodies=*/true);
  impl_->joints.push_back(std::move(j));
  return static_cast<int>(impl_->joints.size()) - 1;
}

int DynamicsWorld::AddArticulation(const ArticulationParams& a) {
  const BodyParams& base = a.base;
  if (base.hull || !(std::isfinite(base.mass) && base.mass > 0))
    throw InputError("articulation base should be a dynamic body of primitives (mass > 0, no hull)");
  if (!(base.inertia_B.allFinite() && (base.inertia_B.array() > 0).all())) {
    std::ostringstream s;
    s << "articulation base principal moments should be positive (were "
      << base.inertia_B.transpose() << ")";
    throw InputError(s.str());
  }
  CheckFrictions("articulation", base.friction, base.spinning_friction, base.rolling_friction);
  CheckPose(base.X_WB, "articulation base pose X_WB");
  const int n = static_cast<int>(a.links.size());
  for (int i = 0; i < n; ++i) {
    const ArticulationLink& l = a.links[i];
    std::ostringstream s;
    if (l.parent < -1 || l.parent >= i)
      s << "articulation link " << i << " parent should be -1 or an earlier link (was " << l.parent
        << ")";
    else if (!(std::isfinite(l.mass) && l.mass > 0 && l.inertia_L.allFinite() &&
               (l.inertia_L.array() > 0).all()))
      s << "articulation link " << i << " should have a positive mass and moments (were " << l.mass
        << " kg, " << l.inertia_L.transpose() << ")";
    else if (!(l.axis_L.allFinite() && std::abs(l.axis_L.norm() - 1) < 1e-9))
      s << "articulation link " << i << " axis should be a unit vector (was "
        << l.axis_L.transpose() << ")";
    if (!s.str().empty()) throw InputError(s.str());
    CheckPose(l.X_WL, "articulation link pose X_WL");
    if (l.drive) CheckDrive(*l.drive);
  }
  Impl& m = *impl_;
  Impl::Articulation art;
  art.multibody = std::make_unique<btMultiBody>(n, base.mass, ToBt(base.inertia_B), false, false);
  btMultiBody& mb = *art.multibody;
  const auto frame = [&](int parent) -> const Isometry3d& {
    return parent < 0 ? base.X_WB : a.links[parent].X_WL;
  };
  for (int i = 0; i < n; ++i) {
    const ArticulationLink& l = a.links[i];
    const Isometry3d& X_WP = frame(l.parent);
    const Matrix3d R_LP = l.X_WL.linear().transpose() * X_WP.linear();
    const Vector3d p_P = X_WP.linear().transpose() * (l.X_WL.translation() - X_WP.translation());
    mb.setupRevolute(i, l.mass, ToBt(l.inertia_L), l.parent, ToBtQuaternion(R_LP), ToBt(l.axis_L),
                     ToBt(p_P), btVector3(0, 0, 0), true);
  }
  mb.finalizeMultiDof();
  mb.setBaseWorldTransform(ToBt(base.X_WB));
  mb.setLinearDamping(0);
  mb.setAngularDamping(0);
  mb.setCanSleep(false);
  mb.setHasSelfCollision(false);
  mb.setUseGyroTerm(true);
  m.world.addMultiBody(&mb, base.group, base.mask);
  mb.forwardKinematics(m.scratch_q, m.scratch_v);
  // bodies: the base, then the links, each with a collider; a link without shapes gets one that
  // collides with nothing (Bullet solves a joint motor only in the island of a collider)
  const int first = static_cast<int>(m.bodies.size());
  for (int i = -1; i < n; ++i) {
    const std::vector<BodyShape>& shapes = i < 0 ? base.shapes : a.links[i].shapes;
    Impl::Body b;
    b.multibody = &mb;
    b.link = i;
    b.mass = i < 0 ? base.mass : a.links[i].mass;
    {
      if (shapes.empty()) b.shape = std::make_unique<btSphereShape>(1e-4);
      else b.shape = Compound(shapes, b.children);
      b.collider = std::make_unique<btMultiBodyLinkCollider>(&mb, i);
      b.collider->setCollisionShape(b.shape.get());
      b.collider->setWorldTransform(Impl::PartPose(b));
      b.collider->setFriction(base.friction);
      b.collider->setRestitution(0);
      b.collider->setRollingFriction(0);
      b.collider->setSpinningFriction(base.spinning_friction);
      b.collider->setActivationState(DISABLE_DEACTIVATION);
      b.collider->setUserIndex(static_cast<int>(m.bodies.size()));
      m.world.addCollisionObject(b.collider.get(), base.group, shapes.empty() ? 0 : base.mask);
      if (i < 0) mb.setBaseCollider(b.collider.get());
      else mb.getLink(i).m_collider = b.collider.get();
    }
    m.bodies.push_back(std::move(b));
  }
  for (int i = 0; i < n; ++i) {
    if (!a.links[i].drive) continue;
    Impl::Motor motor;
    motor.drive = *a.links[i].drive;
    motor.motor = std::make_unique<btMultiBodyJointMotor>(&mb, i, 0.0, 0.0);
    m.world.addMultiBodyConstraint(motor.motor.get());
    art.motors.push_back(std::move(motor));
  }
  m.articulations.push_back(std::move(art));
  return first;
}

void DynamicsWorld::SetBodyAcceleration(int index, const Vector3d& a_W) {
  impl_->at(index, "accelerated body");
  if (!a_W.allFinite()) throw InputError("body acceleration should be finite (was not)");
  Impl::Body& b = impl_->bodies[index];
  if (b.multibody) b.accel_W = a_W;
  else b.body->setGravity(ToBt(a_W));
}

void DynamicsWorld::SetBodyTorque(int index, const Vector3d& tau_W) {
  impl_->at(index, "body given a torque");
  if (!tau_W.allFinite()) throw InputError("body torque should be finite (was not)");
  impl_->bodies[index].torque_W = tau_W;
}

void DynamicsWorld::SetDriveTimeConstants(double t_s) {
  if (!(std::isfinite(t_s) && t_s > 0)) {
    std::ostringstream s;
    s << "joint drive time constant should be a positive number of s (was " << t_s << ")";
    throw InputError(s.str());
  }
  for (Impl::Articulation& a : impl_->articulations)
    for (Impl::Motor& m : a.motors) m.drive.time_constant_s = t_s;
  for (Impl::Joint& j : impl_->joints)
    for (auto& d : j.drives)
      if (d) d->time_constant_s = t_s;
}

void DynamicsWorld::SetJointDriveFeedforward(int joint, int axis, double feedforward) {
  if (joint < 0 || joint >= static_cast<int>(impl_->joints.size()) || axis < 0 || axis > 5 ||
      !impl_->joints[joint].drives[axis]) {
    std::ostringstream s;
    s << "joint drive feed-forward should name a driven axis 0..5 of a joint in 0.."
      << static_cast<int>(impl_->joints.size()) - 1 << " (was joint " << joint << ", axis " << axis
      << ")";
    throw InputError(s.str());
  }
  if (!std::isfinite(feedforward)) {
    std::ostringstream s;
    s << "joint drive feed-forward should be a finite number (was " << feedforward << ")";
    throw InputError(s.str());
  }
  impl_->joints[joint].drives[axis]->feedforward = feedforward;
}

double DynamicsWorld::BodyMass(int index) const { return impl_->at(index, "body").mass; }

void DynamicsWorld::Step() {
  const double dt = impl_->params.timestep_s;
  for (Impl::Body& b : impl_->bodies) {
    if (!b.multibody) {
      if (!b.torque_W.isZero()) b.body->applyTorque(ToBt(b.torque_W));
      continue;
    }
    // articulation parts: the acceleration field and torque as external loads of this step
    if (b.link < 0) {
      b.multibody->addBaseForce(ToBt(b.mass * b.accel_W));
      b.multibody->addBaseTorque(ToBt(b.torque_W));
    } else {
      b.multibody->addLinkForce(b.link, ToBt(b.mass * b.accel_W));
      b.multibody->addLinkTorque(b.link, ToBt(b.torque_W));
    }
  }
  // articulation drives: the torque through the joint motor (at most |tau| this step)
  for (Impl::Articulation& a : impl_->articulations) {
    for (Impl::Motor& m : a.motors) {
      const int link = m.motor->getLinkA();
      const DriveCommand c = Command(m.drive, a.multibody->getJointPos(link));
      m.motor->setVelocityTarget(c.velocity, 1);
      m.motor->setMaxAppliedImpulse(std::abs(c.torque) * dt);
    }
  }
  // joint drives: the torque of each driven axis, applied through Bullet's motor
  for (Impl::Joint& j : impl_->joints) {
    bool any = false;
    for (const auto& d : j.drives) any = any || d.has_value();
    if (!any) continue;
    j.constraint->calculateTransforms();
    for (int k = 0; k < 6; ++k) {
      if (!j.drives[k]) continue;
      // Bullet's angle is the parent's turn relative to the child (negated here, so that
      // positive is the child's turn about +x, +y, +z of J), its offset the child's move
      // along them; its motor velocity is the parent's relative to the child on every axis
      const double position =
          k < 3 ? j.constraint->getRelativePivotPosition(k) : -j.constraint->getAngle(k - 3);
      const DriveCommand c = Command(*j.drives[k], position);
      j.constraint->setTargetVelocity(k, -c.velocity);
      j.constraint->setMaxMotorForce(k, std::abs(c.torque));
    }
  }
  impl_->world.stepSimulation(dt, 0, dt);
  // the links' cached poses, read by BodyPose
  for (Impl::Articulation& a : impl_->articulations)
    a.multibody->forwardKinematics(impl_->scratch_q, impl_->scratch_v);
  impl_->time += dt;
}

Isometry3d DynamicsWorld::BodyPose(int index) const {
  const Impl::Body& b = impl_->at(index, "body");
  return ToEigen(b.multibody ? Impl::PartPose(b) : b.body->getCenterOfMassTransform());
}

Vector3d DynamicsWorld::BodyVelocity(int index) const {
  const Impl::Body& b = impl_->at(index, "body");
  if (!b.multibody) return ToEigen(b.body->getLinearVelocity());
  if (b.link < 0) return ToEigen(b.multibody->getBaseVel());
  throw InputError("body velocity is known for rigid bodies and articulation bases (was a link)");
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

double DynamicsWorld::LinkJointAngle(int index) const {
  const Impl::Body& b = impl_->at(index, "articulation link");
  if (!b.multibody || b.link < 0)
    throw InputError("joint angle should be asked of an articulation link (was another body)");
  return b.multibody->getJointPos(b.link);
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
  if (b.hull) {
    const Vector3d p_B = ToEigen(b.body->getCenterOfMassTransform().inverse() * ToBt(p_W));
    double d = -std::numeric_limits<double>::infinity();
    for (const HullPlane& pl : b.hull->planes) d = std::max(d, pl.n.dot(p_B) - pl.offset);
    return d;
  }
  throw InputError("surface distance should be asked of a static mesh or a hull body (was "
                   "neither)");
}

int DynamicsWorld::num_bodies() const { return static_cast<int>(impl_->bodies.size()); }

double DynamicsWorld::time_s() const { return impl_->time; }

}  // namespace graspsim::sim
