#include "planner/shake/shake.h"

#include <btBulletDynamicsCommon.h>
#include <BulletDynamics/ConstraintSolver/btGeneric6DofSpring2Constraint.h>
#include <LinearMath/btConvexHullComputer.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <memory>
#include <numbers>
#include <sstream>
#include <variant>

#include "hand/kinematics.h"
#include "sim/error.h"
#include "sim/mass_properties.h"
#include "sim/mesh_geometry.h"

namespace graspsim::planner {
namespace {

using Eigen::Isometry3d;
using Eigen::Matrix3d;
using Eigen::Vector3d;

// Collision groups: hand bodies touch only the part.
constexpr int kPartGroup = 1;
constexpr int kHandGroup = 2;
// Collision margin of the part's hull (m); the hull is shrunk by it first.
constexpr double kPartMargin = 0.0005;

btVector3 Bt(const Vector3d& v) { return btVector3(v.x(), v.y(), v.z()); }
Vector3d Eig(const btVector3& v) { return Vector3d(v.x(), v.y(), v.z()); }

btTransform Bt(const Isometry3d& X) {
  const Matrix3d& R = X.linear();
  btMatrix3x3 m(R(0, 0), R(0, 1), R(0, 2), R(1, 0), R(1, 1), R(1, 2), R(2, 0), R(2, 1), R(2, 2));
  return btTransform(m, Bt(Vector3d(X.translation())));
}

Isometry3d Eig(const btTransform& t) {
  Isometry3d X = Isometry3d::Identity();
  const btMatrix3x3& m = t.getBasis();
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) X.linear()(r, c) = m[r][c];
  X.translation() = Eig(t.getOrigin());
  return X;
}

bool Finite(const Vector3d& v) { return v.allFinite(); }

void CheckPositive(double v, const char* name) {
  if (!(std::isfinite(v) && v > 0)) {
    std::ostringstream s;
    s << "shake parameter " << name << " should be a positive number (was " << v << ")";
    throw InputError(s.str());
  }
}

void CheckNonNegative(double v, const char* name) {
  if (!(std::isfinite(v) && v >= 0)) {
    std::ostringstream s;
    s << "shake parameter " << name << " should be a number >= 0 (was " << v << ")";
    throw InputError(s.str());
  }
}

void CheckParams(const ShakeParams& p) {
  CheckPositive(p.duration_s, "duration_s");
  CheckNonNegative(p.oscillation_s, "oscillation_s");
  CheckNonNegative(p.gravity, "gravity");
  CheckNonNegative(p.amplitude, "amplitude");
  CheckPositive(p.frequency_hz, "frequency_hz");
  CheckPositive(p.slip_m, "slip_m");
  CheckPositive(p.slip_angle_rad, "slip_angle_rad");
  CheckNonNegative(p.max_finger_force_n, "max_finger_force_n");
  CheckNonNegative(p.mu, "mu");
  CheckPositive(p.timestep_s, "timestep_s");
  CheckNonNegative(p.settle_s, "settle_s");
  CheckNonNegative(p.ramp_s, "ramp_s");
  CheckPositive(p.squeeze_depth_m, "squeeze_depth_m");
  CheckPositive(p.link_density, "link_density");
  if (p.duration_s / p.timestep_s > 1e7 || p.oscillation_s / p.timestep_s > 1e7)
    throw InputError("shake: more than 10^7 time steps per phase (timestep_s too small)");
}

double ShapeVolume(const sim::ConvexShape& shape) {
  constexpr double pi = std::numbers::pi;
  if (const auto* c = std::get_if<sim::Capsule>(&shape)) {
    const double r = c->radius();
    return pi * r * r * 2 * c->half_length() + 4.0 / 3.0 * pi * r * r * r;
  }
  const auto& s = std::get<sim::Rss>(shape);
  const double r = s.radius(), hx = s.half_x(), hy = s.half_y();
  return 4 * hx * hy * 2 * r + (4 * hx + 4 * hy) * pi * r * r / 2 + 4.0 / 3.0 * pi * r * r * r;
}

// One Bullet world with its bodies; everything freed in reverse order of creation.
struct World {
  btDefaultCollisionConfiguration config;
  btCollisionDispatcher dispatcher{&config};
  btDbvtBroadphase broadphase;
  btSequentialImpulseConstraintSolver solver;
  btDiscreteDynamicsWorld world{&dispatcher, &broadphase, &solver, &config};
  std::vector<std::unique_ptr<btCollisionShape>> shapes;
  std::vector<std::unique_ptr<btRigidBody>> bodies;
  std::vector<std::unique_ptr<btTypedConstraint>> constraints;

  World() {
    btContactSolverInfo& info = world.getSolverInfo();
    info.m_numIterations = 60;
    info.m_splitImpulse = 1;
    // two friction directions per contact, cached between steps: with one, a squeezed part
    // creeps tangentially at centimetres per second although the friction cone holds it
    info.m_solverMode |= SOLVER_USE_2_FRICTION_DIRECTIONS | SOLVER_ENABLE_FRICTION_DIRECTION_CACHING;
  }
  ~World() {
    for (auto& c : constraints) world.removeConstraint(c.get());
    for (auto& b : bodies) world.removeRigidBody(b.get());
  }

  btRigidBody* AddBody(btCollisionShape* shape, double mass, const Vector3d& inertia,
                       const btTransform& X, int group, int mask) {
    btRigidBody::btRigidBodyConstructionInfo ci(mass, nullptr, shape, Bt(inertia));
    ci.m_startWorldTransform = X;
    ci.m_restitution = 0;
    ci.m_friction = 1;
    ci.m_rollingFriction = 0;
    ci.m_linearDamping = 0;
    ci.m_angularDamping = 0;
    bodies.push_back(std::make_unique<btRigidBody>(ci));
    btRigidBody* body = bodies.back().get();
    body->setActivationState(DISABLE_DEACTIVATION);
    world.addRigidBody(body, group, mask);
    return body;
  }
};

// The link's shapes as one compound in the link frame; null for a link without shapes.
btCompoundShape* LinkShape(World& w, const hand::Link& link) {
  if (link.shapes.empty()) return nullptr;
  auto compound = std::make_unique<btCompoundShape>();
  for (const hand::LinkShape& ls : link.shapes) {
    std::unique_ptr<btConvexShape> child;
    if (const auto* c = std::get_if<sim::Capsule>(&ls.shape)) {
      // btCapsuleShapeZ's margin is its radius: its core is exactly the segment
      child = std::make_unique<btCapsuleShapeZ>(c->radius(), 2 * c->half_length());
    } else {
      const auto& s = std::get<sim::Rss>(ls.shape);
      const double r = s.radius();
      btVector3 centres[4] = {{s.half_x(), s.half_y(), 0}, {-s.half_x(), s.half_y(), 0},
                              {-s.half_x(), -s.half_y(), 0}, {s.half_x(), -s.half_y(), 0}};
      btScalar radii[4] = {r, r, r, r};
      auto multi = std::make_unique<btMultiSphereShape>(centres, radii, 4);
      multi->setMargin(r);  // margin = radius: the core is the rectangle itself
      child = std::move(multi);
    }
    compound->addChildShape(Bt(ls.X_LS), child.get());
    w.shapes.push_back(std::move(child));
  }
  btCompoundShape* out = compound.get();
  w.shapes.push_back(std::move(compound));
  return out;
}

// The part as prepared once per test: hull points in the principal body frame B.
struct PreparedPart {
  std::vector<double> hull_B;  // x, y, z per point
  Isometry3d X_WB = Isometry3d::Identity();
  Vector3d principal_inertia = Vector3d::Zero();
  double mass = 0;
};

PreparedPart PreparePart(const ShakePart& part) {
  if (part.mesh.empty()) throw InputError("shake: the part mesh has no triangles");
  if (!(std::isfinite(part.mass) && part.mass > 0)) {
    std::ostringstream s;
    s << "shake: part mass should be a positive number of kg (was " << part.mass << ")";
    throw InputError(s.str());
  }
  if (!Finite(part.p_WCm)) throw InputError("shake: part centre of mass is not finite");
  for (const Vector3d& v : part.mesh.vertices)
    if (!Finite(v)) throw InputError("shake: part mesh has a non-finite vertex");

  Matrix3d I_W;
  if (part.I_Cm_W) {
    I_W = *part.I_Cm_W;
    if (!I_W.allFinite()) throw InputError("shake: part inertia is not finite");
  } else {
    const sim::MassProperties mp = sim::ComputeMassProperties(part.mesh, true);
    if (mp.solid && mp.signed_volume > 0) {
      // inertia about the solid's own centre of mass, moved to the given one (parallel axis)
      const Vector3d d = part.p_WCm - mp.center_of_mass;
      const double m = part.mass;
      I_W = mp.inertia_unit_density * (m / mp.signed_volume) +
            m * (d.squaredNorm() * Matrix3d::Identity() - d * d.transpose());
    } else {
      const Vector3d e = mp.bounds.max - mp.bounds.min;
      I_W = Matrix3d::Zero();
      I_W(0, 0) = part.mass / 12 * (e.y() * e.y() + e.z() * e.z());
      I_W(1, 1) = part.mass / 12 * (e.x() * e.x() + e.z() * e.z());
      I_W(2, 2) = part.mass / 12 * (e.x() * e.x() + e.y() * e.y());
    }
  }
  Eigen::SelfAdjointEigenSolver<Matrix3d> eig(0.5 * (I_W + I_W.transpose()));
  Matrix3d R = eig.eigenvectors();
  if (R.determinant() < 0) R.col(2) = -R.col(2);
  PreparedPart out;
  out.mass = part.mass;
  // a flat or degenerate part still gets a usable (tiny) inertia
  const double floor = 1e-9 * std::max(1e-12, eig.eigenvalues().cwiseAbs().maxCoeff());
  out.principal_inertia = eig.eigenvalues().cwiseMax(floor);
  out.X_WB.linear() = R;
  out.X_WB.translation() = part.p_WCm;

  std::vector<double> coords;
  coords.reserve(3 * part.mesh.vertices.size());
  for (const Vector3d& v : part.mesh.vertices) {
    const Vector3d b = R.transpose() * (v - part.p_WCm);
    coords.insert(coords.end(), {b.x(), b.y(), b.z()});
  }
  // the hull shrunk by the collision margin, so that hull + margin is the mesh's own hull
  btConvexHullComputer hull;
  hull.compute(coords.data(), 3 * sizeof(double), static_cast<int>(part.mesh.vertices.size()),
               kPartMargin, 0.25);
  if (hull.vertices.size() < 4) throw InputError("shake: the part mesh is flat (its convex hull has no volume)");
  for (int i = 0; i < hull.vertices.size(); ++i)
    out.hull_B.insert(out.hull_B.end(),
                      {hull.vertices[i].x(), hull.vertices[i].y(), hull.vertices[i].z()});
  return out;
}

double RotationAngle(const Matrix3d& R) {
  return Eigen::AngleAxisd(R).angle();
}

// Squeeze share of each contact link, in [0, 1] with the largest 1: the non-negative weights
// w (sum fixed) that minimise the net squeeze wrench |sum_i w_i [u_i; (p_i - c) x u_i / r]|,
// by projected gradient descent on the simplex. Equal pushes would not balance a thumb against
// four fingers: the part would be shoved across the palm before any gravity acts on it.
std::vector<double> BalancedSqueeze(const std::vector<Vector3d>& u, const std::vector<Vector3d>& p,
                                    const Vector3d& c) {
  const int n = static_cast<int>(u.size());
  if (n == 0) return {};
  double r = 1e-3;
  for (const Vector3d& pi : p) r = std::max(r, (pi - c).norm());
  Eigen::MatrixXd A(6, n);
  for (int i = 0; i < n; ++i) {
    A.col(i).head<3>() = u[i];
    A.col(i).tail<3>() = (p[i] - c).cross(u[i]) / r;
  }
  const Eigen::MatrixXd H = A.transpose() * A;
  const double L = std::max(1e-12, H.eigenvalues().real().maxCoeff());
  Eigen::VectorXd w = Eigen::VectorXd::Ones(n);
  for (int it = 0; it < 2000; ++it) {
    Eigen::VectorXd v = w - H * w / L;
    // Euclidean projection onto {w >= 0, sum w = n}
    std::vector<double> sorted(v.data(), v.data() + n);
    std::sort(sorted.begin(), sorted.end(), std::greater<>());
    double cum = 0, theta = 0;
    for (int j = 0; j < n; ++j) {
      cum += sorted[j];
      const double t = (cum - n) / (j + 1);
      if (sorted[j] - t > 0) theta = t;
    }
    w = (v.array() - theta).cwiseMax(0.0);
  }
  const double top = w.maxCoeff();
  std::vector<double> out(n);
  for (int i = 0; i < n; ++i) out[i] = top > 0 ? w[i] / top : 1.0;
  return out;
}

}  // namespace

ShakePart ShakePartFromMesh(const sim::TriangleMesh& mesh_P, const Isometry3d& X_WP,
                            std::optional<double> mass, std::optional<Vector3d> p_PCm,
                            double part_density) {
  ShakePart part;
  part.mesh.triangles = mesh_P.triangles;
  part.mesh.vertices.reserve(mesh_P.vertices.size());
  for (const Vector3d& v : mesh_P.vertices) part.mesh.vertices.push_back(X_WP * v);
  const sim::MassProperties mp = sim::ComputeMassProperties(mesh_P, true);
  const bool solid = mp.solid && mp.signed_volume > 0;
  if (mass) {
    part.mass = *mass;
  } else {
    CheckPositive(part_density, "part_density");
    if (!solid)
      throw InputError("shake: the part mesh is not closed, so its mass cannot be computed: "
                       "give part.mass in the scene");
    part.mass = part_density * mp.signed_volume;
  }
  part.p_WCm = X_WP * (p_PCm ? *p_PCm : mp.center_of_mass);
  if (solid && !p_PCm) {
    const Matrix3d R = X_WP.linear();
    part.I_Cm_W = R * mp.inertia_unit_density * (part.mass / mp.signed_volume) * R.transpose();
  }
  return part;
}

ShakeReport ShakeTestReport(const hand::HandModel& hand, const GraspResult& grasp,
                            const ShakePart& part, const ShakeParams& params) {
  CheckParams(params);
  if (grasp.joints.size() != hand.num_dofs()) {
    std::ostringstream s;
    s << "shake: grasp " << grasp.id << " has " << grasp.joints.size() << " joint values, but hand '"
      << hand.name() << "' has " << hand.num_dofs() << " DOFs";
    throw InputError(s.str());
  }
  if (!grasp.joints.allFinite() || !Finite(grasp.p_WH) || !grasp.q_WH.coeffs().allFinite() ||
      grasp.q_WH.norm() < 1e-9) {
    std::ostringstream s;
    s << "shake: grasp " << grasp.id << " has a non-finite palm pose or joint value";
    throw InputError(s.str());
  }
  // push direction of each contact link: the mean inward normal of its contacts
  std::map<int, Vector3d> push, point;
  std::map<int, int> count;
  for (std::size_t i = 0; i < grasp.contacts.size(); ++i) {
    const Contact& c = grasp.contacts[i];
    const int link = hand.FindLink(c.link);
    if (link < 0) {
      std::ostringstream s;
      s << "shake: grasp " << grasp.id << " contacts[" << i << "].link: expected a link of hand '"
        << hand.name() << "' (was '" << c.link << "')";
      throw InputError(s.str());
    }
    if (!Finite(c.n_W) || !Finite(c.p_W) || c.n_W.norm() < 1e-9) {
      std::ostringstream s;
      s << "shake: grasp " << grasp.id << " contacts[" << i << "]: non-finite point or zero normal";
      throw InputError(s.str());
    }
    push.try_emplace(link, Vector3d::Zero()).first->second += c.n_W.normalized();
    point.try_emplace(link, Vector3d::Zero()).first->second += c.p_W;
    ++count[link];
  }
  std::vector<int> pushing;
  std::vector<Vector3d> dirs, points;
  for (const auto& [link, n] : push) {
    if (n.norm() < 1e-9) continue;  // normals that cancel: the link is held fixed
    pushing.push_back(link);
    dirs.push_back(n.normalized());
    points.push_back(point[link] / count[link]);
  }
  const std::vector<double> share_list = BalancedSqueeze(dirs, points, part.p_WCm);
  std::map<int, double> share;
  for (std::size_t i = 0; i < pushing.size(); ++i) share[pushing[i]] = share_list[i];
  const PreparedPart prepared = PreparePart(part);

  const Isometry3d X_WH = grasp.X_WH();
  const std::vector<Isometry3d> X_WL = hand::LinkPoses(hand, X_WH, grasp.joints);
  const double dt = params.timestep_s;
  const double k = params.max_finger_force_n / params.squeeze_depth_m;  // spring stiffness
  // The drive's spring is explicit in Bullet: keep omega * dt <= 0.5 with the link's mass.
  const double min_link_mass = 4 * k * dt * dt;

  // The phases: six palm axes, then the oscillation.
  std::vector<ShakePhase> phases;
  const char* names[6] = {"+x", "-x", "+y", "-y", "+z", "-z"};
  for (int i = 0; i < 6; ++i) {
    ShakePhase ph;
    ph.name = names[i];
    ph.gravity_dir_W = X_WH.linear().col(i / 2) * (i % 2 == 0 ? 1.0 : -1.0);
    phases.push_back(ph);
  }
  if (params.oscillation_s > 0) {
    ShakePhase ph;
    ph.name = "oscillate";
    ph.gravity_dir_W = -Vector3d::UnitZ();
    phases.push_back(ph);
  }

  ShakeReport report;
  double timeline = 0;
  const double limit_m = params.slip_m, limit_rad = params.slip_angle_rad;
  for (ShakePhase& ph : phases) {
    ph.start_s = timeline;
    const bool oscillate = ph.name == "oscillate";
    const double hold = oscillate ? params.oscillation_s : params.duration_s;
    const long settle_steps = std::lround(params.settle_s / dt);
    const long steps = settle_steps + std::max(1L, std::lround(hold / dt));

    World w;
    w.world.setGravity(btVector3(0, 0, 0));
    // hand bodies
    for (int li = 0; li < hand.num_links(); ++li) {
      btCompoundShape* shape = LinkShape(w, hand.links()[li]);
      if (!shape) continue;
      const auto it = share.find(li);
      if (it == share.end()) {
        // fixed: the palm, links without contact, and links whose contact normals cancel
        w.AddBody(shape, 0, Vector3d::Zero(), Bt(X_WL[li]), kHandGroup, kPartGroup);
        continue;
      }
      double volume = 0;
      for (const hand::LinkShape& ls : hand.links()[li].shapes) volume += ShapeVolume(ls.shape);
      const double mass = std::max(params.link_density * volume, min_link_mass);
      btVector3 inertia;
      shape->calculateLocalInertia(mass, inertia);
      btRigidBody* body =
          w.AddBody(shape, mass, Eig(inertia), Bt(X_WL[li]), kHandGroup, kPartGroup);
      body->setFlags(body->getFlags() | BT_DISABLE_WORLD_GRAVITY);  // gravity-compensated drive
      body->setGravity(btVector3(0, 0, 0));
      // constraint frame F at the link origin, x along the push direction
      const Vector3d u = push.at(li).normalized();
      Vector3d a = u.cross(Vector3d::UnitX());
      if (a.norm() < 0.1) a = u.cross(Vector3d::UnitY());
      Matrix3d R_WF;
      R_WF.col(0) = u;
      R_WF.col(1) = a.normalized();
      R_WF.col(2) = u.cross(R_WF.col(1));
      Isometry3d X_WF = Isometry3d::Identity();
      X_WF.linear() = R_WF;
      X_WF.translation() = X_WL[li].translation();
      const btTransform frame_in_link = Bt(X_WL[li].inverse() * X_WF);
      auto c = std::make_unique<btGeneric6DofSpring2Constraint>(*body, frame_in_link);
      const double d = params.squeeze_depth_m;
      c->setLimit(0, -3 * d, 2 * d);  // yields up to 3 d (then stops), advances up to 2 d
      for (int axis = 1; axis < 6; ++axis) c->setLimit(axis, 0, 0);
      c->enableSpring(0, true);
      c->setStiffness(0, k, false);
      c->setDamping(0, 2 * std::sqrt(k * mass), true);
      c->setEquilibriumPoint(0, it->second * d);  // presses with share * F
      w.world.addConstraint(c.get(), true);
      w.constraints.push_back(std::move(c));
    }
    // the part
    auto hull = std::make_unique<btConvexHullShape>(
        prepared.hull_B.data(), static_cast<int>(prepared.hull_B.size() / 3), 3 * sizeof(double));
    hull->setMargin(kPartMargin);
    btRigidBody* body = w.AddBody(hull.get(), prepared.mass, prepared.principal_inertia,
                                  Bt(prepared.X_WB), kPartGroup, kHandGroup | kPartGroup);
    body->setFriction(params.mu);  // combined friction = product with the hand's 1
    w.shapes.push_back(std::move(hull));

    for (long s = 1; s <= steps; ++s) {
      const double t_hold = (s - settle_steps) * dt;  // time since gravity began
      Vector3d g = Vector3d::Zero();
      if (s > settle_steps) {
        const double ramp = params.ramp_s > 0 ? std::min(1.0, t_hold / params.ramp_s) : 1.0;
        g = params.gravity * ph.gravity_dir_W;
        if (oscillate) {
          // the shake: amplitude along palm x, y, z in turn, a third of the phase each
          const int axis = std::min(2, static_cast<int>(3 * t_hold / hold));
          g += params.amplitude *
               std::sin(2 * std::numbers::pi * params.frequency_hz * t_hold) *
               Vector3d(X_WH.linear().col(axis));
        }
        g *= ramp;
      }
      body->setGravity(Bt(g));
      w.world.stepSimulation(dt, 0, dt);
      const Isometry3d X = Eig(body->getCenterOfMassTransform());
      const double slip = (X.translation() - prepared.X_WB.translation()).norm();
      const double angle = RotationAngle(prepared.X_WB.linear().transpose() * X.linear());
      const bool finite = std::isfinite(slip) && std::isfinite(angle);
      ph.slip_m = std::max(ph.slip_m, finite ? slip : INFINITY);
      ph.slip_angle_rad = std::max(ph.slip_angle_rad, finite ? angle : INFINITY);
      if (!finite || slip > limit_m || angle > limit_rad) {
        ph.fell_at_s = timeline + s * dt;
        break;
      }
    }
    timeline += steps * dt;
    report.outcome.slip_m = std::max(report.outcome.slip_m, ph.slip_m);
    report.outcome.slip_angle_rad = std::max(report.outcome.slip_angle_rad, ph.slip_angle_rad);
    if (ph.fell_at_s && !report.outcome.time_to_fall_s) report.outcome.time_to_fall_s = ph.fell_at_s;
  }
  report.outcome.passed = !report.outcome.time_to_fall_s;
  report.phases = std::move(phases);
  return report;
}

ShakeOutcome ShakeTest(const hand::HandModel& hand, const GraspResult& grasp,
                       const ShakePart& part, const ShakeParams& params) {
  return ShakeTestReport(hand, grasp, part, params).outcome;
}

}  // namespace graspsim::planner
