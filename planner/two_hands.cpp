// Two-hand grasps: each hand's samples once, then pairs of the promising ones (two_hands.h).
#include "planner/two_hands.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <variant>
#include <functional>
#include <map>
#include <set>
#include <utility>

#include "hand/kinematics.h"
#include "planner/grouping.h"
#include "planner/parallel.h"
#include "planner/plan_stages.h"
#include "planner/quality/quality.h"
#include "planner/sampling.h"
#include "sim/error.h"

namespace graspsim::planner {
namespace {

using Eigen::Isometry3d;
using Eigen::Vector3d;
using Eigen::VectorXd;

// one hand's side of the plan: its planner, model and the candidates it found
struct HandRun {
  const hand::HandModel& hand;
  const Planner& planner;
  std::vector<GraspResult> candidates;  // ranked: most promising first
  PlanSummary summary;
};

// a candidate touches the part and is rejected for nothing but not being in force closure alone
bool IsCandidate(const GraspResult& g) {
  return !g.contacts.empty() &&
         (g.usable() || g.rejection.rfind("not force closure", 0) == 0);
}

// closest to force closure first (the hand's own epsilon), then more contacts, then id
void RankCandidates(std::vector<GraspResult>& c) {
  std::sort(c.begin(), c.end(), [](const GraspResult& a, const GraspResult& b) {
    if (a.epsilon != b.epsilon) return a.epsilon > b.epsilon;
    if (a.contacts.size() != b.contacts.size()) return a.contacts.size() > b.contacts.size();
    return a.id < b.id;
  });
}

// every sample of one hand (rolls drawn from `seed`, or given), keeping the candidates
HandRun SampleHand(const Planner& planner, const hand::HandModel& hand, std::uint64_t seed,
                   const std::vector<double>& rolls, int samples, int threads,
                   const PlanProgress& progress) {
  HandRun run{hand, planner, {}, {}};
  RejectionTally tally(0);
  MapSettings map;
  map.max_count = samples;
  map.threads = threads;
  if (progress) map.progress = progress;
  const std::function<Planner::Worker()> make = [&] { return planner.MakeWorker(); };
  const std::function<std::optional<GraspResult>(Planner::Worker&, int)> f =
      [&](Planner::Worker& w, int i) -> std::optional<GraspResult> {
    const double roll = rolls.empty() ? DrawSample(seed, i).roll : rolls[i];
    GraspResult g = planner.RunSampleWithRoll(w, i, roll);
    g.sample_seed = SampleSeed(seed, static_cast<std::uint64_t>(i));
    const bool keep = IsCandidate(g);
    GraspResult counted = g;
    if (!g.usable()) tally.Add(std::move(counted));
    if (keep) return g;
    return std::nullopt;
  };
  run.candidates = DeterministicFilterMap(map, make, f).kept;
  std::vector<GraspResult> usable;
  for (const GraspResult& g : run.candidates)
    if (g.usable()) usable.push_back(g);
  run.summary = SummarizeKept(usable, tally, samples);
  RankCandidates(run.candidates);
  return run;
}

HandGrasp ToHandGrasp(const GraspResult& g) {
  HandGrasp h;
  h.id = g.id;
  h.sample_seed = g.sample_seed;
  h.grip = g.grip;
  h.roll = g.roll;
  h.p_WH = g.p_WH;
  h.q_WH = g.q_WH;
  h.joints = g.joints;
  h.contacts = g.contacts;
  h.epsilon = g.epsilon;
  h.approach_distance = g.approach_distance;
  h.palm_gap = g.palm_gap;
  h.natural = g.natural;
  return h;
}

// the pair's human-likeness: the geometric mean of the hands' scores, components averaged
std::optional<Naturalness> PairNaturalness(const std::optional<Naturalness>& a,
                                           const std::optional<Naturalness>& b) {
  if (!a || !b) return std::nullopt;
  const auto mean = [](const std::optional<double>& x, const std::optional<double>& y) {
    return x && y ? std::optional<double>(0.5 * (*x + *y)) : std::nullopt;
  };
  Naturalness n;
  n.score = std::sqrt(a->score * b->score);
  n.palm = mean(a->palm, b->palm);
  n.wrap = mean(a->wrap, b->wrap);
  n.opposition = 0.5 * (a->opposition + b->opposition);
  n.comfort = 0.5 * (a->comfort + b->comfort);
  n.closure = 0.5 * (a->closure + b->closure);
  return n;
}

// every shape of a hand at link poses X_WL, with a bounding sphere for a quick reject
struct PlacedShape {
  const sim::ConvexShape* shape;
  Isometry3d X_WS;
  double radius;
};

double BoundRadius(const sim::ConvexShape& shape) {
  if (const auto* c = std::get_if<sim::Capsule>(&shape)) return c->radius() + c->half_length();
  const auto& r = std::get<sim::Rss>(shape);
  return r.radius() + std::hypot(r.half_x(), r.half_y());
}

std::vector<PlacedShape> PlaceShapes(const hand::HandModel& hand,
                                     const std::vector<Isometry3d>& X_WL) {
  std::vector<PlacedShape> out;
  for (int l = 0; l < hand.num_links(); ++l)
    for (const hand::LinkShape& ls : hand.links()[l].shapes)
      out.push_back({&ls.shape, X_WL[l] * ls.X_LS, BoundRadius(ls.shape)});
  return out;
}

// the smallest gap between two sets of shapes (m); with a finite `enough`, any value above
// `enough` once every pair of shapes is known to be farther apart than that
double Gap(const std::vector<PlacedShape>& a, const std::vector<PlacedShape>& b, double enough) {
  double gap = std::numeric_limits<double>::infinity();
  for (const PlacedShape& sa : a) {
    for (const PlacedShape& sb : b) {
      const double bound =
          (sa.X_WS.translation() - sb.X_WS.translation()).norm() - sa.radius - sb.radius;
      if (bound > std::min(gap, enough)) continue;
      gap = std::min(gap, sim::ShapeDistance(*sa.shape, sa.X_WS, *sb.shape, sb.X_WS));
    }
  }
  return gap;
}

// The second hand's way in, as poses of its links: the open hand along its approach from the
// start to where it stopped, then closing with the joints interpolated open -> final.
std::vector<std::vector<Isometry3d>> SecondHandSweep(const Planner& planner,
                                                     const hand::HandModel& hand,
                                                     const hand::Grip& grip,
                                                     const GraspResult& g, double step) {
  std::vector<std::vector<Isometry3d>> poses;
  const Isometry3d X_WH0 = planner.StartPalmPose(g.roll);
  const Vector3d d_W = planner.approach().d_W;
  const int n = std::max(1, static_cast<int>(std::ceil(g.approach_distance / step)));
  for (int k = 0; k <= n; ++k) {
    Isometry3d X = X_WH0;
    X.translation() += (g.approach_distance * k / n) * d_W;
    poses.push_back(hand::LinkPoses(hand, X, grip.q_open));
  }
  const Isometry3d X_WH = g.X_WH();
  constexpr int kClosingSteps = 10;
  for (int k = 1; k <= kClosingSteps; ++k) {
    const double s = static_cast<double>(k) / kClosingSteps;
    const VectorXd q = (1 - s) * grip.q_open + s * g.joints;
    poses.push_back(hand::LinkPoses(hand, X_WH, q));
  }
  return poses;
}

struct PairContext {
  const PlanRequest& request;   // the first hand's: quality, ranking, volume
  const HandRun& first;
  const HandRun& second;
  const hand::Grip& second_grip;
  const TwoHandSettings& settings;
  int per_hand = 0;             // samples per hand (pair id = first id * per_hand + second id)
};

// The pair of first candidate i and second candidate j: hand gap, the second hand's way in,
// the union's quality.
GraspResult EvaluatePair(const PairContext& c, int i, int j) {
  const GraspResult& a = c.first.candidates[i];
  const GraspResult& b = c.second.candidates[j];
  GraspResult g = a;  // the first hand's fields
  g.id = a.id * c.per_hand + b.id;
  g.rejection.clear();
  g.epsilon = 0;
  g.volume = 0;
  g.force_closure = false;
  g.natural.reset();
  g.task.reset();
  g.shake.reset();
  HandPair pair{ToHandGrasp(a), ToHandGrasp(b), 0};
  g.contacts = a.contacts;
  g.contacts.insert(g.contacts.end(), b.contacts.begin(), b.contacts.end());

  const std::vector<PlacedShape> first_shapes =
      PlaceShapes(c.first.hand, hand::LinkPoses(c.first.hand, a.X_WH(), a.joints));
  pair.hand_gap = Gap(first_shapes,
                      PlaceShapes(c.second.hand, hand::LinkPoses(c.second.hand, b.X_WH(), b.joints)),
                      std::numeric_limits<double>::infinity());
  g.pair = pair;
  if (pair.hand_gap < c.settings.clearance) {
    g.rejection = "hands touch each other";
    return g;
  }
  for (const std::vector<Isometry3d>& X_WL :
       SecondHandSweep(c.second.planner, c.second.hand, c.second_grip, b, c.settings.sweep_step)) {
    if (Gap(first_shapes, PlaceShapes(c.second.hand, X_WL), c.settings.clearance) <
        c.settings.clearance) {
      g.rejection = "second hand's approach hits the first hand";
      return g;
    }
  }
  QualityParams params = c.request.quality;
  const PlanSettings& s = c.request.settings;
  params.need_volume = s.compute_volume || s.rank_by == RankBy::kVolume;
  const GraspQuality q = EvaluateGrasp(g.contacts, params);
  g.epsilon = q.epsilon;
  g.volume = q.volume;
  g.volume_computed = params.need_volume;
  g.force_closure = q.force_closure;
  if (!q.force_closure) {
    g.rejection = q.reason.rfind("not force closure", 0) == 0 ? q.reason
                  : q.reason.empty()                          ? "not force closure"
                                                              : "not force closure: " + q.reason;
    return g;
  }
  g.natural = PairNaturalness(a.natural, b.natural);
  g.palm_gap = std::max(a.palm_gap, b.palm_gap);
  return g;
}

// Evaluates pairs (i, j) not yet in `done`, in parallel, in the order given; stores them.
void EvaluatePairs(const PairContext& c, const std::vector<std::pair<int, int>>& wanted,
                   std::map<std::pair<int, int>, GraspResult>& done, int threads) {
  std::vector<std::pair<int, int>> todo;
  for (const auto& ij : wanted)
    if (!done.count(ij) && std::find(todo.begin(), todo.end(), ij) == todo.end()) todo.push_back(ij);
  if (todo.empty()) return;
  MapSettings map;
  map.max_count = static_cast<int>(todo.size());
  map.threads = threads;
  const std::function<int()> make = [] { return 0; };
  const std::function<GraspResult(int&, int)> f = [&](int&, int k) {
    return EvaluatePair(c, todo[k].first, todo[k].second);
  };
  std::vector<GraspResult> results = DeterministicMap(map, make, f);
  for (std::size_t k = 0; k < todo.size(); ++k) done.emplace(todo[k], std::move(results[k]));
}

// the value a pair is compared by while searching: epsilon of a pair whose hands clear each
// other, -infinity otherwise
double SearchValue(const GraspResult& g) {
  if (!g.force_closure && g.rejection.rfind("not force closure", 0) != 0)
    return -std::numeric_limits<double>::infinity();
  return g.epsilon;
}

// pairs in the order the search visits its best: by search value, then by pair id
std::vector<std::pair<int, int>> BestPairs(const std::map<std::pair<int, int>, GraspResult>& done,
                                           int n) {
  std::vector<std::pair<int, int>> keys;
  for (const auto& [ij, g] : done) keys.push_back(ij);
  std::sort(keys.begin(), keys.end(), [&](const auto& x, const auto& y) {
    const GraspResult& gx = done.at(x);
    const GraspResult& gy = done.at(y);
    if (SearchValue(gx) != SearchValue(gy)) return SearchValue(gx) > SearchValue(gy);
    return gx.id < gy.id;
  });
  if (static_cast<int>(keys.size()) > n) keys.resize(n);
  return keys;
}

void RequireSameTask(const PlanRequest& a, const PlanRequest& b) {
  const bool same_part = a.part_mesh_P.vertices == b.part_mesh_P.vertices &&
                         a.X_WP.isApprox(b.X_WP, 0) && a.obstacles.size() == b.obstacles.size();
  const bool same_quality = a.quality.mu == b.quality.mu && a.quality.edges == b.quality.edges &&
                            a.quality.torque_scale == b.quality.torque_scale &&
                            a.quality.torque_origin == b.quality.torque_origin;
  if (!same_part || !same_quality)
    throw InputError(
        "two-hand plan: both hands' requests must share the part, its pose, the obstacles and "
        "the quality parameters (torque origin and scale); only grip and approach may differ");
}

}  // namespace

std::uint64_t SecondHandSeed(std::uint64_t plan_seed) {
  return SampleSeed(plan_seed, 0x5ec0d4a2d0000000ULL);
}

double HandGap(const hand::HandModel& a, const std::vector<Eigen::Isometry3d>& X_WLa,
               const hand::HandModel& b, const std::vector<Eigen::Isometry3d>& X_WLb) {
  return Gap(PlaceShapes(a, X_WLa), PlaceShapes(b, X_WLb),
             std::numeric_limits<double>::infinity());
}

TwoHandResult PlanTwoHands(const PlanRequest& first, const hand::HandModel& first_hand,
                           const PlanRequest& second, const hand::HandModel& second_hand,
                           const TwoHandSettings& pairs, const PlanProgress& progress) {
  const PlanSettings& s = first.settings;
  if (!s.grasps)
    throw InputError("two-hand plan: give a number of samples per hand (planner.grasps); a time "
                     "budget alone is not enough");
  if (*s.grasps <= 0 || s.threads < 1)
    throw InputError("two-hand plan: grasps and threads must be >= 1 (were " +
                     std::to_string(*s.grasps) + " and " + std::to_string(s.threads) + ")");
  if (pairs.candidates < 1 || pairs.refine < 0 || !(pairs.clearance >= 0) ||
      !(pairs.sweep_step > 0))
    throw InputError("two-hand plan: expected candidates >= 1, refine >= 0, clearance >= 0 and "
                     "sweep_step > 0");
  const int n = *s.grasps;
  for (const std::vector<double>* rolls : {&pairs.first_rolls, &pairs.second_rolls})
    if (!rolls->empty() && static_cast<int>(rolls->size()) != n)
      throw InputError("two-hand plan: explicit rolls must number grasps (" + std::to_string(n) +
                       "), were " + std::to_string(rolls->size()));
  RequireSameTask(first, second);
  const auto start = std::chrono::steady_clock::now();

  // 1. each hand's samples: exact epsilons of the hand alone (they rank the candidates) and
  // human-likeness for the candidates
  const auto hand_request = [](PlanRequest r) {
    r.settings.exact_rejected_epsilon = true;
    r.settings.score_unclosed = true;
    r.settings.rank_by = RankBy::kEpsilon;
    return r;
  };
  PlanRequest first_request = hand_request(first);
  PlanRequest second_request = hand_request(second);
  second_request.settings.threads = s.threads;
  const Planner first_planner(first_request, first_hand);
  const Planner second_planner(second_request, second_hand);
  const HandRun a = SampleHand(first_planner, first_hand, s.seed, pairs.first_rolls, n, s.threads,
                               progress);
  const HandRun b = SampleHand(second_planner, second_hand, SecondHandSeed(s.seed),
                               pairs.second_rolls, n, s.threads, {});

  // 2. pairs: the K x K most promising, then coordinate ascent from the best of them
  const PairContext c{first, a, b, second_hand.GetGrip(second.grip), pairs, n};
  std::map<std::pair<int, int>, GraspResult> done;
  const int na = static_cast<int>(a.candidates.size());
  const int nb = static_cast<int>(b.candidates.size());
  const int ka = pairs.exhaustive ? na : std::min(na, pairs.candidates);
  const int kb = pairs.exhaustive ? nb : std::min(nb, pairs.candidates);
  std::vector<std::pair<int, int>> grid;
  for (int i = 0; i < ka; ++i)
    for (int j = 0; j < kb; ++j) grid.emplace_back(i, j);
  EvaluatePairs(c, grid, done, s.threads);
  if (!pairs.exhaustive) {
    for (const std::pair<int, int>& seed : BestPairs(done, pairs.refine)) {
      std::pair<int, int> at = seed;
      for (int round = 0; round < 8; ++round) {
        const std::pair<int, int> before = at;
        std::vector<std::pair<int, int>> row, column;
        for (int j = 0; j < nb; ++j) row.emplace_back(at.first, j);
        EvaluatePairs(c, row, done, s.threads);
        for (const auto& ij : row)
          if (SearchValue(done.at(ij)) > SearchValue(done.at(at))) at = ij;
        for (int i = 0; i < na; ++i) column.emplace_back(i, at.second);
        EvaluatePairs(c, column, done, s.threads);
        for (const auto& ij : column)
          if (SearchValue(done.at(ij)) > SearchValue(done.at(at))) at = ij;
        if (at == before) break;
      }
    }
  }

  // 3. the usable pairs, ranked and grouped; rejected pairs counted with a few examples
  TwoHandResult out;
  RejectionTally tally(s.rejected_examples);
  for (auto& [ij, g] : done) {
    if (g.usable()) out.pairs.grasps.push_back(std::move(g));
    else tally.Add(std::move(g));
  }
  for (GraspResult& g : tally.examples()) out.pairs.grasps.push_back(std::move(g));
  RankGrasps(out.pairs.grasps, s.rank_by == RankBy::kTask ? RankBy::kEpsilon : s.rank_by);
  if (s.rank_by == RankBy::kTask) {
    TaskLoads loads;
    loads.gravity_W = GravityAlongPath(first.X_WP, first.assembly_path, first.gravity_W);
    loads.wrenches = first.task_wrenches;
    for (GraspResult& g : out.pairs.grasps)
      if (g.usable())
        g.task = EvaluateTaskQuality(g.contacts, first.quality, first.X_WP * first.p_PCm, loads);
    RankGrasps(out.pairs.grasps, s.rank_by);
  }
  GroupGrasps(out.pairs.grasps, first_hand.size().length_m, s.group_distance);
  if (s.rank_by != RankBy::kTask) ScoreTaskOfLeaders(first, out.pairs.grasps);
  out.pairs.summary =
      SummarizeKept(out.pairs.grasps, tally, static_cast<int>(done.size()));
  out.pairs.summary.seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  out.pairs.approach = first_planner.approach();
  out.second_approach = second_planner.approach();
  out.first = a.summary;
  out.second = b.summary;
  out.first_candidates = na;
  out.second_candidates = nb;
  return out;
}

}  // namespace graspsim::planner
