#include "planner/plan.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iomanip>
#include <sstream>
#include <string>

#include "hand/kinematics.h"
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
    : request(r), hand(h), grip(h.GetGrip(r.grip)) {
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
  m.part_normals = sim::TriangleNormals(r.part_mesh_P);
  m.part_around = VertexTriangles(r.part_mesh_P);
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
    g.rejection = hit == 0 ? "hand starts in collision with the part"
                           : "collides with obstacle " + req.obstacles[hit - 1].name +
                                 " at the start of the approach";
    return g;
  }
  // 2. approach, 3. close, 4. contacts and quality, 5. obstacles
  const double t = ApproachHand(m, query, X_WL0, req.settings.step);
  Isometry3d X_WH = X_WH0;
  X_WH.translation() += t * m.line.d_W;
  const VectorXd q = CloseFingers(m, query, X_WH, m.grip.q_open, req.settings.step);
  finish(X_WH, q, t);
  const std::vector<Isometry3d> X_WL = hand::LinkPoses(m.hand, X_WH, q);
  const double contact_distance = 2 * m.tol;
  g.contacts = PartContacts(m, world, X_WL, contact_distance);
  Score(req, g);
  if (std::optional<std::string> why = ObstacleRejection(m, query, X_WL, contact_distance))
    g.rejection = *why;
  return g;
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
  const Planner planner(request, hand);
  if (control.resume && !(control.resume->approach.p_W - planner.approach().p_W).isZero(1e-9))
    throw InputError("plan --resume: the approach point is not the earlier run's (was " +
                     FormatPoint(planner.approach().p_W) + ", expected " +
                     FormatPoint(control.resume->approach.p_W) + ")");

  // usable grasps are kept, rejected ones counted with a few examples (flat memory)
  RejectionTally tally(s.rejected_examples);
  std::vector<GraspResult> kept;
  MapSettings map;
  if (control.resume) {
    for (const GraspResult& g : control.resume->grasps)
      if (g.usable()) kept.push_back(g);
    std::vector<GraspResult> rejected;
    for (const GraspResult& g : control.resume->grasps)
      if (!g.usable()) rejected.push_back(g);
    tally.Restore(control.resume->summary, rejected);
    map.first = control.resume->summary.samples;
  }
  map.max_count = s.grasps ? *s.grasps : s.max_samples;
  map.time_budget_s = s.time_s;
  map.threads = s.threads;
  map.progress = progress;
  map.cancel = control.cancel;
  const std::function<Planner::Worker()> make = [&] { return planner.MakeWorker(); };
  const std::function<std::optional<GraspResult>(Planner::Worker&, int)> run =
      [&](Planner::Worker& w, int i) -> std::optional<GraspResult> {
    GraspResult g = planner.RunSample(w, i);
    if (g.usable()) return g;
    tally.Add(std::move(g));
    return std::nullopt;
  };
  FilteredMap<GraspResult> sampled = DeterministicFilterMap(map, make, run);
  PlanResult result;
  result.grasps = std::move(kept);
  for (GraspResult& g : sampled.kept) result.grasps.push_back(std::move(g));
  for (GraspResult& g : tally.examples()) result.grasps.push_back(std::move(g));
  result.approach = planner.approach();
  RankGrasps(result.grasps, s.rank_by);
  result.summary = SummarizeKept(result.grasps, tally, std::max(map.first, sampled.end));
  result.summary.interrupted = sampled.cancelled;
  result.summary.seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace graspsim::planner
