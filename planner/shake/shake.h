#pragma once
// The dynamic shake test of a grasp (README "Shake test"): in Bullet (through sim's dynamics
// world), the part held by the hand in its grasped pose while gravity turns through six
// directions of the palm frame and then oscillates. Shaking the hand with acceleration a(t) is,
// in the hand's frame, the same as adding -a(t) to gravity.
//
// Exact mode (opt-in, see ShakeMode): the part is its exact triangle mesh, static (Bullet's BVH mesh, so
// every planned contact lies on the surface the fingers touch, concave parts included), and the
// hand is the body that moves: an articulation (Featherstone, reduced coordinates) whose palm
// carries the part's mass and inertia about the part's centre of mass and feels the reversed
// gravity and shake. Every DOF of a finger with a contact is a revolute joint driven by a
// torque-limited position servo (the joint's strength, from published human data), squeezing
// with the force a person would use for the part's weight; the skin's contacts are soft (they
// resist turning about their normal).
// Links mode (opt-in): the exact mesh and the moving hand too, but each contact link is a body of
// its own on three linear drives from the palm, each capped by the finger's joint torques through
// J^T at the contact (no joint chain in the solver; 1/960 s and 200 iterations, kLinksTimestep).
// Its grip is set for the whole test (task_grip) and, where the contacts' friction can hold the
// load at all, presses the least total force that holds it at each moment plus a standing
// squeeze (least_force_grip).
// Hull mode (ShakeParams' default and the reference, the implementation before issue 11; scenes
// default to the links mode since session 15): the part is a dynamic convex
// hull, the palm is fixed, and each contact link is pressed by a spring along its contact normal.
//
//   planner::ShakePart part = planner::ShakePartFromMesh(mesh_P, X_WP, 0.2, {}, 1000);
//   planner::ShakeReport r = planner::ShakeTestReport(hand, grasp, part, params);
//   std::vector<planner::ShakeReport> all = planner::ShakeGrasps(hand, grasps, part, params, 4);
//   planner::ShakeReport two = planner::ShakeTestReport({right, &left}, pair_grasp, part, params);
//
// Two hands (a two-hand grasp, GraspResult::pair): both hands hold the part at once, each at its
// own palm pose and joint angles with its own contacts. Their squeeze is balanced over the union
// of their contacts; the gravity directions and the slip are those of the first hand's palm.
// Hull mode: both palms fixed, every contact link of either hand sprung. Exact mode: one moving
// body carries both palms (the hands keep their distance, as arms holding a part would), each
// hand's contact fingers driven at their joints.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <optional>
#include <string>
#include <vector>

#include "hand/hand_model.h"
#include "planner/results.h"
#include "sim/triangle_mesh.h"

namespace graspsim::planner {

/// The part as the shake test needs it, in the world frame of the grasp.
struct ShakePart {
  sim::TriangleMesh mesh;                    ///< vertices in the world frame (m)
  double mass = 0;                           ///< kg, > 0
  Eigen::Vector3d p_WCm = Eigen::Vector3d::Zero();  ///< centre of mass (m, W)
  /// Inertia about the centre of mass in world axes (kg m^2); unset = the solid enclosed by the
  /// mesh at uniform density (or, for an open mesh, the solid box of its bounds).
  std::optional<Eigen::Matrix3d> I_Cm_W;
};

/// Which collision shape and hand model the test uses (see the top of this file). A scene's
/// default (planner::ShakeSpec) is kExactLinks since session 15: the exact mesh and the moving
/// hand, each contact link its own body held to the palm by three drives capped by the finger's
/// joint caps through J^T (no joint chain in the solver); it agrees with epsilon on 85.7% of
/// issue 11's study (README "Shake test"). ShakeParams' own default stays kConvexHull, the
/// reference of the side-by-side benchmark. kExactMesh, the articulated hand, holds the ball's
/// fingertip grasps but fails the shipped cylinder's and the mug's force-closure grasps.
enum class ShakeMode { kExactMesh, kConvexHull, kExactLinks };

/// Parameters of the test; lengths in m, times in s, forces in N, torques in N m.
/// The hull mode's time step (s): its contact springs are explicit in Bullet.
inline constexpr double kHullTimestep = 1.0 / 480;
/// The exact mode's time step (s): its drives are implicit joint motors.
inline constexpr double kExactTimestep = 1.0 / 240;
/// The links mode's time step (s) and solver iterations: its drives join bodies of different
/// masses in Bullet's sequential-impulse solver, which converges only with both: at 1/240 s and
/// 40 iterations (or 1/480 s and 100) the cylinder scene's 5 best grasps crept out of a hand
/// with 100x the joint caps and a 300 N squeeze within 0.4-0.9 s; at 1/960 s and 200 they held
/// with at most 0.3 mm of slip (README "Shake test").
inline constexpr double kLinksTimestep = 1.0 / 960;
inline constexpr int kLinksSolverIterations = 200;

struct ShakeParams {
  ShakeMode mode = ShakeMode::kConvexHull;
  double duration_s = 1.0;        ///< hold time per gravity direction (after settling)
  double oscillation_s = 2.0;     ///< duration of the oscillation phase (0: none)
  double gravity = 9.81;          ///< magnitude (m/s^2)
  double amplitude = 5.0;         ///< oscillation acceleration amplitude (m/s^2)
  double frequency_hz = 2.0;      ///< oscillation frequency
  double slip_m = 0.01;           ///< the part falls when its centre of mass moves more than this
  double slip_angle_rad = 0.17453292519943295;  ///< ... or it turns more than this
  double max_finger_force_n = 30; ///< hull mode: squeeze of each contact link's spring
  double mu = 0.5;                ///< Coulomb friction between hand and part
  /// Fixed step (s): the hull mode's springs need kHullTimestep (a scene that picks the hull
  /// without a time step gets it); the exact mode holds at 1/240 s (kExactTimestep, likewise).
  double timestep_s = kHullTimestep;
  /// Constraint solver iterations per step (the contacts of a many-fingered grasp on the
  /// articulated hand need ~40: at 20 a ball held by the human hand's Spherical Grip turns
  /// 10 deg within 2 s of gravity, measured).
  int solver_iterations = 40;
  double settle_s = 0.1;          ///< zero-gravity squeeze before each direction
  /// Exact mode: the joint drives' time constant (s) during the settle, 10x the one they hold
  /// the load with (0.02 s): the fingers close the plan's 0-1 mm gaps at a tenth of the speed
  /// and the grip builds up over the settle, as in the preload phase of a human grasp (Johansson
  /// & Westling 1984), instead of striking the part (at 0.02 s the human hand's fingers hit it
  /// at up to 7.5 rad/s and knocked 62 of the 362 force-closure grasps of the agreement study
  /// out of the hand before any load: README "Shake test").
  double settle_drive_time_s = 0.2;
  double ramp_s = 0.05;           ///< gravity ramps linearly from 0 over this time
  double squeeze_depth_m = 0.005; ///< spring rest point inside the part along the push direction
  double link_density = 1100;     ///< kg/m^3 of the moving links (soft tissue + bone ~ 1.1 g/cm^3)
  double part_density = 1000;     ///< kg/m^3, for ShakePartFromMesh when the scene gives no mass
  // exact and links modes: the grip force and the fingers' strength
  /// The squeeze of each trial is the one a person would use for its load: the smallest total
  /// of the balanced squeeze at which, for every field of the trial (its gravity, ramp and
  /// shake), each contact link's force (its squeeze plus its share of the load: the least-norm
  /// contact forces that hold the part's weight and field about its centre of mass) stays inside
  /// its friction cone narrowed by grip_safety (mu / 1.4): the ~40% margin people keep above the
  /// slip force at each digit (Westling & Johansson 1984, Exp Brain Res 53:277), for the load
  /// they expect (grip force follows load force in phase when the hand moves: Flanagan & Wing
  /// 1993, Exp Brain Res 95:131) and the surface they feel (the grip adapts to the contact
  /// surface's angle: Jenmalm & Johansson 1997, J Neurosci 17:4486). At least
  /// min_grip_force_n. Scaled down as a whole so that no joint needs more than 70% of its torque
  /// cap for it (the rest of the cap holds the load).
  double grip_safety = 1.4;
  double min_grip_force_n = 1.0;
  /// Links mode: the grip reflex. Once the part has moved more than reflex_slip_m
  /// or turned more than reflex_slip_rad relative to the palm since gravity began in a trial,
  /// the squeeze rises, after reflex_latency_s, linearly over reflex_rise_s to the largest the
  /// caps allow for it (kSqueezeCapShare, 70%, of the binding joint's cap) and stays there for
  /// the rest of the trial: the catch-up response of a human grip to a slip, a grip-force
  /// increase about 70 ms after the slip (Johansson & Westling 1987, Exp Brain Res 66:141). The
  /// rise time and the thresholds are our assumptions. false: the squeeze stays as set. (Not in
  /// the exact mode: its articulated hand lets go of the part when the squeeze rises under
  /// load; measured on the ball's 10 best Spherical Grip grasps: 9 held without, 0 with it.)
  bool grip_reflex = true;
  double reflex_slip_m = 0.001;
  double reflex_slip_rad = 0.017453292519943295;  // 1 deg
  double reflex_latency_s = 0.07;
  double reflex_rise_s = 0.1;
  /// Links mode: each contact link's drive also presses its share of the load the part feels,
  /// in phase with it (the least-norm contact forces that hold the part's weight and shake about
  /// its centre of mass, plus the field on the link itself): the anticipatory coupling of grip
  /// and load forces (Flanagan & Wing 1993). false: the drives press the squeeze only and the
  /// load is held by their stiffness as the link is pushed from its place.
  bool follow_load = true;
  /// Links mode: the grip is set for the whole test, as a person grips a part for a task they
  /// know (Johansson & Westling 1988, Exp Brain Res 71:59: the grip force is programmed from the
  /// load expected): every trial presses the squeeze the largest field of any trial needs (its
  /// gravity, ramp and shake), not only its own. false: each trial's own (before session 15).
  bool task_grip = true;
  /// Links mode with follow_load, when the contacts' narrowed cones (mu / grip_safety) can hold
  /// every field of the grip's trials: each contact link's drive presses, in phase with the load,
  /// its share of the least total normal force that holds the part's load at that moment (the
  /// grasp-force optimisation of Kerr & Roth 1986 on the linearised cones: shake_internal::
  /// LoadGrip), plus a standing balanced squeeze of standing_grip times that force's peak (at
  /// least min_grip_force_n). Both are scaled down together to 70% of the binding joint's cap.
  /// false, or out of the cones' reach: the balanced squeeze set by the grip rule above plus the
  /// least-norm shares of the load (before session 15).
  bool least_force_grip = true;
  double standing_grip = 1.0;
  /// Largest joint torques, the fingers' maximal strength. Purves & Berme (1980, J Biomed Eng
  /// 2:285) measured the index finger's joint loads while twisting a jar lid as hard as people
  /// could: up to 1.0 N m at the MCP and 0.6 N m at the PIP joint, abduction "of comparable
  /// magnitude" (the ratios kept here). With those as caps an index fingertip, ~90 mm from its
  /// MCP, presses at most ~11 N across the finger, under a third of the index finger's 37 N in a
  /// maximal power grip (32.2% of 114.9 N over four fingers: Li 2002, J Hand Surg 27A:886), so
  /// the caps are 3x theirs:
  /// MCP 3.0, PIP 1.8 N m; DIP 0.9 N m (half the PIP, an assumption). Joints are matched by
  /// name: "*dip*", "*pip*" or "*_ip" (thumb IP), "*mcp*" or "*cmc*"; any other joint (robot
  /// hands) gets other_torque_nm.
  double mcp_torque_nm = 3.0;
  double pip_torque_nm = 1.8;
  double dip_torque_nm = 0.9;
  double other_torque_nm = 1.0;
  /// Each finger bone weighs at most this fraction of the part (the palm carries the rest, so
  /// the hand as a whole has the part's mass; lighter bones make Bullet's iterative solver
  /// converge worse on the palm-bone chains). At most 0.1.
  double bone_mass_fraction = 0.05;
  /// Radius (m) of the skin's contact patch (fingers are soft): a contact resists turning about
  /// its normal with up to 2/3 mu a N (uniform pressure on a disc of radius a), so that two
  /// opposing fingertips hold a part about the line between them. Links mode: it also resists
  /// rolling (turning about an axis in its plane) with up to a/4 N: the moment of a patch on a
  /// bed of springs whose pressure, tilted, just reaches zero at its edge (p ~ 1 + x/a over the
  /// disc); without it a rigid fingertip on a part's edge (a cylinder's rim) rolls over it under
  /// any moment. 0: point contacts.
  double contact_patch_radius_m = 0.005;
  /// Links mode: whether the patch resists rolling (above); false: it resists spinning only, as
  /// before session 14 (for comparisons: shake_bench --agreement --rolling=0).
  bool patch_rolling = true;
  /// > 0: record the part's motion relative to the palm about every this many seconds of the
  /// timeline (ShakeReport::trajectory, for replaying the test); 0: record nothing.
  double record_period_s = 0;
  /// true: record the three moments of the strip picture into ShakeOutcome::strip_frames (only
  /// those: a few poses per phase). A failing trial then runs on, unjudged, for
  /// strip_after_fall_s after its fall (or until the part is 5 times the limits away) for the
  /// strip's last picture; the outcome is bitwise the same as without recording.
  bool record_strip = false;
  double strip_after_fall_s = 0.1;
  /// Bullet's own, slower collision algorithms (sim::DynamicsParams::reference_collision): the
  /// implementation before issue 11's speed-up, for the side-by-side benchmark.
  bool reference_collision = false;
  /// A gravity phase stops once the part is at rest relative to the palm after the ramp (it
  /// moved less than 1/1000 of the slip limits in the last 0.05 s, and at that rate would stay
  /// within them for twice the rest of the phase): the constant field cannot move it further.
  /// Its slip and angle are then the largest until that moment. The oscillation runs in full.
  bool stop_when_settled = true;
};

/// A mode's own step and solver iterations (above; the other modes keep ShakeParams' 40), for a
/// scene or bench that names the mode only.
inline double DefaultTimestep(ShakeMode mode) {
  return mode == ShakeMode::kConvexHull   ? kHullTimestep
         : mode == ShakeMode::kExactLinks ? kLinksTimestep
                                          : kExactTimestep;
}
inline int DefaultSolverIterations(ShakeMode mode) {
  return mode == ShakeMode::kExactLinks ? kLinksSolverIterations : ShakeParams{}.solver_iterations;
}

/// One gravity phase of the test, in the order run: "+x", "-x", "+y", "-y", "+z", "-z" (palm
/// axes), then "oscillate".
struct ShakePhase {
  std::string name;
  Eigen::Vector3d gravity_dir_W = Eigen::Vector3d::Zero();  ///< unit (the mean for "oscillate")
  double start_s = 0;            ///< start on the test's timeline
  double slip_m = 0, slip_angle_rad = 0;   ///< largest in this phase (until it fell)
  std::optional<double> fell_at_s;         ///< timeline time when it exceeded a limit
  bool fell_while_squeezing = false;       ///< it fell before gravity began
  bool fell_by_rotation = false;           ///< the angle limit, not the slip limit, was exceeded
  Eigen::Vector3d slip_direction_H = Eigen::Vector3d::Zero();  ///< at the fall or the worst
  double worst_s = 0;                      ///< timeline time of the largest slip
  int contacts_touching_at_end = 0;        ///< contact links touching the part at its end
  double squeeze_n = 0;                    ///< the squeeze the hand aimed for in this trial (N)
  /// exact and links modes: the squeeze the trial's load needs by the grip rule (N, before the
  /// caps): above squeeze_n when the fingers' strength (70% of the binding joint's cap) limits
  /// the grip below what the load needs; 0 in the hull mode
  double grip_needed_n = 0;
  std::optional<double> reflex_at_s;       ///< timeline time of the slip that set off the grip
                                           ///< reflex (links mode), if one did
};

/// One recorded instant of the test (ShakeParams::record_period_s): where the part is relative
/// to the palm, drawn with the palm kept at its grasped pose.
struct ShakeFrame {
  double t_s = 0;        ///< timeline time
  int phase = 0;         ///< index into ShakeReport::phases
  /// Rigid motion of the part in the grasp's world frame with the palm held at its grasped pose:
  /// the part's points are at D_W * p_W (p_W as grasped). Identity at the grasp.
  Eigen::Isometry3d D_W = Eigen::Isometry3d::Identity();
  Eigen::Vector3d gravity_W = Eigen::Vector3d::Zero();  ///< field on the part (m/s^2, with shake)
};

struct ShakeReport {
  ShakeOutcome outcome;
  std::vector<ShakePhase> phases;
  /// The part's motion relative to the palm, in timeline order (each phase from the grasp, its
  /// last frame at its end or its fall); empty unless params.record_period_s > 0.
  std::vector<ShakeFrame> trajectory;
};

/// The hands of the test: `first` holds a one-hand grasp; a two-hand grasp (GraspResult::pair)
/// needs `second` too (the model of pair->second). Neither is owned: both outlive the call.
struct ShakeHands {
  ShakeHands(const hand::HandModel& first_hand, const hand::HandModel* second_hand = nullptr)
      : first(&first_hand), second(second_hand) {}
  const hand::HandModel* first;
  const hand::HandModel* second;
};

/// Runs every phase, each from the grasped pose (independent trials, concatenated on one
/// timeline: phase k starts where k-1 ended, each lasting settle_s + duration_s). A phase stops
/// when the part exceeds slip_m or slip_angle_rad, or (stop_when_settled) once it is at rest.
/// passed = no phase exceeded; slip = the largest over all phases; time_to_fall_s = the first
/// exceedance. Deterministic: fixed step, fresh world per phase. Throws InputError for a grasp
/// whose joints do not match the hand's DOF count, a contact whose link is not a hand link, a
/// bad part (no triangles, mass <= 0, non-finite values) or bad parameters, a two-hand grasp
/// without hands.second or a one-hand grasp with it.
ShakeReport ShakeTestReport(const ShakeHands& hands, const GraspResult& grasp,
                            const ShakePart& part, const ShakeParams& params);

/// ShakeTestReport for every grasp, over `threads` worker threads (>= 1); the part's collision
/// mesh is built once. Results are in the order of `grasps` and bitwise independent of the
/// thread count. Throws like ShakeTestReport (the first bad grasp), or InputError for threads < 1.
std::vector<ShakeReport> ShakeGrasps(const ShakeHands& hands,
                                     const std::vector<GraspResult>& grasps,
                                     const ShakePart& part, const ShakeParams& params,
                                     int threads);

/// ShakeTestReport(...).outcome.
ShakeOutcome ShakeTest(const ShakeHands& hands, const GraspResult& grasp,
                       const ShakePart& part, const ShakeParams& params);

/// The part of a scene for the shake test: the mesh (scaled, in its world pose X_WP), the
/// scene's mass (or part_density x the enclosed volume) and centre of mass (or the solid's).
ShakePart ShakePartFromMesh(const sim::TriangleMesh& mesh_P, const Eigen::Isometry3d& X_WP,
                            std::optional<double> mass, std::optional<Eigen::Vector3d> p_PCm,
                            double part_density);

}  // namespace graspsim::planner
