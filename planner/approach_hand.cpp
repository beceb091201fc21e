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

Advance AdvanceUntil(const PlanModel& m, const std::vector<Eigen::Isometry3d>& X_WL0,
                     const Blocked& blocked, double t, double t_end, double step) {
  const Eigen::Vector3d& d = m.line.d_W;
  while (t < t_end) {
    const bool far = !blocked(Translated(X_WL0, t * d), m.near);
    const double t_next = std::min(t_end, t + (far ? m.near : step));
    if (!blocked(Translated(X_WL0, t_next * d), 0.0)) {
      t = t_next;
      continue;
    }
    // bisect to the first contact; end on the collision-free side
    double lo = t, hi = t_next;
    while (hi - lo > m.tol) {
      const double mid = 0.5 * (lo + hi);
      (blocked(Translated(X_WL0, mid * d), 0.0) ? hi : lo) = mid;
    }
    return {lo, true};
  }
  return {t, false};
}

double ApproachHand(const PlanModel& m, const HandQuery& query,
                    const std::vector<Eigen::Isometry3d>& X_WL0, double step) {
  const Blocked any_link = [&](const std::vector<Eigen::Isometry3d>& X_WL, double margin) {
    return query.FirstHit(m.all_shapes, X_WL, margin) >= 0;
  };
  return AdvanceUntil(m, X_WL0, any_link, 0, m.goal, step).t;
}

}  // namespace graspsim::planner
