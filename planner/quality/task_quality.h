#pragma once
// Task-oriented grasp quality (the paper's future work): how much of a given load the grasp can
// resist per newton of finger force, instead of epsilon's "any wrench direction at once".
//   - gravity along an assembly path: the part's weight turns in the grasp's frame as the part
//     is carried through the path's poses; the grasp must hold it at every pose;
//   - a task wrench set (e.g. the insertion force along the path's last segment): the largest
//     multiple of every wrench in the set that lies inside the grasp wrench hull.
// Both use the hull of QualityParams' friction pyramids (normal component 1 per edge), so a
// value v means: with total normal force F over all contacts the grasp resists v * F of that load.
//
//   planner::TaskLoads loads = planner::GravityAlongPath(X_WP, path, {0, 0, -1});
//   loads.wrenches = task_wrenches_W;
//   planner::TaskQuality q = planner::EvaluateTaskQuality(contacts, params, p_WCm, loads);

#include <Eigen/Geometry>
#include <optional>
#include <vector>

#include "planner/quality/contact.h"
#include "planner/quality/quality.h"

namespace graspsim::planner {

/// A wrench the hand must exert on the part for the task: force f_W (N) and torque tau_W (N m)
/// about the quality's torque origin, world frame at the grasp pose.
struct TaskWrench {
  Eigen::Vector3d f_W = Eigen::Vector3d::Zero();
  Eigen::Vector3d tau_W = Eigen::Vector3d::Zero();
};

/// What the task asks of a grasp, in the world frame at the grasp (the part at its grasp pose).
struct TaskLoads {
  /// Unit gravity directions (the way the weight pulls), one per pose of the path; empty = no
  /// gravity figure.
  std::vector<Eigen::Vector3d> gravity_W;
  /// The task wrench set; empty = no task wrench figure.
  std::vector<TaskWrench> wrenches;
};

/// The gravity directions of a path in the frame of the grasp: with the part at X_WP_grasp when
/// grasped and at X_WP_k at pose k, the world's gravity g_W (any length > 0) pulls along
/// R_grasp R_k^T g_W / |g_W| relative to the grasped part. An empty path gives the grasp pose
/// alone. Throws InputError for a zero or non-finite g_W.
std::vector<Eigen::Vector3d> GravityAlongPath(const Eigen::Isometry3d& X_WP_grasp,
                                              const std::vector<Eigen::Isometry3d>& path,
                                              const Eigen::Vector3d& g_W);

/// Task figures of one grasp. Both are 0 for a grasp that is not force closure (or degenerate,
/// or when Qhull fails); unset when the loads do not ask for them.
struct TaskQuality {
  /// min over the gravity directions of the largest weight (N) held per newton of total normal
  /// force, the weight acting at the centre of mass
  std::optional<double> gravity_load;
  int worst_pose = -1;  ///< index into TaskLoads::gravity_W where gravity_load is reached
  /// largest s with s * w inside the hull for every task wrench w (per newton of normal force)
  std::optional<double> wrench_scale;
};

/// Task quality of the grasp: one full hull of the contacts' pyramid wrenches, then a ray from
/// the origin per load (RayScales). p_WCm is the part's centre of mass at the grasp (m). Throws
/// InputError for invalid params (ValidateQualityParams) or a non-finite p_WCm.
TaskQuality EvaluateTaskQuality(const std::vector<Contact>& contacts, const QualityParams& params,
                                const Eigen::Vector3d& p_WCm, const TaskLoads& loads);

}  // namespace graspsim::planner
