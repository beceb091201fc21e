// Stage 2 of a sample: the open hand moves along the approach until a link touches.
#include "planner/plan_stages.h"

namespace graspsim::planner {
namespace {

std::vector<Eigen::Isometry3d> Translated(const std::vector<Eigen::Isometry3d>& X_WL,
                                          const Eigen::Vector3d& v) {
  std::vector<Eigen::Isometry3d> out = X_WL;
  for (Eigen::Isometry3d& X : out) X.translation() += v;
  return out;
}

}  // namespace

double ApproachHand(const PlanModel& m, const HandQuery& query,
                    const std::vector<Eigen::Isometry3d>& X_WL0, double step) {
  const Eigen::Vector3d& d = m.line.d_W;
  double t = 0;
  while (t < m.goal) {
    const bool far = query.FirstHit(m.all_shapes, Translated(X_WL0, t * d), m.near) < 0;
    const double t_next = std::min(m.goal, t + (far ? m.near : step));
    if (query.FirstHit(m.all_shapes, Translated(X_WL0, t_next * d), 0.0) < 0) {
      t = t_next;
      continue;
    }
    // bisect to the first contact; end on the collision-free side
    double lo = t, hi = t_next;
    while (hi - lo > m.tol) {
      const double mid = 0.5 * (lo + hi);
      (query.FirstHit(m.all_shapes, Translated(X_WL0, mid * d), 0.0) < 0 ? lo : hi) = mid;
    }
    return lo;
  }
  return t;
}

}  // namespace graspsim::planner
