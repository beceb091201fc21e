// Stage 5 of a sample: the grasped hand must clear every obstacle, at the grasp and at every
// pose of the assembly path (the hand carried rigidly with the part).
#include "planner/plan_stages.h"

namespace graspsim::planner {

std::optional<std::string> ObstacleRejection(const PlanModel& m, const HandQuery& query,
                                             const std::vector<Eigen::Isometry3d>& X_WL,
                                             double distance) {
  const PlanRequest& req = m.request;
  // at the grasp, touching counts
  for (int o = 1; o < query.num_meshes(); ++o) {
    if (query.Hits(X_WL, o, distance)) return "collides with obstacle " + req.obstacles[o - 1].name;
  }
  if (req.assembly_path.empty() || query.num_meshes() <= 1) return std::nullopt;
  const Eigen::Isometry3d X_PW = req.X_WP.inverse();
  for (std::size_t k = 0; k < req.assembly_path.size(); ++k) {
    const Eigen::Isometry3d X_move = req.assembly_path[k] * X_PW;  // carries the grasp along
    std::vector<Eigen::Isometry3d> X_k = X_WL;
    for (Eigen::Isometry3d& X : X_k) X = X_move * X;
    for (int o = 1; o < query.num_meshes(); ++o) {
      if (query.Hits(X_k, o, 0.0)) {
        return "collides with obstacle " + req.obstacles[o - 1].name + " at path pose " +
               std::to_string(k);
      }
    }
  }
  return std::nullopt;
}

}  // namespace graspsim::planner
