#include "planner/shake/shake.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <functional>
#include <iomanip>
#include <map>
#include <numbers>
#include <optional>
#include <sstream>
#include <cstdio>
#include <cstdlib>

#include "hand/kinematics.h"
#include "planner/shake/shake_rig.h"
#include "sim/dynamics_world.h"
#include "sim/error.h"
#include "sim/mass_properties.h"
#include "sim/parallel.h"

namespace graspsim::planner {
namespace {

using Eigen::Isometry3d;
using Eigen::Matrix3d;
using Eigen::Vector3d;
using shake_internal::ContactLink;
using shake_internal::PreparedGrasp;
using shake_internal::PreparedHand;
using shake_internal::PreparedPart;
using shake_internal::Rig;

// A contact link touches the part when a manifold point of theirs is closer than this (m).
constexpr double kTouching = 0.5e-3;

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
  CheckPositive(p.settle_drive_time_s, "settle_drive_time_s");
  CheckNonNegative(p.ramp_s, "ramp_s");
  CheckPositive(p.squeeze_depth_m, "squeeze_depth_m");
  CheckPositive(p.link_density, "link_density");
  CheckPositive(p.grip_safety, "grip_safety");
  CheckNonNegative(p.min_grip_force_n, "min_grip_force_n");
  CheckPositive(p.reflex_slip_m, "reflex_slip_m");
  CheckPositive(p.reflex_slip_rad, "reflex_slip_rad");
  CheckNonNegative(p.reflex_latency_s, "reflex_latency_s");
  CheckNonNegative(p.reflex_rise_s, "reflex_rise_s");
  CheckNonNegative(p.mcp_torque_nm, "mcp_torque_nm");
  CheckNonNegative(p.pip_torque_nm, "pip_torque_nm");
  CheckNonNegative(p.dip_torque_nm, "dip_torque_nm");
  CheckNonNegative(p.other_torque_nm, "other_torque_nm");
  CheckNonNegative(p.contact_patch_radius_m, "contact_patch_radius_m");
  CheckNonNegative(p.record_period_s, "record_period_s");
  CheckNonNegative(p.strip_after_fall_s, "strip_after_fall_s");
  if (!(p.bone_mass_fraction > 0 && p.bone_mass_fraction <= 0.1)) {
    std::ostringstream s;
    s << "shake parameter bone_mass_fraction should be in (0, 0.1] (was "
      << p.bone_mass_fraction << ")";
    throw InputError(s.str());
  }
  if (p.solver_iterations < 1 || p.solver_iterations > 1000) {
    std::ostringstream s;
    s << "shake parameter solver_iterations should be in 1..1000 (was " << p.solver_iterations
      << ")";
    throw InputError(s.str());
  }
  if (p.duration_s / p.timestep_s > 1e7 || p.oscillation_s / p.timestep_s > 1e7)
    throw InputError("shake: more than 10^7 time steps per phase (timestep_s too small)");
}

PreparedPart PreparePart(const ShakePart& part, ShakeMode mode) {
  if (part.mesh.empty()) throw InputError("shake: the part mesh has no triangles");
  if (!(std::isfinite(part.mass) && part.mass > 0)) {
    std::ostringstream s;
    s << "shake: part mass should be a positive number of kg (was " << part.mass << ")";
    throw InputError(s.str());
  }
  if (!part.p_WCm.allFinite()) throw InputError("shake: part centre of mass is not finite");
  for (const Vector3d& v : part.mesh.vertices)
    if (!v.allFinite()) throw InputError("shake: part mesh has a non-finite vertex");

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
  if (mode != ShakeMode::kConvexHull) {
    out.mesh_W = sim::CollisionMesh::Build(part.mesh);
  } else {
    // the hull once per part: every phase's world shares it
    std::vector<Vector3d> points_B;
    points_B.reserve(part.mesh.vertices.size());
    for (const Vector3d& v : part.mesh.vertices) points_B.push_back(R.transpose() * (v - part.p_WCm));
    out.hull_B = sim::PrepareHull(points_B, shake_internal::kHullMargin);
  }
  return out;
}

// Squeeze force of each contact link (relative units): the forces f_i, each inside its friction
// cone at half the friction coefficient with a normal component (along the inward normal u_i)
// of at least 1, whose net wrench |sum_i [f_i; (p_i - c) x f_i / r]| is smallest, by projected
// gradient descent. Pushing along the normals alone cannot balance fingertips that all lie
// above a ball's equator; equal pushes would not balance a thumb against four fingers.
std::vector<Vector3d> BalancedSqueeze(const std::vector<Vector3d>& u, const std::vector<Vector3d>& p,
                                      const Vector3d& c, double mu) {
  const int n = static_cast<int>(u.size());
  if (n == 0) return {};
  double r = 1e-3;
  for (const Vector3d& pi : p) r = std::max(r, (pi - c).norm());
  Eigen::MatrixXd A(6, 3 * n);
  for (int i = 0; i < n; ++i) {
    A.block<3, 3>(0, 3 * i) = Matrix3d::Identity();
    const Vector3d d = (p[i] - c) / r;
    Matrix3d cross;
    cross << 0, -d.z(), d.y(), d.z(), 0, -d.x(), -d.y(), d.x(), 0;
    A.block<3, 3>(3, 3 * i) = cross;
  }
  const Eigen::MatrixXd H = A.transpose() * A;
  const double L = std::max(1e-12, H.eigenvalues().real().maxCoeff());
  const double mu_s = 0.5 * mu;
  Eigen::VectorXd f(3 * n);
  for (int i = 0; i < n; ++i) f.segment<3>(3 * i) = u[i];
  for (int it = 0; it < 3000; ++it) {
    f -= H * f / L;
    for (int i = 0; i < n; ++i) {
      // onto {x . u >= 1, |x_t| <= mu_s x . u}: the cone, then the cap x . u = 1
      Vector3d x = f.segment<3>(3 * i);
      double xn = x.dot(u[i]);
      Vector3d xt = x - xn * u[i];
      const double t = xt.norm();
      if (t > mu_s * xn) {
        if (mu_s * t <= -xn) {
          xn = 0;
          xt.setZero();
        } else {
          const double a = (xn + mu_s * t) / (1 + mu_s * mu_s);
          xn = a;
          xt *= mu_s * a / t;
        }
      }
      if (xn < 1) {
        const double tt = xt.norm();
        if (tt > mu_s) xt *= mu_s / tt;
        xn = 1;
      }
      f.segment<3>(3 * i) = xn * u[i] + xt;
    }
  }
  std::vector<Vector3d> out(n);
  for (int i = 0; i < n; ++i) out[i] = f.segment<3>(3 * i);
  return out;
}

// One hand's grasp as the shake reads it: its model, pose, joints and contacts, and how errors
// name it ("grasp 3", "grasp 3 second hand").
struct HandInput {
  const hand::HandModel* model;
  const Eigen::VectorXd& joints;
  const Vector3d& p_WH;
  const Eigen::Quaterniond& q_WH;
  Isometry3d X_WH;  // from p_WH and q_WH (the result's X_WH())
  const std::vector<Contact>& contacts;
  std::string name;
  std::string contacts_key;  // "contacts" or "pair.second.contacts"
};

// Checks one hand's grasp; its contact links with their push direction (the mean inward normal
// of their contacts) and mean point, forces not yet set. Appends the contact points.
PreparedHand PrepareHand(const HandInput& in, std::vector<Vector3d>& points_W, int& link_count) {
  const hand::HandModel& hand = *in.model;
  if (in.joints.size() != hand.num_dofs()) {
    std::ostringstream s;
    s << "shake: " << in.name << " has " << in.joints.size() << " joint values, but hand '"
      << hand.name() << "' has " << hand.num_dofs() << " DOFs";
    throw InputError(s.str());
  }
  if (!in.joints.allFinite() || !in.p_WH.allFinite() || !in.q_WH.coeffs().allFinite() ||
      in.q_WH.norm() < 1e-9) {
    std::ostringstream s;
    s << "shake: " << in.name << " has a non-finite palm pose or joint value";
    throw InputError(s.str());
  }
  std::map<int, Vector3d> push, point;
  std::map<int, int> count;
  for (std::size_t i = 0; i < in.contacts.size(); ++i) {
    const Contact& c = in.contacts[i];
    const int link = hand.FindLink(c.link);
    if (link < 0) {
      std::ostringstream s;
      s << "shake: " << in.name << " " << in.contacts_key << "[" << i
        << "].link: expected a link of hand '" << hand.name() << "' (was '" << c.link << "')";
      throw InputError(s.str());
    }
    if (!c.n_W.allFinite() || !c.p_W.allFinite() || c.n_W.norm() < 1e-9) {
      std::ostringstream s;
      s << "shake: " << in.name << " " << in.contacts_key << "[" << i
        << "]: non-finite point or zero normal";
      throw InputError(s.str());
    }
    push.try_emplace(link, Vector3d::Zero()).first->second += c.n_W.normalized();
    point.try_emplace(link, Vector3d::Zero()).first->second += c.p_W;
    ++count[link];
    points_W.push_back(c.p_W);
  }
  link_count += static_cast<int>(count.size());
  PreparedHand out;
  out.model = &hand;
  for (const auto& [link, n] : push) {
    if (n.norm() < 1e-9) continue;  // normals that cancel: the link only holds
    ContactLink c;
    c.link = link;
    c.u_W = n.normalized();
    c.p_W = point[link] / count[link];
    out.links.push_back(c);
  }
  out.X_WH = in.X_WH;
  out.X_WL = hand::LinkPoses(hand, out.X_WH, in.joints);
  return out;
}

// The hands of a grasp, checked, with the squeeze balanced over the contact links of all of
// them (both hands of a pair press against each other through the part).
PreparedGrasp PrepareGrasp(const ShakeHands& hands, const GraspResult& grasp,
                           const Vector3d& p_WCm, double mu) {
  const std::string name = "grasp " + std::to_string(grasp.id);
  if (grasp.pair && !hands.second)
    throw InputError("shake: " + name + " is a two-hand grasp: the test needs the second hand's "
                     "model too");
  if (!grasp.pair && hands.second)
    throw InputError("shake: " + name + " is a one-hand grasp, but two hands were given");
  PreparedGrasp out;
  if (!grasp.pair) {
    out.hands.push_back(PrepareHand({hands.first, grasp.joints, grasp.p_WH, grasp.q_WH,
                                     grasp.X_WH(), grasp.contacts, name, "contacts"},
                                    out.contact_points_W, out.contact_link_count));
  } else {
    const HandGrasp& a = grasp.pair->first;
    const HandGrasp& b = grasp.pair->second;
    out.hands.push_back(PrepareHand({hands.first, a.joints, a.p_WH, a.q_WH, a.X_WH(), a.contacts,
                                     name + " first hand", "pair.first.contacts"},
                                    out.contact_points_W, out.contact_link_count));
    out.hands.push_back(PrepareHand({hands.second, b.joints, b.p_WH, b.q_WH, b.X_WH(), b.contacts,
                                     name + " second hand", "pair.second.contacts"},
                                    out.contact_points_W, out.contact_link_count));
  }
  std::vector<Vector3d> dirs, points;
  for (const PreparedHand& h : out.hands)
    for (const ContactLink& c : h.links) {
      dirs.push_back(c.u_W);
      points.push_back(c.p_W);
    }
  const std::vector<Vector3d> forces = BalancedSqueeze(dirs, points, p_WCm, mu);
  double top = 0;
  for (std::size_t i = 0; i < dirs.size(); ++i) top = std::max(top, forces[i].dot(dirs[i]));
  std::size_t i = 0;
  for (PreparedHand& h : out.hands)
    for (ContactLink& c : h.links) {
      c.f_W = forces[i];
      c.share = forces[i].dot(dirs[i]) / top;
      ++i;
    }
  return out;
}

// The phases: six palm axes, then the oscillation.
std::vector<ShakePhase> MakePhases(const Isometry3d& X_WH, const ShakeParams& p) {
  std::vector<ShakePhase> phases;
  const char* names[6] = {"+x", "-x", "+y", "-y", "+z", "-z"};
  for (int i = 0; i < 6; ++i) {
    ShakePhase ph;
    ph.name = names[i];
    ph.gravity_dir_W = X_WH.linear().col(i / 2) * (i % 2 == 0 ? 1.0 : -1.0);
    phases.push_back(ph);
  }
  if (p.oscillation_s > 0) {
    ShakePhase ph;
    ph.name = "oscillate";
    ph.gravity_dir_W = -Vector3d::UnitZ();
    phases.push_back(ph);
  }
  return phases;
}

// Gravity plus shake at time t_hold since gravity began (world frame of the grasp).
Vector3d PhaseGravity(const ShakePhase& ph, const Isometry3d& X_WH, const ShakeParams& p,
                      double t_hold, double hold) {
  const double ramp = p.ramp_s > 0 ? std::min(1.0, t_hold / p.ramp_s) : 1.0;
  Vector3d g = p.gravity * ph.gravity_dir_W;
  if (ph.name == "oscillate") {
    // the shake: amplitude along palm x, y, z in turn, a third of the phase each
    const int axis = std::min(2, static_cast<int>(3 * t_hold / hold));
    g += p.amplitude * std::sin(2 * std::numbers::pi * p.frequency_hz * t_hold) *
         Vector3d(X_WH.linear().col(axis));
  }
  return ramp * g;
}

// Watches a gravity phase for rest. After the ramp the field is constant; a part whose pose
// relative to the palm changed by less than kRestShare of the slip limits over the last window
// (kRestWindow_s, wholly after the ramp), and that would stay within the limits moving at that
// rate for twice the rest of the phase, holds to the end of it: the phase can stop there.
constexpr double kRestWindow_s = 0.05;
constexpr double kRestShare = 1e-3;
class RestWatch {
 public:
  RestWatch(const ShakeParams& p, const ShakePhase& ph, long settle_steps, long steps)
      : p_(p),
        window_(std::max(1L, std::lround(kRestWindow_s / p.timestep_s))),
        first_(settle_steps + std::lround(p.ramp_s / p.timestep_s) + window_),
        steps_(steps),
        on_(p.stop_when_settled && ph.name != "oscillate") {}

  // Whether the phase can stop after step s, the mover at X, the slip and angle so far.
  bool AtRest(long s, const Eigen::Isometry3d& X, double slip, double angle) {
    if (!on_ || s + window_ > steps_) return false;
    if ((s - first_ + window_) % window_ != 0 || s < first_ - window_) return false;
    const Eigen::Isometry3d last = last_;
    last_ = X;
    if (s < first_) return false;
    const double moved = (X.translation() - last.translation()).norm();
    const double turned = Eigen::AngleAxisd(last.linear().transpose() * X.linear()).angle();
    const double windows_left = static_cast<double>(steps_ - s) / window_;
    return moved < kRestShare * p_.slip_m && turned < kRestShare * p_.slip_angle_rad &&
           slip + 2 * windows_left * moved < p_.slip_m &&
           angle + 2 * windows_left * turned < p_.slip_angle_rad;
  }

 private:
  const ShakeParams& p_;
  long window_, first_, steps_;
  bool on_;
  Eigen::Isometry3d last_ = Eigen::Isometry3d::Identity();
};

// The strip's moments of one phase (ShakeParams::record_strip): its start, its worst step (the
// fall when it fell), its last step, and the part strip_after_fall_s after a fall.
struct PhaseMoments {
  ShakeMoment start, worst, end;
  std::optional<ShakeMoment> after_fall;
};

// The strip's run-on after a fall stops once the part is this many times the slip limits away.
constexpr double kAfterFallLimits = 5;

// How near a slip and a turn come to the limits: the larger of each over its limit (> 1: fell).
double LimitRatio(double slip_m, double angle_rad, const ShakeParams& p) {
  return std::max(slip_m / p.slip_m, angle_rad / p.slip_angle_rad);
}

// Runs one phase in a fresh world from the grasped pose; fills the phase's results. When
// `offset` is given, it receives the largest distance of a planned contact from the part's
// collision surface (its squeeze goes to ph.squeeze_n); with p.record_period_s > 0 the part's
// motion relative to the palm is appended to `frames` (as phase `index`); with `moments`, the
// strip's moments of the phase (after the phase's results are fixed, a fall runs on unjudged
// for p.strip_after_fall_s).
void RunPhase(const PreparedGrasp& grasp, const PreparedPart& part,
              const ShakeParams& p, double timeline, ShakePhase& ph, double* offset,
              int index, std::vector<ShakeFrame>& frames,
              PhaseMoments* moments, shake_internal::GripCache* grip_cache) {
  // exact and links modes: the part stays on its exact mesh and the hand moves
  const bool exact = p.mode != ShakeMode::kConvexHull;
  const double dt = p.timestep_s;
  const double hold = ph.name == "oscillate" ? p.oscillation_s : p.duration_s;
  const long settle_steps = std::lround(p.settle_s / dt);
  const long steps = settle_steps + std::max(1L, std::lround(hold / dt));
  sim::DynamicsWorld w({dt, p.solver_iterations, p.reference_collision});
  // the trial's fields on the part, which the grip is set for (people grip for the load they
  // expect: the weight they feel, the shake they make)
  std::vector<Vector3d> fields;
  if (exact) {
    constexpr int kFieldSamples = 240;
    // links mode: the grip for the whole test (ShakeParams::task_grip)
    std::vector<ShakePhase> all{ph};
    if (p.mode == ShakeMode::kExactLinks && p.task_grip) all = MakePhases(grasp.X_WH(), p);
    for (const ShakePhase& q : all) {
      const double qhold = q.name == "oscillate" ? p.oscillation_s : p.duration_s;
      for (int k = 0; k <= kFieldSamples; ++k)
        fields.push_back(PhaseGravity(q, grasp.X_WH(), p, qhold * k / kFieldSamples, qhold));
    }
  }
  const Rig rig = p.mode == ShakeMode::kExactMesh ? shake_internal::BuildExactRig(w, grasp, part, p, fields)
                  : p.mode == ShakeMode::kExactLinks
                      ? shake_internal::BuildLinksRig(w, grasp, part, p, fields, grip_cache)
                      : shake_internal::BuildHullRig(w, grasp, part, p);
  if (offset) {
    *offset = 0;
    for (const Vector3d& c : grasp.contact_points_W)
      *offset = std::max(*offset, std::abs(w.SurfaceDistance(rig.part, c)));
  }
  ph.squeeze_n = rig.squeeze_n;
  ph.grip_needed_n = rig.grip_needed_n;
  // the moving body: the palm (exact mode; the part stays) or the part (hull mode)
  const int mover = exact ? rig.palm : rig.part;
  const Isometry3d X_WM0 = w.BodyPose(mover);
  const Matrix3d R_HW = grasp.X_WH().linear().transpose();
  const long record_every =
      p.record_period_s > 0 ? std::max(1L, std::lround(p.record_period_s / dt)) : 0;
  // the part's motion relative to the palm, the palm held at its grasped pose, the mover at X
  const auto part_motion = [&](const Isometry3d& X) {
    return exact ? Isometry3d(X_WM0 * X.inverse(Eigen::Isometry))
                 : Isometry3d(X * X_WM0.inverse(Eigen::Isometry));
  };
  const auto record = [&](double t, const Vector3d& g) {
    ShakeFrame f;
    f.t_s = t;
    f.phase = index;
    f.D_W = part_motion(w.BodyPose(mover));
    f.gravity_W = g;
    frames.push_back(f);
  };
  if (record_every) record(timeline, Vector3d::Zero());
  // after step s: the field it ran under, the mover's pose, the part's slip and turn
  struct Motion {
    Vector3d g, d_H;
    Isometry3d X;
    double slip, angle;
    bool finite;
  };
  // the fingers close the plan's gaps gently during the settle (ShakeParams::
  // settle_drive_time_s), and follow the part at their holding speed once gravity begins
  if (exact && settle_steps > 0) w.SetDriveTimeConstants(p.settle_drive_time_s);
  // the grip reflex (ShakeParams::grip_reflex): the part's offset and turn relative to the palm
  // when gravity began and after the last step, and when (time since gravity began) it slipped
  struct Reflex {
    bool on = false;
    Vector3d d0 = Vector3d::Zero(), d = Vector3d::Zero();
    double a0 = 0, a = 0, scale = 1;
    std::optional<double> at;
  } reflex;
  // (links mode only: the articulated hand of the exact mode lets go of the part when its
  // squeeze rises under load, measured: the ball's 10 best held 9 without it, 0 with it)
  reflex.on = p.mode == ShakeMode::kExactLinks && p.grip_reflex && rig.reflex_scale > 1;
  const auto tighten = [&](long s) {
    if (!reflex.on || s <= settle_steps) return;
    if (s == settle_steps + 1) {
      reflex.d0 = reflex.d;
      reflex.a0 = reflex.a;
    }
    const double t_hold = (s - settle_steps) * dt;  // at the end of this step
    if (!reflex.at && ((reflex.d - reflex.d0).norm() > p.reflex_slip_m ||
                       std::abs(reflex.a - reflex.a0) > p.reflex_slip_rad))
      reflex.at = t_hold - dt;  // seen after the last step
    if (!reflex.at) return;
    const double since = t_hold - *reflex.at - p.reflex_latency_s;
    const double x = p.reflex_rise_s > 0 ? std::clamp(since / p.reflex_rise_s, 0.0, 1.0)
                                         : (since >= 0 ? 1.0 : 0.0);
    const double scale = 1 + (rig.reflex_scale - 1) * x;
    reflex.scale = scale;  // follow_load presses it
  };
  // links mode: each contact link's drive presses its squeeze (times the reflex's factor) and
  // its share of the load g the part feels (people's grip follows the load in phase)
  std::vector<Vector3d> grip_W;  // the least-force grip's contact forces for g
  shake_internal::LoadGrip::Memo grip_memo;
  const auto follow_load = [&](const Vector3d& g) {
    if (rig.load_grip) rig.load_grip->Forces(g, grip_W, &grip_memo);
    for (const shake_internal::LinkLoad& l : rig.link_loads) {
      Vector3d f = reflex.scale * l.squeeze_J + l.load_J * g;
      if (rig.load_grip) f += rig.load_grip_fit * (l.R_JW * grip_W[l.contact]);
      for (int k = 0; k < 3; ++k) w.SetJointDriveFeedforward(l.joint, k, f[k]);
    }
  };
  const auto advance = [&](long s) {
    if (exact && s == settle_steps + 1 && settle_steps > 0)
      w.SetDriveTimeConstants(shake_internal::kHoldDriveTime);
    tighten(s);
    Motion m;
    const double t_hold = (s - settle_steps) * dt;  // time since gravity began
    m.g = s > settle_steps ? PhaseGravity(ph, grasp.X_WH(), p, t_hold, hold) : Vector3d::Zero();
    if (p.follow_load || reflex.at) follow_load(p.follow_load ? m.g : Vector3d::Zero());
    const Isometry3d X_WM = w.BodyPose(mover);
    if (exact) {
      // the hand feels the reversed field, turned with the palm so that it stays fixed in it
      const Vector3d a = -(X_WM.linear() * X_WM0.linear().transpose()) * m.g;
      // and acts at the part's centre of mass: the bones' share of the field, which acts at
      // their own centres, is balanced by a torque on the palm
      Vector3d tau = Vector3d::Zero();
      for (int b : rig.hand_bodies) {
        w.SetBodyAcceleration(b, a);
        if (b != rig.palm)
          tau -= (w.BodyPose(b).translation() - X_WM.translation()).cross(w.BodyMass(b) * a);
      }
      w.SetBodyTorque(rig.palm, tau);
    } else {
      w.SetBodyAcceleration(rig.part, m.g);
    }
    w.Step();
    // the part's pose relative to the palm, measured from the grasped one
    m.X = w.BodyPose(mover);
    if (exact) {
      const Isometry3d T = m.X.inverse(Eigen::Isometry) * X_WM0;  // part frame in today's palm
      m.d_H = R_HW * X_WM0.linear() * T.translation();
      m.angle = Eigen::AngleAxisd(T.linear()).angle();
    } else {
      m.d_H = R_HW * (m.X.translation() - X_WM0.translation());
      m.angle = Eigen::AngleAxisd(X_WM0.linear().transpose() * m.X.linear()).angle();
    }
    m.slip = m.d_H.norm();
    m.finite = std::isfinite(m.slip) && std::isfinite(m.angle);
    reflex.d = m.d_H;
    reflex.a = m.angle;
    return m;
  };
  const auto moment = [&](const char* label, long s, const Motion& m) {
    return ShakeMoment{label, timeline + s * dt, ph.name, part_motion(m.X), m.slip, m.angle};
  };
  if (moments) {
    moments->start = ShakeMoment{"start", timeline, ph.name, Isometry3d::Identity(), 0, 0};
    moments->worst = moments->end = moments->start;
  }
  double worst = -1;
  long last = 0;  // the last step run
  RestWatch rest(p, ph, settle_steps, steps);
  for (long s = 1; s <= steps; ++s) {
    const Motion m = advance(s);
    last = s;
    const double slip = m.slip, angle = m.angle;
    const bool finite = m.finite;
    ph.slip_m = std::max(ph.slip_m, finite ? slip : INFINITY);
    ph.slip_angle_rad = std::max(ph.slip_angle_rad, finite ? angle : INFINITY);
    const double badness = finite ? LimitRatio(slip, angle, p) : INFINITY;
    if (badness > worst) {
      worst = badness;
      ph.worst_s = timeline + s * dt;
      if (finite && slip > 0) ph.slip_direction_H = m.d_H / slip;
      if (moments && finite) moments->worst = moment("worst", s, m);
    }
    if (moments && finite) moments->end = moment("end", s, m);
    const bool fell = !finite || slip > p.slip_m || angle > p.slip_angle_rad;
    if (record_every && finite && (s % record_every == 0 || s == steps || fell))
      record(timeline + s * dt, m.g);
    if (fell) {
      ph.fell_at_s = timeline + s * dt;
      ph.fell_while_squeezing = s <= settle_steps;
      ph.fell_by_rotation = finite && slip <= p.slip_m;
      break;
    }
    if (finite && rest.AtRest(s, m.X, ph.slip_m, ph.slip_angle_rad)) {
      if (record_every && s % record_every != 0) record(timeline + s * dt, m.g);
      break;
    }
  }
  if (reflex.at) ph.reflex_at_s = timeline + settle_steps * dt + *reflex.at;
  // contact links still touching the part
  const auto pairs = w.TouchingPairs(kTouching);
  for (std::size_t h = 0; h < grasp.hands.size(); ++h)
    for (const ContactLink& c : grasp.hands[h].links) {
      const int body = rig.link_body[h][c.link];
      if (body < 0) continue;
      const std::pair<int, int> key(std::min(body, rig.part), std::max(body, rig.part));
      if (std::binary_search(pairs.begin(), pairs.end(), key)) ++ph.contacts_touching_at_end;
    }
  // the strip's run-on after a fall: where the part goes (the phase's results are fixed)
  if (!moments || !ph.fell_at_s || moments->end.t_s != *ph.fell_at_s) return;
  const long run_on = std::lround(p.strip_after_fall_s / dt);
  for (long s = last + 1; s <= last + run_on; ++s) {
    const Motion m = advance(s);
    if (!m.finite) break;
    moments->after_fall = moment("after fall", s, m);
    if (LimitRatio(m.slip, m.angle, p) > kAfterFallLimits) break;
  }
}

// "palm -y": the palm axis nearest to a unit direction in the palm frame.
std::string PalmAxis(const Vector3d& d_H) {
  int axis = 0;
  d_H.cwiseAbs().maxCoeff(&axis);
  return std::string("palm ") + (d_H[axis] >= 0 ? "+" : "-") + "xyz"[axis];
}

std::string Fixed(double v, int digits) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(digits) << v;
  return s.str();
}

// How near a phase came to the limits (its largest slip and turn).
double PhaseScore(const ShakePhase& ph, const ShakeParams& p) {
  return LimitRatio(ph.slip_m, ph.slip_angle_rad, p);
}

// Whether the fingers' strength held the trial's squeeze below what its load needs.
bool StrengthLimited(const ShakePhase& ph) {
  return ph.grip_needed_n > ph.squeeze_n * (1 + 1e-9);
}

// The outcome and its one-line verdict from the phases.
ShakeOutcome Summarise(const std::vector<ShakePhase>& phases, const ShakeParams& p) {
  ShakeOutcome o;
  const ShakePhase* failed = nullptr;
  const ShakePhase* worst = &phases.front();
  for (const ShakePhase& ph : phases) {
    o.slip_m = std::max(o.slip_m, ph.slip_m);
    o.slip_angle_rad = std::max(o.slip_angle_rad, ph.slip_angle_rad);
    if (ph.fell_at_s && !failed) failed = &ph;
    if (PhaseScore(ph, p) > PhaseScore(*worst, p)) worst = &ph;
  }
  o.passed = failed == nullptr;
  const ShakePhase& shown = failed ? *failed : *worst;
  o.worst_time_s = shown.worst_s;
  o.contacts_touching_at_end =
      failed ? failed->contacts_touching_at_end : phases.back().contacts_touching_at_end;
  if (!failed) {
    o.verdict = "held (largest slip " + Fixed(o.slip_m * 1e3, 1) + " mm, " +
                Fixed(o.slip_angle_rad * 180 / std::numbers::pi, 1) + " deg)";
    return o;
  }
  o.time_to_fall_s = failed->fell_at_s;
  o.failed_phase = failed->name;
  o.while_squeezing = failed->fell_while_squeezing;
  o.slip_direction_H = failed->slip_direction_H;
  const std::string at = " at " + Fixed(*failed->fell_at_s, 3) + " s";
  const bool oscillate = failed->name == "oscillate";
  if (failed->fell_while_squeezing) {
    o.verdict = "ejected while squeezing (slip along " + PalmAxis(o.slip_direction_H) + ")" + at;
  } else if (failed->fell_by_rotation) {
    o.verdict = "rotated " + Fixed(failed->slip_angle_rad * 180 / std::numbers::pi, 0) + " deg " +
                (oscillate ? "during the oscillation" : "under gravity along palm " + failed->name) +
                at;
  } else {
    o.verdict = "slipped " + std::string(oscillate ? "during the oscillation" : "under gravity") +
                " along " + PalmAxis(o.slip_direction_H) + at;
  }
  // why it may have lost: the grip its load needed was beyond the fingers' strength
  if (StrengthLimited(*failed))
    o.verdict += "; the load needs a " + Fixed(failed->grip_needed_n, 1) +
                 " N squeeze, the fingers' strength gives " + Fixed(failed->squeeze_n, 1) + " N";
  return o;
}

// The strip's three moments from every phase's (see ShakeOutcome::strip_frames): held, the
// test's start, the largest slip of the worst phase (as Summarise picks it) and the test's end;
// failed, the failing trial's start, its fall and the part after the fall (the fall again when
// the run-on gave nothing).
std::vector<ShakeMoment> StripMoments(const std::vector<ShakePhase>& phases,
                                      const std::vector<PhaseMoments>& moments,
                                      const ShakeParams& p) {
  std::size_t failed = phases.size(), worst = 0;
  for (std::size_t i = 0; i < phases.size(); ++i) {
    if (phases[i].fell_at_s && failed == phases.size()) failed = i;
    if (PhaseScore(phases[i], p) > PhaseScore(phases[worst], p)) worst = i;
  }
  std::vector<ShakeMoment> out;
  if (failed < phases.size()) {
    const PhaseMoments& m = moments[failed];
    out = {m.start, m.worst, m.after_fall.value_or(m.worst)};
    out[1].label = "fell";
  } else {
    out = {moments.front().start, moments[worst].worst, moments.back().end};
  }
  return out;
}

ShakeReport ShakePrepared(const PreparedGrasp& grasp, const PreparedPart& part,
                          const ShakeParams& params) {
  ShakeReport report;
  report.phases = MakePhases(grasp.X_WH(), params);
  std::vector<PhaseMoments> moments(params.record_strip ? report.phases.size() : 0);
  double timeline = 0, offset = 0;
  shake_internal::GripCache grip_cache;  // the links mode's grip, shared by the trials
  for (std::size_t i = 0; i < report.phases.size(); ++i) {
    ShakePhase& ph = report.phases[i];
    ph.start_s = timeline;
    RunPhase(grasp, part, params, timeline, ph, i == 0 ? &offset : nullptr,
             static_cast<int>(i), report.trajectory,
             params.record_strip ? &moments[i] : nullptr, &grip_cache);
    const double hold = ph.name == "oscillate" ? params.oscillation_s : params.duration_s;
    timeline += (std::lround(params.settle_s / params.timestep_s) +
                 std::max(1L, std::lround(hold / params.timestep_s))) *
                params.timestep_s;
  }
  report.outcome = Summarise(report.phases, params);
  if (params.record_strip) report.outcome.strip_frames = StripMoments(report.phases, moments, params);
  report.outcome.contacts_planned = grasp.contact_link_count;
  report.outcome.max_contact_offset_m = offset;
  for (const ShakePhase& ph : report.phases) {
    report.outcome.squeeze_n = std::max(report.outcome.squeeze_n, ph.squeeze_n);
    report.outcome.reflex_trials += ph.reflex_at_s ? 1 : 0;
    report.outcome.grip_needed_n = std::max(report.outcome.grip_needed_n, ph.grip_needed_n);
    report.outcome.strength_limited_trials += StrengthLimited(ph) ? 1 : 0;
  }
  report.outcome.collision_shape =
      params.mode == ShakeMode::kConvexHull ? "convex hull" : "exact mesh";
  return report;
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

ShakeReport ShakeTestReport(const ShakeHands& hands, const GraspResult& grasp,
                            const ShakePart& part, const ShakeParams& params) {
  CheckParams(params);
  const PreparedGrasp g = PrepareGrasp(hands, grasp, part.p_WCm, params.mu);
  const PreparedPart prepared = PreparePart(part, params.mode);
  return ShakePrepared(g, prepared, params);
}

ShakeOutcome ShakeTest(const ShakeHands& hands, const GraspResult& grasp,
                       const ShakePart& part, const ShakeParams& params) {
  return ShakeTestReport(hands, grasp, part, params).outcome;
}

std::vector<ShakeReport> ShakeGrasps(const ShakeHands& hands,
                                     const std::vector<GraspResult>& grasps,
                                     const ShakePart& part, const ShakeParams& params,
                                     int threads) {
  if (threads < 1) {
    std::ostringstream s;
    s << "shake threads should be at least 1 (was " << threads << ")";
    throw InputError(s.str());
  }
  CheckParams(params);
  std::vector<PreparedGrasp> prepared;
  prepared.reserve(grasps.size());
  for (const GraspResult& g : grasps)
    prepared.push_back(PrepareGrasp(hands, g, part.p_WCm, params.mu));
  std::vector<ShakeReport> reports(grasps.size());
  if (grasps.empty()) return reports;
  const PreparedPart p = PreparePart(part, params.mode);  // one collision mesh for all
  // each grasp runs in its own worlds: the result does not depend on which thread ran it
  // one grasp per block, each written to its own slot: the result does not depend on the schedule
  sim::ParallelBlocks(static_cast<int>(grasps.size()), 1, threads, [&](int i, int) {
    reports[i] = ShakePrepared(prepared[i], p, params);
  });
  return reports;
}

}  // namespace graspsim::planner
