// Scene file parser: yaml-cpp reads the text, small typed readers validate each value and
// report "file:line: key.path: expected ... (was ...)". Every section lists its keys, so an
// unknown key is an error (with a did-you-mean suggestion when one is close).

#include "planner/scene/scene.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <limits>
#include <map>
#include <set>
#include <sstream>

#include "hand/hand_tables.h"
#include "planner/scene/yaml_readers.h"
#include "sim/error.h"

namespace graspsim::planner {
namespace {

using namespace yaml_readers;  // NOLINT: the readers are this file's vocabulary

// ---- composite readers ----------------------------------------------------------------------


/// A pose: position (file units) and at most one rotation (rpy_deg, quaternion [w, x, y, z], or
/// axis + angle_deg).
Pose ReadPose(const Context& ctx, const Value& v) {
  const Section s(ctx, v, {"position", "rpy_deg", "quaternion", "axis", "angle_deg"});
  Pose X = Pose::Identity();
  if (auto p = s.Get("position")) X.translation() = Point(ctx, *p);

  std::vector<std::string> forms;
  for (const char* k : {"rpy_deg", "quaternion", "axis"}) {
    if (s.Has(k)) forms.push_back(k);
  }
  if (s.Has("angle_deg") && !s.Has("axis")) {
    Fail(ctx, s.KeyLine("angle_deg"), v.path + ": angle_deg needs an axis: [x, y, z]");
  }
  if (forms.size() > 1) {
    Fail(ctx, s.KeyLine(forms[1]),
         v.path + ": give one rotation (rpy_deg, quaternion, or axis + angle_deg), not both " +
             forms[0] + " and " + forms[1]);
  }
  if (auto r = s.Get("rpy_deg")) {
    const auto a = Numbers(ctx, *r, 3, "a list of 3 angles [roll, pitch, yaw] in degrees");
    // R = Rz(yaw) Ry(pitch) Rx(roll): roll about x first, then pitch about y, yaw about z
    X.linear() = (Eigen::AngleAxisd(a[2] * kDegToRad, Eigen::Vector3d::UnitZ()) *
                  Eigen::AngleAxisd(a[1] * kDegToRad, Eigen::Vector3d::UnitY()) *
                  Eigen::AngleAxisd(a[0] * kDegToRad, Eigen::Vector3d::UnitX()))
                     .toRotationMatrix();
  } else if (auto q = s.Get("quaternion")) {
    const auto c = Numbers(ctx, *q, 4, "a unit quaternion [w, x, y, z]");
    const Eigen::Quaterniond quat(c[0], c[1], c[2], c[3]);
    if (std::abs(quat.norm() - 1.0) > 1e-3) {
      std::ostringstream norm;
      norm << quat.norm();
      Fail(ctx, q->line,
           q->path + ": expected a unit quaternion [w, x, y, z] (its norm was " + norm.str() + ")");
    }
    X.linear() = quat.normalized().toRotationMatrix();
  } else if (auto axis = s.Get("axis")) {
    const Eigen::Vector3d a = Direction(ctx, *axis);
    const double angle = Number(ctx, s.Require("angle_deg"), "an angle in degrees");
    X.linear() = Eigen::AngleAxisd(angle * kDegToRad, a).toRotationMatrix();
  }
  return X;
}

/// A mesh reference inside a section: `mesh` (required) and `mesh_units` (default: the scene's).
std::pair<std::string, double> ReadMesh(const Context& ctx, const Section& s) {
  const std::string mesh = ExistingFile(ctx, s.Require("mesh"), "mesh file");
  double scale = ctx.metres_per_unit;
  if (auto u = s.Get("mesh_units")) scale = MetresPerUnit(Choice(ctx, *u, UnitChoices()));
  return {mesh, scale};
}

PartSpec ReadPart(const Context& ctx, const Value& v) {
  const Section s(ctx, v, {"mesh", "mesh_units", "pose", "mass_kg", "center_of_mass",
                           "centre_of_mass", "friction"});
  PartSpec part;
  part.line = v.line;
  std::tie(part.mesh, part.mesh_scale) = ReadMesh(ctx, s);
  if (auto p = s.Get("pose")) part.X_WP = ReadPose(ctx, *p);
  if (auto m = s.Get("mass_kg")) {
    part.mass = NumberIn(ctx, *m, 0, 1000, true, false, "a mass in kg in (0, 1000]");
  }
  if (s.Has("center_of_mass") && s.Has("centre_of_mass")) {
    Fail(ctx, s.KeyLine("centre_of_mass"),
         v.path + ": give center_of_mass or centre_of_mass, not both");
  }
  if (auto c = s.Get("center_of_mass")) part.p_PCm = Point(ctx, *c);
  if (auto c = s.Get("centre_of_mass")) part.p_PCm = Point(ctx, *c);
  if (auto f = s.Get("friction")) {
    part.friction = NumberIn(ctx, *f, 0, 5, false, false, "a friction coefficient in [0, 5]");
  }
  return part;
}

std::vector<ObstacleSpec> ReadObstacles(const Context& ctx, const Value& v) {
  std::vector<ObstacleSpec> out;
  if (v.node.IsNull()) return out;
  if (!v.node.IsSequence()) Expected(ctx, v, "a list of obstacles (each with mesh and pose)");
  std::map<std::string, int> names;
  for (size_t i = 0; i < v.node.size(); ++i) {
    const Value item = Item(v, i);
    const Section s(ctx, item, {"name", "mesh", "mesh_units", "pose"});
    ObstacleSpec o;
    o.line = item.line;
    std::tie(o.mesh, o.mesh_scale) = ReadMesh(ctx, s);
    o.name = s.Has("name") ? String(ctx, *s.Get("name")) : fs::path(o.mesh).stem().string();
    if (auto p = s.Get("pose")) o.X_WB = ReadPose(ctx, *p);
    if (names.count(o.name)) {
      Fail(ctx, s.Has("name") ? s.KeyLine("name") : item.line,
           item.path + ": duplicate obstacle name \"" + o.name + "\" (first used on line " +
               std::to_string(names[o.name]) + "; give each obstacle a unique name)");
    }
    names[o.name] = item.line;
    out.push_back(std::move(o));
  }
  return out;
}

/// Poses of the part from start to goal: a list of poses, or {start, goal, steps} interpolated
/// (translation linearly, rotation by slerp), `steps` poses including both ends.
std::vector<Pose> ReadAssemblyPath(const Context& ctx, const Value& v) {
  std::vector<Pose> path;
  if (v.node.IsSequence()) {
    if (v.node.size() < 2) Expected(ctx, v, "a list of at least 2 poses (start to goal)");
    for (size_t i = 0; i < v.node.size(); ++i) path.push_back(ReadPose(ctx, Item(v, i)));
    return path;
  }
  if (!v.node.IsMap()) {
    Expected(ctx, v, "a list of poses, or a mapping with start, goal and steps");
  }
  const Section s(ctx, v, {"start", "goal", "steps"});
  const Pose start = ReadPose(ctx, s.Require("start"));
  const Pose goal = ReadPose(ctx, s.Require("goal"));
  const int steps = static_cast<int>(Integer(ctx, s.Require("steps"), 2, 100000,
                                             "an integer of at least 2 (poses including start "
                                             "and goal)"));
  const Eigen::Quaterniond q0(start.linear()), q1(goal.linear());
  for (int i = 0; i < steps; ++i) {
    const double t = static_cast<double>(i) / (steps - 1);
    Pose X = Pose::Identity();
    X.translation() = (1 - t) * start.translation() + t * goal.translation();
    X.linear() = q0.slerp(t, q1).toRotationMatrix();
    path.push_back(X);
  }
  return path;
}

const std::vector<std::string>& BuiltInHands() {
  static const std::vector<std::string> k = hand::BuiltInHandNames();
  return k;
}

// the hand keys (name, file, side, size) of a section that may hold others
HandSpec ReadHandKeys(const Context& ctx, const Value& v, const Section& s) {
  HandSpec hand;
  hand.line = v.line;
  if (s.Has("name") && s.Has("file")) {
    Fail(ctx, s.KeyLine("file"), v.path + ": give name (a built-in hand) or file, not both");
  }
  if (auto f = s.Get("file")) {
    hand.choice.file = ExistingFile(ctx, *f, "hand file");
    hand.choice.name.clear();
  } else if (auto n = s.Get("name")) {
    const std::string name = String(ctx, *n);
    if (std::find(BuiltInHands().begin(), BuiltInHands().end(), name) == BuiltInHands().end()) {
      Fail(ctx, n->line,
           n->path + ": unknown built-in hand \"" + name + "\"" + DidYouMean(name, BuiltInHands()) +
               " (expected " + JoinQuoted(BuiltInHands()) + ", or use file: for a hand file)");
    }
    hand.choice.name = name;
  }
  if (auto side = s.Get("side")) {
    hand.choice.side = Choice<hand::Side>(ctx, *side, {{"right", hand::Side::kRight}, {"left", hand::Side::kLeft}});
  }
  if (auto size = s.Get("size")) {
    if (size->node.IsScalar()) {
      std::vector<std::string> names;
      for (const auto& p : hand::HandSizePercentiles()) names.push_back(p.name);
      const std::string name = size->node.Scalar();
      const auto& table = hand::HandSizePercentiles();
      auto it = std::find_if(table.begin(), table.end(),
                             [&](const hand::HandSizePercentile& p) { return name == p.name; });
      if (it == table.end()) {
        Fail(ctx, size->line,
             size->path + ": expected a percentile name (" + JoinQuoted(names) +
                 ") or a mapping with hand_length_mm and hand_breadth_mm (was " +
                 Describe(size->node) + ")" + DidYouMean(name, names));
      }
      hand.percentile = name;
      hand.choice.length_m = it->hand_length;
      hand.choice.breadth_m = it->hand_breadth;
    } else {
      const Section z(ctx, *size, {"hand_length_mm", "hand_breadth_mm"});
      if (!z.Has("hand_length_mm") && !z.Has("hand_breadth_mm")) {
        Fail(ctx, size->line, size->path + ": expected hand_length_mm and/or hand_breadth_mm");
      }
      if (auto l = z.Get("hand_length_mm")) {
        hand.choice.length_m =
            kMm * NumberIn(ctx, *l, 100, 300, false, false, "a hand length in mm in [100, 300]");
      }
      if (auto b = z.Get("hand_breadth_mm")) {
        hand.choice.breadth_m =
            kMm * NumberIn(ctx, *b, 40, 150, false, false, "a hand breadth in mm in [40, 150]");
      }
    }
  }
  return hand;
}

HandSpec ReadHand(const Context& ctx, const Value& v) {
  const Section s(ctx, v, {"name", "file", "side", "size"});
  return ReadHandKeys(ctx, v, s);
}

ApproachSpec ReadApproach(const Context& ctx, const Value& v) {
  const Section s(ctx, v, {"point", "suggested", "tilt_deg", "direction"});
  ApproachSpec a;
  a.line = v.line;
  if (s.Has("point") && s.Has("suggested")) {
    Fail(ctx, s.KeyLine("suggested"), v.path + ": give point or suggested, not both");
  }
  if (auto p = s.Get("point")) {
    a.kind = ApproachSpec::Kind::kPoint;
    a.p_PA = Point(ctx, *p);
  } else if (auto n = s.Get("suggested")) {
    a.kind = ApproachSpec::Kind::kSuggested;
    a.suggested = PositiveInt(ctx, *n);
  } else {
    Fail(ctx, v.line,
         v.path + ": missing required key \"point\" (a point [x, y, z] on the part) or "
                  "\"suggested\" (a suggestion number of graspsim color)");
  }
  if (s.Has("tilt_deg") && s.Has("direction")) {
    Fail(ctx, s.KeyLine("direction"), v.path + ": give tilt_deg or direction, not both");
  }
  if (auto t = s.Get("tilt_deg")) {
    const std::string expected =
        "a list of 2 angles [about x, about y] in degrees, each in [-90, 90]";
    if (!t->node.IsSequence() || t->node.size() != 2) Expected(ctx, *t, expected);
    for (size_t i = 0; i < 2; ++i) {
      a.tilt[static_cast<Eigen::Index>(i)] =
          kDegToRad * NumberIn(ctx, Item(*t, i), -90, 90, false, false, "an angle in [-90, 90] degrees");
    }
  }
  if (auto d = s.Get("direction")) a.direction_P = Direction(ctx, *d);
  return a;
}

// a grip name: canonical, or (with a hand file) as given; `hand_file` says which
std::string ReadGrip(const Context& ctx, const Value& v, bool hand_file) {
  const std::string given = String(ctx, v);
  const std::string grip = hand::CanonicalGripName(given);
  if (!grip.empty()) return grip;
  if (hand_file) return given;  // a hand file may define its own grips; the hand loader checks
  Fail(ctx, v.line,
       v.path + ": unknown grip type \"" + given + "\"" + DidYouMean(given, hand::GripNames()) +
           " (expected one of " + JoinQuoted(hand::GripNames()) + ")");
}

SecondHandSpec ReadSecondHand(const Context& ctx, const Value& v, const HandSpec& first,
                              const std::string& first_grip, int first_grip_line) {
  const Section s(ctx, v, {"name", "file", "side", "size", "grip", "approach", "candidates",
                           "refine", "pairing", "clearance_mm"});
  SecondHandSpec h;
  h.line = v.line;
  h.hand = ReadHandKeys(ctx, v, s);
  if (!s.Has("side"))
    h.hand.choice.side = first.choice.side == hand::Side::kRight ? hand::Side::kLeft : hand::Side::kRight;
  if (!s.Has("name") && !s.Has("file")) {
    h.hand.choice.name = first.choice.name;
    h.hand.choice.file = first.choice.file;
  }
  if (!s.Has("size")) {
    h.hand.choice.length_m = first.choice.length_m;
    h.hand.choice.breadth_m = first.choice.breadth_m;
    h.hand.percentile = first.percentile;
  }
  h.grip = first_grip;
  h.grip_line = first_grip_line;
  if (auto g = s.Get("grip")) {
    h.grip = ReadGrip(ctx, *g, !h.hand.choice.file.empty());
    h.grip_line = g->line;
  }
  if (!s.Has("approach"))
    Fail(ctx, v.line,
         v.path + ": missing required key \"approach\" (the second hand's own approach: "
                  "{point: [x, y, z]} on the part, with tilt_deg or direction)");
  h.approach = ReadApproach(ctx, s.Require("approach"));
  if (auto x = s.Get("candidates")) h.pairs.candidates = PositiveInt(ctx, *x, 100000);
  if (auto x = s.Get("refine"))
    h.pairs.refine = static_cast<int>(Integer(ctx, *x, 0, 1000, "an integer in [0, 1000]"));
  if (auto x = s.Get("pairing"))
    h.pairs.exhaustive = Choice<bool>(ctx, *x, {{"promising", false}, {"exhaustive", true}});
  if (auto x = s.Get("clearance_mm"))
    h.pairs.clearance = kMm * NumberIn(ctx, *x, 0, 100, false, false, "a distance in mm in [0, 100]");
  return h;
}

PlanSettings ReadPlanner(const Context& ctx, const Value& v) {
  const Section s(ctx, v, {"seed", "time_s", "grasps", "threads", "rank_by", "max_samples",
                           "contact_tolerance_mm", "approach_step_mm", "standoff_mm",
                           "reference", "approach", "group_distance_mm", "diagnose_after",
                           "roll_sampling"});
  PlanSettings p;
  p.threads = 0;
  double approach_step = 2e-3;
  if (auto x = s.Get("seed")) {
    // accept the full unsigned 64-bit range
    std::string str = x->node.IsScalar() ? x->node.Scalar() : "";
    std::uint64_t seed = 0;
    const auto [end, ec] = std::from_chars(str.data(), str.data() + str.size(), seed);
    if (str.empty() || ec != std::errc() || end != str.data() + str.size()) {
      Expected(ctx, *x, "a non-negative integer");
    }
    p.seed = seed;
  }
  if (auto x = s.Get("time_s")) p.time_s = Positive(ctx, *x, " of seconds");
  if (auto x = s.Get("grasps")) p.grasps = PositiveInt(ctx, *x);
  if (auto x = s.Get("threads")) p.threads = PositiveInt(ctx, *x, 1024);
  if (auto x = s.Get("rank_by")) {
    p.rank_by = Choice<RankBy>(ctx, *x, {{"epsilon", RankBy::kEpsilon},
                                         {"volume", RankBy::kVolume},
                                         {"natural", RankBy::kNatural},
                                         {"task", RankBy::kTask}});
  }
  if (auto x = s.Get("approach")) {
    p.approach_mode = Choice<ApproachMode>(
        ctx, *x, {{"seat_palm", ApproachMode::kSeatPalm}, {"first_contact", ApproachMode::kFirstContact}});
  }
  if (auto x = s.Get("roll_sampling")) {
    p.sample_near_good_rolls = Choice<bool>(ctx, *x, {{"near", true}, {"uniform", false}});
  }
  if (auto x = s.Get("group_distance_mm")) {
    p.group_distance = kMm * NumberIn(ctx, *x, 0, 1000, true, false, "a distance in mm in (0, 1000]");
  }
  if (auto x = s.Get("diagnose_after")) {
    p.diagnose_after = static_cast<int>(Integer(ctx, *x, 0, 100000000, "an integer >= 0 (0: never)"));
  }
  if (auto x = s.Get("max_samples")) p.max_samples = PositiveInt(ctx, *x);
  if (auto x = s.Get("contact_tolerance_mm")) {
    p.contact_tolerance = kMm * NumberIn(ctx, *x, 0, 10, true, false, "a tolerance in mm in (0, 10]");
  }
  if (auto x = s.Get("approach_step_mm")) {
    approach_step = kMm * NumberIn(ctx, *x, 0, 100, true, false, "a step in mm in (0, 100]");
  }
  if (auto x = s.Get("standoff_mm")) {
    p.standoff = kMm * NumberIn(ctx, *x, 0, 2000, true, false, "a distance in mm in (0, 2000]");
  }
  if (auto x = s.Get("reference")) {
    p.query_mode = Bool(ctx, *x) ? sim::QueryMode::kReference : sim::QueryMode::kFast;
  }
  if (!p.time_s && !p.grasps) p.grasps = 200;
  // the step must exceed the bisection tolerance
  p.step = std::max(approach_step, 2 * p.contact_tolerance);
  return p;
}

QualitySpec ReadQuality(const Context& ctx, const Value& v, const std::optional<double>& friction) {
  const Section s(ctx, v, {"mu", "edges", "torque_scale", "torque_origin", "task_wrenches"});
  QualitySpec q;
  if (auto x = s.Get("task_wrenches")) {
    if (!x->node.IsSequence() || x->node.size() == 0)
      Expected(ctx, *x, "a list of wrenches, each {force_n: [x, y, z], torque_nm: [x, y, z]}");
    for (size_t i = 0; i < x->node.size(); ++i) {
      const Value item = Item(*x, i);
      const Section w(ctx, item, {"force_n", "torque_nm"});
      TaskWrench t;
      if (auto f = w.Get("force_n")) t.f_W = Vec3(ctx, *f, "[x, y, z] in newtons");
      if (auto m = w.Get("torque_nm")) t.tau_W = Vec3(ctx, *m, "[x, y, z] in newton metres");
      if (t.f_W.norm() == 0 && t.tau_W.norm() == 0)
        Expected(ctx, item, "a non-zero force_n or torque_nm");
      q.task_wrenches_P.push_back(t);
    }
  }
  if (friction) q.mu = *friction;
  if (auto x = s.Get("mu")) {
    q.mu = NumberIn(ctx, *x, 0, 5, false, false, "a friction coefficient in [0, 5]");
  }
  if (auto x = s.Get("edges")) {
    q.edges = static_cast<int>(Integer(ctx, *x, 3, 64, "an integer number of edges in [3, 64]"));
  }
  if (auto x = s.Get("torque_scale")) {
    using Kind = QualityParams::TorqueScaleKind;
    q.torque_scale = Choice<Kind>(
        ctx, *x, {{"r_max", Kind::kRmax}, {"one", Kind::kOne}, {"half_bbox", Kind::kHalfBbox}});
  }
  if (auto x = s.Get("torque_origin")) {
    if (x->node.IsScalar()) {
      if (x->node.Scalar() != "com") Expected(ctx, *x, "\"com\" or a point [x, y, z] in the part frame");
    } else {
      q.p_PT = Point(ctx, *x);
    }
  }
  return q;
}

ShakeSpec ReadShake(const Context& ctx, const Value& v) {
  const Section s(ctx, v, {"enabled", "top", "duration_s", "oscillation_s", "gravity_m_s2",
                           "amplitude_m_s2", "frequency_hz", "slip_mm", "slip_deg",
                           "max_finger_force_n", "timestep_s", "collision", "solver_iterations",
                           "grip_safety", "grip_reflex", "follow_load"});
  ShakeSpec k;
  if (auto x = s.Get("enabled")) k.enabled = Bool(ctx, *x);
  if (auto x = s.Get("top")) k.top = PositiveInt(ctx, *x);
  if (auto x = s.Get("duration_s")) {
    k.params.duration_s = NumberIn(ctx, *x, 0, 600, true, false, "a duration in seconds in (0, 600]");
  }
  if (auto x = s.Get("oscillation_s")) {
    k.params.oscillation_s = NumberIn(ctx, *x, 0, 600, false, false, "a duration in seconds in [0, 600]");
  }
  if (auto x = s.Get("gravity_m_s2")) {
    k.params.gravity = NumberIn(ctx, *x, 0, 1000, false, false, "an acceleration in m/s^2 in [0, 1000]");
  }
  if (auto x = s.Get("amplitude_m_s2")) {
    k.params.amplitude = NumberIn(ctx, *x, 0, 1000, false, false, "an acceleration in m/s^2 in [0, 1000]");
  }
  if (auto x = s.Get("frequency_hz")) {
    k.params.frequency_hz = NumberIn(ctx, *x, 0, 100, true, false, "a frequency in Hz in (0, 100]");
  }
  if (auto x = s.Get("slip_mm")) k.params.slip_m = kMm * Positive(ctx, *x, " of mm");
  if (auto x = s.Get("slip_deg")) {
    k.params.slip_angle_rad = kDegToRad * NumberIn(ctx, *x, 0, 180, true, false, "an angle in (0, 180] degrees");
  }
  if (auto x = s.Get("max_finger_force_n")) k.params.max_finger_force_n = Positive(ctx, *x, " of newtons");
  if (auto x = s.Get("timestep_s")) {
    k.params.timestep_s = NumberIn(ctx, *x, 0, 0.1, true, false, "a time step in seconds in (0, 0.1]");
  }
  if (auto x = s.Get("collision")) {
    k.params.mode = Choice<ShakeMode>(
        ctx, *x, {{"exact", ShakeMode::kExactMesh}, {"hull", ShakeMode::kConvexHull},
                   {"exact_links", ShakeMode::kExactLinks}});
    if (!s.Get("timestep_s"))
      k.params.timestep_s = DefaultTimestep(k.params.mode);
    if (!s.Get("solver_iterations"))
      k.params.solver_iterations = DefaultSolverIterations(k.params.mode);
  }
  if (auto x = s.Get("solver_iterations")) k.params.solver_iterations = PositiveInt(ctx, *x, 1000);
  if (auto x = s.Get("grip_safety")) {
    k.params.grip_safety = NumberIn(ctx, *x, 1, 20, false, false, "a factor in [1, 20]");
  }
  if (auto x = s.Get("grip_reflex")) k.params.grip_reflex = Bool(ctx, *x);
  if (auto x = s.Get("follow_load")) k.params.follow_load = Bool(ctx, *x);
  return k;
}

ColorSpec ReadColor(const Context& ctx, const Value& v) {
  const Section s(ctx, v, {"method", "red_mm", "blue_mm", "max_range_mm", "cone_deg", "rays",
                           "suggestions", "max_edge_mm"});
  ColorSpec c;
  if (auto x = s.Get("method")) {
    c.params.method = Choice<sim::FeasibilityMethod>(
        ctx, *x, {{"psd", sim::FeasibilityMethod::kPointwiseShortestDistance},
                  {"clearance", sim::FeasibilityMethod::kEnvironmentClearance}});
  }
  if (auto x = s.Get("red_mm")) {
    c.red = kMm * NumberIn(ctx, *x, 0, 1e6, false, false, "a distance in mm of at least 0");
  }
  if (auto x = s.Get("blue_mm")) c.blue = kMm * Positive(ctx, *x, " of mm");
  if (c.blue <= c.red) {
    Fail(ctx, s.KeyLine(s.Has("blue_mm") ? "blue_mm" : "red_mm"),
         v.path + ": blue_mm must be larger than red_mm (were " + std::to_string(c.blue / kMm) +
             " and " + std::to_string(c.red / kMm) + ")");
  }
  if (auto x = s.Get("max_range_mm")) c.params.range = kMm * Positive(ctx, *x, " of mm");
  if (c.params.range < c.blue) {
    Fail(ctx, s.KeyLine(s.Has("max_range_mm") ? "max_range_mm" : "blue_mm"),
         v.path + ": max_range_mm must be at least blue_mm (were " +
             std::to_string(c.params.range / kMm) + " and " + std::to_string(c.blue / kMm) + ")");
  }
  if (auto x = s.Get("cone_deg")) {
    c.params.cone_half_angle =
        kDegToRad * NumberIn(ctx, *x, 0, 89, false, false, "an angle in [0, 89] degrees");
  }
  const bool cone = c.params.cone_half_angle > 0;
  c.rays = cone ? 16 : 1;
  if (auto x = s.Get("rays")) {
    c.rays = PositiveInt(ctx, *x, 4096);
    if (cone && c.rays < 4) {
      Expected(ctx, *x, "at least 4 rays for a cone (the normal and at least 3 on the rim)");
    }
  }
  c.params.cone_rays = cone ? c.rays - 1 : 0;  // rays counts the central one too
  if (auto x = s.Get("max_edge_mm")) {
    c.max_edge = kMm * NumberIn(ctx, *x, 0, 1e6, false, false, "a length in mm of at least 0");
  }
  if (auto x = s.Get("suggestions")) {
    c.suggestions = static_cast<int>(Integer(ctx, *x, 0, 100, "an integer in [0, 100]"));
  }
  return c;
}

RenderSpec ReadRender(const Context& ctx, const Value& v) {
  const Section s(ctx, v, {"size", "view", "supersample", "camera", "hand", "grasp_view"});
  RenderSpec r;
  if (auto x = s.Get("size")) {
    const std::string expected = "a list of 2 integers [width, height] in pixels, each in [16, 8192]";
    if (!x->node.IsSequence() || x->node.size() != 2) Expected(ctx, *x, expected);
    r.width = static_cast<int>(Integer(ctx, Item(*x, 0), 16, 8192, "a width in pixels in [16, 8192]"));
    r.height = static_cast<int>(Integer(ctx, Item(*x, 1), 16, 8192, "a height in pixels in [16, 8192]"));
  }
  if (auto x = s.Get("view")) {
    r.view = Choice<sim::View>(ctx, *x,
                               {{"approach", sim::View::kApproach},
                                {"iso", sim::View::kIso},
                                {"front", sim::View::kFront},
                                {"side", sim::View::kSide},
                                {"top", sim::View::kTop}});
  }
  if (auto x = s.Get("supersample")) {
    r.supersample = static_cast<int>(Integer(ctx, *x, 1, 4, "an integer in [1, 4]"));
  }
  if (auto x = s.Get("hand"))
    r.hand_skin = Choice<bool>(ctx, *x, {{"skin", true}, {"links", false}});
  if (auto x = s.Get("grasp_view"))
    r.best_grasp_view = Choice<bool>(ctx, *x, {{"best", true}, {"fixed", false}});
  if (auto x = s.Get("camera")) {
    const Section c(ctx, *x, {"eye", "target", "up", "fov_deg"});
    sim::Camera cam;
    cam.fov_y_deg = 35;
    cam.eye = Point(ctx, c.Require("eye"));
    cam.target = Point(ctx, c.Require("target"));
    if ((cam.eye - cam.target).norm() < 1e-9) {
      Fail(ctx, c.KeyLine("target"), x->path + ": eye and target must differ");
    }
    if (auto u = c.Get("up")) {
      cam.up = Direction(ctx, *u);
      if (cam.up.cross((cam.target - cam.eye).normalized()).norm() < 1e-6) {
        Fail(ctx, u->line, u->path + ": up must not be parallel to the viewing direction");
      }
    }
    if (auto f = c.Get("fov_deg")) {
      cam.fov_y_deg = NumberIn(ctx, *f, 1, 179, false, false, "an angle in [1, 179] degrees");
    }
    r.camera = cam;
  }
  return r;
}

OutputSpec ReadOutput(const Context& ctx, const Value& v) {
  const Section s(ctx, v, {"dir", "top", "png", "csv", "rejected"});
  OutputSpec o;
  if (auto x = s.Get("dir")) {
    fs::path p(String(ctx, *x));
    if (p.is_relative()) p = ctx.base_dir / p;
    std::error_code ec;
    o.dir = fs::absolute(p, ec).lexically_normal().string();
  }
  if (auto x = s.Get("top")) o.top = PositiveInt(ctx, *x);
  if (auto x = s.Get("png")) o.png = Bool(ctx, *x);
  if (auto x = s.Get("csv")) o.csv = Bool(ctx, *x);
  if (auto x = s.Get("rejected")) o.rejected = Bool(ctx, *x);
  return o;
}

}  // namespace

double MetresPerUnit(LengthUnit unit) {
  switch (unit) {
    case LengthUnit::kMetre:
      return 1.0;
    case LengthUnit::kCentimetre:
      return 0.01;
    case LengthUnit::kMillimetre:
      return 0.001;
    case LengthUnit::kInch:
      return 0.0254;
  }
  return 1.0;
}

const char* UnitName(LengthUnit unit) {
  switch (unit) {
    case LengthUnit::kMetre:
      return "m";
    case LengthUnit::kCentimetre:
      return "cm";
    case LengthUnit::kMillimetre:
      return "mm";
    case LengthUnit::kInch:
      return "inch";
  }
  return "m";
}

Eigen::Vector3d TiltApproach(const Eigen::Vector3d& d_P, const Eigen::Vector2d& tilt) {
  return Eigen::AngleAxisd(tilt(1), Eigen::Vector3d::UnitY()) *
         (Eigen::AngleAxisd(tilt(0), Eigen::Vector3d::UnitX()) * d_P);
}

SceneSpec ParseScene(const std::string& yaml_text, const std::string& name_for_messages,
                     const std::string& base_dir) {
  Context ctx;
  ctx.file = name_for_messages;
  ctx.base_dir = base_dir.empty() ? fs::current_path() : fs::path(base_dir);

  const YAML::Node root = LoadYaml(ctx, yaml_text);
  if (root.IsNull() || !root.IsDefined()) {
    Fail(ctx, 0, "empty scene file (expected a mapping with at least a \"part\" section)");
  }
  const Value top{root, "", LineOf(root, 1)};
  if (!root.IsMap()) {
    Fail(ctx, top.line,
         "expected a mapping of sections (part, obstacles, hand, grip, approach, ...) (was " +
             Describe(root) + ")");
  }
  const Section s(ctx, top,
                  {"name", "description", "units", "part", "obstacles", "assembly_path", "hand",
                   "grip", "approach", "second_hand", "planner", "quality", "shake", "color",
                   "render", "output"});

  SceneSpec scene;
  scene.file = name_for_messages;
  scene.name = fs::path(name_for_messages).stem().string();
  if (auto x = s.Get("name")) scene.name = String(ctx, *x);
  if (auto x = s.Get("description")) String(ctx, *x);
  if (auto x = s.Get("units")) scene.units = Choice(ctx, *x, UnitChoices());
  ctx.metres_per_unit = MetresPerUnit(scene.units);

  scene.part = ReadPart(ctx, s.Require("part"));
  if (auto x = s.Get("obstacles")) scene.obstacles = ReadObstacles(ctx, *x);
  if (auto x = s.Get("assembly_path")) scene.assembly_path = ReadAssemblyPath(ctx, *x);
  if (auto x = s.Get("hand")) scene.hand = ReadHand(ctx, *x);
  if (auto x = s.Get("grip")) {
    scene.grip = ReadGrip(ctx, *x, !scene.hand.choice.file.empty());
    scene.grip_line = x->line;
  }
  if (auto x = s.Get("approach")) scene.approach = ReadApproach(ctx, *x);
  if (auto x = s.Get("second_hand"))
    scene.second_hand = ReadSecondHand(ctx, *x, scene.hand, scene.grip, scene.grip_line);
  // an absent section reads as an empty one: the same defaults either way
  scene.planner = ReadPlanner(ctx, s.Get("planner").value_or(Value{YAML::Node(YAML::NodeType::Map), "planner", 0}));
  scene.quality.mu = scene.part.friction.value_or(scene.quality.mu);
  if (auto x = s.Get("quality")) scene.quality = ReadQuality(ctx, *x, scene.part.friction);
  if (auto x = s.Get("shake")) scene.shake = ReadShake(ctx, *x);
  if (auto x = s.Get("color")) scene.color = ReadColor(ctx, *x);
  if (auto x = s.Get("render")) scene.render = ReadRender(ctx, *x);
  if (auto x = s.Get("output")) scene.output = ReadOutput(ctx, *x);
  return scene;
}

SceneSpec LoadScene(const std::string& path) {
  std::error_code ec;
  if (!fs::exists(path, ec)) Fail(path, 0, "scene file not found");
  if (fs::is_directory(path, ec)) {
    Fail(path, 0, "expected a scene file (was a directory)");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) Fail(path, 0, "cannot open the scene file for reading");
  std::ostringstream text;
  text << in.rdbuf();
  const fs::path dir = fs::absolute(fs::path(path), ec).parent_path();
  return ParseScene(text.str(), path, dir.string());
}

void RequireForPlanning(const SceneSpec& scene) {
  if (scene.grip.empty()) {
    Fail(scene.file, 0,
                     "missing required key \"grip\" for planning (one of " +
                         JoinQuoted(hand::GripNames()) + ")");
  }
  if (!scene.approach) {
    Fail(scene.file, 0,
                     "missing required section \"approach\" for planning (approach: {point: "
                     "[x, y, z]} on the part, or approach: {suggested: N})");
  }
}

}  // namespace graspsim::planner
