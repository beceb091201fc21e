// Warnings of check and plan: what looks wrong but does not stop the command (a part in the
// wrong units, an approach point far off the part). The CLI's --strict makes them errors.
#include <optional>
#include <string>
#include <vector>

#include "planner/app/app.h"
#include "planner/approach.h"
#include "planner/scale_check.h"

namespace graspsim::app {

std::optional<std::string> MeshScaleWarning(const MeshCheck& check, double hand_length_m,
                                            const std::string& unit_setting) {
  if (!check.prepared || (check.role != "part" && check.role != "mesh")) return std::nullopt;
  const sim::Aabb& bounds = check.prepared->report.mass.bounds;
  if (!bounds.valid()) return std::nullopt;
  const std::optional<planner::ScaleWarning> w =
      planner::CheckPartScale(bounds.extent(), hand_length_m, check.scale, unit_setting);
  if (!w) return std::nullopt;
  return w->message;
}

std::vector<std::string> PlanWarnings(const planner::SceneSpec& scene, const SceneMeshes& meshes) {
  std::vector<std::string> warnings;
  const double hand_length = SceneHand(scene).size().length_m;
  const sim::Aabb& bounds = meshes.part_report.mass.bounds;
  if (bounds.valid()) {
    if (const auto w = planner::CheckPartScale(bounds.extent(), hand_length,
                                               scene.part.mesh_scale, "mesh_units")) {
      warnings.push_back(w->message);
    }
  }
  // a suggested approach lies on the part by construction (and resolving it colours the part)
  if (scene.approach && scene.approach->kind == planner::ApproachSpec::Kind::kPoint) {
    const planner::ApproachRequest request = SceneApproach(scene, meshes);
    const Eigen::Isometry3d X_WP =
        scene.assembly_path.empty() ? scene.part.X_WP : scene.assembly_path.front();
    const planner::ApproachLine line = planner::ResolveApproach(request, meshes.part_P, X_WP);
    if (const auto w = planner::ApproachPointWarning(request.point_W, line.p_W, hand_length)) {
      warnings.push_back(*w);
    }
  }
  return warnings;
}

}  // namespace graspsim::app
