#pragma once
// Internal to planner/shake: the part and the hand of one shake phase placed in a
// sim::DynamicsWorld, for the exact mode (static exact mesh, moving hand driven at its joints)
// and the hull mode (the reference: dynamic convex hull, fixed palm, sprung contact links).

#include <Eigen/Geometry>
#include <memory>
#include <vector>

#include "hand/hand_model.h"
#include "planner/quality/wrench_hull.h"
#include "planner/shake/shake.h"
#include "sim/collision_world.h"
#include "sim/dynamics_world.h"

namespace graspsim::planner::shake_internal {

/// The part, prepared once per part: its principal frame B at the centre of mass, and the shape
/// the mode collides with.
struct PreparedPart {
  Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();
  Eigen::Vector3d principal_inertia = Eigen::Vector3d::Zero();
  double mass = 0;
  std::shared_ptr<const sim::CollisionMesh> mesh_W;  ///< exact mode: the mesh, world frame
  std::shared_ptr<const sim::PreparedHull> hull_B;   ///< hull mode: the hull, shrunk by kHullMargin
};

/// A link of the grasp that has contacts: its hand (index into PreparedGrasp::hands), its push
/// direction (mean inward normal, unit), the mean contact point, its balanced squeeze force
/// (relative units, normal component >= 1, inside the friction cone) and its normal share of the
/// squeeze (largest 1, over the links of every hand).
struct ContactLink {
  int link = 0;
  Eigen::Vector3d u_W = Eigen::Vector3d::Zero();
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();
  Eigen::Vector3d f_W = Eigen::Vector3d::Zero();
  double share = 1;
};

/// One hand of a grasp, checked and prepared: its model, palm and link poses, contact links.
struct PreparedHand {
  const hand::HandModel* model = nullptr;
  Eigen::Isometry3d X_WH = Eigen::Isometry3d::Identity();
  std::vector<Eigen::Isometry3d> X_WL;
  std::vector<ContactLink> links;            ///< links with contacts whose normals do not cancel
};

/// A grasp, checked and prepared once: its hands (one, or two for a two-hand grasp; the first's
/// palm frame is the test's) and every planned contact point.
struct PreparedGrasp {
  std::vector<PreparedHand> hands;
  std::vector<Eigen::Vector3d> contact_points_W;
  int contact_link_count = 0;                ///< distinct links named by the contacts (all hands)
  const Eigen::Isometry3d& X_WH() const { return hands.front().X_WH; }
};

/// Exact mode: time constant (s) of the joint drives once gravity acts (JointAxis::Drive): they
/// follow a part moving away at up to tau / (stiffness x this), 7.5 rad/s for 0.3 N m at an MCP.
inline constexpr double kHoldDriveTime = 0.02;

/// Collision margin of the hull in the hull mode (m); the hull is shrunk by it first.
inline constexpr double kHullMargin = 0.0005;

/// Links mode: a contact link's drive, whose feed-forward follows the load (RunPhase): the
/// squeeze_J (N, J) times the grip reflex's factor plus load_J g, g the field on the part (W).
struct LinkLoad {
  int joint = -1;
  int contact = -1;                  ///< its index in ContactLinks (LoadGrip::Forces)
  Eigen::Matrix3d R_JW = Eigen::Matrix3d::Identity();
  Eigen::Vector3d squeeze_J = Eigen::Vector3d::Zero();
  Eigen::Matrix3d load_J = Eigen::Matrix3d::Zero();
};

/// Links mode: the contact forces that hold the part's load with the least total normal force,
/// each inside its friction cone narrowed by ShakeParams::grip_safety (planner::WrenchGauge over
/// the contact links' cone edges); the rig scales them by the fingers' strength
/// (Rig::load_grip_fit).
class LoadGrip {
 public:
  /// From the contact links (ContactLinks order), their cones' edges with mu (narrowed), the
  /// part's mass and centre of mass p_WC. ok() is false when Qhull found no 6D hull.
  LoadGrip(const std::vector<Eigen::Vector3d>& p_W, const std::vector<Eigen::Vector3d>& u_W,
           double mu, double mass, const Eigen::Vector3d& p_WC);
  bool ok() const { return gauge_.ok(); }
  /// Whether the contacts can hold the part against the field a_W at all (Forces' sum exerts it).
  bool Reaches(const Eigen::Vector3d& a_W) const;
  /// The last field solved for and its forces: a field along the same direction (a ramp, a
  /// constant gravity) scales them instead of solving again (the least force is homogeneous).
  struct Memo {
    Eigen::Vector3d a_W = Eigen::Vector3d::Zero();
    std::vector<Eigen::Vector3d> f_W;
  };
  /// The contact forces (W, on the part, one per contact link, unscaled) that hold the part
  /// against the field a_W (m/s^2): they exert -mass a_W about the centre of mass. With a memo
  /// (one per thread), solved again only when the field turns.
  void Forces(const Eigen::Vector3d& a_W, std::vector<Eigen::Vector3d>& f_W,
              Memo* memo = nullptr) const;

 private:
  LoadGrip(const std::vector<Wrench>& edges, double mass);
  void Solve(const Eigen::Vector3d& a_W, std::vector<Eigen::Vector3d>& f_W) const;
  WrenchGauge gauge_;
  std::vector<Eigen::Vector3d> edge_force_;  // every cone edge's force, 8 per contact link
  double mass_ = 0;
};

/// Links mode: what the trials of one grasp share (one per grasp, on the thread that runs its
/// trials): its least-force grip, built once, and the grip set for the last fields (the task
/// grip's fields are every trial's).
struct GripCache {
  bool grip_built = false;
  std::shared_ptr<const LoadGrip> grip;  ///< null: no 6D wrench hull
  bool set = false;
  std::vector<Eigen::Vector3d> fields_W;  ///< the fields the values below are for
  bool reached = false;                   ///< the least-force grip holds every one of them
  double squeeze = 0;                     ///< the balanced squeeze (N)
  /// least-force grip (reached): its peak total normal force (N), and the scale (<= 1 once
  /// clamped) at which it and the standing squeeze reach the caps' share
  double peak = 0, fit = 1;
};

/// What was placed in the world.
struct Rig {
  int part = -1;                 ///< the part's body
  int palm = -1;                 ///< exact mode: the moving palm body (carries the part's mass)
  std::vector<int> hand_bodies;  ///< exact mode: every dynamic hand body (palm first)
  /// body holding each link of each hand (-1: none), link_body[hand][link]
  std::vector<std::vector<int>> link_body;
  double squeeze_n = 0;          ///< total squeeze the hands aim for
  /// exact and links modes: the squeeze the trial's load needs by the grip rule (GripForce),
  /// before it is scaled down to the caps: above squeeze_n when the fingers' strength limits it
  double grip_needed_n = 0;
  /// links mode: the factor on the squeeze at which the first link drive needs
  /// kSqueezeCapShare of its cap, >= 1: how far the grip reflex may raise it
  double reflex_scale = 1;
  std::vector<LinkLoad> link_loads;  ///< links mode: every contact link's drive
  /// links mode, a force-closure grasp: the least-force grip that holds the load (LoadGrip); then
  /// each drive presses squeeze_J (times the reflex) + load_J g + load_grip_fit times its
  /// contact's LoadGrip force (load_grip_fit: the fingers' strength, <= 1)
  std::shared_ptr<const LoadGrip> load_grip;
  double load_grip_fit = 1;
};

/// Exact and links modes: the squeeze is the one a person would use for the fields fields_W
/// (m/s^2, W, on the part) of the trial: the smallest that holds each of them by the contact
/// links' friction with the safety margin ShakeParams::grip_safety (see GripForce in
/// shake_rig.cpp), scaled down to the caps.
///
/// Exact mode: the part as a static exact mesh; the hands as one articulation: its base the
/// palms (with the links of fingers without contact and of joints with less than 0.15 rad of
/// range) carrying the part's mass and inertia about its centre of mass, and one revolute link
/// per DOF of every finger with a contact, each driven by a torque-limited servo that presses
/// with the balanced squeeze at the grasped pose.
Rig BuildExactRig(sim::DynamicsWorld& world, const PreparedGrasp& grasp, const PreparedPart& part,
                  const ShakeParams& params, const std::vector<Eigen::Vector3d>& fields_W);

/// Links mode: the part as a static exact mesh; each hand's palm a rigid body (with every link
/// that has no contact) carrying the part's mass and inertia about its centre of mass, and each
/// contact link a body of its own held to the palm by three linear drives along its push
/// direction and two tangents (its turns locked): each presses with its share of the squeeze
/// and holds the link's grasped place with at most the force the finger's joint caps allow at
/// the contact in that direction (J^T: the cap of every joint of the finger over its lever).
/// `cache` (may be null): the grasp's GripCache, shared by its trials.
Rig BuildLinksRig(sim::DynamicsWorld& world, const PreparedGrasp& grasp, const PreparedPart& part,
                  const ShakeParams& params, const std::vector<Eigen::Vector3d>& fields_W,
                  GripCache* cache);

/// Links mode: the largest force (N) along unit v_W at p_W on link `link` of hand h that its
/// finger's joints can hold, each joint with range (not a metacarpal's few degrees) giving at
/// most its cap over `sharing[j]` (the contact links distal to it, so that all of them at their
/// caps at once stay within it): min over the joints of cap / (sharing |((p - o) x v) . e|),
/// at most kLinkForceCeiling (a force through every joint axis is held by the bones).
double LinkForceCap(const PreparedHand& h, const std::vector<int>& sharing, int link,
                    const Eigen::Vector3d& p_W, const Eigen::Vector3d& v_W,
                    const ShakeParams& params);

/// Links mode: the largest force of a contact link's drive (N), for a direction no joint resists.
inline constexpr double kLinkForceCeiling = 100;

/// Hull mode (the implementation before issue 11): the part as a dynamic convex hull, every
/// link without a contact fixed (of every hand), every contact link pressed by a spring along
/// its push direction.
Rig BuildHullRig(sim::DynamicsWorld& world, const PreparedGrasp& grasp, const PreparedPart& part,
                 const ShakeParams& params);

/// Joint torque limit (N m) of a hand joint, by its name (see ShakeParams).
double JointTorqueLimit(const std::string& joint, const ShakeParams& params);

}  // namespace graspsim::planner::shake_internal
