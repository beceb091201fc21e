#pragma once
// Two-hand grasps (the paper's future work: "a second hand to handle larger objects"). Each hand
// has its own request (grip, approach; the same part, obstacles, path and quality parameters)
// and hand model. A two-hand grasp is a pair of one-hand samples whose contacts, together, are
// scored on one wrench hull (the same torque origin and scale).
//
//   1. Each hand's rolls are planned once, as one-hand samples (Planner::RunSampleWithRoll).
//      A sample is a candidate when it touches the part and is rejected for nothing but "not
//      force closure" (or is in force closure alone).
//   2. Candidates are ranked per hand by their own epsilon (closest to force closure first),
//      then by contact count. The best `candidates` of each hand are paired with each other
//      (K x K pairs); from the `refine` best of those pairs, coordinate ascent over every
//      candidate: keep the first hand, try each candidate of the second, keep the best; then
//      the other way round; until nothing improves. `exhaustive` pairs every candidate with
//      every candidate instead.
//   3. A pair is rejected when the hands touch (come within `clearance`) in the final grasp, or
//      when the second hand, moving in along its approach (open) and closing (joints
//      interpolated open -> final), comes within `clearance` of the first hand's final grasp:
//      the second hand treats the first as an obstacle. Both hands are carried rigidly with the
//      part along the assembly path, so their gap stays what it is at the grasp; each hand's
//      own obstacle and path checks are its sample's.
//   4. Usable pairs are in force closure on the union of both hands' contacts; their
//      human-likeness is the geometric mean of the hands' scores, their task quality that of
//      the union.
// Every step is a deterministic map ordered by index: the result does not depend on the thread
// count.
//
//   planner::TwoHandResult r = planner::PlanTwoHands(first, right, second, left, {});
//   r.pairs.grasps.front().pair->second.p_WH;   // the best pair's second palm

#include <vector>

#include "hand/hand_model.h"
#include "planner/plan.h"
#include "planner/plan_request.h"
#include "planner/results.h"

namespace graspsim::planner {

/// How pairs are formed and checked.
struct TwoHandSettings {
  int candidates = 16;       ///< per hand: the most promising candidates paired K x K
  int refine = 4;            ///< best K x K pairs from which coordinate ascent starts
  bool exhaustive = false;   ///< pair every candidate of one hand with every one of the other
  double clearance = 2e-3;   ///< m: the hands stay at least this far apart
  /// m: step of the second hand's approach when checked against the first hand
  double sweep_step = 5e-3;
  /// Explicit rolls (rad) instead of drawn ones, sample i taking rolls[i] (tests: mirrored
  /// hands); empty: drawn from the plan seed (the second hand from its own stream).
  std::vector<double> first_rolls, second_rolls;
};

/// The pairs of a two-hand plan and what each hand did alone.
struct TwoHandResult {
  PlanResult pairs;          ///< ranked pairs; summary.samples = pairs evaluated
  ApproachLine second_approach;
  PlanSummary first, second; ///< each hand alone: samples, force closure, rejections
  int first_candidates = 0, second_candidates = 0;
};

/// The plan seed of the second hand's rolls, from the plan seed (a stream of its own).
std::uint64_t SecondHandSeed(std::uint64_t plan_seed);

/// Plans two-hand grasps: `first` and `second` are each hand's request (the same part, pose,
/// obstacles, path and quality parameters; their own grip and approach) and hands. The sample
/// count is first.settings.grasps per hand; threads, seed, ranking and grouping come from
/// first.settings. Throws InputError when no sample count is set (a time budget alone is not
/// enough), the requests differ in their part or quality parameters, or as Plan.
TwoHandResult PlanTwoHands(const PlanRequest& first, const hand::HandModel& first_hand,
                           const PlanRequest& second, const hand::HandModel& second_hand,
                           const TwoHandSettings& pairs, const PlanProgress& progress = {});

/// The smallest signed distance (m) between any shape of hand a at link poses X_WLa and any
/// shape of hand b at X_WLb (negative: they overlap).
double HandGap(const hand::HandModel& a, const std::vector<Eigen::Isometry3d>& X_WLa,
               const hand::HandModel& b, const std::vector<Eigen::Isometry3d>& X_WLb);

}  // namespace graspsim::planner
