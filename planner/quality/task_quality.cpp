#include "planner/quality/task_quality.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "planner/quality/wrench_hull.h"
#include "sim/error.h"

namespace graspsim::planner {

std::vector<Eigen::Vector3d> GravityAlongPath(const Eigen::Isometry3d& X_WP_grasp,
                                              const std::vector<Eigen::Isometry3d>& path,
                                              const Eigen::Vector3d& g_W) {
  if (!g_W.allFinite() || !(g_W.norm() > 0))
    throw InputError("task quality: gravity must be a finite non-zero vector");
  const Eigen::Vector3d u_W = g_W.normalized();
  if (path.empty()) return {u_W};
  std::vector<Eigen::Vector3d> out;
  out.reserve(path.size());
  // gravity in the part frame at pose k, expressed back in the world at the grasp pose
  for (const Eigen::Isometry3d& X_WP_k : path)
    out.push_back(X_WP_grasp.linear() * (X_WP_k.linear().transpose() * u_W));
  return out;
}

TaskQuality EvaluateTaskQuality(const std::vector<Contact>& contacts, const QualityParams& params,
                                const Eigen::Vector3d& p_WCm, const TaskLoads& loads) {
  ValidateQualityParams(params);
  if (!p_WCm.allFinite()) throw InputError("task quality: centre of mass must be finite");
  TaskQuality out;
  if (!loads.gravity_W.empty()) out.gravity_load = 0.0;
  if (!loads.wrenches.empty()) out.wrench_scale = 0.0;
  if (loads.gravity_W.empty() && loads.wrenches.empty()) return out;
  QualityParams cheap = params;
  cheap.need_volume = false;
  cheap.exact_nonclosure_epsilon = false;
  if (!EvaluateGrasp(contacts, cheap).force_closure) return out;

  // the wrench the hand must exert: against the weight (up), at the centre of mass
  const Eigen::Vector3d d = (p_WCm - params.torque_origin) / params.torque_scale;
  std::vector<Wrench> directions;
  for (const Eigen::Vector3d& g : loads.gravity_W) {
    const Eigen::Vector3d up = -g.normalized();
    Wrench w;
    w << up, d.cross(up);
    directions.push_back(w);
  }
  for (const TaskWrench& t : loads.wrenches) {
    Wrench w;
    w << t.f_W, t.tau_W / params.torque_scale;
    directions.push_back(w);
  }
  std::string error;
  const std::vector<double> scale = RayScales(GraspWrenches(contacts, params), directions, &error);
  if (!error.empty() || scale.size() != directions.size()) return out;
  const std::size_t ng = loads.gravity_W.size();
  if (ng > 0) {
    const auto worst = std::min_element(scale.begin(), scale.begin() + static_cast<long>(ng));
    out.gravity_load = *worst;
    out.worst_pose = static_cast<int>(worst - scale.begin());
  }
  if (!loads.wrenches.empty()) {
    double s = std::numeric_limits<double>::infinity();
    for (std::size_t k = ng; k < scale.size(); ++k) s = std::min(s, scale[k]);
    out.wrench_scale = std::isfinite(s) ? s : 0.0;
  }
  return out;
}

}  // namespace graspsim::planner
