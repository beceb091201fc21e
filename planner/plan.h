#pragma once
// The user-guided grasp planner (paper, "Grasp Planning"), sample by sample:
//   1. roll_i uniform about the approach direction; the open hand placed clear of the part with
//      its GCP on the approach line and (y+z)/sqrt2 of the GCP frame along the approach;
//   2. approach: translate along the approach until the GCP reaches the part surface or a link
//      touches the part (first contact located to the contact tolerance, never penetrating);
//      obstacles stop the hand too;
//   3. close the fingers one by one (grip order), joint angles interpolated open -> closed; a
//      link that touches stops itself and the DOFs proximal to it on its finger, distal DOFs go
//      on until they touch or reach the closed configuration (GraspIt!'s autoGrasp);
//   4. one contact per touching link (nearest point on the part, inward normal), scored with
//      epsilon and volume; a hand touching an obstacle, at the grasp or at any pose of the
//      assembly path (the hand carried rigidly with the part), is rejected with that reason.
//
//   hand::HandModel hand = hand::BuiltInHand("human");
//   planner::PlanResult r = planner::Plan(request, hand);
//   r.grasps.front();  // best grasp (usable ones first, by epsilon or volume)

#include <atomic>
#include <functional>
#include <limits>
#include <memory>
#include <vector>

#include "hand/hand_model.h"
#include "planner/approach.h"
#include "planner/plan_request.h"
#include "planner/results.h"

namespace graspsim::planner {

struct PlanResult {
  std::vector<GraspResult> grasps;  ///< ranked (RankGrasps)
  PlanSummary summary;
  ApproachLine approach;
};

/// Progress of a run: (samples done, seconds elapsed), called from the calling thread.
using PlanProgress = std::function<void(int, double)>;

/// Counts of a running plan, updated by the sampling threads as each sample finishes (for a
/// live display: `serve` polls them while Plan runs). They count this run's samples only.
struct PlanLiveCounts {
  std::atomic<int> force_closure{0};  ///< samples in force closure (usable or not)
  std::atomic<int> usable{0};         ///< force closure and no obstacle collision
  /// largest epsilon of a usable grasp so far; -infinity while there is none
  std::atomic<double> best_epsilon{-std::numeric_limits<double>::infinity()};
};

/// Where a run starts (it is stopped by PlanSettings::cancel: the result is then marked
/// interrupted).
struct PlanControl {
  /// an earlier interrupted run of the same request (its grasps and summary as written):
  /// sampling continues at sample resume->summary.samples and the result is the one an
  /// uninterrupted run would have given
  const PlanResult* resume = nullptr;
  /// when set, the run keeps these counts up to date (not owned)
  PlanLiveCounts* live = nullptr;
};

/// Plans grasps for the request with `hand`: every usable grasp, and of the rejected samples
/// the settings.rejected_examples lowest ids per reason (all counted in the summary). Throws
/// InputError for unusable input: no sample limit (neither grasps nor time), an unknown grip, an
/// empty part mesh, a bad approach, bad quality parameters. The result does not depend on
/// settings.threads.
PlanResult Plan(const PlanRequest& request, const hand::HandModel& hand,
                const PlanProgress& progress = {}, const PlanControl& control = {});

/// A prepared plan: meshes with their hierarchies, the approach, the hand's tables. Samples may
/// be run from many threads, each with its own Worker.
class Planner {
 public:
  /// Prepares everything shared by the samples; throws InputError as Plan.
  Planner(const PlanRequest& request, const hand::HandModel& hand);
  ~Planner();
  Planner(const Planner&) = delete;
  Planner& operator=(const Planner&) = delete;

  const ApproachLine& approach() const;
  /// Where the GCP starts (m along the approach line before the snapped point).
  double start_distance() const;
  /// Pose X_WH of the open hand's palm H at the start of the approach for a roll (rad).
  Eigen::Isometry3d StartPalmPose(double roll) const;

  /// A thread's own collision world over the shared meshes.
  class Worker {
   public:
    ~Worker();
    Worker(Worker&&) noexcept;
    Worker& operator=(Worker&&) noexcept;

   private:
    friend class Planner;
    struct Impl;
    explicit Worker(std::unique_ptr<Impl> impl);
    std::unique_ptr<Impl> impl_;
  };
  Worker MakeWorker() const;

  /// Runs sample `index` (its roll from DrawSample(seed, index)) with the worker's world.
  GraspResult RunSample(Worker& worker, int index) const;
  /// Runs a sample with an explicit roll (rad) instead of the drawn one.
  GraspResult RunSampleWithRoll(Worker& worker, int index, double roll) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace graspsim::planner
