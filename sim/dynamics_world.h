#pragma once
// Rigid-body dynamics for the shake test, backed by Bullet (double precision); no Bullet type
// appears here. Bodies are compounds of convex primitives or one convex hull; static bodies may
// also be an exact triangle mesh (the CollisionMesh's BVH, shared read-only between worlds).
// Joints tie a body to another body (or to the world) with six axes in a joint frame J, each
// locked, free within a range, sprung, or turned by a torque-limited PD drive. An articulation
// is a tree of bodies on a floating base joined by revolute joints in reduced coordinates
// (Featherstone's algorithm: its joints cannot drift apart, whatever the mass ratios), each
// joint optionally turned by a torque-limited drive.
//
//   sim::DynamicsWorld w({.timestep_s = 1.0 / 240});
//   const int part = w.AddStaticMesh(mesh, X_WM, 0.5);
//   const int palm = w.AddBody(palm_body);
//   w.SetBodyAcceleration(palm, g_W);
//   for (int s = 0; s < n; ++s) w.Step();
//
// One world per thread; a world is deterministic (same calls, same results, bit for bit).

#include <Eigen/Geometry>
#include <array>
#include <memory>
#include <optional>
#include <utility>
#include <vector>

#include "sim/collision_world.h"

namespace graspsim::sim {

/// A convex hull prepared once (shrunk by its margin, its faces and vertex graph) and shared
/// read-only by every world that uses it (PrepareHull).
struct PreparedHull;

/// The convex hull of points_B (a body frame) for BodyParams::hull: Bullet's collision margin
/// margin_m taken from inside it. Throws InputError for fewer than 4 points, a non-finite point
/// or margin, or flat points.
std::shared_ptr<const PreparedHull> PrepareHull(const std::vector<Eigen::Vector3d>& points_B,
                                                double margin_m);

/// Solver settings of a world.
struct DynamicsParams {
  double timestep_s = 1.0 / 240;  ///< fixed step (s), > 0
  int solver_iterations = 30;     ///< sequential-impulse iterations per step, >= 1
  /// Bullet's own collision algorithms (the implementation before issue 11, for benchmarks):
  /// every triangle of a primitive's bounds through GJK, hull support by a dot product with
  /// every vertex. Slower; the hull's contacts are the same up to its ties, a primitive's on a
  /// mesh are GJK's (micrometres off the exact ones the fast algorithm makes, and in the mesh's
  /// order, which can lose the deepest: sim/primitive_mesh_algorithm.h).
  bool reference_collision = false;
};

/// A convex primitive fixed to a body at X_BS in the body frame B.
struct BodyShape {
  ConvexShape shape = Capsule(0.01, 0.0);
  Eigen::Isometry3d X_BS = Eigen::Isometry3d::Identity();
};

/// A rigid body. Its frame B is at its centre of mass with principal axes, so that its inertia
/// is the diagonal `inertia_B`. Collision shape: `hull` when set (PrepareHull), else `shapes`
/// (a compound).
struct BodyParams {
  std::vector<BodyShape> shapes;
  std::shared_ptr<const PreparedHull> hull;
  double mass = 0;                                    ///< kg; 0 = static
  Eigen::Vector3d inertia_B = Eigen::Vector3d::Zero();  ///< principal moments (kg m^2)
  Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();
  double friction = 1;  ///< Coulomb coefficient; a contact's is the product of both bodies'
  /// Torsional friction about the contact normal (a soft contact's patch): a contact resists
  /// turning about its normal with up to (this x the other body's friction + the other's value x
  /// this body's friction, Bullet's combination; a length, m) x its normal force.
  double spinning_friction = 0;
  /// Rolling resistance (a soft contact's patch): a contact resists turning about an axis in
  /// its plane with up to (this x the other body's friction + the other's value x this body's
  /// friction, Bullet's combination; a length, m) x its normal force. Rigid bodies only (an
  /// articulation's links do not roll-resist; its base's value must still be >= 0).
  double rolling_friction = 0;
  int group = 1;        ///< collision group bits
  int mask = -1;        ///< groups this body collides with (both sides must agree)
};

/// One axis of a joint, in the joint frame J: axes 0-2 translate along x, y, z of J (m), axes
/// 3-5 turn about them (rad; Bullet's XYZ Euler angles of the child's J relative to the
/// parent's, so keep the y angle within +-90 deg). The default is locked.
struct JointAxis {
  double lower = 0, upper = 0;  ///< range; lower == upper: locked; lower > upper: free
  /// Spring towards `equilibrium` with `stiffness` (N/m or N m/rad) and `damping_ratio`
  /// (relative to critical for the child's mass), when stiffness > 0.
  double stiffness = 0, damping_ratio = 0, equilibrium = 0;
  /// Effort-limited drive of the axis (a position controller with a feed-forward torque or
  /// force), when set: each step its effort is
  ///   tau = clamp(feedforward + stiffness (target - position), -max_effort, max_effort)
  /// (N m for an angular axis, angle in rad, positive = the child turned about +axis relative
  /// to the parent; N for a linear one, offset in m, positive = the child moved along +axis),
  /// applied by Bullet's joint motor as an implicit constraint: at most |tau|, in tau's sense,
  /// and only until the axis moves at tau / (stiffness time_constant_s) (so an unloaded drive
  /// settles where tau = 0 instead of overshooting).
  struct Drive {
    double target = 0;
    double feedforward = 0;
    double stiffness = 0;
    double max_effort = 0;
    double time_constant_s = 0.02;
  };
  std::optional<Drive> drive;
};

/// A joint between body `parent` (-1: the world) and body `child`; J given in the world frame at
/// the bodies' current poses.
struct JointParams {
  int parent = -1;
  int child = 0;
  Eigen::Isometry3d X_WJ = Eigen::Isometry3d::Identity();
  std::array<JointAxis, 6> axes;
};

/// One link of an articulation: a body hinged to its parent by a revolute joint through the
/// link's origin. Its frame L (at joint angle 0) is at its centre of mass with principal axes.
struct ArticulationLink {
  int parent = -1;  ///< -1: the base; else an earlier link of the same articulation
  Eigen::Isometry3d X_WL = Eigen::Isometry3d::Identity();  ///< the link's frame at angle 0
  Eigen::Vector3d axis_L = Eigen::Vector3d::UnitX();  ///< joint axis (unit, L); q > 0 turns L about it
  double mass = 0;                                    ///< kg, > 0
  Eigen::Vector3d inertia_L = Eigen::Vector3d::Zero();  ///< principal moments (kg m^2), > 0
  std::vector<BodyShape> shapes;  ///< collision shapes in L (none: the link does not collide)
  std::optional<JointAxis::Drive> drive;  ///< as JointAxis::Drive, angle = this joint's q
};

/// An articulation: a floating base (a dynamic compound body: `base.hull_B` must be empty) and
/// its links; friction, spinning friction, group and mask of the links are the base's.
struct ArticulationParams {
  BodyParams base;
  std::vector<ArticulationLink> links;
};

/// A world of rigid bodies, static meshes and joints, stepped with a fixed time step.
class DynamicsWorld {
 public:
  /// Throws InputError on a non-positive time step or iteration count.
  explicit DynamicsWorld(const DynamicsParams& params);
  ~DynamicsWorld();
  DynamicsWorld(const DynamicsWorld&) = delete;
  DynamicsWorld& operator=(const DynamicsWorld&) = delete;

  /// Adds a body; returns its index (bodies and static meshes share one index space). Throws
  /// InputError on a negative or non-finite mass, a dynamic body with a non-positive moment, a
  /// non-rigid pose, no shape at all, or a hull of fewer than 4 points.
  int AddBody(const BodyParams& body);
  /// Adds a static exact triangle mesh at X_WM (the mesh's BVH is shared, not copied), its
  /// friction, spinning and rolling friction as BodyParams'. Throws InputError on a null mesh, a
  /// bad pose or a friction value that is not a number >= 0.
  int AddStaticMesh(std::shared_ptr<const CollisionMesh> mesh, const Eigen::Isometry3d& X_WM,
                    double friction, int group = 1, int mask = -1, double spinning_friction = 0,
                    double rolling_friction = 0);
  /// Adds a joint; returns its index. Throws InputError on a bad body index or pose.
  int AddJoint(const JointParams& joint);
  /// Adds an articulation; returns the body index of its base; link i is body base + 1 + i.
  /// Throws InputError on a static or hull base, a link whose parent is not an earlier link, a
  /// non-positive link mass or moment, a non-unit axis, a bad pose or a bad drive.
  int AddArticulation(const ArticulationParams& articulation);

  /// Uniform acceleration field on body `index` (m/s^2, W), e.g. gravity; 0 at the start.
  void SetBodyAcceleration(int index, const Eigen::Vector3d& a_W);
  /// Constant external torque on body `index` (N m, W), applied every step until changed.
  void SetBodyTorque(int index, const Eigen::Vector3d& tau_W);
  /// Sets the time constant of every joint drive, of articulations and joints (JointAxis::Drive::
  /// time_constant_s: how fast an unloaded drive may turn, tau / (stiffness time_constant_s)).
  /// Throws InputError unless t_s is a positive number.
  void SetDriveTimeConstants(double t_s);
  /// Sets the feed-forward (N or N m) of the drive on axis `axis` (0-2 linear, 3-5 angular) of
  /// joint `joint` (AddJoint's index) from the next step on, e.g. a grip that follows a load.
  /// Throws InputError for an axis without a drive or a non-finite value.
  void SetJointDriveFeedforward(int joint, int axis, double feedforward);
  /// Mass of body `index` (kg; 0 for static bodies).
  double BodyMass(int index) const;
  /// Advances one time step (joint drives first, then Bullet's step).
  void Step();

  /// Pose of body `index` (its frame B: centre of mass, principal axes).
  Eigen::Isometry3d BodyPose(int index) const;
  /// Linear velocity of body `index`'s centre of mass (m/s, W).
  Eigen::Vector3d BodyVelocity(int index) const;
  /// Current angle or offset of axis `axis` (0-5) of joint `joint`.
  double JointPosition(int joint, int axis) const;
  /// Current angle (rad) of the joint of articulation link body `index`. Throws InputError for
  /// a body that is not an articulation link.
  double LinkJointAngle(int index) const;
  /// Pairs of bodies (a < b) whose contact manifolds hold a point closer than `max_distance`
  /// (m; negative = penetrating) after the last step.
  std::vector<std::pair<int, int>> TouchingPairs(double max_distance) const;
  /// Signed distance (m) from the point p_W to the surface of static mesh or hull body `index`:
  /// the distance to the nearest triangle for a mesh (unsigned), the signed distance to the
  /// hull's face planes grown by its margin for a hull (negative inside). Throws InputError for a
  /// body that is neither.
  double SurfaceDistance(int index, const Eigen::Vector3d& p_W) const;
  int num_bodies() const;
  double time_s() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace graspsim::sim
