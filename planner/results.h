#pragma once
// Results of a planning run as plain values, their ranking and summary, and the files:
// grasps.json (everything needed to replay and re-score each grasp) and grasps.csv (one row per
// grasp for spreadsheets), both written atomically (temporary file + rename).

#include <Eigen/Geometry>
#include <cstdint>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "planner/natural.h"
#include "planner/plan_request.h"
#include "planner/quality/contact.h"
#include "planner/quality/quality.h"

namespace graspsim::planner {

/// One picture of a shake strip (ShakeOutcome::strip_frames): where the part was relative to
/// the palm at one moment of the test, drawn with the hand at its grasped pose.
struct ShakeMoment {
  std::string label;     ///< "start", "worst", "fell", "after fall" or "end"
  double t_s = 0;        ///< timeline time
  std::string phase;     ///< the trial: "+x", "-x", "+y", "-y", "+z", "-z" or "oscillate"
  /// Rigid motion of the part with the palm held at its grasped pose: the part's points are at
  /// D_W * p_W (p_W as grasped). Identity at the grasp.
  Eigen::Isometry3d D_W = Eigen::Isometry3d::Identity();
  double slip_m = 0;          ///< the part's centre-of-mass displacement relative to the palm
  double slip_angle_rad = 0;  ///< its rotation relative to the palm
};

/// Outcome of the dynamic shake test of one grasp (planner/shake), with the reason.
struct ShakeOutcome {
  bool passed = false;
  double slip_m = 0;               ///< largest displacement of the part relative to the palm
  double slip_angle_rad = 0;       ///< largest rotation of the part relative to the palm
  std::optional<double> time_to_fall_s;  ///< when it fell; unset = held throughout
  /// One line: "held (largest slip 1.2 mm, 0.8 deg)", "ejected while squeezing before gravity
  /// along palm +x (slip along palm -y) at 0.004 s", "slipped under gravity along palm -y at
  /// 1.31 s", "rotated 12 deg during the oscillation at 6.2 s".
  std::string verdict;
  /// Phase of the failure ("+x", "-x", "+y", "-y", "+z", "-z", "oscillate"; "" when it held)
  /// and whether it failed while squeezing (before gravity acted).
  std::string failed_phase;
  bool while_squeezing = false;
  /// Unit direction of the part's slip relative to the palm at the failure (palm frame H);
  /// zero when it held.
  Eigen::Vector3d slip_direction_H = Eigen::Vector3d::Zero();
  int contacts_planned = 0;        ///< contact links of the grasp
  int contacts_touching_at_end = 0;  ///< of those, still touching the part at the end
  /// Largest distance (m) of a planned contact from the surface the shake collides with (the
  /// exact mesh: ~0; the convex hull: how far inside it the contact lies).
  double max_contact_offset_m = 0;
  std::string collision_shape;     ///< "exact mesh" or "convex hull"
  /// Total normal force the fingers aimed for (N; the largest of the trials'; links mode with
  /// the least-force grip: the standing squeeze plus the load grip at its peak).
  double squeeze_n = 0;
  /// Trials in which the part slipped enough to set off the grip reflex (exact and links modes:
  /// ShakeParams::grip_reflex), which raised the squeeze to what the caps allow.
  int reflex_trials = 0;
  /// Exact and links modes: the largest squeeze (N) a trial's load needs by the grip rule (the
  /// least that holds it with the safety margin), before the fingers' strength caps it; and the
  /// trials whose squeeze the strength held below that (a failure's verdict then says so).
  double grip_needed_n = 0;
  int strength_limited_trials = 0;
  double worst_time_s = 0;         ///< timeline time of the largest slip (for pictures)
  /// The three moments of the strip picture (ShakeParams::record_strip; README "Shake test"):
  /// held: the start, the largest slip, the end of the test; failed: the start of the failing
  /// trial, the moment it fell, and the part a little later (the trial run on unjudged).
  /// Empty when not recorded.
  std::vector<ShakeMoment> strip_frames;
  std::string strip;               ///< file name of the strip picture (beside grasps.json); "" none
};

/// One hand's grasp within a two-hand grasp (planner/two_hands.h): its own sample, final pose,
/// joints and contacts.
struct HandGrasp {
  int id = 0;                      ///< the hand's sample index
  std::uint64_t sample_seed = 0;
  std::string grip;
  double roll = 0;                 ///< rotation about this hand's approach direction (rad)
  Eigen::Vector3d p_WH = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q_WH = Eigen::Quaterniond::Identity();
  Eigen::VectorXd joints;          ///< joint angles (rad), this hand's model order
  std::vector<Contact> contacts;   ///< this hand's contacts (world frame, inward normals)
  double epsilon = 0;              ///< of this hand's contacts alone (<= 0 when it cannot hold)
  double approach_distance = 0;
  double palm_gap = 0;
  std::optional<Naturalness> natural;
  Eigen::Isometry3d X_WH() const;
};

/// The two hands of a two-hand grasp. The GraspResult that holds it keeps the first hand in its
/// own fields (id aside) and the union of both hands' contacts, the first hand's first.
struct HandPair {
  HandGrasp first, second;
  /// m: the smallest distance between a shape of one hand and a shape of the other
  double hand_gap = 0;
};

/// One sample of the planner: the hand's final pose and joints, its contacts and quality.
struct GraspResult {
  int id = 0;                      ///< sample index
  std::uint64_t sample_seed = 0;   ///< SampleSeed(plan seed, id)
  std::string grip;
  double roll = 0;                 ///< rotation about the approach direction (rad)
  Eigen::Vector3d p_WH = Eigen::Vector3d::Zero();          ///< palm (root link) position (m)
  Eigen::Quaterniond q_WH = Eigen::Quaterniond::Identity(); ///< palm orientation
  Eigen::VectorXd joints;          ///< joint angles (rad), hand model order
  std::vector<Contact> contacts;   ///< on the part surface, inward normals, world frame
  double epsilon = 0;
  double volume = 0;
  bool volume_computed = false;    ///< false: volume not computed (written as null)
  bool force_closure = false;
  QualityParams quality;           ///< the parameters the quality was computed with
  /// Why the grasp is unusable ("no contact", "not force closure: ...", "collides with obstacle
  /// <name>", "collides with obstacle <name> at path pose 7"); empty for a usable grasp.
  std::string rejection;
  double approach_distance = 0;    ///< how far the hand moved along the approach (m)
  /// m: distance from the palm links to the part at the grasp (capped at 5 cm)
  double palm_gap = 0;
  std::optional<Naturalness> natural;  ///< human-likeness (usable grasps)
  std::optional<TaskQuality> task;     ///< task qualities (usable grasps)
  int group = 0;                   ///< distinct-grasp group, 1-based (0: not usable, not grouped)
  int group_size = 0;              ///< grasps in that group
  std::optional<ShakeOutcome> shake;
  /// Set for a two-hand grasp: both hands; id is then first.id * samples per hand + second.id
  /// and contacts the union of both hands' contacts.
  std::optional<HandPair> pair;

  bool usable() const { return rejection.empty(); }
  Eigen::Isometry3d X_WH() const;
};

/// Counts of a run.
struct PlanSummary {
  int samples = 0;
  int force_closure = 0;           ///< samples in force closure (usable or not)
  int usable = 0;                  ///< force closure and no obstacle collision
  std::map<std::string, int> rejections;  ///< reason (without details after ':') -> count
  std::optional<double> best_epsilon;     ///< of the usable grasps
  std::optional<double> best_volume;
  int groups = 0;                         ///< distinct groups of usable grasps
  /// Set when planning stopped early because the approach cannot work: what happened and what
  /// to change.
  std::string diagnosis;
  /// sampling was stopped (SIGINT/SIGTERM) before its limit: samples 0..samples-1 are done and
  /// `plan --resume` continues from there
  bool interrupted = false;
  double seconds = 0;
  double grasps_per_second() const { return seconds > 0 ? samples / seconds : 0; }
};

/// grasps.json's text (read from `path`) with the shake outcomes of the grasps at the given
/// positions of its "grasps" list set, laid out as GraspsJson lays it out; InputError names the
/// file when it is not JSON or a position is not in the list.
std::string WithShakeOutcomes(const std::string& text, const std::string& path,
                              const std::vector<std::pair<int, ShakeOutcome>>& outcomes);

/// The resolution a grasp is recorded with: positions (m), joint angles and the approach distance
/// (m), unit normals and quaternion components are rounded to multiples of 1e-7 when the sample
/// is made, before it is scored. 0.1 um and 0.1 urad are far below any mesh's or joint's
/// precision, the file needs about half the digits, and what grasps.json holds is exactly what
/// was scored: re-scoring it (`graspsim quality`) or resuming from it gives the same numbers.
/// The roll stays exact (later rounds sample near it).
constexpr double kRecordResolution = 1e-7;

/// x rounded to the nearest multiple of kRecordResolution (written in the shortest form).
double RoundForRecord(double x);
/// The recorded pose, joints, approach distance and contacts of g rounded (RoundForRecord).
void RoundForRecord(GraspResult& g);

/// The value rank_by orders by: epsilon, volume, natural score (0 when unset), or the task
/// quality (wrench scale when set, else gravity load; 0 when unset).
double RankValue(const GraspResult& g, RankBy rank_by);

/// "epsilon", "volume", "natural", "task" <-> RankBy; throws InputError naming the bad value.
RankBy ParseRankBy(const std::string& name);
std::string ToString(RankBy rank_by);

/// Usable grasps first, by RankValue descending, then by epsilon, then the rejected ones by the
/// same measures; ties broken by id. Stable and independent of the input order.
void RankGrasps(std::vector<GraspResult>& grasps, RankBy rank_by);

/// Counts over the grasps (seconds filled by the caller).
PlanSummary Summarize(const std::vector<GraspResult>& grasps);

/// The rejected samples of a run, counted per reason category (as PlanSummary::rejections),
/// keeping only the `examples` lowest-id samples of each category (every one when examples < 0),
/// so memory stays flat over millions of rejections. Add is thread-safe, and what is kept depends
/// only on the set of samples added, never on their order or the thread count.
class RejectionTally {
 public:
  explicit RejectionTally(int examples) : examples_(examples) {}
  /// Starts from an earlier run's counts and kept rejected grasps (a resumed plan).
  void Restore(const PlanSummary& earlier, const std::vector<GraspResult>& rejected);
  void Add(GraspResult rejected);
  /// The kept examples (any order) and the counts.
  std::vector<GraspResult> examples() const;
  const std::map<std::string, int>& counts() const { return counts_; }
  int force_closure() const { return force_closure_; }  ///< rejected yet in force closure

 private:
  int examples_;
  mutable std::mutex mutex_;
  std::map<std::string, int> counts_;
  std::map<std::string, std::vector<GraspResult>> kept_;  // per category, sorted by id
  int force_closure_ = 0;
};

/// The summary of a run that kept `grasps` (every usable one, some rejected ones) out of
/// `samples` samples whose rejections `tally` counted.
PlanSummary SummarizeKept(const std::vector<GraspResult>& grasps, const RejectionTally& tally,
                          int samples);

/// The summary as the CLI prints it (several lines, each ending in '\n').
std::string FormatSummary(const PlanSummary& summary);

/// The best grasp of each of the first n groups of a ranked, grouped list (planner/grouping.h),
/// one line each: "#k id I group of N eps E natural S palm G mm task T"; empty without groups.
std::string FormatBestOfGroups(const std::vector<GraspResult>& ranked, int n);

/// A note for the shaken grasps whose planned contacts lie inside the shape the shake collided
/// with by more than 0.5 mm (the convex hull of a concave part, README "Shake test"): then
/// their verdicts are the hull's, not the part's. One sentence without a line end, e.g. "3 of 3
/// shaken grasps have a contact up to 35.6 mm inside the convex hull the shake collides with:
/// their verdicts are the convex hull's; shake: {collision: exact} shakes the part's own
/// surface"; "" when every shaken grasp's contacts are within 0.5 mm of it (or none was shaken).
std::string FormatShakeSurfaceNote(const std::vector<GraspResult>& grasps);

/// What grasps.json records about a two-hand run (planner/two_hands.h).
struct TwoHandInfo {
  std::string second_hand;         ///< the second hand model's name
  std::vector<std::string> second_dof_names;
  ApproachLine second_approach;
  std::string pairing;             ///< how pairs were chosen, e.g. "16 x 16, refine 4"
  PlanSummary first, second;       ///< each hand alone
  int first_candidates = 0, second_candidates = 0;
};

/// What grasps.json records about the run besides the grasps.
struct RunInfo {
  std::string scene;               ///< scene file as given
  std::string hand;                ///< hand model name
  std::vector<std::string> dof_names;
  std::vector<std::string> link_names;
  PlanSettings settings;
  ApproachLine approach;
  Eigen::Isometry3d X_WP = Eigen::Isometry3d::Identity();  ///< part pose of the grasps
  std::optional<TwoHandInfo> two_hands;   ///< set for a two-hand run
};

/// Each hand alone and the pairing, as the CLI prints it before the pairs' summary (lines
/// ending in '\n').
std::string FormatTwoHandSummary(const TwoHandInfo& info);

/// The whole document as JSON text (2-space indentation, trailing newline).
std::string GraspsJson(const RunInfo& info, const PlanSummary& summary,
                       const std::vector<GraspResult>& grasps);

/// The grasps as CSV (header row + one row per grasp).
std::string GraspsCsv(const std::vector<GraspResult>& grasps);


/// Reads the grasps of a grasps.json document (what GraspsJson wrote). Throws InputError
/// "file: grasps[3].contacts[1].normal: expected ... (was ...)" on malformed input.
std::vector<GraspResult> ParseGraspsJson(const std::string& json_text,
                                         const std::string& name_for_messages);

/// What the shake test needs of a grasps.json besides its grasps.
struct PlanFileInfo {
  std::string scene;  ///< the scene file as `plan` was given it; empty when absent
  Eigen::Isometry3d X_WP = Eigen::Isometry3d::Identity();  ///< part pose of the grasps
  /// the recorded settings (seed, grasps, time_s, rank_by, query_mode, compute_volume,
  /// contact_tolerance, step, standoff, rejected_examples) over the defaults
  PlanSettings settings;
  /// the recorded counts (samples, force_closure, usable, rejections, best values, interrupted)
  PlanSummary summary;
  Eigen::Vector3d approach_point_W = Eigen::Vector3d::Zero();  ///< "approach.point"
};

/// Reads "scene", "part_pose", "settings", "summary", "interrupted" and "approach" of a
/// grasps.json (the ones a file lacks keep their defaults). Throws InputError "file: element:
/// expected ... (was ...)" on malformed input.
PlanFileInfo ParsePlanFileInfo(const std::string& json_text, const std::string& name_for_messages);

/// One grasp to re-score: its contacts and the quality parameters.
struct QualityInput {
  std::vector<Contact> contacts;
  QualityParams params;
};

/// Reads {"contacts": [{"position", "normal"[, "link"]}...], "mu", "edges", "torque_origin",
/// "torque_scale"} (other keys are ignored: a grasp record of a version-1 grasps.json qualifies;
/// for version 2, `graspsim quality FILE --grasp K` expands the record first).
/// Throws InputError naming the element on malformed input.
QualityInput ParseQualityInput(const std::string& json_text, const std::string& name_for_messages);

}  // namespace graspsim::planner
