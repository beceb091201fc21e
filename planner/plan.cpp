#include "planner/plan.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <string>

#include "hand/kinematics.h"
#include "planner/parallel.h"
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

// one hand shape and the link that carries it
struct HandShape {
  int link;
  const sim::ConvexShape* shape;
  Isometry3d X_LS;
};

}  // namespace

struct Planner::Impl {
  PlanRequest request;
  const hand::HandModel& hand;
  const hand::Grip& grip;
  std::shared_ptr<const sim::CollisionMesh> part;
  std::vector<Eigen::Vector3d> part_normals;          // per triangle, part frame
  std::vector<std::vector<int>> part_around;          // triangles around each vertex
  std::vector<std::shared_ptr<const sim::CollisionMesh>> obstacles;
  ApproachLine line;
  double start = 0;       // GCP start: p_s - start * d
  double goal = 0;        // approach length at which the GCP reaches the surface
  double tol = 1e-4;      // contact tolerance (m)
  double near = 0.02;     // far-phase margin (m): farther than this, big steps
  std::vector<HandShape> shapes;
  std::vector<std::vector<int>> shapes_of_link;
  std::vector<double> lever;                  // per DOF: bound on |p - joint origin| of distal points
  std::vector<std::vector<int>> descendants;  // per link: itself and every link below it
  std::vector<std::vector<int>> finger_dofs;  // per grip finger, in closing order
  Isometry3d X_HG;

  Impl(const PlanRequest& r, const hand::HandModel& h)
      : request(r), hand(h), grip(h.GetGrip(r.grip)) {}
};

struct Planner::Worker::Impl {
  explicit Impl(sim::QueryMode mode) : world(mode) {}
  sim::CollisionWorld world;  // mesh 0: the part; 1..n: the obstacles
};

Planner::Worker::Worker(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Planner::Worker::~Worker() = default;
Planner::Worker::Worker(Worker&&) noexcept = default;
Planner::Worker& Planner::Worker::operator=(Worker&&) noexcept = default;

Planner::~Planner() = default;
const ApproachLine& Planner::approach() const { return impl_->line; }
double Planner::start_distance() const { return impl_->start; }

Eigen::Isometry3d Planner::StartPalmPose(double roll) const {
  const Impl& m = *impl_;
  Isometry3d X_WG0 = Isometry3d::Identity();
  X_WG0.linear() = GcpRotation(m.line.d_W, roll);
  X_WG0.translation() = m.line.p_W - m.start * m.line.d_W;
  return X_WG0 * m.X_HG.inverse();
}

Planner::Planner(const PlanRequest& request, const hand::HandModel& hand)
    : impl_(std::make_unique<Impl>(request, hand)) {
  Impl& m = *impl_;
  const PlanSettings& s = request.settings;
  if (request.part_mesh_O.empty()) throw InputError("plan: the part mesh has no triangles");
  if (!(s.contact_tolerance > 0) || !(s.step > s.contact_tolerance) || !(s.standoff >= 0))
    throw InputError("plan: expected contact_tolerance > 0, step > contact_tolerance and "
                     "standoff >= 0 (were " + std::to_string(s.contact_tolerance) + ", " +
                     std::to_string(s.step) + ", " + std::to_string(s.standoff) + ")");
  ValidateQualityParams(request.quality);
  m.tol = s.contact_tolerance;
  m.near = std::max(4 * s.step, 0.02);
  m.part = sim::CollisionMesh::Build(request.part_mesh_O);
  m.part_normals = sim::TriangleNormals(request.part_mesh_O);
  m.part_around = VertexTriangles(request.part_mesh_O);
  for (const PlanObstacle& o : request.obstacles) m.obstacles.push_back(sim::CollisionMesh::Build(o.mesh_B));
  m.line = ResolveApproach(request.approach, request.part_mesh_O, request.X_WO);
  m.X_HG = m.grip.X_PG;

  // the hand's shapes, and bounds on how far a joint moves the points distal to it
  const auto& links = hand.links();
  const auto& dofs = hand.dofs();
  m.shapes_of_link.resize(links.size());
  std::vector<double> extent(links.size(), 0.0);
  for (int l = 0; l < hand.num_links(); ++l) {
    for (const hand::LinkShape& ls : links[l].shapes) {
      m.shapes_of_link[l].push_back(static_cast<int>(m.shapes.size()));
      m.shapes.push_back({l, &ls.shape, ls.X_LS});
      extent[l] = std::max(extent[l], ls.X_LS.translation().norm() + BoundingRadius(ls.shape));
    }
  }
  std::vector<double> reach = extent;  // about the link frame origin, whole subtree
  m.descendants.resize(links.size());
  for (int l = hand.num_links() - 1; l >= 0; --l) {
    m.descendants[l].insert(m.descendants[l].begin(), l);
    if (l == 0) break;
    const int d = links[l].parent_dof;
    const int p = dofs[d].parent_link;
    reach[p] = std::max(reach[p], dofs[d].X_PJ.translation().norm() + reach[l]);
    m.descendants[p].insert(m.descendants[p].end(), m.descendants[l].begin(), m.descendants[l].end());
  }
  m.lever.resize(dofs.size());
  for (int d = 0; d < hand.num_dofs(); ++d) m.lever[d] = reach[dofs[d].child_link];
  for (const std::string& f : m.grip.finger_order) m.finger_dofs.push_back(hand::FingerDofs(hand, f));

  // start: the GCP `standoff` before the snapped point, or farther if the open hand would then
  // reach past the plane through the part's highest point against the approach (the forward
  // reach of the hand does not depend on the roll), so the hand starts clear of the part
  const std::vector<Isometry3d> X_HL = hand::LinkPoses(hand, Isometry3d::Identity(), m.grip.q_open);
  const Vector3d a_G = Vector3d(0, 1, 1).normalized();
  double forward = 0;
  for (const HandShape& hs : m.shapes) {
    const Vector3d p_GS = m.X_HG.inverse() * (X_HL[hs.link] * hs.X_LS).translation();
    forward = std::max(forward, p_GS.dot(a_G) + BoundingRadius(*hs.shape));
  }
  const double height = PartHeightAgainst(request.part_mesh_O, request.X_WO, m.line.p_W, m.line.d_W);
  m.start = std::max(s.standoff, height + forward + kStartClearance);
  const Vector3d gcp0 = m.line.p_W - m.start * m.line.d_W;
  const std::optional<double> hit = RayCast(request.part_mesh_O, request.X_WO, gcp0, m.line.d_W);
  m.goal = hit ? *hit : m.start;
}

Planner::Worker Planner::MakeWorker() const {
  auto w = std::make_unique<Worker::Impl>(impl_->request.settings.query_mode);
  w->world.AddMesh(impl_->part, impl_->request.X_WO);
  for (std::size_t i = 0; i < impl_->obstacles.size(); ++i)
    w->world.AddMesh(impl_->obstacles[i], impl_->request.obstacles[i].X_WB);
  return Worker(std::move(w));
}

GraspResult Planner::RunSample(Worker& worker, int index) const {
  const Sample sample = DrawSample(impl_->request.settings.seed, index);
  return RunSampleWithRoll(worker, index, sample.roll);
}

namespace {

// the world poses of a set of hand shapes, and collision queries over them
class HandQuery {
 public:
  HandQuery(const sim::CollisionWorld& world, const std::vector<HandShape>& shapes)
      : world_(world), shapes_(shapes) {}

  // first mesh (part 0, obstacles 1..) that one of the shapes comes within `margin` of, or -1
  int FirstHit(const std::vector<int>& which, const std::vector<Isometry3d>& X_WL,
               double margin) const {
    for (int mesh = 0; mesh < world_.num_meshes(); ++mesh)
      for (int i : which)
        if (world_.Intersects(*shapes_[i].shape, X_WL[shapes_[i].link] * shapes_[i].X_LS, mesh,
                              margin))
          return mesh;
    return -1;
  }
  // links among `which` shapes touching any mesh (margin 0), with the first mesh each touches
  std::vector<std::pair<int, int>> Touching(const std::vector<int>& which,
                                            const std::vector<Isometry3d>& X_WL) const {
    std::vector<std::pair<int, int>> out;
    for (int i : which) {
      const int link = shapes_[i].link;
      bool seen = false;
      for (const auto& t : out) seen = seen || t.first == link;
      if (seen) continue;
      for (int mesh = 0; mesh < world_.num_meshes(); ++mesh) {
        if (world_.Intersects(*shapes_[i].shape, X_WL[link] * shapes_[i].X_LS, mesh, 0.0)) {
          out.emplace_back(link, mesh);
          break;
        }
      }
    }
    return out;
  }

 private:
  const sim::CollisionWorld& world_;
  const std::vector<HandShape>& shapes_;
};

std::vector<Isometry3d> Translated(const std::vector<Isometry3d>& X_WL, const Vector3d& v) {
  std::vector<Isometry3d> out = X_WL;
  for (Isometry3d& X : out) X.translation() += v;
  return out;
}

}  // namespace

GraspResult Planner::RunSampleWithRoll(Worker& worker, int index, double roll) const {
  const Impl& m = *impl_;
  const PlanRequest& req = m.request;
  const sim::CollisionWorld& world = worker.impl_->world;
  const HandQuery query(world, m.shapes);
  const auto obstacle_name = [&](int mesh) { return req.obstacles[mesh - 1].name; };

  GraspResult g;
  g.id = index;
  g.sample_seed = SampleSeed(req.settings.seed, static_cast<std::uint64_t>(index));
  g.grip = m.grip.name;
  g.roll = roll;
  g.quality = req.quality;

  // 1. the open hand at the start of the approach line
  const Vector3d d = m.line.d_W;
  const Isometry3d X_WH0 = StartPalmPose(roll);
  VectorXd q = m.grip.q_open;
  const std::vector<Isometry3d> X_WL0 = hand::LinkPoses(m.hand, X_WH0, q);
  std::vector<int> all(m.shapes.size());
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = static_cast<int>(i);

  const auto finish = [&](const Isometry3d& X_WH, double t) {
    g.p_WH = X_WH.translation();
    g.q_WH = Eigen::Quaterniond(X_WH.linear());
    g.joints = q;
    g.approach_distance = t;
  };

  if (const int hit = query.FirstHit(all, X_WL0, 0.0); hit >= 0) {
    finish(X_WH0, 0);
    g.rejection = hit == 0 ? "hand starts in collision with the part"
                           : "collides with obstacle " + obstacle_name(hit) +
                                 " at the start of the approach";
    return g;
  }

  // 2. approach: big steps while nothing is near, then steps of `step`, bisection on a hit
  double t = 0;
  const double step = req.settings.step;
  while (t < m.goal) {
    const std::vector<Isometry3d> X_t = Translated(X_WL0, t * d);
    const bool far = query.FirstHit(all, X_t, m.near) < 0;
    const double t_next = std::min(m.goal, t + (far ? m.near : step));
    if (query.FirstHit(all, Translated(X_WL0, t_next * d), 0.0) < 0) {
      t = t_next;
      continue;
    }
    double lo = t, hi = t_next;
    while (hi - lo > m.tol) {
      const double mid = 0.5 * (lo + hi);
      (query.FirstHit(all, Translated(X_WL0, mid * d), 0.0) < 0 ? lo : hi) = mid;
    }
    t = lo;
    break;
  }
  Isometry3d X_WH = X_WH0;
  X_WH.translation() += t * d;

  // 3. close the fingers one by one
  const auto& dofs = m.hand.dofs();
  const auto& links = m.hand.links();
  const VectorXd dq = m.grip.q_closed - m.grip.q_open;
  for (std::size_t f = 0; f < m.finger_dofs.size(); ++f) {
    const std::string& finger = m.grip.finger_order[f];
    std::vector<int> active;
    for (int j : m.finger_dofs[f])
      if (dq[j] != 0) active.push_back(j);
    double s = 0;
    while (!active.empty() && s < 1) {
      // shapes moved by the active DOFs, and a bound on how far a unit of s moves them
      double speed = 0;
      std::vector<char> moved(links.size(), 0);
      for (int j : active) {
        speed += std::abs(dq[j]) * m.lever[j];
        for (int l : m.descendants[dofs[j].child_link]) moved[l] = 1;
      }
      std::vector<int> which;
      for (int l = 0; l < m.hand.num_links(); ++l)
        if (moved[l])
          which.insert(which.end(), m.shapes_of_link[l].begin(), m.shapes_of_link[l].end());
      if (which.empty() || speed <= 0) break;
      const auto config = [&](double s_at) {
        VectorXd qs = q;
        for (int j : active) qs[j] = m.grip.q_open[j] + s_at * dq[j];
        return qs;
      };
      bool far = true;
      std::vector<std::pair<int, int>> touching;
      while (s < 1) {
        std::vector<Isometry3d> X_s = hand::LinkPoses(m.hand, X_WH, config(s));
        if (far) far = query.FirstHit(which, X_s, m.near) < 0;
        const double s_next = std::min(1.0, s + (far ? m.near : step) / speed);
        const std::vector<Isometry3d> X_next = hand::LinkPoses(m.hand, X_WH, config(s_next));
        if (query.FirstHit(which, X_next, 0.0) < 0) {
          s = s_next;
          continue;
        }
        double lo = s, hi = s_next;
        while ((hi - lo) * speed > m.tol) {
          const double mid = 0.5 * (lo + hi);
          (query.FirstHit(which, hand::LinkPoses(m.hand, X_WH, config(mid)), 0.0) < 0 ? lo : hi) =
              mid;
        }
        touching = query.Touching(which, hand::LinkPoses(m.hand, X_WH, config(hi)));
        s = lo;
        break;
      }
      q = config(s);
      if (touching.empty()) break;  // reached the closed configuration
      // a touching link stops itself and the DOFs proximal to it on this finger
      for (const auto& [link, mesh] : touching) {
        (void)mesh;
        for (int j = links[link].parent_dof; j >= 0 && dofs[j].finger == finger;
             j = links[dofs[j].parent_link].parent_dof)
          active.erase(std::remove(active.begin(), active.end(), j), active.end());
      }
      // the remaining DOFs share the interpolation parameter and go on from s
    }
  }
  finish(X_WH, t);

  // 4. contacts with the part: one per touching link, the nearest point pair of its shapes
  const std::vector<Isometry3d> X_WL = hand::LinkPoses(m.hand, X_WH, q);
  const double contact_distance = 2 * m.tol;
  for (int l = 0; l < m.hand.num_links(); ++l) {
    std::optional<sim::ShapeMeshContact> best;
    for (int i : m.shapes_of_link[l]) {
      const auto c = world.Closest(*m.shapes[i].shape, X_WL[l] * m.shapes[i].X_LS, 0, contact_distance);
      if (c && (!best || c->distance < best->distance)) best = c;
    }
    if (best) {
      Contact c;
      // the inward normal of the surface at the point, the same whichever triangle of an edge
      // or vertex the query returned
      c.p_W = best->p_WM;
      const Vector3d n_O = SurfaceNormalAt(req.part_mesh_O, m.part_normals, m.part_around,
                                           best->triangle, req.X_WO.inverse() * best->p_WM);
      c.n_W = -(req.X_WO.linear() * n_O);
      c.link = links[l].name;
      g.contacts.push_back(std::move(c));
    }
  }

  // quality (also for grasps rejected below: it tells how close they were)
  if (!g.contacts.empty()) {
    // the fast path computes the hull volume (it needs the full hull, ~3x the cost of the rest
    // of a grasp) only when asked or ranking by volume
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
  } else {
    g.rejection = "no contact";
  }

  // obstacles: at the grasp (touching counts), then along the assembly path
  const auto hits_obstacle = [&](const std::vector<Isometry3d>& X_L, int o, double margin) {
    for (int i : all)
      if (world.Intersects(*m.shapes[i].shape, X_L[m.shapes[i].link] * m.shapes[i].X_LS, o, margin))
        return true;
    return false;
  };
  for (int o = 1; o < world.num_meshes(); ++o) {
    if (hits_obstacle(X_WL, o, contact_distance)) {
      g.rejection = "collides with obstacle " + obstacle_name(o);
      return g;
    }
  }
  if (!req.assembly_path.empty() && world.num_meshes() > 1) {
    const Isometry3d X_OW = req.X_WO.inverse();
    for (std::size_t k = 0; k < req.assembly_path.size(); ++k) {
      const Isometry3d X_move = req.assembly_path[k] * X_OW;  // carries the grasp along
      std::vector<Isometry3d> X_k = X_WL;
      for (Isometry3d& X : X_k) X = X_move * X;
      for (int o = 1; o < world.num_meshes(); ++o) {
        if (hits_obstacle(X_k, o, 0.0)) {
          g.rejection = "collides with obstacle " + obstacle_name(o) + " at path pose " +
                        std::to_string(k);
          return g;
        }
      }
    }
  }
  return g;
}

PlanResult Plan(const PlanRequest& request, const hand::HandModel& hand,
                const PlanProgress& progress) {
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

  MapSettings map;
  map.max_count = s.grasps ? *s.grasps : s.max_samples;
  map.time_budget_s = s.time_s;
  map.threads = s.threads;
  map.progress = progress;
  const std::function<Planner::Worker()> make = [&] { return planner.MakeWorker(); };
  const std::function<GraspResult(Planner::Worker&, int)> run =
      [&](Planner::Worker& w, int i) { return planner.RunSample(w, i); };
  PlanResult result;
  result.grasps = DeterministicMap(map, make, run);
  result.approach = planner.approach();
  RankGrasps(result.grasps, s.rank_by);
  result.summary = Summarize(result.grasps);
  result.summary.seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace graspsim::planner
