// Stage 3 of a sample: the fingers close one by one (GraspIt!'s autoGrasp).
#include <algorithm>
#include <cmath>

#include "hand/kinematics.h"
#include "planner/plan_stages.h"

namespace graspsim::planner {
namespace {

using Eigen::Isometry3d;
using Eigen::VectorXd;

// the shapes moved by the active DOFs, and a bound (m per unit of s) on how fast they move
std::pair<std::vector<int>, double> MovedShapes(const PlanModel& m, const std::vector<int>& active,
                                                const VectorXd& dq) {
  double speed = 0;
  std::vector<char> moved(m.hand.links().size(), 0);
  for (int j : active) {
    speed += std::abs(dq[j]) * m.lever[j];
    for (int l : m.descendants[m.hand.dofs()[j].child_link]) moved[l] = 1;
  }
  std::vector<int> which;
  for (int l = 0; l < m.hand.num_links(); ++l)
    if (moved[l]) which.insert(which.end(), m.shapes_of_link[l].begin(), m.shapes_of_link[l].end());
  return {which, speed};
}

// Moves the active DOFs of one finger together from s towards 1 until a moved link touches;
// returns the links touching (with their mesh) just past the stop, and updates q and s.
std::vector<std::pair<int, int>> CloseUntilTouch(const PlanModel& m, const HandQuery& query,
                                                 const Isometry3d& X_WH,
                                                 const std::vector<int>& active,
                                                 const VectorXd& q_start, const VectorXd& dq,
                                                 double step, VectorXd& q, double& s) {
  const auto [which, speed] = MovedShapes(m, active, dq);
  if (which.empty() || speed <= 0) {
    s = 1;
    return {};
  }
  const auto config = [&](double s_at) {
    VectorXd qs = q;
    for (int j : active) qs[j] = q_start[j] + s_at * dq[j];
    return qs;
  };
  bool far = true;
  std::vector<std::pair<int, int>> touching;
  while (s < 1) {
    if (far) far = query.FirstHit(which, hand::LinkPoses(m.hand, X_WH, config(s)), m.near) < 0;
    const double s_next = std::min(1.0, s + (far ? m.near : step) / speed);
    if (query.FirstHit(which, hand::LinkPoses(m.hand, X_WH, config(s_next)), 0.0) < 0) {
      s = s_next;
      continue;
    }
    // bisect to the first touch; stop on the collision-free side
    double lo = s, hi = s_next;
    while ((hi - lo) * speed > m.tol) {
      const double mid = 0.5 * (lo + hi);
      (query.FirstHit(which, hand::LinkPoses(m.hand, X_WH, config(mid)), 0.0) < 0 ? lo : hi) = mid;
    }
    touching = query.Touching(which, hand::LinkPoses(m.hand, X_WH, config(hi)));
    s = lo;
    break;
  }
  q = config(s);
  return touching;
}

}  // namespace

VectorXd CloseFingers(const PlanModel& m, const HandQuery& query, const Isometry3d& X_WH,
                      VectorXd q, double step) {
  const auto& dofs = m.hand.dofs();
  const auto& links = m.hand.links();
  // each finger goes from where the approach left it (q_open, or yielded by palm seating)
  const VectorXd q_start = q;
  const VectorXd dq = m.grip.q_closed - q_start;
  for (std::size_t f = 0; f < m.finger_dofs.size(); ++f) {
    const std::string& finger = m.grip.finger_order[f];
    std::vector<int> active;
    for (int j : m.finger_dofs[f])
      if (dq[j] != 0) active.push_back(j);
    double s = 0;
    while (!active.empty() && s < 1) {
      const std::vector<std::pair<int, int>> touching =
          CloseUntilTouch(m, query, X_WH, active, q_start, dq, step, q, s);
      if (touching.empty()) break;  // reached the closed configuration
      // a touching link stops itself and the DOFs proximal to it on this finger; the remaining
      // DOFs share the interpolation parameter and go on from s
      for (const auto& touch : touching) {
        for (int j = links[touch.first].parent_dof; j >= 0 && dofs[j].finger == finger;
             j = links[dofs[j].parent_link].parent_dof)
          active.erase(std::remove(active.begin(), active.end(), j), active.end());
      }
    }
  }
  return q;
}

}  // namespace graspsim::planner
