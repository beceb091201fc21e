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
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "planner/approach.h"
#include "planner/quality/quality.h"
#include "sim/collision_world.h"
#include "sim/triangle_mesh.h"

namespace graspsim::planner {

/// A fixed obstacle: a triangle mesh in its own frame B placed at X_WB.
struct PlanObstacle {
  std::string name;
  sim::TriangleMesh mesh_B;
  Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();
};

/// Which measure orders the grasps (the paper: epsilon, or volume for parts too large for one
/// hand).
enum class RankBy { kEpsilon, kVolume };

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
  double contact_tolerance = 1e-4;    ///< m: first contacts are located to within this
  /// m: largest motion of any hand point between two collision checks once the hand is near the
  /// part or an obstacle (below any link's radius, so no link passes through a surface)
  double step = 3e-3;
  /// m: the GCP starts this far before the snapped point along the approach line (farther when
  /// the open hand would otherwise reach the part)
  double standoff = 0.05;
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
  /// Friction cone and torque model; torque_origin in the world frame (m), usually the centre
  /// of mass X_WP * p_PCm.
  QualityParams quality;
};

}  // namespace graspsim::planner
