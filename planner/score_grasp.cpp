// Stage 6 of a sample, usable grasps only: the palm gap, the human-likeness and, when it ranks,
// the task quality.
#include <algorithm>

#include "hand/kinematics.h"
#include "planner/natural.h"
#include "planner/plan_stages.h"
#include "planner/quality/task_quality.h"

namespace graspsim::planner {

void ScoreUsableGrasp(const PlanModel& m, const sim::CollisionWorld& world,
                      const std::vector<Eigen::Isometry3d>& X_WL, GraspResult& g) {
  // palm gap: the palm shape nearest the part, up to kPalmGapCap
  constexpr double kPalmGapCap = 0.05;
  g.palm_gap = kPalmGapCap;
  for (int i : m.seat.palm_shapes) {
    const HandShape& s = m.shapes[i];
    if (const auto c = world.Closest(*s.shape, X_WL[s.link] * s.X_LS, 0, kPalmGapCap))
      g.palm_gap = std::min(g.palm_gap, std::max(0.0, c->distance));
  }
  NaturalInput in;
  in.hand = &m.hand;
  in.grip = &m.grip;
  in.X_WH = g.X_WH();
  in.q = g.joints;
  in.contacts = &g.contacts;
  in.palm_gap = g.palm_gap;
  in.part = &m.surface;
  in.X_WP = m.request.X_WP;
  g.natural = ScoreNaturalness(in);
  // the task quality needs a full hull (several ms): here only when it ranks; otherwise Plan
  // computes it for the leaders of the first groups
  if (m.request.settings.rank_by == RankBy::kTask)
    g.task = EvaluateTaskQuality(g.contacts, m.request.quality, m.p_WCm, m.task_loads);
}

}  // namespace graspsim::planner
