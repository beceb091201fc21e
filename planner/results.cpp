#include "planner/results.h"

#include "planner/scale_check.h"

#include <unistd.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <nlohmann/json.hpp>
#include <sstream>

#include "sim/error.h"

namespace graspsim::planner {
namespace {

using nlohmann::json;

json Vec3(const Eigen::Vector3d& v) { return json::array({v.x(), v.y(), v.z()}); }

// the reason without its details: "collides with obstacle wall at path pose 3" -> counted under
// "collides with obstacle"; "not force closure: rank 5 < 6" -> "not force closure"
std::string ReasonCategory(const std::string& reason) {
  for (const char* prefix : {"collides with obstacle", "not force closure", "no contact"})
    if (reason.rfind(prefix, 0) == 0) return prefix;
  const std::size_t colon = reason.find(':');
  return colon == std::string::npos ? reason : reason.substr(0, colon);
}

std::string Csv(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

std::string Num(double v) {
  std::ostringstream s;
  s << std::setprecision(17) << v;
  return s.str();
}

// The JSON document of a file; any nlohmann exception (a syntax error, and out_of_range for a
// number too large for a double, "1E400") becomes InputError naming the file.
json ParseDocument(const std::string& text, const std::string& name) {
  try {
    return json::parse(text);
  } catch (const json::exception& e) {
    throw InputError(name + ": not valid JSON (" + e.what() + ")");
  }
}

// JSON reading with messages that name the element
struct Reader {
  const std::string& file;
  [[noreturn]] void Fail(const std::string& where, const std::string& what,
                         const json& was) const {
    std::string shown = was.dump();
    if (shown.size() > 60) shown = shown.substr(0, 57) + "...";
    throw InputError(file + ": " + where + ": expected " + what + " (was " + shown + ")");
  }
  const json& Field(const json& obj, const std::string& where, const char* key) const {
    if (!obj.is_object()) Fail(where, "an object", obj);
    const auto it = obj.find(key);
    if (it == obj.end()) {
      throw InputError(file + ": " + where + ": missing key \"" + std::string(key) + "\"");
    }
    return *it;
  }
  double Number(const json& v, const std::string& where) const {
    if (!v.is_number()) Fail(where, "a number", v);
    const double d = v.get<double>();
    if (!std::isfinite(d)) Fail(where, "a finite number", v);
    return d;
  }
  Eigen::Vector3d Vector(const json& v, const std::string& where) const {
    if (!v.is_array() || v.size() != 3) Fail(where, "an array of 3 numbers", v);
    return {Number(v[0], where + "[0]"), Number(v[1], where + "[1]"), Number(v[2], where + "[2]")};
  }
  // pose.quaternion_wxyz (a pose object at `where`): a unit quaternion
  Eigen::Quaterniond Quaternion(const json& pose, const std::string& where) const {
    const std::string at = where + ".quaternion_wxyz";
    const json& q = Field(pose, where, "quaternion_wxyz");
    if (!q.is_array() || q.size() != 4) Fail(at, "an array of 4 numbers", q);
    const Eigen::Quaterniond quat(Number(q[0], at + "[0]"), Number(q[1], at + "[1]"),
                                  Number(q[2], at + "[2]"), Number(q[3], at + "[3]"));
    if (std::abs(quat.norm() - 1) > 1e-6) Fail(at, "a unit quaternion", q);
    return quat;
  }
  std::string String(const json& v, const std::string& where) const {
    if (!v.is_string()) Fail(where, "a string", v);
    return v.get<std::string>();
  }
};

json Optional(const std::optional<double>& v) { return v ? json(*v) : json(); }

json NaturalJson(const Naturalness& n) {
  return {{"score", n.score},         {"palm", Optional(n.palm)},   {"wrap", Optional(n.wrap)},
          {"opposition", n.opposition}, {"comfort", n.comfort},     {"closure", n.closure}};
}

json TaskJson(const TaskQuality& t) {
  return {{"gravity_load", Optional(t.gravity_load)},
          {"worst_pose", t.worst_pose},
          {"wrench_scale", Optional(t.wrench_scale)}};
}

json PoseJson(const Eigen::Vector3d& p, const Eigen::Quaterniond& q) {
  return {{"position", Vec3(p)}, {"quaternion_wxyz", {q.w(), q.x(), q.y(), q.z()}}};
}

json ContactsJson(const std::vector<Contact>& contacts) {
  json out = json::array();
  for (const Contact& c : contacts)
    out.push_back({{"link", c.link}, {"position", Vec3(c.p_W)}, {"normal", Vec3(c.n_W)}});
  return out;
}

// one hand of a two-hand grasp
json HandGraspJson(const HandGrasp& h) {
  return {{"id", h.id},
          {"sample_seed", h.sample_seed},
          {"grip", h.grip},
          {"roll_rad", h.roll},
          {"hand_pose", PoseJson(h.p_WH, h.q_WH)},
          {"joint_angles_rad", std::vector<double>(h.joints.data(), h.joints.data() + h.joints.size())},
          {"contacts", ContactsJson(h.contacts)},
          {"epsilon_alone", h.epsilon},
          {"approach_distance", h.approach_distance},
          {"palm_gap", h.palm_gap},
          {"natural", h.natural ? NaturalJson(*h.natural) : json()}};
}

json SummaryJson(const PlanSummary& summary) {
  json rej = json::object();
  for (const auto& [reason, n] : summary.rejections) rej[reason] = n;
  return {{"samples", summary.samples},
          {"force_closure", summary.force_closure},
          {"usable", summary.usable},
          {"rejections", rej},
          {"best_epsilon", summary.best_epsilon ? json(*summary.best_epsilon) : json()},
          {"best_volume", summary.best_volume ? json(*summary.best_volume) : json()},
          {"groups", summary.groups},
          {"diagnosis", summary.diagnosis.empty() ? json() : json(summary.diagnosis)}};
}

std::string CsvOptional(const std::optional<double>& v) { return v ? Num(*v) : std::string(); }

}  // namespace

Eigen::Isometry3d GraspResult::X_WH() const {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = q_WH.normalized().toRotationMatrix();
  X.translation() = p_WH;
  return X;
}

Eigen::Isometry3d HandGrasp::X_WH() const {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = q_WH.normalized().toRotationMatrix();
  X.translation() = p_WH;
  return X;
}

double RankValue(const GraspResult& g, RankBy rank_by) {
  switch (rank_by) {
    case RankBy::kVolume: return g.volume;
    case RankBy::kNatural: return g.natural ? g.natural->score : 0.0;
    case RankBy::kTask:
      if (!g.task) return 0.0;
      if (g.task->wrench_scale) return *g.task->wrench_scale;
      return g.task->gravity_load ? *g.task->gravity_load : 0.0;
    case RankBy::kEpsilon: break;
  }
  return g.epsilon;
}

RankBy ParseRankBy(const std::string& name) {
  for (RankBy r : {RankBy::kEpsilon, RankBy::kVolume, RankBy::kNatural, RankBy::kTask})
    if (ToString(r) == name) return r;
  throw InputError("rank_by: expected epsilon, volume, natural or task (was '" + name + "')");
}

std::string ToString(RankBy rank_by) {
  switch (rank_by) {
    case RankBy::kVolume: return "volume";
    case RankBy::kNatural: return "natural";
    case RankBy::kTask: return "task";
    case RankBy::kEpsilon: break;
  }
  return "epsilon";
}

void RankGrasps(std::vector<GraspResult>& grasps, RankBy rank_by) {
  std::sort(grasps.begin(), grasps.end(), [rank_by](const GraspResult& a, const GraspResult& b) {
    if (a.usable() != b.usable()) return a.usable();
    const double va = RankValue(a, rank_by), vb = RankValue(b, rank_by);
    if (va != vb) return va > vb;
    if (a.epsilon != b.epsilon) return a.epsilon > b.epsilon;
    return a.id < b.id;
  });
}

PlanSummary Summarize(const std::vector<GraspResult>& grasps) {
  PlanSummary s;
  s.samples = static_cast<int>(grasps.size());
  for (const GraspResult& g : grasps) {
    if (g.force_closure) ++s.force_closure;
    if (g.usable()) {
      ++s.usable;
      if (!s.best_epsilon || g.epsilon > *s.best_epsilon) s.best_epsilon = g.epsilon;
      if (g.volume_computed && (!s.best_volume || g.volume > *s.best_volume))
        s.best_volume = g.volume;
      s.groups = std::max(s.groups, g.group);
    } else {
      ++s.rejections[ReasonCategory(g.rejection)];
    }
  }
  return s;
}

void RejectionTally::Restore(const PlanSummary& earlier, const std::vector<GraspResult>& rejected) {
  std::lock_guard<std::mutex> lock(mutex_);
  counts_ = earlier.rejections;
  force_closure_ = earlier.force_closure - earlier.usable;
  kept_.clear();
  for (const GraspResult& g : rejected) kept_[ReasonCategory(g.rejection)].push_back(g);
  for (auto& [reason, list] : kept_)
    std::sort(list.begin(), list.end(), [](const auto& a, const auto& b) { return a.id < b.id; });
}

void RejectionTally::Add(GraspResult g) {
  const std::string reason = ReasonCategory(g.rejection);
  std::lock_guard<std::mutex> lock(mutex_);
  ++counts_[reason];
  if (g.force_closure) ++force_closure_;
  std::vector<GraspResult>& list = kept_[reason];
  // keep the lowest ids: insert in id order, drop the highest beyond the limit
  const auto at = std::lower_bound(list.begin(), list.end(), g.id,
                                   [](const GraspResult& a, int id) { return a.id < id; });
  if (examples_ >= 0 && at - list.begin() >= examples_) return;
  list.insert(at, std::move(g));
  if (examples_ >= 0 && static_cast<int>(list.size()) > examples_) list.pop_back();
}

std::vector<GraspResult> RejectionTally::examples() const {
  std::lock_guard<std::mutex> lock(mutex_);
  std::vector<GraspResult> out;
  for (const auto& [reason, list] : kept_) out.insert(out.end(), list.begin(), list.end());
  return out;
}

PlanSummary SummarizeKept(const std::vector<GraspResult>& grasps, const RejectionTally& tally,
                          int samples) {
  PlanSummary s = Summarize(grasps);
  s.samples = samples;
  s.rejections = tally.counts();
  s.force_closure = s.usable + tally.force_closure();
  return s;
}

std::string FormatSummary(const PlanSummary& s) {
  std::ostringstream out;
  const auto pct = [&](int n) {
    std::ostringstream p;
    p << std::fixed << std::setprecision(1) << (s.samples ? 100.0 * n / s.samples : 0.0) << "%";
    return p.str();
  };
  out << "samples:        " << s.samples << " in " << std::fixed << std::setprecision(2)
      << s.seconds << " s (" << std::setprecision(1) << s.grasps_per_second()
      << " grasps/s)\n";
  out << "force closure:  " << s.force_closure << " (" << pct(s.force_closure) << ")\n";
  out << "usable:         " << s.usable << " (" << pct(s.usable) << ")\n";
  out.unsetf(std::ios::floatfield);
  out << std::setprecision(6);
  if (s.best_epsilon) out << "best epsilon:   " << *s.best_epsilon << "\n";
  else out << "best epsilon:   none (no usable grasp)\n";
  if (s.best_volume) out << "best volume:    " << *s.best_volume << "\n";
  if (s.groups) out << "distinct:       " << s.groups << " groups of usable grasps\n";
  if (s.interrupted) out << "interrupted:    after " << s.samples << " samples\n";
  if (!s.rejections.empty()) {
    out << "rejected:\n";
    std::vector<std::pair<std::string, int>> r(s.rejections.begin(), s.rejections.end());
    std::stable_sort(r.begin(), r.end(),
                     [](const auto& a, const auto& b) { return a.second > b.second; });
    for (const auto& [reason, n] : r) out << "  " << std::setw(6) << n << "  " << reason << "\n";
  }
  if (!s.diagnosis.empty()) out << "stopped early:  " << s.diagnosis << "\n";
  if (const std::optional<std::string> hint = PlanHint(s)) out << *hint << "\n";
  return out.str();
}

std::string FormatTwoHandSummary(const TwoHandInfo& t) {
  std::ostringstream out;
  const auto hand = [&](const char* which, const PlanSummary& s, int candidates) {
    out << which << s.samples << " samples, " << s.force_closure << " in force closure alone, "
        << candidates << " candidates to pair\n";
  };
  hand("first hand:     ", t.first, t.first_candidates);
  hand("second hand:    ", t.second, t.second_candidates);
  out << "pairing:        " << t.pairing << " (the counts below are pairs)\n";
  return out.str();
}

std::string FormatBestOfGroups(const std::vector<GraspResult>& ranked, int n) {
  std::ostringstream out;
  int k = 0;
  for (const GraspResult& g : ranked) {
    if (k >= n) break;
    if (g.group != k + 1) continue;  // leaders come in group order
    if (k == 0) out << "best of the first groups:\n";
    ++k;
    out << "  #" << k << "  id " << g.id << "  group of " << g.group_size << "  eps "
        << std::setprecision(4) << g.epsilon;
    if (g.natural) out << "  natural " << std::setprecision(3) << g.natural->score;
    out << "  palm " << std::fixed << std::setprecision(1) << 1000 * g.palm_gap << " mm";
    out.unsetf(std::ios::floatfield);
    if (g.task && g.task->gravity_load) out << "  gravity load " << std::setprecision(3) << *g.task->gravity_load;
    if (g.task && g.task->wrench_scale) out << "  task scale " << std::setprecision(3) << *g.task->wrench_scale;
    out << "\n";
  }
  return out.str();
}

std::string FormatShakeSurfaceNote(const std::vector<GraspResult>& grasps) {
  constexpr double kOnSurface = 0.5e-3;  // issue 11's tolerance for a contact on the surface
  int shaken = 0, inside = 0;
  double deepest = 0;
  std::string shape;
  for (const GraspResult& g : grasps) {
    if (!g.shake) continue;
    ++shaken;
    if (g.shake->max_contact_offset_m <= kOnSurface) continue;
    ++inside;
    if (g.shake->max_contact_offset_m > deepest) {
      deepest = g.shake->max_contact_offset_m;
      shape = g.shake->collision_shape;
    }
  }
  if (inside == 0) return "";
  std::ostringstream out;
  out << inside << " of " << shaken << " shaken grasp" << (shaken == 1 ? "" : "s")
      << (inside == 1 ? " has" : " have") << " a contact up to " << std::fixed
      << std::setprecision(1) << 1000 * deepest << " mm inside the " << shape
      << " the shake collides with: " << (inside == 1 ? "its verdict is" : "their verdicts are")
      << " the " << shape << "'s"
      << (shape == "convex hull" ? "; shake: {collision: exact} shakes the part's own surface" : "");
  return out.str();
}

namespace {

json ShakeJson(const ShakeOutcome& k) {
  json j{{"passed", k.passed},
          {"verdict", k.verdict},
          {"failed_phase", k.failed_phase.empty() ? json() : json(k.failed_phase)},
          {"while_squeezing", k.while_squeezing},
          {"slip_m", k.slip_m},
          {"slip_angle_rad", k.slip_angle_rad},
          {"slip_direction_palm", Vec3(k.slip_direction_H)},
          {"time_to_fall_s", k.time_to_fall_s ? json(*k.time_to_fall_s) : json()},
          {"worst_time_s", k.worst_time_s},
          {"contacts_planned", k.contacts_planned},
          {"contacts_touching_at_end", k.contacts_touching_at_end},
          {"max_contact_offset_m", k.max_contact_offset_m},
          {"collision_shape", k.collision_shape},
          {"squeeze_n", k.squeeze_n},
          {"reflex_trials", k.reflex_trials},
          {"grip_needed_n", k.grip_needed_n},
          {"strength_limited_trials", k.strength_limited_trials}};
  // the strip (absent when none was drawn, as in files written before it existed)
  if (!k.strip.empty()) j["strip"] = k.strip;
  if (!k.strip_frames.empty()) {
    json frames = json::array();
    for (const ShakeMoment& m : k.strip_frames)
      frames.push_back({{"label", m.label},
                        {"t_s", m.t_s},
                        {"phase", m.phase},
                        {"slip_m", m.slip_m},
                        {"slip_angle_rad", m.slip_angle_rad},
                        {"part_motion", PoseJson(m.D_W.translation(),
                                                 Eigen::Quaterniond(m.D_W.linear()))}});
    j["strip_frames"] = std::move(frames);
  }
  return j;
}

// the file's head indented, each grasp compact on a line of its own: still one grasp per line to
// read or grep
std::string LayOut(json doc) {
  const std::string kPlace = "\x01grasps\x01";
  json list = std::move(doc["grasps"]);
  doc["grasps"] = kPlace;
  std::string text = doc.dump(2);
  std::string rows = "[";
  for (std::size_t i = 0; i < list.size(); ++i) {
    rows.append(i ? ",\n    " : "\n    ");
    rows.append(list[i].dump());
  }
  rows.append(list.empty() ? "]" : "\n  ]");
  const std::string quoted = json(kPlace).dump();
  text.replace(text.find(quoted), quoted.size(), rows);
  text.append("\n");
  return text;
}

// ---- the two versions of the file -------------------------------------------------------------
// GraspsJson builds each grasp as a version-1 record (named fields, contacts as objects); Compact
// turns a document of such records into version 2, Expand turns version 2 back into version-1
// records. So one reader reads both versions, and whatever is rewritten is written as version 2.

constexpr const char* kFormat1 = "graspsim grasps 1";
constexpr const char* kFormat2 = "graspsim grasps 2";
constexpr double kPerUnit = 1 / kRecordResolution;  // 1e7, exact
const std::vector<std::string> kContactColumns = {"link", "px", "py", "pz", "nx", "ny", "nz"};
const std::vector<std::string> kHandPoseColumns = {"px", "py", "pz", "qw", "qx", "qy", "qz"};
const std::vector<std::string> kNaturalColumns = {"score",      "palm",    "wrap",
                                                  "opposition", "comfort", "closure"};
// a grasp's fields that are the run's (the same in every grasp of a plan): written once, in the
// head's grasp_defaults, when every grasp has the same value
constexpr const char* kDefaultKeys[] = {"grip", "mu", "edges", "torque_scale", "torque_origin"};
// a grasp's fields that are left out when null
constexpr const char* kOmittedWhenNull[] = {"rejection", "volume", "natural", "task", "shake"};
constexpr const char* kLayoutNote =
    "one grasp a line; a key absent from a grasp takes its value from grasp_defaults, else null; "
    "contacts are rows of contact_columns (link: index into links), hand_pose a row of "
    "hand_pose_columns, natural a row of natural_columns; the numbers of contacts, hand_pose and "
    "joint_angles_rad are integers in units of record_unit (m, rad; unitless for normals)";

// 1 or 2 from "format" (1 for files written before it existed); InputError for another format
int FormatVersion(const Reader& r, const json& doc) {
  if (!doc.is_object()) r.Fail("document", "an object", doc);
  const auto it = doc.find("format");
  if (it == doc.end() || *it == kFormat1) return 1;
  if (*it == kFormat2) return 2;
  r.Fail("format", std::string("\"") + kFormat1 + "\" or \"" + kFormat2 + "\"", *it);
}

// x (m, rad, unitless) as an integer count of kRecordResolution; null when it has none
json Units(double x) {
  const double k = std::round(x * kPerUnit);
  if (!(std::abs(k) <= 9e15)) return json();  // NaN, infinite or beyond 2^53: the reader refuses it
  return static_cast<std::int64_t>(k);
}

double FromUnits(const Reader& r, const json& v, const std::string& where,
                 const std::string& what) {
  const bool in_range = (v.is_number_unsigned() && v.get<std::uint64_t>() <= 9000000000000000ULL) ||
                        (v.is_number_integer() && !v.is_number_unsigned() &&
                         std::llabs(v.get<std::int64_t>()) <= 9000000000000000LL);
  if (!in_range) r.Fail(where, "an integer (" + what + " in units of record_unit 1e-7)", v);
  return static_cast<double>(v.get<std::int64_t>()) / kPerUnit;
}

json UnitsOf(const Reader& r, const json& numbers, const std::string& where, std::size_t size) {
  if (!numbers.is_array() || (size && numbers.size() != size))
    r.Fail(where, size ? "an array of " + std::to_string(size) + " numbers" : "an array of numbers",
           numbers);
  json out = json::array();
  for (std::size_t k = 0; k < numbers.size(); ++k)
    out.push_back(Units(r.Number(numbers[k], where + "[" + std::to_string(k) + "]")));
  return out;
}

// one hand's pose, joints, contacts and naturalness of a version-1 record, in version 2
void CompactHand(const Reader& r, json& h, const std::string& at,
                 const std::vector<std::string>& links) {
  json& contacts = h["contacts"];
  if (!contacts.is_array()) r.Fail(at + ".contacts", "an array", contacts);
  for (std::size_t k = 0; k < contacts.size(); ++k) {
    const std::string ck = at + ".contacts[" + std::to_string(k) + "]";
    const json& c = contacts[k];
    const std::string link = r.String(r.Field(c, ck, "link"), ck + ".link");
    json row = UnitsOf(r, r.Field(c, ck, "position"), ck + ".position", 3);
    for (json& n : UnitsOf(r, r.Field(c, ck, "normal"), ck + ".normal", 3)) row.push_back(n);
    row.insert(row.begin(), std::lower_bound(links.begin(), links.end(), link) - links.begin());
    contacts[k] = std::move(row);
  }
  const json& pose = r.Field(h, at, "hand_pose");
  json row =
      UnitsOf(r, r.Field(pose, at + ".hand_pose", "position"), at + ".hand_pose.position", 3);
  for (json& q : UnitsOf(r, r.Field(pose, at + ".hand_pose", "quaternion_wxyz"),
                         at + ".hand_pose.quaternion_wxyz", 4))
    row.push_back(q);
  h["hand_pose"] = std::move(row);
  h["joint_angles_rad"] =
      UnitsOf(r, r.Field(h, at, "joint_angles_rad"), at + ".joint_angles_rad", 0);
  if (h.contains("natural") && h["natural"].is_object()) {
    json natural = json::array();
    for (const std::string& key : kNaturalColumns)
      natural.push_back(r.Field(h["natural"], at + ".natural", key.c_str()));
    h["natural"] = std::move(natural);
  }
  for (const char* key : kOmittedWhenNull)
    if (h.contains(key) && h[key].is_null()) h.erase(key);
}

// a document of version-1 records as version 2: contacts as rows, the run's values in the head
void Compact(const Reader& r, json& doc) {
  json& list = doc["grasps"];
  if (!list.is_array()) r.Fail("grasps", "an array", list);
  // the link names of every contact, sorted: the "links" table the rows index into
  std::vector<std::string> links;
  const auto collect = [&](const json& h, const std::string& at) {
    const json& contacts = r.Field(h, at, "contacts");
    if (!contacts.is_array()) r.Fail(at + ".contacts", "an array", contacts);
    for (std::size_t k = 0; k < contacts.size(); ++k) {
      const std::string ck = at + ".contacts[" + std::to_string(k) + "]";
      links.push_back(r.String(r.Field(contacts[k], ck, "link"), ck + ".link"));
    }
  };
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string at = "grasps[" + std::to_string(i) + "]";
    collect(list[i], at);
    if (list[i].contains("hands") && list[i]["hands"].is_array())
      for (std::size_t k = 0; k < list[i]["hands"].size(); ++k)
        collect(list[i]["hands"][k], at + ".hands[" + std::to_string(k) + "]");
  }
  std::sort(links.begin(), links.end());
  links.erase(std::unique(links.begin(), links.end()), links.end());
  json defaults = json::object();
  for (const char* key : kDefaultKeys) {
    if (list.empty() || !list[0].is_object() || !list[0].contains(key)) continue;
    const json& first = list[0].at(key);
    if (std::all_of(list.begin(), list.end(),
                    [&](const json& g) { return g.contains(key) && g.at(key) == first; }))
      defaults[key] = first;
  }
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string at = "grasps[" + std::to_string(i) + "]";
    json& g = list[i];
    CompactHand(r, g, at, links);
    g.erase("rank");  // the position in the list
    for (const auto& [key, value] : defaults.items()) g.erase(key);
    if (g.contains("hands") && g["hands"].is_array())
      for (std::size_t k = 0; k < g["hands"].size(); ++k)
        CompactHand(r, g["hands"][k], at + ".hands[" + std::to_string(k) + "]", links);
  }
  doc["format"] = kFormat2;
  doc["layout"] = kLayoutNote;
  doc["record_unit"] = kRecordResolution;
  doc["links"] = links;
  doc["contact_columns"] = kContactColumns;
  doc["hand_pose_columns"] = kHandPoseColumns;
  doc["natural_columns"] = kNaturalColumns;
  doc["grasp_defaults"] = std::move(defaults);
}

// the head's "name" as the array `expected` or InputError: the columns are fixed by version 2
void ExpectColumns(const Reader& r, const json& doc, const char* name,
                   const std::vector<std::string>& expected) {
  const json& v = r.Field(doc, "document", name);
  if (v != json(expected)) r.Fail(name, json(expected).dump(), v);
}

// one hand of a version-2 grasp as a version-1 record
void ExpandHand(const Reader& r, json& h, const std::string& at, const json& links) {
  r.Field(h, at, "contacts");
  json& list = h["contacts"];
  if (!list.is_array()) r.Fail(at + ".contacts", "an array of rows", list);
  for (std::size_t k = 0; k < list.size(); ++k) {
    const std::string ck = at + ".contacts[" + std::to_string(k) + "]";
    const json& row = list[k];
    if (!row.is_array() || row.size() != kContactColumns.size())
      r.Fail(ck, "a row of 7 numbers [link, px, py, pz, nx, ny, nz] (contact_columns)", row);
    const json& link = row[0];
    if (!link.is_number_integer() || link.get<std::int64_t>() < 0 ||
        link.get<std::int64_t>() >= static_cast<std::int64_t>(links.size()))
      r.Fail(ck + "[0]",
             "a link index from 0 to " + std::to_string(std::ssize(links) - 1) + " (into links)",
             link);
    std::array<double, 6> v;
    for (std::size_t c = 0; c < 6; ++c)
      v[c] =
          FromUnits(r, row[c + 1], ck + "[" + std::to_string(c + 1) + "]", kContactColumns[c + 1]);
    list[k] = {{"link", links[link.get<std::size_t>()]},
               {"position", {v[0], v[1], v[2]}},
               {"normal", {v[3], v[4], v[5]}}};
  }
  const json& pose = r.Field(h, at, "hand_pose");
  if (!pose.is_array() || pose.size() != kHandPoseColumns.size())
    r.Fail(at + ".hand_pose", "a row of 7 numbers [px, py, pz, qw, qx, qy, qz] (hand_pose_columns)",
           pose);
  std::array<double, 7> p;
  for (std::size_t c = 0; c < 7; ++c)
    p[c] = FromUnits(r, pose[c], at + ".hand_pose[" + std::to_string(c) + "]", kHandPoseColumns[c]);
  h["hand_pose"] = {{"position", {p[0], p[1], p[2]}},
                    {"quaternion_wxyz", {p[3], p[4], p[5], p[6]}}};
  r.Field(h, at, "joint_angles_rad");
  json& angles = h["joint_angles_rad"];
  if (!angles.is_array()) r.Fail(at + ".joint_angles_rad", "an array of numbers", angles);
  for (std::size_t k = 0; k < angles.size(); ++k)
    angles[k] =
        FromUnits(r, angles[k], at + ".joint_angles_rad[" + std::to_string(k) + "]", "angle");
  if (h.contains("natural") && !h["natural"].is_null()) {
    const json& row = h["natural"];
    if (!row.is_array() || row.size() != kNaturalColumns.size())
      r.Fail(at + ".natural", "a row of 6 numbers or nulls (natural_columns)", row);
    json natural = json::object();
    for (std::size_t c = 0; c < kNaturalColumns.size(); ++c) natural[kNaturalColumns[c]] = row[c];
    h["natural"] = std::move(natural);
  }
}

// a version-2 document with version-1 records: what the reader of version 1 reads
void Expand(const Reader& r, json& doc) {
  const json& links = r.Field(doc, "document", "links");
  if (!links.is_array() ||
      !std::all_of(links.begin(), links.end(), [](const json& l) { return l.is_string(); }))
    r.Fail("links", "an array of link names", links);
  ExpectColumns(r, doc, "contact_columns", kContactColumns);
  ExpectColumns(r, doc, "hand_pose_columns", kHandPoseColumns);
  ExpectColumns(r, doc, "natural_columns", kNaturalColumns);
  const json& unit = r.Field(doc, "document", "record_unit");
  if (unit != json(kRecordResolution)) r.Fail("record_unit", "1e-07", unit);
  const json& defaults = r.Field(doc, "document", "grasp_defaults");
  if (!defaults.is_object()) r.Fail("grasp_defaults", "an object", defaults);
  json& list = doc["grasps"];
  if (!list.is_array()) r.Fail("grasps", "an array", list);
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string at = "grasps[" + std::to_string(i) + "]";
    json& g = list[i];
    if (!g.is_object()) r.Fail(at, "an object", g);
    ExpandHand(r, g, at, links);
    for (const auto& [key, value] : defaults.items())
      if (!g.contains(key)) g[key] = value;
    for (const char* key : kOmittedWhenNull)
      if (!g.contains(key)) g[key] = nullptr;
    if (g.contains("hands") && g["hands"].is_array())
      for (std::size_t k = 0; k < g["hands"].size(); ++k) {
        const std::string hk = at + ".hands[" + std::to_string(k) + "]";
        if (!g["hands"][k].is_object()) r.Fail(hk, "an object", g["hands"][k]);
        ExpandHand(r, g["hands"][k], hk, links);
      }
  }
}

}  // namespace

std::string GraspsJson(const RunInfo& info, const PlanSummary& summary,
                       const std::vector<GraspResult>& grasps) {
  json doc;
  doc["format"] = kFormat1;  // Compact makes it version 2
  doc["scene"] = info.scene;
  doc["hand"] = info.hand;
  doc["dof_names"] = info.dof_names;
  const PlanSettings& st = info.settings;
  doc["settings"] = {{"seed", st.seed},
                     {"rank_by", ToString(st.rank_by)},
                     {"approach_mode",
                      st.approach_mode == ApproachMode::kSeatPalm ? "seat_palm" : "first_contact"},
                     {"group_distance", st.group_distance},
                     {"sample_near_good_rolls", st.sample_near_good_rolls},
                     {"diagnose_after", st.diagnose_after},
                     {"query_mode", st.query_mode == sim::QueryMode::kReference ? "reference" : "fast"},
                     {"contact_tolerance", st.contact_tolerance},
                     {"compute_volume", st.compute_volume},
                     {"step", st.step},
                     {"standoff", st.standoff},
                     {"rejected_examples", st.rejected_examples}};
  if (st.grasps) doc["settings"]["grasps"] = *st.grasps;
  if (st.time_s) doc["settings"]["time_s"] = *st.time_s;
  // how to re-score a grasp from this file alone (README "Grasp quality")
  doc["wrench_model"] = {
      {"friction_pyramid",
       "edge k of m: f_k = n + mu (cos(2 pi k/m) t1 + sin(2 pi k/m) t2), n the unit inward normal"},
      {"tangent_basis",
       "t1 = e_i - n_i n normalised, e_i the world axis with the smallest |n_i| (the first such "
       "axis on a tie, x before y before z); t2 = n x t1"},
      {"torque", "tau_k = (position - torque_origin) x f_k / torque_scale"},
      {"mu_zero", "mu = 0: one wrench per contact, the normal force"},
      {"epsilon",
       "min over the facets of the convex hull of all edge wrenches of the origin's distance "
       "inside the facet's hyperplane; force closure iff epsilon > 1e-10"},
      {"volume", "6D volume of that hull (null where not computed)"}};
  doc["approach"] = {{"point", Vec3(info.approach.p_W)},
                     {"normal", Vec3(info.approach.n_W)},
                     {"direction", Vec3(info.approach.d_W)}};
  const Eigen::Quaterniond q_WP(info.X_WP.linear());
  doc["part_pose"] = {{"position", Vec3(info.X_WP.translation())},
                      {"quaternion_wxyz", {q_WP.w(), q_WP.x(), q_WP.y(), q_WP.z()}}};
  doc["interrupted"] = summary.interrupted;
  doc["summary"] = SummaryJson(summary);
  if (info.two_hands) {
    const TwoHandInfo& t = *info.two_hands;
    doc["two_hands"] = {
        {"second_hand", t.second_hand},
        {"second_dof_names", t.second_dof_names},
        {"second_approach",
         {{"point", Vec3(t.second_approach.p_W)},
          {"normal", Vec3(t.second_approach.n_W)},
          {"direction", Vec3(t.second_approach.d_W)}}},
        {"pairing", t.pairing},
        {"first_alone", SummaryJson(t.first)},
        {"second_alone", SummaryJson(t.second)},
        {"first_candidates", t.first_candidates},
        {"second_candidates", t.second_candidates}};
  }
  json list = json::array();
  for (const GraspResult& g : grasps) {
    json j;
    j["id"] = g.id;
    j["sample_seed"] = g.sample_seed;
    j["grip"] = g.grip;
    j["roll_rad"] = g.roll;
    // the planner records the pose rounded (RoundForRecord) and the file keeps it as it is, so a
    // grasp read back (plan --resume) is written again with the same bytes
    j["hand_pose"] = PoseJson(g.p_WH, g.q_WH);
    j["joint_angles_rad"] = std::vector<double>(g.joints.data(), g.joints.data() + g.joints.size());
    // a two-hand grasp: contacts is the union (first hand's first), re-scorable as it is
    j["contacts"] = ContactsJson(g.contacts);
    if (g.pair) {
      j["hands"] = json::array({HandGraspJson(g.pair->first), HandGraspJson(g.pair->second)});
      j["hand_gap"] = g.pair->hand_gap;
    }
    j["mu"] = g.quality.mu;
    j["edges"] = g.quality.edges;
    j["torque_scale"] = g.quality.torque_scale;
    j["torque_origin"] = Vec3(g.quality.torque_origin);
    j["epsilon"] = g.epsilon;
    j["volume"] = g.volume_computed ? json(g.volume) : json();
    j["force_closure"] = g.force_closure;
    j["rejection"] = g.usable() ? json() : json(g.rejection);
    j["approach_distance"] = g.approach_distance;
    j["palm_gap"] = g.palm_gap;
    j["group"] = g.group;
    j["group_size"] = g.group_size;
    j["natural"] = g.natural ? NaturalJson(*g.natural) : json();
    j["task"] = g.task ? TaskJson(*g.task) : json();
    j["shake"] = g.shake ? ShakeJson(*g.shake) : json();
    list.push_back(std::move(j));
  }
  doc["grasps"] = std::move(list);
  Compact(Reader{"grasps.json"}, doc);
  return LayOut(std::move(doc));
}

std::string WithShakeOutcomes(const std::string& text, const std::string& path,
                              const std::vector<std::pair<int, ShakeOutcome>>& outcomes) {
  json doc = ParseDocument(text, path);
  const Reader r{path};
  const int version = FormatVersion(r, doc);
  json& list = doc["grasps"];
  if (!list.is_array()) throw InputError(path + ": grasps: expected an array of grasps");
  if (version == 2) Expand(r, doc);
  for (const auto& [i, outcome] : outcomes) {
    if (i < 0 || i >= static_cast<int>(list.size()))
      throw InputError(path + ": grasps[" + std::to_string(i) + "] does not exist");
    list[i]["shake"] = ShakeJson(outcome);
  }
  Compact(r, doc);  // a version-1 file is rewritten as version 2
  return LayOut(std::move(doc));
}

double RoundForRecord(double x) {
  // k / 1e7 is the double nearest to the decimal k * 1e-7: its shortest form has <= 7 decimals
  // + 0.0 turns -0 into 0: grasps.json writes both as the integer 0
  return std::round(x * kPerUnit) / kPerUnit + 0.0;
}

void RoundForRecord(GraspResult& g) {
  const auto round_all = [](auto&& v) {
    for (int i = 0; i < v.size(); ++i) v[i] = RoundForRecord(v[i]);
  };
  round_all(g.p_WH);
  round_all(g.q_WH.coeffs());
  round_all(g.joints);
  g.approach_distance = RoundForRecord(g.approach_distance);
  for (Contact& c : g.contacts) {
    round_all(c.p_W);
    round_all(c.n_W);
  }
}

std::string GraspsCsv(const std::vector<GraspResult>& grasps) {
  std::ostringstream out;
  out << "rank,id,usable,force_closure,epsilon,volume,contacts,rejection,roll_rad,"
         "px,py,pz,qw,qx,qy,qz,sample_seed,group,group_size,natural,palm,wrap,opposition,"
         "comfort,closure,palm_gap,gravity_load,wrench_scale";
  const bool two = std::any_of(grasps.begin(), grasps.end(),
                               [](const GraspResult& g) { return g.pair.has_value(); });
  // two-hand grasps: the px.. columns are the first hand's, these the hands' own
  if (two)
    out << ",hand1_id,hand1_contacts,hand2_id,hand2_contacts,hand2_roll_rad,hand2_px,hand2_py,"
           "hand2_pz,hand2_qw,hand2_qx,hand2_qy,hand2_qz,hand_gap";
  out << "\n";
  int rank = 0;
  for (const GraspResult& g : grasps) {
    const Eigen::Quaterniond q = g.q_WH.normalized();
    out << ++rank << "," << g.id << "," << (g.usable() ? 1 : 0) << "," << (g.force_closure ? 1 : 0)
        << "," << Num(g.epsilon) << "," << (g.volume_computed ? Num(g.volume) : "") << "," << g.contacts.size() << ","
        << Csv(g.rejection) << "," << Num(g.roll) << "," << Num(g.p_WH.x()) << ","
        << Num(g.p_WH.y()) << "," << Num(g.p_WH.z()) << "," << Num(q.w()) << "," << Num(q.x())
        << "," << Num(q.y()) << "," << Num(q.z()) << "," << g.sample_seed << "," << g.group
        << "," << g.group_size << ",";
    if (g.natural) {
      out << Num(g.natural->score) << "," << CsvOptional(g.natural->palm) << ","
          << CsvOptional(g.natural->wrap) << "," << Num(g.natural->opposition) << ","
          << Num(g.natural->comfort) << "," << Num(g.natural->closure);
    } else {
      out << ",,,,,";
    }
    out << "," << Num(g.palm_gap) << ",";
    if (g.task) out << CsvOptional(g.task->gravity_load) << "," << CsvOptional(g.task->wrench_scale);
    else out << ",";
    if (two && g.pair) {
      const HandGrasp& h1 = g.pair->first;
      const HandGrasp& h2 = g.pair->second;
      const Eigen::Quaterniond q2 = h2.q_WH.normalized();
      out << "," << h1.id << "," << h1.contacts.size() << "," << h2.id << "," << h2.contacts.size()
          << "," << Num(h2.roll) << "," << Num(h2.p_WH.x()) << "," << Num(h2.p_WH.y()) << ","
          << Num(h2.p_WH.z()) << "," << Num(q2.w()) << "," << Num(q2.x()) << "," << Num(q2.y())
          << "," << Num(q2.z()) << "," << Num(g.pair->hand_gap);
    } else if (two) {
      out << ",,,,,,,,,,,,,";
    }
    out << "\n";
  }
  return out.str();
}

namespace {

// a hand's sample, pose, joints and contacts as GraspsJson writes them (a grasp or one of its
// "hands")
struct HandState {
  int id = 0;
  std::uint64_t sample_seed = 0;
  std::string grip;
  double roll = 0;
  Eigen::Vector3d p_WH;
  Eigen::Quaterniond q_WH;
  Eigen::VectorXd joints;
  std::vector<Contact> contacts;
};

// a shake object's strip_frames (at w + "strip_frames")
std::vector<ShakeMoment> ReadShakeMoments(const Reader& r, const json& list, const std::string& w) {
  const std::string at = w + "strip_frames";
  if (!list.is_array()) r.Fail(at, "an array of frames", list);
  std::vector<ShakeMoment> out;
  for (std::size_t k = 0; k < list.size(); ++k) {
    const std::string f = at + "[" + std::to_string(k) + "]";
    const json& j = list[k];
    ShakeMoment m;
    m.label = r.String(r.Field(j, f, "label"), f + ".label");
    m.t_s = r.Number(r.Field(j, f, "t_s"), f + ".t_s");
    m.phase = r.String(r.Field(j, f, "phase"), f + ".phase");
    m.slip_m = r.Number(r.Field(j, f, "slip_m"), f + ".slip_m");
    m.slip_angle_rad = r.Number(r.Field(j, f, "slip_angle_rad"), f + ".slip_angle_rad");
    const json& pose = r.Field(j, f, "part_motion");
    m.D_W.translation() =
        r.Vector(r.Field(pose, f + ".part_motion", "position"), f + ".part_motion.position");
    m.D_W.linear() =
        r.Quaternion(pose, f + ".part_motion").normalized().toRotationMatrix();
    out.push_back(std::move(m));
  }
  return out;
}

HandState ReadHandState(const Reader& r, const json& j, const std::string& at) {
  HandState h;
  const json& id = r.Field(j, at, "id");
  if (!id.is_number_integer()) r.Fail(at + ".id", "an integer", id);
  h.id = id.get<int>();
  const json& seed = r.Field(j, at, "sample_seed");
  if (!seed.is_number_unsigned()) r.Fail(at + ".sample_seed", "an unsigned integer", seed);
  h.sample_seed = seed.get<std::uint64_t>();
  h.grip = r.String(r.Field(j, at, "grip"), at + ".grip");
  h.roll = r.Number(r.Field(j, at, "roll_rad"), at + ".roll_rad");
    const json& pose = r.Field(j, at, "hand_pose");
    h.p_WH = r.Vector(r.Field(pose, at + ".hand_pose", "position"), at + ".hand_pose.position");
    h.q_WH = r.Quaternion(pose, at + ".hand_pose");
    const json& joints = r.Field(j, at, "joint_angles_rad");
    if (!joints.is_array()) r.Fail(at + ".joint_angles_rad", "an array of numbers", joints);
    h.joints.resize(static_cast<Eigen::Index>(joints.size()));
    for (std::size_t k = 0; k < joints.size(); ++k)
      h.joints[static_cast<Eigen::Index>(k)] =
          r.Number(joints[k], at + ".joint_angles_rad[" + std::to_string(k) + "]");
    const json& contacts = r.Field(j, at, "contacts");
    if (!contacts.is_array()) r.Fail(at + ".contacts", "an array", contacts);
    for (std::size_t k = 0; k < contacts.size(); ++k) {
      const std::string ck = at + ".contacts[" + std::to_string(k) + "]";
      Contact c;
      c.link = r.String(r.Field(contacts[k], ck, "link"), ck + ".link");
      c.p_W = r.Vector(r.Field(contacts[k], ck, "position"), ck + ".position");
      c.n_W = r.Vector(r.Field(contacts[k], ck, "normal"), ck + ".normal");
      if (std::abs(c.n_W.norm() - 1) > 1e-6) r.Fail(ck + ".normal", "a unit vector", contacts[k]["normal"]);
      h.contacts.push_back(std::move(c));
    }
  return h;
}

}  // namespace

std::vector<GraspResult> ParseGraspsJson(const std::string& json_text,
                                         const std::string& name_for_messages) {
  json doc = ParseDocument(json_text, name_for_messages);
  const Reader r{name_for_messages};
  if (FormatVersion(r, doc) == 2) Expand(r, doc);
  const json& list = r.Field(doc, "document", "grasps");
  if (!list.is_array()) r.Fail("grasps", "an array", list);
  std::vector<GraspResult> out;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string at = "grasps[" + std::to_string(i) + "]";
    const json& j = list[i];
    GraspResult g;
    HandState state = ReadHandState(r, j, at);
    g.id = state.id;
    g.sample_seed = state.sample_seed;
    g.grip = std::move(state.grip);
    g.roll = state.roll;
    g.p_WH = state.p_WH;
    g.q_WH = state.q_WH;
    g.joints = std::move(state.joints);
    g.contacts = std::move(state.contacts);
    g.quality.mu = r.Number(r.Field(j, at, "mu"), at + ".mu");
    const json& edges = r.Field(j, at, "edges");
    if (!edges.is_number_integer()) r.Fail(at + ".edges", "an integer", edges);
    g.quality.edges = edges.get<int>();
    g.quality.torque_scale = r.Number(r.Field(j, at, "torque_scale"), at + ".torque_scale");
    g.quality.torque_origin = r.Vector(r.Field(j, at, "torque_origin"), at + ".torque_origin");
    g.epsilon = r.Number(r.Field(j, at, "epsilon"), at + ".epsilon");
    const json& volume = r.Field(j, at, "volume");
    g.volume_computed = !volume.is_null();
    if (g.volume_computed) g.volume = r.Number(volume, at + ".volume");
    const json& fc = r.Field(j, at, "force_closure");
    if (!fc.is_boolean()) r.Fail(at + ".force_closure", "true or false", fc);
    g.force_closure = fc.get<bool>();
    const json& rejection = r.Field(j, at, "rejection");
    if (!rejection.is_null()) g.rejection = r.String(rejection, at + ".rejection");
    if (j.contains("approach_distance"))
      g.approach_distance = r.Number(j["approach_distance"], at + ".approach_distance");
    if (j.contains("palm_gap")) g.palm_gap = r.Number(j["palm_gap"], at + ".palm_gap");
    if (j.contains("group")) {
      const json& group = j["group"];
      const json& size = r.Field(j, at, "group_size");
      if (!group.is_number_integer() || group.get<int>() < 0) r.Fail(at + ".group", "an integer >= 0", group);
      if (!size.is_number_integer() || size.get<int>() < 0) r.Fail(at + ".group_size", "an integer >= 0", size);
      g.group = group.get<int>();
      g.group_size = size.get<int>();
    }
    const auto optional_number = [&](const json& obj, const std::string& where,
                                     const char* key) -> std::optional<double> {
      const json& v = r.Field(obj, where, key);
      if (v.is_null()) return std::nullopt;
      return r.Number(v, where + "." + key);
    };
    if (j.contains("natural") && !j["natural"].is_null()) {
      const json& nj = j["natural"];
      const std::string nat = at + ".natural";
      Naturalness n;
      n.score = r.Number(r.Field(nj, nat, "score"), nat + ".score");
      n.palm = optional_number(nj, nat, "palm");
      n.wrap = optional_number(nj, nat, "wrap");
      n.opposition = r.Number(r.Field(nj, nat, "opposition"), nat + ".opposition");
      n.comfort = r.Number(r.Field(nj, nat, "comfort"), nat + ".comfort");
      n.closure = r.Number(r.Field(nj, nat, "closure"), nat + ".closure");
      g.natural = n;
    }
    if (j.contains("task") && !j["task"].is_null()) {
      const json& tj = j["task"];
      const std::string task = at + ".task";
      TaskQuality t;
      t.gravity_load = optional_number(tj, task, "gravity_load");
      t.wrench_scale = optional_number(tj, task, "wrench_scale");
      const json& worst = r.Field(tj, task, "worst_pose");
      if (!worst.is_number_integer()) r.Fail(task + ".worst_pose", "an integer", worst);
      t.worst_pose = worst.get<int>();
      g.task = t;
    }
    if (j.contains("hands")) {
      const json& hands = j["hands"];
      if (!hands.is_array() || hands.size() != 2)
        r.Fail(at + ".hands", "an array of the 2 hands of a two-hand grasp", hands);
      HandPair pair;
      for (std::size_t k = 0; k < 2; ++k) {
        const std::string hk = at + ".hands[" + std::to_string(k) + "]";
        const json& hj = hands[k];
        HandGrasp& h = k == 0 ? pair.first : pair.second;
        HandState hs = ReadHandState(r, hj, hk);
        h.p_WH = hs.p_WH;
        h.q_WH = hs.q_WH;
        h.joints = std::move(hs.joints);
        h.contacts = std::move(hs.contacts);
        h.id = hs.id;
        h.sample_seed = hs.sample_seed;
        h.grip = std::move(hs.grip);
        h.roll = hs.roll;
        if (hj.contains("epsilon_alone")) h.epsilon = r.Number(hj["epsilon_alone"], hk + ".epsilon_alone");
        if (hj.contains("approach_distance"))
          h.approach_distance = r.Number(hj["approach_distance"], hk + ".approach_distance");
        if (hj.contains("palm_gap")) h.palm_gap = r.Number(hj["palm_gap"], hk + ".palm_gap");
      }
      if (pair.first.contacts.size() + pair.second.contacts.size() != g.contacts.size())
        r.Fail(at + ".hands", "the hands' contacts to add up to the grasp's " +
                   std::to_string(g.contacts.size()) + " contacts", hands);
      if (j.contains("hand_gap")) pair.hand_gap = r.Number(j["hand_gap"], at + ".hand_gap");
      g.pair = std::move(pair);
    }
    if (j.contains("shake") && !j["shake"].is_null()) {
      const json& sh = j["shake"];
      ShakeOutcome s;
      const json& passed = r.Field(sh, at + ".shake", "passed");
      if (!passed.is_boolean()) r.Fail(at + ".shake.passed", "true or false", passed);
      s.passed = passed.get<bool>();
      s.slip_m = r.Number(r.Field(sh, at + ".shake", "slip_m"), at + ".shake.slip_m");
      s.slip_angle_rad =
          r.Number(r.Field(sh, at + ".shake", "slip_angle_rad"), at + ".shake.slip_angle_rad");
      if (sh.contains("time_to_fall_s") && !sh["time_to_fall_s"].is_null())
        s.time_to_fall_s = r.Number(sh["time_to_fall_s"], at + ".shake.time_to_fall_s");
      // the reason fields (absent in files written before they existed)
      const std::string w = at + ".shake.";
      if (sh.contains("verdict")) s.verdict = r.String(sh["verdict"], w + "verdict");
      if (sh.contains("failed_phase") && !sh["failed_phase"].is_null())
        s.failed_phase = r.String(sh["failed_phase"], w + "failed_phase");
      if (sh.contains("while_squeezing")) {
        if (!sh["while_squeezing"].is_boolean())
          r.Fail(w + "while_squeezing", "true or false", sh["while_squeezing"]);
        s.while_squeezing = sh["while_squeezing"].get<bool>();
      }
      if (sh.contains("slip_direction_palm"))
        s.slip_direction_H = r.Vector(sh["slip_direction_palm"], w + "slip_direction_palm");
      if (sh.contains("worst_time_s")) s.worst_time_s = r.Number(sh["worst_time_s"], w + "worst_time_s");
      const auto count = [&](const char* key) {
        const double v = r.Number(sh[key], w + key);
        if (v < 0 || v != std::floor(v) || v > 1e6) r.Fail(w + key, "a count >= 0", sh[key]);
        return static_cast<int>(v);
      };
      if (sh.contains("contacts_planned")) s.contacts_planned = count("contacts_planned");
      if (sh.contains("contacts_touching_at_end"))
        s.contacts_touching_at_end = count("contacts_touching_at_end");
      if (sh.contains("max_contact_offset_m"))
        s.max_contact_offset_m = r.Number(sh["max_contact_offset_m"], w + "max_contact_offset_m");
      if (sh.contains("collision_shape"))
        s.collision_shape = r.String(sh["collision_shape"], w + "collision_shape");
      if (sh.contains("squeeze_n")) s.squeeze_n = r.Number(sh["squeeze_n"], w + "squeeze_n");
      if (sh.contains("reflex_trials")) s.reflex_trials = count("reflex_trials");
      if (sh.contains("grip_needed_n"))
        s.grip_needed_n = r.Number(sh["grip_needed_n"], w + "grip_needed_n");
      if (sh.contains("strength_limited_trials"))
        s.strength_limited_trials = count("strength_limited_trials");
      if (sh.contains("strip")) s.strip = r.String(sh["strip"], w + "strip");
      if (sh.contains("strip_frames")) s.strip_frames = ReadShakeMoments(r, sh["strip_frames"], w);
      g.shake = s;
    }
    out.push_back(std::move(g));
  }
  return out;
}

namespace {

int Integer(const Reader& r, const json& v, const std::string& where) {
  if (!v.is_number_integer()) r.Fail(where, "an integer", v);
  return v.get<int>();
}

bool Boolean(const Reader& r, const json& v, const std::string& where) {
  if (!v.is_boolean()) r.Fail(where, "true or false", v);
  return v.get<bool>();
}

// the "settings" object GraspsJson writes, over the defaults in `s`
void ReadSettings(const Reader& r, const json& j, PlanSettings& s) {
  if (!j.is_object()) r.Fail("settings", "an object", j);
  if (j.contains("seed")) {
    if (!j["seed"].is_number_unsigned()) r.Fail("settings.seed", "an unsigned integer", j["seed"]);
    s.seed = j["seed"].get<std::uint64_t>();
  }
  if (j.contains("grasps")) s.grasps = Integer(r, j["grasps"], "settings.grasps");
  if (j.contains("time_s")) s.time_s = r.Number(j["time_s"], "settings.time_s");
  if (j.contains("rank_by")) {
    const std::string v = r.String(j["rank_by"], "settings.rank_by");
    try {
      s.rank_by = ParseRankBy(v);
    } catch (const InputError&) {
      r.Fail("settings.rank_by", "epsilon, volume, natural or task", j["rank_by"]);
    }
  }
  if (j.contains("approach_mode")) {
    const std::string v = r.String(j["approach_mode"], "settings.approach_mode");
    if (v != "seat_palm" && v != "first_contact")
      r.Fail("settings.approach_mode", "seat_palm or first_contact", j["approach_mode"]);
    s.approach_mode = v == "seat_palm" ? ApproachMode::kSeatPalm : ApproachMode::kFirstContact;
  }
  if (j.contains("group_distance"))
    s.group_distance = r.Number(j["group_distance"], "settings.group_distance");
  if (j.contains("sample_near_good_rolls"))
    s.sample_near_good_rolls = Boolean(r, j["sample_near_good_rolls"], "settings.sample_near_good_rolls");
  if (j.contains("diagnose_after"))
    s.diagnose_after = Integer(r, j["diagnose_after"], "settings.diagnose_after");
  if (j.contains("query_mode")) {
    const std::string v = r.String(j["query_mode"], "settings.query_mode");
    if (v != "fast" && v != "reference") r.Fail("settings.query_mode", "fast or reference", j["query_mode"]);
    s.query_mode = v == "reference" ? sim::QueryMode::kReference : sim::QueryMode::kFast;
  }
  if (j.contains("compute_volume"))
    s.compute_volume = Boolean(r, j["compute_volume"], "settings.compute_volume");
  if (j.contains("contact_tolerance"))
    s.contact_tolerance = r.Number(j["contact_tolerance"], "settings.contact_tolerance");
  if (j.contains("step")) s.step = r.Number(j["step"], "settings.step");
  if (j.contains("standoff")) s.standoff = r.Number(j["standoff"], "settings.standoff");
  if (j.contains("rejected_examples"))
    s.rejected_examples = Integer(r, j["rejected_examples"], "settings.rejected_examples");
}

// the "summary" object GraspsJson writes
void ReadSummary(const Reader& r, const json& j, PlanSummary& s) {
  if (!j.is_object()) r.Fail("summary", "an object", j);
  s.samples = Integer(r, r.Field(j, "summary", "samples"), "summary.samples");
  s.force_closure = Integer(r, r.Field(j, "summary", "force_closure"), "summary.force_closure");
  s.usable = Integer(r, r.Field(j, "summary", "usable"), "summary.usable");
  const json& rej = r.Field(j, "summary", "rejections");
  if (!rej.is_object()) r.Fail("summary.rejections", "an object", rej);
  for (const auto& [reason, n] : rej.items())
    s.rejections[reason] = Integer(r, n, "summary.rejections." + reason);
  for (const char* key : {"best_epsilon", "best_volume"}) {
    if (!j.contains(key) || j[key].is_null()) continue;
    const double v = r.Number(j[key], std::string("summary.") + key);
    (std::string(key) == "best_epsilon" ? s.best_epsilon : s.best_volume) = v;
  }
}

}  // namespace

PlanFileInfo ParsePlanFileInfo(const std::string& json_text, const std::string& name_for_messages) {
  const json doc = ParseDocument(json_text, name_for_messages);
  const Reader r{name_for_messages};
  FormatVersion(r, doc);  // the head is the same in both versions
  PlanFileInfo info;
  if (doc.contains("scene") && !doc["scene"].is_null()) info.scene = r.String(doc["scene"], "scene");
  if (doc.contains("part_pose")) {
    const json& pose = doc["part_pose"];
    info.X_WP.translation() = r.Vector(r.Field(pose, "part_pose", "position"), "part_pose.position");
    info.X_WP.linear() = r.Quaternion(pose, "part_pose").normalized().toRotationMatrix();
  }
  if (doc.contains("settings")) ReadSettings(r, doc["settings"], info.settings);
  if (doc.contains("summary")) ReadSummary(r, doc["summary"], info.summary);
  if (doc.contains("interrupted")) {
    if (!doc["interrupted"].is_boolean()) r.Fail("interrupted", "true or false", doc["interrupted"]);
    info.summary.interrupted = doc["interrupted"].get<bool>();
  }
  if (doc.contains("approach"))
    info.approach_point_W =
        r.Vector(r.Field(doc["approach"], "approach", "point"), "approach.point");
  return info;
}

QualityInput ParseQualityInput(const std::string& json_text, const std::string& name_for_messages) {
  const json root = ParseDocument(json_text, name_for_messages);
  const Reader r{name_for_messages};
  if (!root.is_object()) r.Fail("document", "a JSON object with \"contacts\"", root);
  QualityInput input;
  const json& contacts = r.Field(root, "grasp", "contacts");
  if (!contacts.is_array()) r.Fail("contacts", "an array", contacts);
  for (std::size_t i = 0; i < contacts.size(); ++i) {
    const std::string at = "contacts[" + std::to_string(i) + "]";
    Contact c;
    c.p_W = r.Vector(r.Field(contacts[i], at, "position"), at + ".position");
    c.n_W = r.Vector(r.Field(contacts[i], at, "normal"), at + ".normal");
    if (!(c.n_W.norm() > 1e-12)) r.Fail(at + ".normal", "a non-zero vector", contacts[i]["normal"]);
    if (auto link = contacts[i].find("link"); link != contacts[i].end() && link->is_string())
      c.link = link->get<std::string>();
    input.contacts.push_back(std::move(c));
  }
  QualityParams& p = input.params;
  p.mu = r.Number(r.Field(root, "grasp", "mu"), "mu");
  if (p.mu < 0.0) r.Fail("mu", "a number >= 0", root["mu"]);
  const json& edges = r.Field(root, "grasp", "edges");
  if (!edges.is_number_integer() || edges.get<long long>() < 3 || edges.get<long long>() > 4096)
    r.Fail("edges", "an integer from 3 to 4096", edges);
  p.edges = static_cast<int>(edges.get<long long>());
  p.torque_origin = r.Vector(r.Field(root, "grasp", "torque_origin"), "torque_origin");
  p.torque_scale = r.Number(r.Field(root, "grasp", "torque_scale"), "torque_scale");
  if (p.torque_scale <= 0.0) r.Fail("torque_scale", "a number > 0", root["torque_scale"]);
  return input;
}

}  // namespace graspsim::planner
