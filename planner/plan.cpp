#include "planner/plan.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <iomanip>
#include <mutex>
#include <optional>
#include <set>
#include <sstream>
#include <string>

#include "hand/kinematics.h"
#include "planner/diagnosis.h"
#include "planner/grouping.h"
#include "planner/parallel.h"
#include "planner/plan_stages.h"
#include "planner/quality/quality.h"
#include "planner/sampling.h"
#include "sim/error.h"
#include "sim/mesh_geometry.h"

namespace graspsim::planner {
namespace {

using Eigen::Isometry3d;
using Eigen::Vector3d;
using Eigen::VectorXd;

// gap (m) between the open hand and the part's extent at the start of the approach
constexpr double kStartClearance = 2e-3;

// radius of a sphere about the shape frame's origin that holds the shape
double BoundingRadius(const sim::ConvexShape& shape) {
  if (const auto* c = std::get_if<sim::Capsule>(&shape)) return c->radius() + c->half_length();
  const auto& r = std::get<sim::Rss>(shape);
  return r.radius() + std::hypot(r.half_x(), r.half_y());
}

std::string FormatPoint(const Vector3d& p) {
  std::ostringstream s;
  s << std::setprecision(9) << p.x() << ", " << p.y() << ", " << p.z();
  return s.str();
}

}  // namespace

PlanModel::PlanModel(const PlanRequest& r, const hand::HandModel& h)
    : request(r), hand(h), grip(h.GetGrip(r.grip)), surface(r.part_mesh_P) {
  PlanModel& m = *this;
  const PlanSettings& s = request.settings;
  if (r.part_mesh_P.empty()) throw InputError("plan: the part mesh has no triangles");
  if (!(s.contact_tolerance > 0) || !(s.step > s.contact_tolerance) || !(s.standoff >= 0))
    throw InputError("plan: expected contact_tolerance > 0, step > contact_tolerance and "
                     "standoff >= 0 (were " + std::to_string(s.contact_tolerance) + ", " +
                     std::to_string(s.step) + ", " + std::to_string(s.standoff) + ")");
  ValidateQualityParams(r.quality);
  m.tol = s.contact_tolerance;
  m.near = std::max(4 * s.step, 0.02);
  m.part = sim::CollisionMesh::Build(r.part_mesh_P);
  for (const PlanObstacle& o : r.obstacles) m.obstacles.push_back(sim::CollisionMesh::Build(o.mesh_B));
  m.line = ResolveApproach(r.approach, r.part_mesh_P, r.X_WP);
  m.X_HG = m.grip.X_HG;

  // the hand's shapes, and bounds on how far a joint moves the points distal to it
  const auto& links = h.links();
  const auto& dofs = h.dofs();
  m.shapes_of_link.resize(links.size());
  std::vector<double> extent(links.size(), 0.0);
  for (int l = 0; l < h.num_links(); ++l) {
    for (const hand::LinkShape& ls : links[l].shapes) {
      m.shapes_of_link[l].push_back(static_cast<int>(m.shapes.size()));
      m.shapes.push_back({l, &ls.shape, ls.X_LS});
      extent[l] = std::max(extent[l], ls.X_LS.translation().norm() + BoundingRadius(ls.shape));
    }
  }
  std::vector<double> reach = extent;  // about the link frame origin, whole subtree
  m.descendants.resize(links.size());
  for (int l = h.num_links() - 1; l >= 0; --l) {
    m.descendants[l].insert(m.descendants[l].begin(), l);
    if (l == 0) break;
    const int d = links[l].parent_dof;
    const int p = dofs[d].parent_link;
    reach[p] = std::max(reach[p], dofs[d].X_LJ.translation().norm() + reach[l]);
    m.descendants[p].insert(m.descendants[p].end(), m.descendants[l].begin(), m.descendants[l].end());
  }
  m.lever.resize(dofs.size());
  for (int d = 0; d < h.num_dofs(); ++d) m.lever[d] = reach[dofs[d].child_link];
  for (const std::string& f : m.grip.finger_order) m.finger_dofs.push_back(hand::FingerDofs(h, f));
  m.seat = PrepareSeat(m);
  m.p_WCm = r.X_WP * r.p_PCm;
  m.task_loads.gravity_W = GravityAlongPath(r.X_WP, r.assembly_path, r.gravity_W);
  m.task_loads.wrenches = r.task_wrenches;

  // start: the GCP `standoff` before the snapped point, or farther if the open hand would then
  // reach past the plane through the part's highest point against the approach (the forward
  // reach of the hand does not depend on the roll), so the hand starts clear of the part
  const std::vector<Isometry3d> X_HL = hand::LinkPoses(h, Isometry3d::Identity(), m.grip.q_open);
  const Vector3d a_G = Vector3d(0, 1, 1).normalized();
  double forward = 0;
  for (const HandShape& hs : m.shapes) {
    const Vector3d p_GS = m.X_HG.inverse() * (X_HL[hs.link] * hs.X_LS).translation();
    forward = std::max(forward, p_GS.dot(a_G) + BoundingRadius(*hs.shape));
  }
  const double height = PartHeightAgainst(r.part_mesh_P, r.X_WP, m.line.p_W, m.line.d_W);
  m.start = std::max(s.standoff, height + forward + kStartClearance);
  const Vector3d gcp0 = m.line.p_W - m.start * m.line.d_W;
  const std::optional<double> hit = RayCast(r.part_mesh_P, r.X_WP, gcp0, m.line.d_W);
  m.goal = hit ? *hit : m.start;
  m.all_shapes.resize(m.shapes.size());
  for (std::size_t i = 0; i < m.all_shapes.size(); ++i) m.all_shapes[i] = static_cast<int>(i);
}

struct Planner::Impl : PlanModel {
  using PlanModel::PlanModel;
};

struct Planner::Worker::Impl {
  explicit Impl(sim::QueryMode mode) : world(mode) {}
  sim::CollisionWorld world;  // mesh 0: the part; 1..n: the obstacles
};

Planner::Worker::Worker(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Planner::Worker::~Worker() = default;
Planner::Worker::Worker(Worker&&) noexcept = default;
Planner::Worker& Planner::Worker::operator=(Worker&&) noexcept = default;

Planner::Planner(const PlanRequest& request, const hand::HandModel& hand)
    : impl_(std::make_unique<Impl>(request, hand)) {}
Planner::~Planner() = default;
const ApproachLine& Planner::approach() const { return impl_->line; }
double Planner::start_distance() const { return impl_->start; }
Eigen::Isometry3d Planner::StartPalmPose(double roll) const {
  return planner::StartPalmPose(*impl_, roll);
}

Planner::Worker Planner::MakeWorker() const {
  auto w = std::make_unique<Worker::Impl>(impl_->request.settings.query_mode);
  w->world.AddMesh(impl_->part, impl_->request.X_WP);
  for (std::size_t i = 0; i < impl_->obstacles.size(); ++i)
    w->world.AddMesh(impl_->obstacles[i], impl_->request.obstacles[i].X_WB);
  return Worker(std::move(w));
}

GraspResult Planner::RunSample(Worker& worker, int index) const {
  const Sample sample = DrawSample(impl_->request.settings.seed, index);
  return RunSampleWithRoll(worker, index, sample.roll);
}

namespace {

// the grasp's quality (also for grasps rejected later: it tells how close they were); the fast
// path computes the hull volume (the full hull, ~3x the cost of the rest of a grasp) only when
// asked or ranking by volume
void Score(const PlanRequest& req, GraspResult& g) {
  if (g.contacts.empty()) {
    g.rejection = "no contact";
    return;
  }
  GraspQuality quality;
  if (req.settings.query_mode == sim::QueryMode::kReference) {
    quality = EvaluateGraspReference(g.contacts, req.quality);
    g.volume_computed = true;
  } else {
    QualityParams params = req.quality;
    params.need_volume = req.settings.compute_volume || req.settings.rank_by == RankBy::kVolume;
    params.exact_nonclosure_epsilon = req.settings.exact_rejected_epsilon;
    quality = EvaluateGrasp(g.contacts, params);
    g.volume_computed = params.need_volume;
  }
  g.epsilon = quality.epsilon;
  g.volume = quality.volume;
  g.force_closure = quality.force_closure;
  if (!quality.force_closure)
    g.rejection = quality.reason.rfind("not force closure", 0) == 0 ? quality.reason
                  : quality.reason.empty()                          ? "not force closure"
                                                                    : "not force closure: " + quality.reason;
}

}  // namespace

GraspResult Planner::RunSampleWithRoll(Worker& worker, int index, double roll) const {
  const PlanModel& m = *impl_;
  const PlanRequest& req = m.request;
  const sim::CollisionWorld& world = worker.impl_->world;
  const HandQuery query(world, m.shapes);

  GraspResult g;
  g.id = index;
  g.sample_seed = SampleSeed(req.settings.seed, static_cast<std::uint64_t>(index));
  g.grip = m.grip.name;
  g.roll = roll;
  g.quality = req.quality;
  const auto finish = [&](const Isometry3d& X_WH, const VectorXd& q, double t) {
    g.p_WH = X_WH.translation();
    g.q_WH = Eigen::Quaterniond(X_WH.linear()).normalized();
    g.joints = q;
    g.approach_distance = t;
  };

  // 1. the open hand at the start of the approach line
  const Isometry3d X_WH0 = planner::StartPalmPose(m, roll);
  const std::vector<Isometry3d> X_WL0 = hand::LinkPoses(m.hand, X_WH0, m.grip.q_open);
  if (const int hit = query.FirstHit(m.all_shapes, X_WL0, 0.0); hit >= 0) {
    finish(X_WH0, m.grip.q_open, 0);
    RoundForRecord(g);
    g.rejection = hit == 0 ? "hand starts in collision with the part"
                           : "collides with obstacle " + req.obstacles[hit - 1].name +
                                 " at the start of the approach";
    return g;
  }
  // 2. approach (power grips: on until the palm touches), 3. close, 4. contacts and quality,
  // 5. obstacles, 6. human-likeness
  double t = ApproachHand(m, query, X_WL0, req.settings.step);
  VectorXd q_start = m.grip.q_open;
  if (m.seat.enabled) t = SeatPalm(m, query, X_WH0, t, req.settings.step, q_start);
  Isometry3d X_WH = X_WH0;
  X_WH.translation() += t * m.line.d_W;
  const VectorXd q = CloseFingers(m, query, X_WH, q_start, req.settings.step);
  finish(X_WH, q, t);
  const std::vector<Isometry3d> X_WL = hand::LinkPoses(m.hand, X_WH, q);
  const double contact_distance = 2 * m.tol;
  g.contacts = PartContacts(m, world, X_WL, contact_distance);
  RoundForRecord(g);  // scored as recorded: the file re-scores to the same numbers
  Score(req, g);
  if (std::optional<std::string> why = ObstacleRejection(m, query, X_WL, contact_distance))
    g.rejection = *why;
  const bool only_unclosed =
      !g.contacts.empty() && g.rejection.rfind("not force closure", 0) == 0;
  if (g.usable() || (req.settings.score_unclosed && only_unclosed))
    ScoreUsableGrasp(m, world, X_WL, g);
  return g;
}

namespace {

// Samples in rounds of diagnose_after (500 when 0): round 0 draws rolls uniformly; each later
// round spends kNearShare of its samples near the rolls of the usable grasps of the rounds before
// (DrawSampleNear), so a result depends only on the finished rounds, never on the thread count.
// Stops after round 0 with a diagnosis when each of its samples was rejected for one reason.
// Usable grasps are kept; rejected ones go to the tally (counted, a few examples kept), so memory
// stays flat over rejected samples. A resumed run restarts inside the round it stopped in, with
// the good rolls of the rounds before, and so continues exactly as the uninterrupted run did.
constexpr double kNearShare = 0.75;
constexpr double kNearSpread = 0.1;  // rad

struct Sampled {
  std::vector<GraspResult> usable;  ///< in id order
  int end = 0;                      ///< samples 0..end-1 are done
  bool cancelled = false;
  std::string diagnosis;
};

// one finished sample into the live counts (any thread)
void CountLive(const GraspResult& g, PlanLiveCounts& live) {
  if (g.force_closure) live.force_closure.fetch_add(1);
  if (!g.usable()) return;
  live.usable.fetch_add(1);
  double best = live.best_epsilon.load();
  while (g.epsilon > best && !live.best_epsilon.compare_exchange_weak(best, g.epsilon)) {
  }
}

Sampled SampleInRounds(const Planner& planner, const PlanRequest& request,
                       const PlanProgress& progress, const std::function<double()>& elapsed,
                       const PlanResult* resume, RejectionTally& tally, PlanLiveCounts* live) {
  const PlanSettings& s = request.settings;
  const int total = s.grasps ? *s.grasps : s.max_samples;
  const int round = s.diagnose_after > 0 ? s.diagnose_after : 500;
  const double share = s.sample_near_good_rolls ? kNearShare : 0.0;
  Sampled out;
  // the rejection kinds of round 0 (for the diagnosis) and whether it had a usable grasp
  std::mutex kinds_mutex;
  std::set<std::string> round0_kinds;
  bool round0_usable = false;
  if (resume) {
    out.end = resume->summary.samples;
    for (const GraspResult& g : resume->grasps) {
      if (g.usable()) {
        out.usable.push_back(g);
        // the task quality of the earlier run's group leaders: recomputed for the new leaders
        // (with rank_by task every grasp keeps its own, computed when it was sampled)
        if (request.settings.rank_by != RankBy::kTask) out.usable.back().task.reset();
        if (g.id < round) round0_usable = true;
      } else if (g.id < round) {
        round0_kinds.insert(RejectionKind(g.rejection));
      }
    }
    std::sort(out.usable.begin(), out.usable.end(),
              [](const GraspResult& x, const GraspResult& y) { return x.id < y.id; });
  }
  const std::function<Planner::Worker()> make = [&] { return planner.MakeWorker(); };
  while (out.end < total) {
    const int round_start = out.end / round * round;
    const int round_end = std::min(round_start + round, total);
    std::vector<double> good_rolls;  // of the rounds before this one, in id order
    for (const GraspResult& g : out.usable)
      if (g.id < round_start) good_rolls.push_back(g.roll);
    MapSettings map;
    map.first = out.end;
    map.max_count = round_end;
    if (s.time_s) {
      map.time_budget_s = *s.time_s - elapsed();
      if (*map.time_budget_s <= 0) break;
    }
    map.threads = s.threads;
    map.cancel = s.cancel;
    if (progress) map.progress = [&](int done, double) { progress(done, elapsed()); };
    const std::function<std::optional<GraspResult>(Planner::Worker&, int)> run =
        [&](Planner::Worker& w, int index) -> std::optional<GraspResult> {
      GraspResult g = planner.RunSampleWithRoll(
          w, index, DrawSampleNear(s.seed, index, good_rolls, share, kNearSpread).roll);
      if (live) CountLive(g, *live);
      if (index < round) {
        const std::lock_guard<std::mutex> lock(kinds_mutex);
        if (g.usable()) round0_usable = true;
        else round0_kinds.insert(RejectionKind(g.rejection));
      }
      if (g.usable()) return g;
      tally.Add(std::move(g));
      return std::nullopt;
    };
    FilteredMap<GraspResult> batch = DeterministicFilterMap(map, make, run);
    for (GraspResult& g : batch.kept) out.usable.push_back(std::move(g));
    out.end = batch.end;
    if (batch.cancelled) {
      out.cancelled = true;
      break;
    }
    if (batch.end < round_end) break;  // out of time
    if (round_start == 0 && s.diagnose_after > 0 && round_end == s.diagnose_after &&
        !round0_usable && round0_kinds.size() == 1) {
      out.diagnosis = DiagnoseRejectionKind(*round0_kinds.begin(), s.diagnose_after, request.grip);
      break;
    }
  }
  return out;
}

}  // namespace

void ScoreTaskOfLeaders(const PlanRequest& request, std::vector<GraspResult>& ranked) {
  const PlanSettings& s = request.settings;
  const std::vector<int> leaders = GroupLeaders(ranked, s.task_quality_groups);
  if (leaders.empty()) return;
  TaskLoads loads;
  loads.gravity_W = GravityAlongPath(request.X_WP, request.assembly_path, request.gravity_W);
  loads.wrenches = request.task_wrenches;
  const Vector3d p_WCm = request.X_WP * request.p_PCm;
  MapSettings map;
  map.max_count = static_cast<int>(leaders.size());
  map.threads = s.threads;
  const std::function<int()> make = [] { return 0; };
  const std::function<TaskQuality(int&, int)> run = [&](int&, int i) {
    return EvaluateTaskQuality(ranked[leaders[i]].contacts, request.quality, p_WCm, loads);
  };
  const std::vector<TaskQuality> task = DeterministicMap(map, make, run);
  for (std::size_t i = 0; i < leaders.size(); ++i) ranked[leaders[i]].task = task[i];
}

PlanResult Plan(const PlanRequest& request, const hand::HandModel& hand,
                const PlanProgress& progress, const PlanControl& control) {
  const PlanSettings& s = request.settings;
  if (!s.grasps && !s.time_s)
    throw InputError("plan: give a number of grasps or a time budget (neither was set)");
  if (s.grasps && *s.grasps <= 0)
    throw InputError("plan: grasps must be > 0 (was " + std::to_string(*s.grasps) + ")");
  if (s.time_s && !(*s.time_s > 0))
    throw InputError("plan: time must be > 0 s (was " + std::to_string(*s.time_s) + ")");
  if (s.threads < 1)
    throw InputError("plan: threads must be >= 1 (was " + std::to_string(s.threads) + ")");
  const auto start = std::chrono::steady_clock::now();
  const auto elapsed = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  const Planner planner(request, hand);
  if (control.resume && !(control.resume->approach.p_W - planner.approach().p_W).isZero(1e-9))
    throw InputError("plan --resume: the approach point is not the earlier run's (was " +
                     FormatPoint(planner.approach().p_W) + ", expected " +
                     FormatPoint(control.resume->approach.p_W) + ")");
  PlanResult result;
  result.approach = planner.approach();
  if (std::optional<std::string> d = DiagnoseRequest(request, hand, planner.approach())) {
    result.summary.diagnosis = *d;
    result.summary.seconds = elapsed();
    return result;
  }
  // usable grasps are kept, rejected ones counted with a few examples (flat memory)
  RejectionTally tally(s.rejected_examples);
  if (control.resume) {
    std::vector<GraspResult> rejected;
    for (const GraspResult& g : control.resume->grasps)
      if (!g.usable()) rejected.push_back(g);
    tally.Restore(control.resume->summary, rejected);
  }
  Sampled sampled = SampleInRounds(planner, request, progress, elapsed, control.resume, tally,
                                   control.live);
  result.grasps = std::move(sampled.usable);
  for (GraspResult& g : tally.examples()) result.grasps.push_back(std::move(g));
  RankGrasps(result.grasps, s.rank_by);
  GroupGrasps(result.grasps, hand.size().length_m, s.group_distance);
  if (s.rank_by != RankBy::kTask) ScoreTaskOfLeaders(request, result.grasps);
  result.summary = SummarizeKept(result.grasps, tally, sampled.end);
  result.summary.diagnosis = sampled.diagnosis;
  result.summary.interrupted = sampled.cancelled;
  result.summary.seconds = elapsed();
  return result;
}

}  // namespace graspsim::planner
