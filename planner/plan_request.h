#pragma once
// Everything one grasp-planning run needs, as plain values in the world frame W: the part (mesh,
// pose, mass properties), the obstacles, an optional assembly path, the grip, the user's approach,
// the planner settings and the quality parameters. The hand model is passed to Plan separately.
//
// Frames and points: one letter each, everywhere in graspsim (Drake's notation: X_AB is the pose
// of frame B in frame A, p_AQ point Q measured in A, n_A / d_A a direction expressed in A).
//
//   | letter | frame or point                                                                   |
//   |--------|----------------------------------------------------------------------------------|
//   | W      | world                                                                            |
//   | P      | part: the object being grasped (its mesh's own frame)                            |
//   | B      | obstacle body (its mesh's own frame)                                             |
//   | M      | any mesh, in functions that take one whatever it is                              |
//   | H      | hand: the palm, the hand model's root link                                       |
//   | L      | a hand link; J a joint frame on its parent link (X_LJ)                           |
//   | S      | a collision shape on a link (X_LS)                                               |
//   | G      | the grip's Grasp Center Point (X_HG; its (y+z)/sqrt2 is the approach direction)  |
//   | Cm     | point: the part's centre of mass (p_PCm, p_WCm)                                  |
//   | T      | point: the torque origin of the wrench space (p_WT; by default Cm)               |
//   | A      | point: the user's approach point (p_PA)                                          |
//   | C      | point: a contact on the part surface (p_WC)                                      |

#include <Eigen/Geometry>
#include <atomic>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "planner/approach.h"
#include "planner/quality/quality.h"
#include "planner/quality/task_quality.h"
#include "sim/collision_world.h"
#include "sim/triangle_mesh.h"

namespace graspsim::planner {

/// A fixed obstacle: a triangle mesh in its own frame B placed at X_WB.
struct PlanObstacle {
  std::string name;
  sim::TriangleMesh mesh_B;
  Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();
};

/// Which measure orders the usable grasps (ties broken by epsilon, then by id):
///   kEpsilon  the paper's epsilon (largest wrench ball inside the hull);
///   kVolume   hull volume (the paper, for parts too large for one hand);
///   kNatural  human-likeness (planner/natural.h): prefer it when a person will perform the grasp
///             (ergonomics, digital human studies) or when epsilon favours fingertip grasps;
///   kTask     the task quality (planner/quality/task_quality.h): the task wrench scale when the
///             request has task wrenches, else the gravity load along the assembly path.
enum class RankBy { kEpsilon, kVolume, kNatural, kTask };

/// How the hand approaches the part.
enum class ApproachMode {
  /// Until the GCP reaches the part surface or any link touches the part (the paper).
  kFirstContact,
  /// Power grips: on until the palm touches the part, fingers that meet the part first yielding
  /// (opening within their joint limits) as a compliant hand does; other grips as kFirstContact.
  kSeatPalm,
};

struct PlanSettings {
  std::uint64_t seed = 1;             ///< sample i draws from SampleSeed(seed, i)
  std::optional<int> grasps;          ///< number of samples to evaluate
  std::optional<double> time_s;       ///< wall-clock budget (s); the first limit reached stops
  int max_samples = 100000;           ///< cap on samples under a time budget alone
  int threads = 1;                    ///< worker threads (>= 1)
  /// rejected samples kept in the result per reason category (the lowest ids); the others are
  /// only counted. < 0 keeps every rejected sample (`plan --keep-rejected`).
  int rejected_examples = 3;
  RankBy rank_by = RankBy::kEpsilon;
  /// kFast: BVH walks and the fast quality; kReference: Bullet's contactPairTest and the full
  /// Qhull hull (the straightforward path the fast one is checked against).
  sim::QueryMode query_mode = sim::QueryMode::kFast;
  /// Fast path: also compute every grasp's hull volume (the full hull; about 3x slower). Always
  /// on with rank_by volume and in the reference path.
  bool compute_volume = false;
  /// Fast path: give grasps that are not force closure the full hull's (negative) epsilon, as
  /// the reference path does. false (default): one separating facet's distance, an upper bound
  /// <= 0 of it, enough to reject them and several times cheaper (QualityParams::
  /// exact_nonclosure_epsilon); force-closure grasps always get the exact epsilon.
  bool exact_rejected_epsilon = false;
  double contact_tolerance = 1e-4;    ///< m: first contacts are located to within this
  /// m: largest motion of any hand point between two collision checks once the hand is near the
  /// part or an obstacle (below any link's radius, so no link passes through a surface)
  double step = 3e-3;
  ApproachMode approach_mode = ApproachMode::kSeatPalm;
  /// After the first round of samples (uniform rolls), spend half of each later round near the
  /// rolls of the usable grasps found so far (DrawSampleNear); false: every roll uniform.
  bool sample_near_good_rolls = true;
  /// m: grasps closer than this (planner/grouping.h) are one group
  double group_distance = 0.04;
  /// The task quality (a full hull per grasp, several ms) is computed for the best grasp of each
  /// of the first `task_quality_groups` groups; with rank_by task, for every usable grasp.
  int task_quality_groups = 10;
  /// Stop after the first `diagnose_after` samples when all of them are rejected for one reason
  /// (0: never).
  int diagnose_after = 500;
  /// m: the GCP starts this far before the snapped point along the approach line (farther when
  /// the open hand would otherwise reach the part)
  double standoff = 0.05;
  /// Also give the grasps rejected only for "not force closure" their palm gap and
  /// human-likeness (two-hand planning pairs such grasps, planner/two_hands.h).
  bool score_unclosed = false;
  /// When set, the run stops starting samples once it reads true and returns the samples done
  /// so far (a prefix 0..k-1, as under a time budget); not owned.
  const std::atomic<bool>* cancel = nullptr;
};

struct PlanRequest {
  sim::TriangleMesh part_mesh_P;      ///< outward-oriented part mesh, part frame P (m)
  /// Part pose where the grasp is planned (for an assembly, the path's start, where the hand
  /// picks the part up).
  Eigen::Isometry3d X_WP = Eigen::Isometry3d::Identity();
  double mass = 1.0;                  ///< kg
  Eigen::Vector3d p_PCm = Eigen::Vector3d::Zero();  ///< centre of mass, part frame (m)
  std::vector<PlanObstacle> obstacles;
  /// Part poses X_WP along the assembly path, start to goal; the grasped hand moves with the
  /// part and must not hit an obstacle at any of them. Empty: no path.
  std::vector<Eigen::Isometry3d> assembly_path;
  std::string grip;                   ///< name of a grip of the hand model
  ApproachRequest approach;           ///< world frame
  PlanSettings settings;
  /// Gravity (m/s^2, world frame): the task quality's weight along the assembly path.
  Eigen::Vector3d gravity_W{0, 0, -9.81};
  /// Task wrench set (force N, torque N m about quality.torque_origin), world frame at the grasp
  /// pose; empty: no task wrench figure.
  std::vector<TaskWrench> task_wrenches;
  /// Friction cone and torque model; torque_origin in the world frame (m), usually the centre
  /// of mass X_WP * p_PCm.
  QualityParams quality;
};

}  // namespace graspsim::planner
