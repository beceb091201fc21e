#pragma once
// Saying early when an approach cannot work, instead of sampling 100,000 times to no avail:
//   - before sampling (DiagnoseRequest): the approach point is off the part (farther than half
//     a hand length from its surface), the part is far too small for the hand (its largest
//     extent under a twentieth of the hand breadth), or far too large (the surface is flat
//     within 10 degrees for a hand length all round the approach point: no grip can close
//     round anything there);
//   - after the first samples (DiagnoseRejections): every one was rejected for the same reason.
// Each diagnosis says what happened and what to change; an empty optional means go on.

#include <optional>
#include <string>
#include <vector>

#include "hand/hand_model.h"
#include "planner/approach.h"
#include "planner/plan_request.h"
#include "planner/results.h"

namespace graspsim::planner {

/// Checks the request against the resolved approach line before any sample is run; the hand's
/// size() gives its length and breadth.
std::optional<std::string> DiagnoseRequest(const PlanRequest& request, const hand::HandModel& hand,
                                           const ApproachLine& line);

/// The reason a grasp was rejected, as DiagnoseRejections compares them: the text without the
/// path pose index ("collides with obstacle shelf at path pose 5" -> "collides with obstacle
/// shelf along the assembly path") and without details after "not force closure".
std::string RejectionKind(const std::string& rejection);

/// A diagnosis when every grasp of `first` (the first samples, in any order; at least one) is
/// rejected and all for the same RejectionKind; nullopt otherwise.
std::optional<std::string> DiagnoseRejections(const std::vector<GraspResult>& first,
                                              const std::string& grip);

/// The diagnosis when each of the first `samples` samples was rejected with the RejectionKind
/// `kind`: what happened and what to change (what DiagnoseRejections says for such samples).
std::string DiagnoseRejectionKind(const std::string& kind, int samples, const std::string& grip);

}  // namespace graspsim::planner
