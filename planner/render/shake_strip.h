#pragma once
// The shake strip of a shaken grasp: three pictures side by side (ShakeOutcome::strip_frames:
// the start, the worst moment, the end; README "Shake test"), the hand at its grasped pose and
// the part where the test moved it relative to the palm, each captioned with its time, trial
// and slip; and the verdict's short form for captions.

#include <string>
#include <vector>

#include "hand/hand_model.h"
#include "planner/plan_request.h"
#include "planner/render/grasp_render.h"
#include "planner/results.h"
#include "sim/image.h"
#include "sim/renderer.h"

namespace graspsim::planner {

/// "shake_<rank>_id<id>.png" (rank two digits at least, as grasp_<k>_id<id>.png): rank is the
/// grasp's position in grasps.json, 1 for the best.
std::string ShakeStripName(int rank, int id);

/// The verdict in a few words: "held, 1.2 mm 0.8 deg", "slipped in +x at 0.183 s", "ejected
/// in -y at 0.031 s", "rotated in oscillate at 6.200 s".
std::string ShakeShortVerdict(const ShakeOutcome& outcome);

/// The caption of one strip picture: "fell  0.183 s  trial +x" and "slip 10.1 mm  3.2 deg".
std::string ShakeMomentCaption(const ShakeMoment& moment);

/// How a strip looks: the size of each of its pictures and how the grasp is drawn.
struct ShakeStripSettings {
  int width = 400, height = 300, supersample = 2;  ///< of each picture
  GraspPictureOptions picture;
};

/// Where a strip looks from (options.choose_view): when the part's centre of mass moved 0.1 mm or
/// more in the strip's frames, square to its largest displacement and to the approach (from the
/// side of the hand, which then does not hide the part; the slip lies across the image), on the
/// side of the grasp's chosen view (ChooseGraspView); when it slipped along the approach, the
/// chosen view turned square to the slip. Below 0.1 mm the chosen view itself.
Eigen::Vector3d ShakeStripViewDirection(const PlanRequest& request, const hand::HandModel& hand,
                                        const GraspResult& grasp,
                                        const Eigen::Vector3d& approach_W,
                                        const GraspPictureOptions& options = {});

/// The strip of a shaken grasp: its shake->strip_frames side by side, drawn by
/// RenderGraspMoments with the part moved by each frame's D_W, one camera for all (ShakeStripViewDirection, or the
/// fixed view when options.choose_view is false), each captioned. The obstacles are left out:
/// the shake holds the part in free space, relative to the palm.
/// Throws InputError naming the grasp when it has no shake outcome or no strip frames.
sim::Image RenderShakeStrip(sim::Renderer& renderer, const PlanRequest& request,
                            const hand::HandModel& hand, const GraspResult& grasp,
                            const Eigen::Vector3d& approach_W,
                            const GraspPictureOptions& options = {},
                            const hand::HandModel* second_hand = nullptr);

/// Writes the strip of each grasps[i], i in `shaken`, that has strip frames into dir as
/// ShakeStripName(i + 1, id) and records that name in its shake->strip; returns the paths
/// written. Each file is written atomically (never half-written); throws InputError naming the
/// file when it cannot be written. Two-hand grasps show second_hand when given.
std::vector<std::string> WriteShakeStrips(const std::string& dir, const PlanRequest& request,
                                          const hand::HandModel& hand,
                                          std::vector<GraspResult>& grasps,
                                          const std::vector<int>& shaken,
                                          const Eigen::Vector3d& approach_W,
                                          const ShakeStripSettings& settings,
                                          const hand::HandModel* second_hand = nullptr);

}  // namespace graspsim::planner
