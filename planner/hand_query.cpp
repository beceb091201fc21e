// Collision queries of the hand's shapes, and where the open hand starts.
#include "planner/plan_stages.h"

namespace graspsim::planner {

int HandQuery::FirstHit(const std::vector<int>& which, const std::vector<Eigen::Isometry3d>& X_WL,
                        double margin) const {
  for (int mesh = 0; mesh < world_.num_meshes(); ++mesh)
    for (int i : which)
      if (world_.Intersects(*shapes_[i].shape, X_WL[shapes_[i].link] * shapes_[i].X_LS, mesh,
                            margin))
        return mesh;
  return -1;
}

std::vector<std::pair<int, int>> HandQuery::Touching(
    const std::vector<int>& which, const std::vector<Eigen::Isometry3d>& X_WL) const {
  std::vector<std::pair<int, int>> out;
  for (int i : which) {
    const int link = shapes_[i].link;
    bool seen = false;
    for (const auto& t : out) seen = seen || t.first == link;
    if (seen) continue;
    for (int mesh = 0; mesh < world_.num_meshes(); ++mesh) {
      if (world_.Intersects(*shapes_[i].shape, X_WL[link] * shapes_[i].X_LS, mesh, 0.0)) {
        out.emplace_back(link, mesh);
        break;
      }
    }
  }
  return out;
}

bool HandQuery::Hits(const std::vector<Eigen::Isometry3d>& X_WL, int mesh, double margin) const {
  for (const HandShape& s : shapes_)
    if (world_.Intersects(*s.shape, X_WL[s.link] * s.X_LS, mesh, margin)) return true;
  return false;
}

Eigen::Isometry3d StartPalmPose(const PlanModel& m, double roll) {
  Eigen::Isometry3d X_WG0 = Eigen::Isometry3d::Identity();
  X_WG0.linear() = GcpRotation(m.line.d_W, roll);
  X_WG0.translation() = m.line.p_W - m.start * m.line.d_W;
  return X_WG0 * m.X_HG.inverse();
}

}  // namespace graspsim::planner
