#pragma once
// Pictures of grasps: the part, the obstacles see-through, the hand's links, the contact points
// and their friction cones; snapshots of the best grasps and a contact sheet of them.

#include <string>
#include <vector>

#include "hand/hand_model.h"
#include "planner/plan_request.h"
#include "planner/results.h"
#include "sim/image.h"
#include "sim/renderer.h"

namespace graspsim::planner {

/// The scene of one grasp: part at its pose, obstacles see-through, the hand in the grasp's
/// pose and joint angles, a sphere at each contact and its friction cone (half angle atan mu).
/// A two-hand grasp (grasp.pair) shows second_hand too when it is given.
sim::RenderScene GraspScene(const PlanRequest& request, const hand::HandModel& hand,
                            const GraspResult& grasp,
                            const hand::HandModel* second_hand = nullptr);

/// Renders one grasp, the camera framing the part and the hand from `view` (kApproach: along
/// the approach direction turned towards iso).
sim::Image RenderGrasp(sim::Renderer& renderer, const PlanRequest& request,
                       const hand::HandModel& hand, const GraspResult& grasp, sim::View view,
                       const Eigen::Vector3d& approach_W,
                       const hand::HandModel* second_hand = nullptr);

struct SnapshotSettings {
  int top = 10;            ///< how many of the ranked grasps
  int width = 800, height = 600, supersample = 2;
  sim::View view = sim::View::kIso;
  int columns = 5;         ///< of the contact sheet
};

/// Writes grasp_<k>_id<id>.png for the best grasp of each of the first `top` groups of the
/// ranked and grouped list (planner/grouping.h; without usable grasps: the first `top` grasps)
/// and contact_sheet.png with captions (k, id, epsilon, contacts or reason, group size, natural
/// score) into `dir`; returns the paths written. Nothing is written for an empty list. Throws
/// InputError if a file cannot be written. Two-hand grasps show second_hand when given.
std::vector<std::string> WriteGraspSnapshots(const std::string& dir, const PlanRequest& request,
                                             const hand::HandModel& hand,
                                             const std::vector<GraspResult>& ranked,
                                             const Eigen::Vector3d& approach_W,
                                             const SnapshotSettings& settings,
                                             const hand::HandModel* second_hand = nullptr);

}  // namespace graspsim::planner
