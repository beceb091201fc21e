#include "planner/shake/shake_rig.h"

#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <variant>

#include "planner/quality/quality.h"

namespace graspsim::planner::shake_internal {
namespace {

using Eigen::Isometry3d;
using Eigen::Matrix3d;
using Eigen::Vector3d;

// Collision groups: hand bodies touch only the part.
constexpr int kPartGroup = 1;
constexpr int kHandGroup = 2;
// A joint chain whose DOFs all move less than this (rad) is rigid (e.g. finger metacarpals).
constexpr double kRigidRange = 0.15;
// A joint drive reaches its torque cap this far (rad) from the grasped angle.
constexpr double kHoldSpan = 0.5;
// The squeeze may take at most this share of a joint's torque cap.
constexpr double kSqueezeCapShare = 0.7;
constexpr double kInfinity = std::numeric_limits<double>::infinity();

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

// Half extents of a primitive's bounding box in its own frame.
Vector3d HalfExtents(const sim::ConvexShape& shape) {
  if (const auto* c = std::get_if<sim::Capsule>(&shape))
    return Vector3d(c->radius(), c->radius(), c->half_length() + c->radius());
  const auto& s = std::get<sim::Rss>(shape);
  return Vector3d(s.half_x() + s.radius(), s.half_y() + s.radius(), s.radius());
}

// Diagonal inertia (kg m^2) about the body origin of mass m spread over the boxes of the shapes
// (each shape's share by volume): the parallel-axis sum, diagonal kept.
Vector3d BoxInertia(const std::vector<sim::BodyShape>& shapes, double m) {
  double total = 0;
  for (const sim::BodyShape& s : shapes) total += ShapeVolume(s.shape);
  Vector3d I = Vector3d::Zero();
  for (const sim::BodyShape& s : shapes) {
    const double mi = total > 0 ? m * ShapeVolume(s.shape) / total : m / shapes.size();
    const Vector3d e = 2 * HalfExtents(s.shape);
    const Vector3d c = s.X_BS.translation();
    const Vector3d box(e.y() * e.y() + e.z() * e.z(), e.x() * e.x() + e.z() * e.z(),
                       e.x() * e.x() + e.y() * e.y());
    const Vector3d shift(c.y() * c.y() + c.z() * c.z(), c.x() * c.x() + c.z() * c.z(),
                         c.x() * c.x() + c.y() * c.y());
    I += mi * (box / 12 + shift);
  }
  return I.cwiseMax(1e-12);
}

bool IsAncestorOrSelf(const hand::HandModel& hand, int ancestor, int link) {
  for (int l = link; l >= 0; l = hand.links()[l].parent_link)
    if (l == ancestor) return true;
  return false;
}

// The sum of the contact links' balanced squeeze forces along their push directions (every hand).
double NormalSum(const PreparedGrasp& grasp) {
  double sum = 0;
  for (const PreparedHand& h : grasp.hands)
    for (const ContactLink& c : h.links) sum += c.f_W.dot(c.u_W);
  return sum;
}

// The contact links of every hand, in order, and the least-norm contact forces (3 per link, W)
// that exert a wrench (force, torque about the part's centre of mass, W) on the part: the
// pseudo-inverse of the grasp matrix, 3n x 6.
std::vector<const ContactLink*> ContactLinks(const PreparedGrasp& grasp) {
  std::vector<const ContactLink*> links;
  for (const PreparedHand& h : grasp.hands)
    for (const ContactLink& c : h.links) links.push_back(&c);
  return links;
}
Eigen::MatrixXd LoadShares(const std::vector<const ContactLink*>& links, const PreparedPart& part) {
  const int n = static_cast<int>(links.size());
  const Vector3d o = part.X_WB.translation();
  Eigen::MatrixXd G = Eigen::MatrixXd::Zero(6, 3 * n);
  for (int i = 0; i < n; ++i) {
    const Vector3d r = links[i]->p_W - o;
    G.block<3, 3>(0, 3 * i).setIdentity();
    G.block<3, 3>(3, 3 * i) << 0, -r.z(), r.y(), r.z(), 0, -r.x(), -r.y(), r.x(), 0;
  }
  return Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd>(G).pseudoInverse();
}

// Exact and links modes: the squeeze a person would use for the trial (ShakeParams::
// grip_safety), N of summed normal force of the balanced squeeze: the smallest s at which, for
// every field a_W of the trial, each contact link's force s b + l stays inside its friction
// cone narrowed by the safety margin (mu / grip_safety), b being its balanced squeeze force per
// N and l its share of the load (`share`: LoadShares of ContactLinks(grasp)) holding the part's
// m a_W. At least min_grip_force_n; at most kMaxGrip (a load the contacts cannot hold at any
// squeeze, e.g. along the axis of a two-point grasp).
constexpr double kMaxGrip = 1e5;
double GripForce(const PreparedGrasp& grasp, const PreparedPart& part, const ShakeParams& p,
                 const std::vector<Vector3d>& fields_W, const Eigen::MatrixXd& share) {
  const std::vector<const ContactLink*> links = ContactLinks(grasp);
  const int n = static_cast<int>(links.size());
  if (n == 0) return p.min_grip_force_n;
  const double normal_sum = NormalSum(grasp);
  const double mu = std::max(p.mu, 0.05) / p.grip_safety;
  const auto holds = [&](double s, const Eigen::VectorXd& l) {
    for (int i = 0; i < n; ++i) {
      const Vector3d f = s / normal_sum * links[i]->f_W + l.segment<3>(3 * i);
      const double fn = f.dot(links[i]->u_W);
      if (!(fn > 0 && (f - fn * links[i]->u_W).norm() <= mu * fn)) return false;
    }
    return true;
  };
  double need = p.min_grip_force_n;
  for (const Vector3d& a : fields_W) {
    Eigen::Matrix<double, 6, 1> w;
    w << -part.mass * a, Vector3d::Zero();
    const Eigen::VectorXd l = share * w;
    if (holds(need, l)) continue;
    double lo = need, hi = 2 * need;
    while (hi < kMaxGrip && !holds(hi, l)) lo = hi, hi *= 2;
    if (hi >= kMaxGrip) return kMaxGrip;
    for (int k = 0; k < 40; ++k) {
      const double mid = 0.5 * (lo + hi);
      (holds(mid, l) ? hi : lo) = mid;
    }
    need = hi;
  }
  return need;
}

// A frame at `origin` whose x axis is the unit push direction u (y, z: any tangents).
Isometry3d PushFrame(const Vector3d& u, const Vector3d& origin) {
  Vector3d a = u.cross(Vector3d::UnitX());
  if (a.norm() < 0.1) a = u.cross(Vector3d::UnitY());
  Isometry3d X = Isometry3d::Identity();
  X.linear().col(0) = u;
  X.linear().col(1) = a.normalized();
  X.linear().col(2) = u.cross(a.normalized());
  X.translation() = origin;
  return X;
}

// Exact and links modes: a hand body's surface. The soft contact's torsional friction is
// 2/3 mu a; Bullet combines spinning friction as spin_A friction_B + spin_B friction_A
// (btManifoldResult::calculateCombinedSpinningFriction), so the hand carries the patch's lever
// 2/3 a with friction 1 and the part mu with spinning friction 0 (with mu on both sides the
// lever was mu (1 + 2/3 a) = 0.50 m, 300x the patch).
void SetHandSurface(sim::BodyParams& b, const ShakeParams& p) {
  b.friction = 1;  // the contact's friction is the product: the part's mu
  b.spinning_friction = 2.0 / 3.0 * p.contact_patch_radius_m;
  b.group = kHandGroup;
  b.mask = kPartGroup;
}

}  // namespace

double JointTorqueLimit(const std::string& joint, const ShakeParams& p) {
  const auto has = [&](const char* s) { return joint.find(s) != std::string::npos; };
  const bool ends_ip = joint.size() >= 3 && joint.compare(joint.size() - 3, 3, "_ip") == 0;
  if (has("dip")) return p.dip_torque_nm;
  if (has("pip") || ends_ip) return p.pip_torque_nm;
  if (has("mcp") || has("cmc")) return p.mcp_torque_nm;
  return p.other_torque_nm;
}

namespace {

// Exact mode, one hand of the grasp: which links move with their own DOF (owner[l] == l) and
// which are welded to the body of another (0: the palm, the articulation's base).
std::vector<int> LinkOwners(const PreparedHand& h) {
  const hand::HandModel& hand = *h.model;
  const int n = hand.num_links();
  // fingers with a contact move; the palm and the other fingers are one rigid body
  std::vector<bool> moving_finger(n, false);
  for (const ContactLink& c : h.links) {
    const std::string& finger = hand.links()[c.link].finger;
    if (c.link == 0 || finger == "palm") continue;
    for (int l = 0; l < n; ++l)
      if (hand.links()[l].finger == finger) moving_finger[l] = true;
  }
  // a link is an articulation link of its own when its DOF has range (not a metacarpal's few
  // degrees); otherwise it is welded to the body that holds its parent
  std::vector<int> owner(n, 0);
  for (int l = 1; l < n; ++l) {
    const hand::Link& link = hand.links()[l];
    const hand::Dof& dof = hand.dofs()[link.parent_dof];
    owner[l] = moving_finger[l] && dof.upper - dof.lower >= kRigidRange ? l
                                                                         : owner[link.parent_link];
  }
  return owner;
}

// Exact mode: the bone masses of one hand (each a small fraction of the part; the massless
// intermediate links of multi-DOF joints a thousandth of that), 0 for welded links.
std::vector<double> BoneMasses(const hand::HandModel& hand, const std::vector<int>& owner,
                               const PreparedPart& part, const ShakeParams& p) {
  const int n = hand.num_links();
  std::vector<double> mass(n, 0);
  for (int l = 1; l < n; ++l) {
    if (owner[l] != l) continue;
    double volume = 0;
    for (int k = 0; k < n; ++k)
      if (owner[k] == l)
        for (const hand::LinkShape& s : hand.links()[k].shapes) volume += ShapeVolume(s.shape);
    const double bone = p.bone_mass_fraction * part.mass;
    mass[l] = volume > 0 ? std::min(p.link_density * volume, bone) : 1e-3 * bone;
  }
  return mass;
}

}  // namespace

Rig BuildExactRig(sim::DynamicsWorld& world, const PreparedGrasp& grasp, const PreparedPart& part,
                  const ShakeParams& p, const std::vector<Vector3d>& fields_W) {
  Rig rig;
  // the part's side of the soft contact (SetHandSurface)
  rig.part = world.AddStaticMesh(part.mesh_W, Isometry3d::Identity(), p.mu, kPartGroup,
                                 kHandGroup, 0.0);
  // per hand: the owners and bone masses; the palms carry the rest (the hands weigh the part)
  std::vector<std::vector<int>> owners;
  std::vector<std::vector<double>> masses;
  double links_mass = 0;
  for (const PreparedHand& h : grasp.hands) {
    owners.push_back(LinkOwners(h));
    masses.push_back(BoneMasses(*h.model, owners.back(), part, p));
    for (double m : masses.back()) links_mass += m;
  }
  const double palm_mass = part.mass - links_mass;

  // squeeze forces of the contact links of every hand (N, W), balanced together
  const double normal_sum = NormalSum(grasp);
  rig.squeeze_n = GripForce(grasp, part, p, fields_W, LoadShares(ContactLinks(grasp), part));
  rig.grip_needed_n = rig.squeeze_n;
  // the torque of hand h's squeeze about the joint of its link l at rig.squeeze_n (J^T f over
  // the contacts distal to it)
  const auto squeeze_torque = [&](const PreparedHand& h, int l) {
    const hand::HandModel& hand = *h.model;
    const Vector3d o = h.X_WL[l].translation();
    const Vector3d e =
        h.X_WL[l].linear() * hand.dofs()[hand.links()[l].parent_dof].axis_J.normalized();
    double tau = 0;
    for (const ContactLink& c : h.links)
      if (IsAncestorOrSelf(hand, l, c.link))
        tau += (c.p_W - o).cross(rig.squeeze_n / normal_sum * c.f_W).dot(e);
    return tau;
  };
  // the squeeze scaled as a whole so that no joint needs more than kSqueezeCapShare of its cap:
  // clamping joints one by one would unbalance it (the hand would push the part away), and the
  // stiffness term keeps the rest of the cap to hold the load
  double fit = 1;
  for (std::size_t h = 0; h < grasp.hands.size(); ++h) {
    const hand::HandModel& hand = *grasp.hands[h].model;
    for (int l = 1; l < hand.num_links(); ++l) {
      if (owners[h][l] != l) continue;
      const double cap = JointTorqueLimit(hand.dofs()[hand.links()[l].parent_dof].joint, p);
      const double tau = std::abs(squeeze_torque(grasp.hands[h], l));
      if (tau > 0 && cap > 0) fit = std::min(fit, kSqueezeCapShare * cap / tau);
    }
  }
  rig.squeeze_n *= fit;

  sim::ArticulationParams a;
  a.base.X_WB = part.X_WB;
  a.base.mass = palm_mass;
  a.base.inertia_B = part.principal_inertia * (palm_mass / part.mass);
  SetHandSurface(a.base, p);
  std::vector<std::vector<int>> indices;  // articulation link of hand h's link l (-1: the base)
  for (std::size_t h = 0; h < grasp.hands.size(); ++h) {
    const PreparedHand& ph = grasp.hands[h];
    const hand::HandModel& hand = *ph.model;
    const std::vector<int>& owner = owners[h];
    const int n = hand.num_links();
    // shapes of every body in its frame: the part's principal frame for the palm, the link frame
    // at the grasped pose for the others
    std::vector<std::vector<sim::BodyShape>> shapes(n);
    std::vector<Isometry3d> X_WBody(n);
    X_WBody[0] = part.X_WB;
    for (int l = 1; l < n; ++l)
      if (owner[l] == l) X_WBody[l] = ph.X_WL[l];
    for (int l = 0; l < n; ++l) {
      const Isometry3d X_BL = X_WBody[owner[l]].inverse(Eigen::Isometry) * ph.X_WL[l];
      for (const hand::LinkShape& s : hand.links()[l].shapes)
        shapes[owner[l]].push_back({s.shape, X_BL * s.X_LS});
    }
    a.base.shapes.insert(a.base.shapes.end(), shapes[0].begin(), shapes[0].end());
    std::vector<int>& index = indices.emplace_back(n, -1);
    for (int l = 1; l < n; ++l) {
      if (owner[l] != l) continue;
      const hand::Link& link = hand.links()[l];
      const hand::Dof& dof = hand.dofs()[link.parent_dof];
      sim::ArticulationLink al;
      al.parent = index[owner[link.parent_link]];
      al.X_WL = ph.X_WL[l];
      al.axis_L = dof.axis_J.normalized();
      al.mass = masses[h][l];
      al.shapes = shapes[l];
      al.inertia_L = shapes[l].empty() ? Vector3d::Constant(al.mass * 1e-6)
                                       : BoxInertia(shapes[l], al.mass);
      // at the grasped angle the drive presses with the squeeze torque (so the fingers press the
      // balanced forces); away from it, it pulls back with stiffness; never beyond the joint's cap
      const double tau = squeeze_torque(ph, l);
      const double cap = JointTorqueLimit(dof.joint, p);
      sim::JointAxis::Drive d;
      d.target = 0;
      d.feedforward = std::clamp(tau, -cap, cap);
      d.stiffness = cap / kHoldSpan;
      d.max_effort = cap;
      d.time_constant_s = kHoldDriveTime;  // RunPhase slows it for the settle
      if (cap > 0) al.drive = d;
      index[l] = static_cast<int>(a.links.size());
      a.links.push_back(std::move(al));
    }
  }
  const int base = world.AddArticulation(a);
  rig.palm = base;
  for (std::size_t h = 0; h < grasp.hands.size(); ++h) {
    const std::vector<int>& owner = owners[h];
    std::vector<int>& body = rig.link_body.emplace_back(owner.size(), -1);
    for (std::size_t l = 0; l < owner.size(); ++l)
      body[l] = owner[l] == 0 ? base : base + 1 + indices[h][owner[l]];
  }
  for (int b = 0; b <= static_cast<int>(a.links.size()); ++b) rig.hand_bodies.push_back(base + b);
  return rig;
}

namespace {

// The cone edges (8 per contact, unit normal force, torques about p_WC in N m) of the contacts
// at p_W pressing along u_W.
constexpr int kGripEdges = 8;
std::vector<Wrench> GripEdges(const std::vector<Vector3d>& p_W, const std::vector<Vector3d>& u_W,
                              double mu, const Vector3d& p_WC) {
  std::vector<Wrench> edges;
  for (std::size_t i = 0; i < p_W.size(); ++i) {
    Contact c;
    c.p_W = p_W[i];
    c.n_W = u_W[i];
    for (const Wrench& w : FrictionConeWrenches(c, p_WC, mu, kGripEdges, 1.0)) edges.push_back(w);
  }
  return edges;
}

// Whether field a points along b (a ramp of it: the least force scales).
bool Along(const Vector3d& a, const Vector3d& b) {
  return a.dot(b) > 0 && a.cross(b).norm() <= 1e-12 * a.norm() * b.norm();
}

}  // namespace

LoadGrip::LoadGrip(const std::vector<Vector3d>& p_W, const std::vector<Vector3d>& u_W, double mu,
                   double mass, const Vector3d& p_WC)
    : LoadGrip(GripEdges(p_W, u_W, mu, p_WC), mass) {}

LoadGrip::LoadGrip(const std::vector<Wrench>& edges, double mass) : gauge_(edges), mass_(mass) {
  for (const Wrench& w : edges) edge_force_.push_back(w.head<3>());
}

bool LoadGrip::Reaches(const Vector3d& a_W) const {
  Wrench w;
  w << -mass_ * a_W, Vector3d::Zero();
  return gauge_.Reaches(w);
}

void LoadGrip::Forces(const Vector3d& a_W, std::vector<Vector3d>& f_W, Memo* memo) const {
  if (memo && !memo->f_W.empty() && Along(a_W, memo->a_W)) {
    const double scale = a_W.norm() / memo->a_W.norm();
    f_W.resize(memo->f_W.size());
    for (std::size_t i = 0; i < f_W.size(); ++i) f_W[i] = scale * memo->f_W[i];
    return;
  }
  Solve(a_W, f_W);
  if (memo && !a_W.isZero()) {
    memo->a_W = a_W;
    memo->f_W = f_W;
  }
}

void LoadGrip::Solve(const Vector3d& a_W, std::vector<Vector3d>& f_W) const {
  f_W.assign(edge_force_.size() / kGripEdges, Vector3d::Zero());
  Wrench w;
  w << -mass_ * a_W, Vector3d::Zero();
  const Eigen::VectorXd lambda = gauge_.Decompose(w);
  for (std::size_t k = 0; k < edge_force_.size(); ++k)
    if (lambda[k] > 0) f_W[k / kGripEdges] += lambda[k] * edge_force_[k];
}

namespace {

// Links mode: how far (m) from its grasped place a contact link's drive reaches its cap.
constexpr double kLinkHoldSpan = 0.002;
// Links mode: each contact link's share of the part's mass (at most half of it for all).
constexpr double kLinkMassShare = 0.15;

// Links mode: the contact links of hand h distal to (or on) each of its links.
std::vector<int> DistalContactLinks(const PreparedHand& h) {
  const hand::HandModel& hand = *h.model;
  std::vector<int> n(hand.num_links(), 0);
  for (const ContactLink& c : h.links)
    for (int l = c.link; l > 0; l = hand.links()[l].parent_link) ++n[l];
  return n;
}

}  // namespace

double LinkForceCap(const PreparedHand& h, const std::vector<int>& sharing, int link,
                    const Vector3d& p_W, const Vector3d& v_W, const ShakeParams& p) {
  const hand::HandModel& hand = *h.model;
  double cap = kLinkForceCeiling;
  for (int l = link; l > 0; l = hand.links()[l].parent_link) {
    const hand::Dof& dof = hand.dofs()[hand.links()[l].parent_dof];
    if (dof.upper - dof.lower < kRigidRange) continue;
    const Vector3d e = h.X_WL[l].linear() * dof.axis_J.normalized();
    const double lever = std::abs((p_W - h.X_WL[l].translation()).cross(v_W).dot(e));
    const double tau = JointTorqueLimit(dof.joint, p);
    if (lever * cap * std::max(1, sharing[l]) > tau) cap = tau / (std::max(1, sharing[l]) * lever);
  }
  return cap;
}

Rig BuildLinksRig(sim::DynamicsWorld& world, const PreparedGrasp& grasp, const PreparedPart& part,
                  const ShakeParams& p, const std::vector<Vector3d>& fields_W, GripCache* cache) {
  Rig rig;
  // the part's side of the soft contact (SetHandSurface), and the patch's resistance to rolling
  // (ShakeParams::contact_patch_radius_m: a/4 with the hand's friction 1, Bullet's combination)
  rig.part = world.AddStaticMesh(part.mesh_W, Isometry3d::Identity(), p.mu, kPartGroup,
                                 kHandGroup, 0.0, p.patch_rolling ? p.contact_patch_radius_m / 4 : 0.0);
  // the contact links' drive frames (x: the push direction), caps and masses
  struct LinkDrive {
    int hand = 0, link = 0;
    Isometry3d X_WJ = Isometry3d::Identity();
    Vector3d cap = Vector3d::Zero();      // N, along x, y, z of J
    Vector3d squeeze = Vector3d::Zero();  // N, J, before the fit
    int index = 0;                        // in ContactLinks(grasp)
  };
  std::vector<LinkDrive> drives;
  const double normal_sum = NormalSum(grasp);
  // each contact link's least-norm share of a load on the part (GripForce, and the drives'
  // feed-forward below)
  const Eigen::MatrixXd shares = LoadShares(ContactLinks(grasp), part);
  // the least-force grip for the load (ShakeParams::least_force_grip), built once per grasp
  std::vector<Vector3d> contact_u;
  for (const ContactLink* c : ContactLinks(grasp)) contact_u.push_back(c->u_W);
  GripCache local;
  GripCache& memo = cache ? *cache : local;
  if (p.least_force_grip && p.follow_load && !memo.grip_built) {
    std::vector<Vector3d> contact_p;
    for (const ContactLink* c : ContactLinks(grasp)) contact_p.push_back(c->p_W);
    auto grip = std::make_shared<LoadGrip>(contact_p, contact_u, std::max(p.mu, 0.05) / p.grip_safety,
                                           part.mass, part.X_WB.translation());
    if (grip->ok()) memo.grip = grip;
    memo.grip_built = true;
  }
  // the grip for these fields (the task grip's are every trial's): whether the least-force grip
  // reaches them all, and the balanced squeeze: the grip rule's (GripForce), or on top of the
  // load grip the standing squeeze, standing_grip times the load grip's peak total normal force
  const bool fresh = !memo.set || memo.fields_W != fields_W;
  if (fresh) {
    memo.set = true;
    memo.fields_W = fields_W;
    memo.reached = memo.grip != nullptr;
    // (a field along the last one's direction is reached if that one was)
    for (std::size_t k = 0; memo.reached && k < fields_W.size(); ++k)
      memo.reached = (k > 0 && Along(fields_W[k], fields_W[k - 1])) || memo.grip->Reaches(fields_W[k]);
    memo.squeeze = p.min_grip_force_n;
    if (memo.reached) {
      std::vector<Vector3d> f_W;
      LoadGrip::Memo last;
      memo.peak = 0;
      for (const Vector3d& a : fields_W) {
        memo.grip->Forces(a, f_W, &last);
        double normal = 0;
        for (std::size_t i = 0; i < f_W.size(); ++i) normal += f_W[i].dot(contact_u[i]);
        memo.peak = std::max(memo.peak, normal);
      }
      memo.squeeze = std::max(memo.squeeze, p.standing_grip * memo.peak);
    } else {
      memo.squeeze = GripForce(grasp, part, p, fields_W, shares);
    }
  }
  const std::shared_ptr<const LoadGrip> grip = memo.reached ? memo.grip : nullptr;
  const double squeeze = memo.squeeze;
  int index = -1;
  for (std::size_t hi = 0; hi < grasp.hands.size(); ++hi) {
    const PreparedHand& h = grasp.hands[hi];
    const std::vector<int> sharing = DistalContactLinks(h);
    for (const ContactLink& c : h.links) {
      ++index;
      if (c.link == 0 || h.model->links()[c.link].shapes.empty()) continue;
      LinkDrive d;
      d.index = index;
      d.hand = static_cast<int>(hi);
      d.link = c.link;
      d.X_WJ = PushFrame(c.u_W, c.p_W);
      for (int k = 0; k < 3; ++k)  // (a joint whose cap is 0 still holds a little)
        d.cap[k] = std::max(1e-3, LinkForceCap(h, sharing, c.link, c.p_W, d.X_WJ.linear().col(k), p));
      d.squeeze = d.X_WJ.linear().transpose() * (squeeze / normal_sum * c.f_W);
      drives.push_back(d);
    }
  }
  // each contact link a share of the part's mass, the palm the rest: not the bones' weight, for
  // the sequential-impulse solver's sake, which converges poorly on a joint between bodies of
  // very different masses (a 7 g pad on a 0.19 kg palm let a box slide 10 mm under 1.5 g where
  // 30 g pads held it within 0.2 mm, measured)
  const double link_mass =
      part.mass * std::min(kLinkMassShare, 0.5 / static_cast<double>(std::max<std::size_t>(1, drives.size())));
  // the squeeze scaled as a whole so that no drive needs more than kSqueezeCapShare of its cap
  double fit_max = kInfinity;  // the scale at which the first drive reaches that share
  for (const LinkDrive& d : drives)
    for (int k = 0; k < 3; ++k)
      if (std::abs(d.squeeze[k]) > 0)
        fit_max = std::min(fit_max, kSqueezeCapShare * d.cap[k] / std::abs(d.squeeze[k]));
  double fit = std::min(1.0, fit_max);
  rig.squeeze_n = squeeze * fit;
  rig.grip_needed_n = squeeze;
  rig.reflex_scale = std::isfinite(fit_max) ? fit_max / fit : 1.0;
  if (grip) {
    // the least-force grip holds the load, the standing squeeze on top: both scaled down
    // together (fit) so that their sum needs at most kSqueezeCapShare of any drive's cap at any
    // field. (Scaling the standing squeeze first, the load's grip only once the standing one is
    // gone, let the shipped cylinder's 4 best grasps slip out under the task grip, where the
    // common scale held all 4, measured.)
    if (fresh) {
      std::vector<Vector3d> f_W;
      LoadGrip::Memo last;
      memo.fit = kInfinity;
      for (const Vector3d& a : fields_W) {
        grip->Forces(a, f_W, &last);
        for (const LinkDrive& d : drives) {
          const Vector3d total = d.squeeze + d.X_WJ.linear().transpose() * f_W[d.index];
          for (int k = 0; k < 3; ++k)
            if (std::abs(total[k]) > 0)
              memo.fit = std::min(memo.fit, kSqueezeCapShare * d.cap[k] / std::abs(total[k]));
        }
      }
    }
    fit = std::min(1.0, memo.fit);
    rig.load_grip_fit = fit;
    // what the load needs is the least force (and the least squeeze); the hand aims for the
    // standing squeeze on top, both as the caps allow
    rig.grip_needed_n = memo.peak + p.min_grip_force_n;
    rig.squeeze_n = fit * (memo.peak + squeeze);
    rig.reflex_scale = std::isfinite(fit_max) ? std::max(1.0, fit_max / fit) : 1.0;
    rig.load_grip = grip;
  }

  // the palms, with every link that is not a contact link's body, in the part's principal frame
  sim::BodyParams palm;
  const Isometry3d X_BW = part.X_WB.inverse(Eigen::Isometry);
  for (std::size_t hi = 0; hi < grasp.hands.size(); ++hi) {
    const PreparedHand& h = grasp.hands[hi];
    for (int l = 0; l < h.model->num_links(); ++l) {
      const bool own = std::any_of(drives.begin(), drives.end(), [&](const LinkDrive& d) {
        return d.hand == static_cast<int>(hi) && d.link == l;
      });
      if (own) continue;
      for (const hand::LinkShape& s : h.model->links()[l].shapes)
        palm.shapes.push_back({s.shape, X_BW * h.X_WL[l] * s.X_LS});
    }
  }
  palm.X_WB = part.X_WB;
  double links_mass = 0;  // (summed, not multiplied: the same bits as the measured runs)
  for (std::size_t i = 0; i < drives.size(); ++i) links_mass += link_mass;
  palm.mass = part.mass - links_mass;
  palm.inertia_B = part.principal_inertia * (palm.mass / part.mass);
  SetHandSurface(palm, p);
  rig.palm = world.AddBody(palm);
  rig.hand_bodies.push_back(rig.palm);
  for (const PreparedHand& h : grasp.hands) rig.link_body.emplace_back(h.model->num_links(), rig.palm);
  const double d_max = p.squeeze_depth_m;
  for (const LinkDrive& d : drives) {
    const PreparedHand& h = grasp.hands[d.hand];
    sim::BodyParams b;
    for (const hand::LinkShape& s : h.model->links()[d.link].shapes) b.shapes.push_back({s.shape, s.X_LS});
    b.X_WB = h.X_WL[d.link];
    b.mass = link_mass;
    b.inertia_B = BoxInertia(b.shapes, b.mass);
    SetHandSurface(b, p);
    const int body = world.AddBody(b);
    rig.link_body[d.hand][d.link] = body;
    rig.hand_bodies.push_back(body);
    sim::JointParams j;
    j.parent = rig.palm;
    j.child = body;
    j.X_WJ = d.X_WJ;
    for (int k = 0; k < 3; ++k) {
      sim::JointAxis& x = j.axes[k];
      // yields up to 3 d, advances up to 2 d along the push direction; 3 d either way across
      x.lower = -3 * d_max;
      x.upper = k == 0 ? 2 * d_max : 3 * d_max;
      sim::JointAxis::Drive drive;
      drive.target = 0;
      drive.feedforward = fit * d.squeeze[k];
      drive.stiffness = d.cap[k] / kLinkHoldSpan;
      drive.max_effort = d.cap[k];
      drive.time_constant_s = kHoldDriveTime;  // RunPhase slows it for the settle
      x.drive = drive;
    }
    LinkLoad load;
    load.joint = world.AddJoint(j);
    load.contact = d.index;
    load.R_JW = d.X_WJ.linear().transpose();
    load.squeeze_J = fit * d.squeeze;
    // its share of the load: its contact's share of the part's m g, and the field on its own
    // link (the palm pulls the link, the link holds the part)
    load.load_J = grip ? Matrix3d(link_mass * load.R_JW)
                       : Matrix3d(load.R_JW * (-part.mass * shares.block<3, 3>(3 * d.index, 0) +
                                               link_mass * Matrix3d::Identity()));
    rig.link_loads.push_back(load);
  }
  return rig;
}

Rig BuildHullRig(sim::DynamicsWorld& world, const PreparedGrasp& grasp, const PreparedPart& part,
                 const ShakeParams& p) {
  Rig rig;
  const double dt = p.timestep_s;
  const double k = p.max_finger_force_n / p.squeeze_depth_m;  // spring stiffness
  // the drive's spring is explicit in Bullet: keep omega * dt <= 0.5 with the link's mass
  const double min_link_mass = 4 * k * dt * dt;
  for (const PreparedHand& h : grasp.hands) {
    const hand::HandModel& hand = *h.model;
    std::vector<int>& link_body = rig.link_body.emplace_back(hand.num_links(), -1);
    for (int li = 0; li < hand.num_links(); ++li) {
      const hand::Link& link = hand.links()[li];
      if (link.shapes.empty()) continue;
      sim::BodyParams b;
      for (const hand::LinkShape& s : link.shapes) b.shapes.push_back({s.shape, s.X_LS});
      b.X_WB = h.X_WL[li];
      b.group = kHandGroup;
      b.mask = kPartGroup;
      const auto it = std::find_if(h.links.begin(), h.links.end(),
                                   [&](const ContactLink& c) { return c.link == li; });
      if (it == h.links.end()) {
        // fixed: the palm, links without contact, and links whose contact normals cancel
        link_body[li] = world.AddBody(b);
        continue;
      }
      double volume = 0;
      for (const hand::LinkShape& s : link.shapes) volume += ShapeVolume(s.shape);
      b.mass = std::max(p.link_density * volume, min_link_mass);
      b.inertia_B = BoxInertia(b.shapes, b.mass);
      const int body = world.AddBody(b);
      link_body[li] = body;
      // constraint frame F at the link origin, x along the push direction
      sim::JointParams j;
      j.parent = -1;
      j.child = body;
      j.X_WJ = PushFrame(it->u_W, h.X_WL[li].translation());
      const double d = p.squeeze_depth_m;
      sim::JointAxis& x = j.axes[0];
      x.lower = -3 * d;  // yields up to 3 d (then stops), advances up to 2 d
      x.upper = 2 * d;
      x.stiffness = k;
      x.damping_ratio = 1;
      x.equilibrium = it->share * d;  // presses with share * F
      world.AddJoint(j);
    }
  }
  sim::BodyParams b;
  b.hull = part.hull_B;
  b.mass = part.mass;
  b.inertia_B = part.principal_inertia;
  b.X_WB = part.X_WB;
  b.friction = p.mu;  // combined friction = product with the hand's 1
  b.group = kPartGroup;
  b.mask = kHandGroup | kPartGroup;
  rig.part = world.AddBody(b);
  rig.squeeze_n = 0;
  for (const PreparedHand& h : grasp.hands)
    for (const ContactLink& c : h.links) rig.squeeze_n += c.share * p.max_finger_force_n;
  return rig;
}

}  // namespace graspsim::planner::shake_internal
