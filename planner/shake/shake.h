#pragma once
// The dynamic shake test of a grasp (README "Shake test"): in Bullet, the part held by the hand
// in its grasped pose while gravity turns through six directions of the palm frame and then
// oscillates. Shaking the hand with acceleration a(t) is, in the hand's frame, the same as adding
// -a(t) to gravity, so the palm stays fixed and the gravity vector moves.
//
// Hand model: the palm and every link without a contact are fixed bodies. Every link with a
// contact is a dynamic body tied to the palm by a 6-DOF constraint that is rigid except along
// its push direction (the mean inward contact normal), where a spring with its rest point
// `squeeze_depth_m` inside the part presses with `max_finger_force_n` at the grasped pose (so a
// finger squeezes with a bounded force and yields under load, like a joint position controller
// with a torque limit). The part: a dynamic body with the given mass, centre of mass and
// inertia, whose collision shape is the convex hull of its mesh.
//
//   planner::ShakePart part{mesh_W, 0.2, p_WCm};
//   planner::ShakeOutcome r = planner::ShakeTest(hand, grasp, part, scene.shake.params);

#include <Eigen/Core>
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

/// Parameters of the test; lengths in m, times in s, forces in N.
struct ShakeParams {
  double duration_s = 1.0;        ///< hold time per gravity direction (after settling)
  double oscillation_s = 2.0;     ///< duration of the oscillation phase (0: none)
  double gravity = 9.81;          ///< magnitude (m/s^2)
  double amplitude = 5.0;         ///< oscillation acceleration amplitude (m/s^2)
  double frequency_hz = 2.0;      ///< oscillation frequency
  double slip_m = 0.01;           ///< the part falls when its centre of mass moves more than this
  double slip_angle_rad = 0.17453292519943295;  ///< ... or it turns more than this
  double max_finger_force_n = 30; ///< squeeze of each contact link at the grasped pose
  double mu = 0.5;                ///< Coulomb friction between hand and part
  double timestep_s = 1.0 / 480;  ///< fixed step
  double settle_s = 0.1;          ///< zero-gravity squeeze before each direction
  double ramp_s = 0.05;           ///< gravity ramps linearly from 0 over this time
  double squeeze_depth_m = 0.005; ///< spring rest point inside the part along the push direction
  double link_density = 1100;     ///< kg/m^3 of the moving links (soft tissue + bone ~ 1.1 g/cm^3)
  double part_density = 1000;     ///< kg/m^3, for ShakePartFromMesh when the scene gives no mass
};

/// One gravity phase of the test, in the order run: "+x", "-x", "+y", "-y", "+z", "-z" (palm
/// axes), then "oscillate".
struct ShakePhase {
  std::string name;
  Eigen::Vector3d gravity_dir_W = Eigen::Vector3d::Zero();  ///< unit (the mean for "oscillate")
  double start_s = 0;            ///< start on the test's timeline
  double slip_m = 0, slip_angle_rad = 0;   ///< largest in this phase (until it fell)
  std::optional<double> fell_at_s;         ///< timeline time when it exceeded a limit
};

struct ShakeReport {
  ShakeOutcome outcome;
  std::vector<ShakePhase> phases;
};

/// Runs every phase, each from the grasped pose (independent trials, concatenated on one
/// timeline: phase k starts where k-1 ended, each lasting settle_s + duration_s). A phase stops
/// when the part exceeds slip_m or slip_angle_rad. passed = no phase exceeded; slip = the
/// largest over all phases; time_to_fall_s = the first exceedance. Deterministic: fixed step,
/// fresh world per phase. Throws InputError for a grasp whose joints do not match the hand's
/// DOF count, a contact whose link is not a hand link, a bad part (no triangles, mass <= 0,
/// non-finite values) or bad parameters.
ShakeReport ShakeTestReport(const hand::HandModel& hand, const GraspResult& grasp,
                            const ShakePart& part, const ShakeParams& params);

/// ShakeTestReport(...).outcome.
ShakeOutcome ShakeTest(const hand::HandModel& hand, const GraspResult& grasp,
                       const ShakePart& part, const ShakeParams& params);

/// The part of a scene for the shake test: the mesh (scaled, in its world pose X_WP), the
/// scene's mass (or part_density x the enclosed volume) and centre of mass (or the solid's).
ShakePart ShakePartFromMesh(const sim::TriangleMesh& mesh_P, const Eigen::Isometry3d& X_WP,
                            std::optional<double> mass, std::optional<Eigen::Vector3d> p_PCm,
                            double part_density);

}  // namespace graspsim::planner
