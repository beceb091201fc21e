// Stage 2b of a sample, power grips only: the palm seats on the part (a person's power grip
// seats the palm first; the paper's "until the GCP reaches the part"), fingers in the way
// yielding towards the flat hand as a compliant hand does.
#include <algorithm>
#include <cmath>

#include "hand/kinematics.h"
#include "planner/natural.h"
#include "planner/plan_stages.h"

namespace graspsim::planner {

using Eigen::Isometry3d;
using Eigen::VectorXd;

SeatModel PrepareSeat(const PlanModel& m) {
  SeatModel seat;
  const auto& dofs = m.hand.dofs();
  const VectorXd dq = m.grip.q_closed - m.grip.q_open;
  std::vector<char> moving(m.hand.num_links(), 0);
  seat.finger_shapes.assign(m.finger_dofs.size(), {});
  seat.yield_speed.assign(m.finger_dofs.size(), 0.0);
  seat.q_flat = hand::ClampToLimits(m.hand, VectorXd::Zero(m.hand.num_dofs()));
  for (std::size_t f = 0; f < m.finger_dofs.size(); ++f) {
    std::vector<char> mine(m.hand.num_links(), 0);
    for (int j : m.finger_dofs[f]) {
      seat.yield_speed[f] += std::abs(seat.q_flat[j] - m.grip.q_open[j]) * m.lever[j];
      if (dq[j] == 0) continue;
      for (int l : m.descendants[dofs[j].child_link]) mine[l] = moving[l] = 1;
    }
    for (int l = 0; l < m.hand.num_links(); ++l)
      if (mine[l])
        seat.finger_shapes[f].insert(seat.finger_shapes[f].end(), m.shapes_of_link[l].begin(),
                                     m.shapes_of_link[l].end());
  }
  for (int l = 0; l < m.hand.num_links(); ++l) {
    if (!moving[l])
      seat.rigid_shapes.insert(seat.rigid_shapes.end(), m.shapes_of_link[l].begin(),
                               m.shapes_of_link[l].end());
    if (IsPalmLink(m.hand, l))
      seat.palm_shapes.insert(seat.palm_shapes.end(), m.shapes_of_link[l].begin(),
                              m.shapes_of_link[l].end());
  }
  seat.enabled = m.request.settings.approach_mode == ApproachMode::kSeatPalm &&
                 IsPowerGrip(m.grip.name) && !seat.rigid_shapes.empty();
  return seat;
}

double SeatPalm(const PlanModel& m, const HandQuery& query, const Isometry3d& X_WH0, double t,
                double step, VectorXd& q) {
  const SeatModel& seat = m.seat;
  const std::vector<Isometry3d> X_WL0 = hand::LinkPoses(m.hand, X_WH0, q);
  // blocked: the rigid shapes touch anything, or any shape an obstacle
  const Blocked blocked = [&](const std::vector<Isometry3d>& X_WL, double margin) {
    if (query.FirstHit(seat.rigid_shapes, X_WL, margin) >= 0) return true;
    for (int mesh = 1; mesh < query.num_meshes(); ++mesh)
      if (query.Hits(X_WL, mesh, margin)) return true;
    return false;
  };
  // on until the palm touches, at most 0.6 hand lengths (the open fingers' reach beyond it)
  const double t_max = t + 0.6 * m.hand.size().length_m;
  const Advance touch = AdvanceUntil(m, X_WL0, blocked, t, t_max, step);
  if (!touch.blocked || touch.t <= t) return t;  // the palm passes beside the part: no seating
  double t_palm = touch.t;

  // fingers overlapping the part (or an obstacle) yield towards the flat hand, each as little
  // as frees it; false when one cannot get free even flat
  const auto with_finger = [&](VectorXd qq, std::size_t f, double u) {
    for (int j : m.finger_dofs[f]) qq[j] = m.grip.q_open[j] + u * (seat.q_flat[j] - m.grip.q_open[j]);
    return qq;
  };
  const auto yield = [&](double tt, bool exact, VectorXd* q_out) {
    Isometry3d X_WH = X_WH0;
    X_WH.translation() += tt * m.line.d_W;
    VectorXd qq = m.grip.q_open;
    const auto overlaps = [&](const VectorXd& q_try, std::size_t f) {
      return query.FirstHit(seat.finger_shapes[f], hand::LinkPoses(m.hand, X_WH, q_try), 0.0) >= 0;
    };
    for (std::size_t f = 0; f < m.finger_dofs.size(); ++f) {
      if (seat.finger_shapes[f].empty() || !overlaps(qq, f)) continue;
      double free = 1, hit = 0;  // yield parameters: flat must be free, open overlaps
      if (overlaps(with_finger(qq, f, free), f)) return false;
      while (exact && (free - hit) * seat.yield_speed[f] > m.tol) {
        const double mid = 0.5 * (free + hit);
        (overlaps(with_finger(qq, f, mid), f) ? hit : free) = mid;
      }
      qq = with_finger(qq, f, free);
    }
    *q_out = qq;
    return true;
  };
  VectorXd q_seat;
  if (!yield(t_palm, true, &q_seat)) {
    // a finger cannot yield far enough: stop short, where every finger can (at t none overlaps)
    double lo = t, hi = t_palm;
    while (hi - lo > std::max(m.tol, 5e-4)) {
      const double mid = 0.5 * (lo + hi);
      (yield(mid, false, &q_seat) ? lo : hi) = mid;
    }
    t_palm = lo;
    if (!yield(t_palm, true, &q_seat)) return t;
  }
  q = q_seat;
  return t_palm;
}

}  // namespace graspsim::planner
