#pragma once
// Distinct grasps: usable grasps grouped by a grasp distance, so the user is shown the best grasp
// of each group instead of near copies of one.
//
// Grasp distance (metres), for two grasps a, b of one hand of length L:
//   D(a, b) = sqrt(dp^2 + (L theta)^2 + (L/2 dq)^2 + (L j)^2)
//   dp     distance between the palm positions p_WH;
//   theta  angle of the relative palm rotation (rad): L theta is how far it moves the fingertips;
//   dq     root-mean-square difference of the joint angles (rad) over the DOFs, times half a
//          hand length (a finger's length);
//   j      Jaccard distance of the sets of touching links (1 - |A n B| / |A u B|; 0 if both
//          are empty): a different link touching is as far as L.
// Two grasps closer than the group distance (PlanSettings::group_distance, 4 cm by default:
// about 12 degrees of palm rotation, or 4 cm of palm travel) are the same grasp for the user.
//
// Grouping is greedy leader clustering over the ranked list: the best grasp leads group 1; each
// next usable grasp joins the first group (in rank order) whose leader is within the distance,
// or leads a new group. So leaders are pairwise farther apart than the distance, every member is
// within it of its leader, and the groups depend only on the ranked list (the same seed gives
// the same groups whatever the thread count).

#include <vector>

#include "hand/hand_model.h"
#include "planner/results.h"

namespace graspsim::planner {

/// D(a, b) above (m) for the hand of length hand_length_m. Throws InputError when the joint
/// vectors differ in size.
double GraspDistance(const GraspResult& a, const GraspResult& b, double hand_length_m);

/// Sets group (1-based, in order of the leaders' ranks) and group_size of every usable grasp of
/// the ranked list, and group = group_size = 0 for the others. Throws InputError unless
/// distance_m > 0.
void GroupGrasps(std::vector<GraspResult>& ranked, double hand_length_m, double distance_m);

/// Indices into the ranked (and grouped) list of the leaders of the first n groups, best first.
std::vector<int> GroupLeaders(const std::vector<GraspResult>& ranked, int n);

/// Number of groups of a grouped list.
int CountGroups(const std::vector<GraspResult>& grouped);

}  // namespace graspsim::planner
