#include "planner/results.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "planner/quality/quality.h"
#include "sim/error.h"

namespace graspsim::planner {
namespace {

using Eigen::Vector3d;

// Six contacts on the faces of a 5 cm cube about the origin, pressing inward: force closure
// with friction.
std::vector<Contact> CubeContacts() {
  std::vector<Contact> out;
  const char* links[] = {"thumb_distal", "index_distal", "middle_distal",
                         "ring_distal",  "palm",         "little_distal"};
  for (int k = 0; k < 6; ++k) {
    Contact c;
    const Vector3d n = (k % 2 ? 1.0 : -1.0) * Vector3d::Unit(k / 2);
    c.p_W = -0.025 * n + Vector3d(0.003 * k, -0.002 * k, 0.001 * k).cwiseProduct(
                              Vector3d::Ones() - n.cwiseAbs());
    c.n_W = n;
    c.link = links[k];
    out.push_back(c);
  }
  return out;
}

GraspResult SomeGrasp(int id) {
  GraspResult g;
  g.id = id;
  g.sample_seed = 0xfedcba9876543210ULL + static_cast<std::uint64_t>(id);
  g.grip = "Spherical Grip";
  g.roll = 1.0 / 3.0 + id;
  g.p_WH = Vector3d(0.1, -0.2 / 3.0, 0.7);
  g.q_WH = Eigen::Quaterniond(Eigen::AngleAxisd(0.4, Vector3d(1, 2, 2).normalized()));
  g.joints = Eigen::VectorXd::LinSpaced(5, 0.1, 1.0 / 7.0);
  g.contacts = CubeContacts();
  g.quality.mu = 0.45;
  g.quality.edges = 7;
  g.quality.torque_origin = Vector3d(0.001, 0.002, -0.003);
  g.quality.torque_scale = 0.043;
  g.quality.need_volume = true;
  g.approach_distance = 0.0123;
  RoundForRecord(g);  // as the planner records a sample, before it is scored
  const GraspQuality q = EvaluateGrasp(g.contacts, g.quality);
  g.epsilon = q.epsilon;
  g.volume = q.volume;
  g.volume_computed = true;
  g.force_closure = q.force_closure;
  return g;
}

RunInfo SomeRun() {
  RunInfo info;
  info.scene = "scenes/cube.yaml";
  info.hand = "human";
  info.dof_names = {"a", "b", "c", "d", "e"};
  info.approach = {Vector3d(0, 0, 0.025), Vector3d::UnitZ(), -Vector3d::UnitZ()};
  return info;
}

// every field of grasp a read back as b (the quaternion up to its sign)
void ExpectSameGrasp(const GraspResult& a, const GraspResult& b) {
  EXPECT_EQ(a.id, b.id);
  EXPECT_EQ(a.sample_seed, b.sample_seed);
  EXPECT_EQ(a.grip, b.grip);
  EXPECT_EQ(a.roll, b.roll);
  EXPECT_EQ(a.p_WH, b.p_WH);
  EXPECT_TRUE(a.q_WH.coeffs().isApprox(b.q_WH.coeffs(), 1e-15) ||
              a.q_WH.coeffs().isApprox(-b.q_WH.coeffs(), 1e-15));
  EXPECT_EQ(a.joints, b.joints);
  ASSERT_EQ(a.contacts.size(), b.contacts.size());
  for (std::size_t k = 0; k < a.contacts.size(); ++k) {
    EXPECT_EQ(a.contacts[k].p_W, b.contacts[k].p_W);
    EXPECT_EQ(a.contacts[k].n_W, b.contacts[k].n_W);
    EXPECT_EQ(a.contacts[k].link, b.contacts[k].link);
  }
  EXPECT_EQ(a.quality.mu, b.quality.mu);
  EXPECT_EQ(a.quality.edges, b.quality.edges);
  EXPECT_EQ(a.quality.torque_scale, b.quality.torque_scale);
  EXPECT_EQ(a.quality.torque_origin, b.quality.torque_origin);
  EXPECT_EQ(a.epsilon, b.epsilon);
  EXPECT_EQ(a.volume, b.volume);
  EXPECT_EQ(a.volume_computed, b.volume_computed);
  EXPECT_EQ(a.force_closure, b.force_closure);
  EXPECT_EQ(a.rejection, b.rejection);
  EXPECT_EQ(a.approach_distance, b.approach_distance);
  EXPECT_EQ(a.shake.has_value(), b.shake.has_value());
  EXPECT_EQ(a.group, b.group);
  EXPECT_EQ(a.group_size, b.group_size);
  EXPECT_EQ(a.palm_gap, b.palm_gap);
  ASSERT_EQ(a.natural.has_value(), b.natural.has_value());
  if (a.natural) {
    EXPECT_EQ(a.natural->score, b.natural->score);
    EXPECT_EQ(a.natural->palm, b.natural->palm);
    EXPECT_EQ(a.natural->wrap, b.natural->wrap);
    EXPECT_EQ(a.natural->opposition, b.natural->opposition);
    EXPECT_EQ(a.natural->comfort, b.natural->comfort);
    EXPECT_EQ(a.natural->closure, b.natural->closure);
  }
  ASSERT_EQ(a.task.has_value(), b.task.has_value());
  if (a.task) {
    EXPECT_EQ(a.task->gravity_load, b.task->gravity_load);
    EXPECT_EQ(a.task->worst_pose, b.task->worst_pose);
    EXPECT_EQ(a.task->wrench_scale, b.task->wrench_scale);
  }
}

TEST(GraspsJson, RoundTripsEveryFieldExactly) {
  std::vector<GraspResult> grasps = {SomeGrasp(0), SomeGrasp(1)};
  grasps[1].rejection = "collides with obstacle wall at path pose 7";
  ShakeOutcome held;
  held.passed = true;
  held.slip_m = 0.002;
  held.slip_angle_rad = 0.01;
  grasps[1].shake = held;
  ShakeOutcome fell;
  fell.slip_m = 0.011;
  fell.slip_angle_rad = 0.05;
  fell.time_to_fall_s = 1.31;
  fell.verdict = "slipped under gravity along palm -y at 1.310 s";
  fell.failed_phase = "-y";
  fell.slip_direction_H = Eigen::Vector3d(0, -1, 0);
  fell.contacts_planned = 4;
  fell.contacts_touching_at_end = 2;
  fell.max_contact_offset_m = 2e-5;
  fell.collision_shape = "exact mesh";
  fell.squeeze_n = 8.25;
  fell.reflex_trials = 3;
  fell.grip_needed_n = 12.5;
  fell.strength_limited_trials = 2;
  fell.worst_time_s = 1.31;
  fell.strip = "shake_01_id0.png";
  ShakeMoment fall;
  fall.label = "fell";
  fall.t_s = 1.31;
  fall.phase = "-y";
  fall.D_W = Eigen::Translation3d(0, -0.011, 0) * Eigen::AngleAxisd(0.05, Eigen::Vector3d::UnitX());
  fall.slip_m = 0.011;
  fall.slip_angle_rad = 0.05;
  fell.strip_frames = {ShakeMoment{"start", 1.1, "-y", Eigen::Isometry3d::Identity(), 0, 0}, fall};
  grasps[0].shake = fell;
  grasps[1].volume_computed = false;
  grasps[0].group = 3;
  grasps[0].group_size = 17;
  grasps[0].palm_gap = 0.0015;
  grasps[0].natural = Naturalness{0.7, 0.9, std::nullopt, 0.6, 1.0 / 3.0, 0.8};
  grasps[0].task = TaskQuality{0.25, 4, std::nullopt};
  grasps[1].task = TaskQuality{std::nullopt, -1, 0.125};
  const std::string text = GraspsJson(SomeRun(), Summarize(grasps), grasps);
  const std::vector<GraspResult> back = ParseGraspsJson(text, "grasps.json");
  ASSERT_EQ(back.size(), 2u);
  EXPECT_GT(grasps[0].volume, 0);
  for (int i = 0; i < 2; ++i) {
    SCOPED_TRACE(i);
    GraspResult a = grasps[i];
    if (!a.volume_computed) a.volume = 0;  // written as null
    ExpectSameGrasp(a, back[i]);
    EXPECT_TRUE(back[i].task);
  }
  EXPECT_TRUE(back[0].natural);
  EXPECT_FALSE(back[1].natural);
  EXPECT_TRUE(back[1].shake->passed);
  EXPECT_EQ(back[1].shake->slip_m, 0.002);
  // the verdict and its reason come back as written
  const ShakeOutcome& f = *back[0].shake;
  EXPECT_FALSE(f.passed);
  EXPECT_EQ(f.time_to_fall_s, 1.31);
  EXPECT_EQ(f.verdict, "slipped under gravity along palm -y at 1.310 s");
  EXPECT_EQ(f.failed_phase, "-y");
  EXPECT_FALSE(f.while_squeezing);
  EXPECT_EQ(f.slip_direction_H, Eigen::Vector3d(0, -1, 0));
  EXPECT_EQ(f.contacts_planned, 4);
  EXPECT_EQ(f.contacts_touching_at_end, 2);
  EXPECT_EQ(f.max_contact_offset_m, 2e-5);
  EXPECT_EQ(f.collision_shape, "exact mesh");
  EXPECT_EQ(f.squeeze_n, 8.25);
  EXPECT_EQ(f.reflex_trials, 3);
  EXPECT_EQ(f.grip_needed_n, 12.5);
  EXPECT_EQ(f.strength_limited_trials, 2);
  EXPECT_EQ(f.worst_time_s, 1.31);
  // the strip's name and moments too; a grasp shaken without a strip has neither
  EXPECT_EQ(f.strip, "shake_01_id0.png");
  ASSERT_EQ(f.strip_frames.size(), 2u);
  EXPECT_EQ(f.strip_frames[1].label, "fell");
  EXPECT_EQ(f.strip_frames[1].t_s, 1.31);
  EXPECT_EQ(f.strip_frames[1].phase, "-y");
  EXPECT_EQ(f.strip_frames[1].slip_m, 0.011);
  EXPECT_EQ(f.strip_frames[1].slip_angle_rad, 0.05);
  EXPECT_TRUE(f.strip_frames[1].D_W.isApprox(fall.D_W, 1e-12));
  EXPECT_EQ(back[1].shake->strip, "");
  EXPECT_TRUE(back[1].shake->strip_frames.empty());
  const std::string t_s = "\"t_s\":1.1}";  // keys in order: t_s is the last
  ASSERT_NE(text.find(t_s), std::string::npos);
  const std::string bad = std::string(text).replace(text.find(t_s), t_s.size(), "\"t_s\":\"x\"}");
  try {
    ParseGraspsJson(bad, "grasps.json");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("grasps[0].shake.strip_frames[0].t_s"), std::string::npos)
        << e.what();
  }
}

TEST(GraspsJson, ReScoringAGraspFromTheFileGivesTheSameEpsilon) {
  const GraspResult g = SomeGrasp(3);
  ASSERT_TRUE(g.force_closure);
  const std::vector<GraspResult> back =
      ParseGraspsJson(GraspsJson(SomeRun(), Summarize({g}), {g}), "grasps.json");
  const GraspQuality q = EvaluateGraspReference(back[0].contacts, back[0].quality);
  EXPECT_NEAR(q.epsilon, g.epsilon, 1e-12);
  EXPECT_TRUE(q.force_closure);
}

// the message of the InputError ParseGraspsJson throws on doc, or "no error"
std::string ParseError(const nlohmann::json& doc, const std::string& name) {
  try {
    ParseGraspsJson(doc.dump(), name);
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

TEST(ParseGraspsJson, NamesTheBadElement) {
  GraspResult g = SomeGrasp(0);
  nlohmann::json doc = nlohmann::json::parse(GraspsJson(SomeRun(), Summarize({g}), {g}));
  doc["grasps"][0]["hand_pose"] = {0, 0};
  EXPECT_EQ(ParseError(doc, "out/grasps.json"),
            "out/grasps.json: grasps[0].hand_pose: expected a row of 7 numbers [px, py, pz, qw, "
            "qx, qy, qz] (hand_pose_columns) (was [0,0])");
  EXPECT_THROW(ParseGraspsJson("{not json", "x.json"), InputError);
  EXPECT_THROW(ParseGraspsJson("{}", "x.json"), InputError);
}

// two grasps of a run as the planner records them (on the 1e-7 grid), one rejected, one shaken
std::vector<GraspResult> RecordedGrasps() {
  std::vector<GraspResult> grasps = {SomeGrasp(0), SomeGrasp(1)};
  grasps[0].natural = Naturalness{0.7, 0.9, std::nullopt, 0.6, 1.0 / 3.0, 0.8};
  grasps[0].task = TaskQuality{0.25, 4, std::nullopt};
  grasps[0].group = 1;
  grasps[0].group_size = 1;
  grasps[0].palm_gap = 0.0015;
  grasps[1].rejection = "collides with obstacle wall at path pose 7";
  grasps[1].contacts.pop_back();
  grasps[1].contacts[0].n_W = Vector3d(-0.0, 0.6, -0.8);  // a negative zero reads back as 0
  ShakeOutcome held;
  held.passed = true;
  held.verdict = "held (largest slip 1.2 mm, 0.8 deg)";
  grasps[0].shake = held;
  for (GraspResult& g : grasps) RoundForRecord(g);
  return grasps;
}

TEST(GraspsJson, WritesVersionTwoWithContactRowsAndTheRunsValuesOnceInTheHead) {
  const std::vector<GraspResult> grasps = RecordedGrasps();
  const nlohmann::json doc =
      nlohmann::json::parse(GraspsJson(SomeRun(), Summarize(grasps), grasps));
  EXPECT_EQ(doc["format"], "graspsim grasps 2");
  EXPECT_EQ(doc["contact_columns"], nlohmann::json({"link", "px", "py", "pz", "nx", "ny", "nz"}));
  EXPECT_EQ(doc["record_unit"].get<double>(), kRecordResolution);
  // the links the contacts name, sorted; each contact a row indexing into them
  EXPECT_EQ(doc["links"], nlohmann::json({"index_distal", "little_distal", "middle_distal", "palm",
                                          "ring_distal", "thumb_distal"}));
  const nlohmann::json& row = doc["grasps"][0]["contacts"][0];
  ASSERT_EQ(row.size(), 7u);
  EXPECT_EQ(doc["links"][row[0].get<int>()], grasps[0].contacts[0].link);
  EXPECT_EQ(row[1].get<std::int64_t>(), std::llround(grasps[0].contacts[0].p_W.x() * 1e7));
  EXPECT_EQ(row[4].get<std::int64_t>(), -10000000);  // the normal -x, unitless
  // mu, edges, torque scale and origin and the grip are the run's: in the head, not in a grasp
  EXPECT_EQ(doc["grasp_defaults"]["mu"].get<double>(), 0.45);
  EXPECT_EQ(doc["grasp_defaults"]["edges"].get<int>(), 7);
  EXPECT_EQ(doc["grasp_defaults"]["grip"], "Spherical Grip");
  for (const char* key : {"mu", "edges", "torque_scale", "torque_origin", "grip", "rank"})
    EXPECT_FALSE(doc["grasps"][0].contains(key)) << key;
  // nulls are left out: the usable grasp has no rejection, the rejected one no natural or shake
  EXPECT_FALSE(doc["grasps"][0].contains("rejection"));
  EXPECT_FALSE(doc["grasps"][1].contains("natural"));
  EXPECT_FALSE(doc["grasps"][1].contains("shake"));
  EXPECT_EQ(doc["grasps"][0]["natural"].size(), doc["natural_columns"].size());
}

TEST(GraspsJson, WritesWhatItReadsBackWithTheSameBytes) {
  const std::vector<GraspResult> grasps = RecordedGrasps();
  const std::string text = GraspsJson(SomeRun(), Summarize(grasps), grasps);
  const std::vector<GraspResult> back = ParseGraspsJson(text, "grasps.json");
  EXPECT_EQ(GraspsJson(SomeRun(), Summarize(back), back), text);
  EXPECT_EQ(WithShakeOutcomes(text, "grasps.json", {}), text);
  EXPECT_EQ(back[1].contacts[0].n_W, Vector3d(0, 0.6, -0.8));
}

TEST(GraspsJson, KeepsAGraspsOwnQualityParametersWhenTheyDifferFromTheOthers) {
  std::vector<GraspResult> grasps = RecordedGrasps();
  grasps[1].quality.mu = 0.3;
  const std::string text = GraspsJson(SomeRun(), Summarize(grasps), grasps);
  const nlohmann::json doc = nlohmann::json::parse(text);
  EXPECT_FALSE(doc["grasp_defaults"].contains("mu"));
  EXPECT_TRUE(doc["grasp_defaults"].contains("edges"));
  const std::vector<GraspResult> back = ParseGraspsJson(text, "grasps.json");
  EXPECT_EQ(back[0].quality.mu, 0.45);
  EXPECT_EQ(back[1].quality.mu, 0.3);
  EXPECT_EQ(back[1].quality.edges, 7);
}

// A version-1 file as graspsim wrote it before version 2 (one grasp, cut down by hand: two
// contacts, three joints).
const char* const kVersionOne = R"({
  "dof_names": ["a", "b", "c"],
  "format": "graspsim grasps 1",
  "hand": "human",
  "scene": "scenes/cylinder.yaml",
  "summary": {"samples": 4, "force_closure": 1, "usable": 1, "rejections": {"no contact": 3}},
  "grasps": [
    {"approach_distance":0.0815176,"contacts":[{"link":"thumb_proximal","normal":[-0.9992291,-0.0392593,-0.0],"position":[0.034973,0.0013741,0.1186084]},{"link":"index_proximal","normal":[-0.009819,0.4999731,-0.8659852],"position":[9.85e-05,-0.0339981,0.1507321]}],"edges":8,"epsilon":0.04751463697771553,"force_closure":true,"grip":"Spherical Grip","group":1,"group_size":13,"hand_pose":{"position":[0.0111186,0.0353807,0.1822181],"quaternion_wxyz":[-0.1454897,0.9438607,-0.2931182,0.0451822]},"id":198,"joint_angles_rad":[0.6551096,0.0,-1.0471976],"mu":0.5,"natural":{"closure":0.5634434339764474,"comfort":0.693347807623415,"opposition":0.8038158632936881,"palm":0.9300496868362144,"score":0.7711091026738113,"wrap":null},"palm_gap":0.002909354071129213,"rank":1,"rejection":null,"roll_rad":5.314608155611844,"sample_seed":13478619391420535884,"shake":null,"task":{"gravity_load":0.20602329056079194,"worst_pose":0,"wrench_scale":null},"torque_origin":[1.2812691538908624e-19,-4.586632815350918e-19,0.07600000268530527],"torque_scale":0.08210286198148967,"volume":null}
  ]
}
)";

TEST(ParseGraspsJson, ReadsAVersionOneFileAsTheSameGraspsAsItsVersionTwoRewrite) {
  const std::vector<GraspResult> one = ParseGraspsJson(kVersionOne, "old/grasps.json");
  const std::string rewritten = WithShakeOutcomes(kVersionOne, "old/grasps.json", {});
  EXPECT_EQ(nlohmann::json::parse(rewritten)["format"], "graspsim grasps 2");
  const std::vector<GraspResult> two = ParseGraspsJson(rewritten, "old/grasps.json");
  ASSERT_EQ(one.size(), 1u);
  ASSERT_EQ(two.size(), 1u);
  const GraspResult& a = one[0];
  ExpectSameGrasp(a, two[0]);
  EXPECT_EQ(a.id, 198);
  EXPECT_EQ(a.sample_seed, 13478619391420535884ULL);
  ASSERT_EQ(a.contacts.size(), 2u);
  EXPECT_EQ(a.contacts[1].p_W.x(), 9.85e-05);
  EXPECT_EQ(a.quality.mu, 0.5);
  EXPECT_EQ(a.quality.edges, 8);
  EXPECT_FALSE(a.volume_computed);
  EXPECT_TRUE(a.usable());
  EXPECT_EQ(a.group_size, 13);
  ASSERT_TRUE(a.natural && a.task);
  EXPECT_FALSE(a.natural->wrap);
  EXPECT_EQ(a.task->gravity_load, 0.20602329056079194);
  EXPECT_FALSE(a.shake);
  // the head reads the same from both
  EXPECT_EQ(ParsePlanFileInfo(rewritten, "x").summary.rejections,
            ParsePlanFileInfo(kVersionOne, "x").summary.rejections);
}

TEST(ParseGraspsJson, NamesTheGraspTheContactAndWhatAMalformedRowShouldBe) {
  const std::vector<GraspResult> grasps = RecordedGrasps();
  const nlohmann::json good =
      nlohmann::json::parse(GraspsJson(SomeRun(), Summarize(grasps), grasps));
  ASSERT_EQ(good["links"].size(), 6u);
  struct Case {
    const char* row;  // replaces grasps[1].contacts[2]
    std::string message;
  };
  const std::string at = "out/grasps.json: grasps[1].contacts[2]";
  const Case cases[] = {
      {"[1, 2, 3]",
       at + ": expected a row of 7 numbers [link, px, py, pz, nx, ny, nz] (contact_columns) (was "
            "[1,2,3])"},
      {"[6, 0, 0, 0, 0, 0, 10000000]",
       at + "[0]: expected a link index from 0 to 5 (into links) (was 6)"},
      {"[-1, 0, 0, 0, 0, 0, 10000000]",
       at + "[0]: expected a link index from 0 to 5 (into links) (was -1)"},
      {"[0, \"x\", 0, 0, 0, 0, 10000000]",
       at + "[1]: expected an integer (px in units of record_unit 1e-7) (was \"x\")"},
      {"[0, 0, 0.5, 0, 0, 0, 10000000]",
       at + "[2]: expected an integer (py in units of record_unit 1e-7) (was 0.5)"},
      // a NaN: nlohmann writes it as null
      {"[0, 0, 0, null, 0, 0, 10000000]",
       at + "[3]: expected an integer (pz in units of record_unit 1e-7) (was null)"},
      {"[0, 0, 0, 0, 0, 0, 1e300]",
       at + "[6]: expected an integer (nz in units of record_unit 1e-7) (was 1e+300)"},
      {"{\"link\": \"palm\"}",
       at + ": expected a row of 7 numbers [link, px, py, pz, nx, ny, nz] (contact_columns) (was "
            "{\"link\":\"palm\"})"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.row);
    nlohmann::json doc = good;
    doc["grasps"][1]["contacts"][2] = nlohmann::json::parse(c.row);
    EXPECT_EQ(ParseError(doc, "out/grasps.json"), c.message);
  }
  // a normal that is not unit after decoding is named as in version 1
  nlohmann::json doc = good;
  doc["grasps"][1]["contacts"][2] = {0, 0, 0, 0, 0, 0, 1};
  EXPECT_THROW(ParseGraspsJson(doc.dump(), "out/grasps.json"), InputError);
  doc = good;
  doc["format"] = "graspsim grasps 3";
  EXPECT_EQ(ParseError(doc, "new/grasps.json"),
            "new/grasps.json: format: expected \"graspsim grasps 1\" or \"graspsim grasps 2\" "
            "(was \"graspsim grasps 3\")");
}

TEST(RankGrasps, RanksByNaturalOrTaskWithEpsilonBreakingTies) {
  std::vector<GraspResult> g(4);
  const double eps[] = {0.1, 0.3, 0.2, 0.4};
  const double natural[] = {0.5, 0.5, 0.9, 0.1};
  for (int i = 0; i < 4; ++i) {
    g[i].id = i;
    g[i].epsilon = eps[i];
    g[i].natural = Naturalness{natural[i], std::nullopt, std::nullopt, 0, 0, 0};
    g[i].task = TaskQuality{1.0 - natural[i], 0, std::nullopt};
  }
  std::vector<GraspResult> by_natural = g;
  RankGrasps(by_natural, ParseRankBy("natural"));
  std::vector<int> ids;
  for (const GraspResult& x : by_natural) ids.push_back(x.id);
  EXPECT_EQ(ids, (std::vector<int>{2, 1, 0, 3}));
  std::vector<GraspResult> by_task = g;
  RankGrasps(by_task, ParseRankBy("task"));
  ids.clear();
  for (const GraspResult& x : by_task) ids.push_back(x.id);
  EXPECT_EQ(ids, (std::vector<int>{3, 1, 0, 2}));
  // a task wrench scale, when present, decides over the gravity load
  by_task[0].task->wrench_scale = 0.0;
  by_task[3].task->wrench_scale = 5.0;
  RankGrasps(by_task, RankBy::kTask);
  EXPECT_EQ(by_task[0].id, 2);
  EXPECT_EQ(ToString(RankBy::kNatural), "natural");
  EXPECT_THROW(ParseRankBy("beauty"), InputError);
}

TEST(FormatBestOfGroups, ListsTheLeaderOfEachOfTheFirstGroupsInRankOrder) {
  std::vector<GraspResult> g(4);
  const int group[] = {1, 1, 2, 3};
  for (int i = 0; i < 4; ++i) {
    g[i].id = 10 + i;
    g[i].group = group[i];
    g[i].group_size = group[i] == 1 ? 2 : 1;
    g[i].epsilon = 0.1 - 0.01 * i;
    g[i].palm_gap = 0.0015;
  }
  g[0].natural = Naturalness{0.75, 1.0, 0.9, 0.5, 0.6, 0.7};
  const std::string two = FormatBestOfGroups(g, 2);
  EXPECT_EQ(two,
            "best of the first groups:\n"
            "  #1  id 10  group of 2  eps 0.1  natural 0.75  palm 1.5 mm\n"
            "  #2  id 12  group of 1  eps 0.08  palm 1.5 mm\n");
  EXPECT_EQ(FormatBestOfGroups(g, 0), "");
  for (GraspResult& x : g) x.group = 0;
  EXPECT_EQ(FormatBestOfGroups(g, 5), "") << "no groups: nothing usable to list";
}

TEST(RankGrasps, PutsUsableGraspsFirstByEpsilonWithTiesById) {
  std::vector<GraspResult> g(5);
  const double eps[] = {0.1, 0.3, 0.3, 0.5, 0.2};
  for (int i = 0; i < 5; ++i) {
    g[i].id = i;
    g[i].epsilon = eps[i];
    g[i].volume = 1.0 - eps[i];
  }
  g[3].rejection = "collides with obstacle wall";
  std::vector<GraspResult> shuffled = {g[4], g[2], g[0], g[3], g[1]};
  RankGrasps(shuffled, RankBy::kEpsilon);
  std::vector<int> ids;
  for (const auto& r : shuffled) ids.push_back(r.id);
  EXPECT_EQ(ids, (std::vector<int>{1, 2, 4, 0, 3}));
  RankGrasps(shuffled, RankBy::kVolume);
  ids.clear();
  for (const auto& r : shuffled) ids.push_back(r.id);
  EXPECT_EQ(ids, (std::vector<int>{0, 4, 1, 2, 3}));
}

TEST(Summarize, CountsForceClosureAndRejectionCategories) {
  std::vector<GraspResult> g(4);
  g[0].force_closure = true;
  g[0].epsilon = 0.2;
  g[1].force_closure = true;
  g[1].epsilon = 0.4;
  g[1].rejection = "collides with obstacle wall at path pose 3";
  g[2].rejection = "not force closure: wrench rank 4 < 6";
  g[3].rejection = "no contact";
  PlanSummary s = Summarize(g);
  s.seconds = 2;
  EXPECT_EQ(s.samples, 4);
  EXPECT_EQ(s.force_closure, 2);
  EXPECT_EQ(s.usable, 1);
  EXPECT_EQ(s.best_epsilon, 0.2);
  EXPECT_EQ(s.rejections.at("collides with obstacle"), 1);
  EXPECT_EQ(s.rejections.at("not force closure"), 1);
  EXPECT_EQ(s.rejections.at("no contact"), 1);
  EXPECT_DOUBLE_EQ(s.grasps_per_second(), 2);
  const std::string text = FormatSummary(s);
  EXPECT_NE(text.find("force closure:  2 (50.0%)"), std::string::npos) << text;
  EXPECT_NE(text.find("2.0 grasps/s"), std::string::npos) << text;
}

TEST(RejectionTally, KeepsTheLowestIdsPerReasonWhateverTheOrderOfArrival) {
  std::vector<GraspResult> g(10);
  for (int i = 0; i < 10; ++i) {
    g[i].id = i;
    // (appended: GCC 12 misreports `"literal" + std::string&&` as -Wrestrict)
    g[i].rejection = "no contact";
    if (i % 2 == 0) g[i].rejection = std::string("collides with obstacle wall at path pose ").append(std::to_string(i));
    g[i].force_closure = i % 2 == 0;
  }
  std::vector<std::vector<int>> kept;
  for (const std::vector<int>& order : {std::vector<int>{0, 1, 2, 3, 4, 5, 6, 7, 8, 9},
                                        std::vector<int>{9, 7, 8, 3, 1, 6, 5, 0, 2, 4}}) {
    RejectionTally tally(2);
    for (int i : order) tally.Add(g[i]);
    EXPECT_EQ(tally.counts().at("no contact"), 5);
    EXPECT_EQ(tally.counts().at("collides with obstacle"), 5);
    EXPECT_EQ(tally.force_closure(), 5);
    std::vector<int> ids;
    for (const GraspResult& e : tally.examples()) ids.push_back(e.id);
    std::sort(ids.begin(), ids.end());
    kept.push_back(ids);
  }
  EXPECT_EQ(kept[0], (std::vector<int>{0, 1, 2, 3}));
  EXPECT_EQ(kept[1], kept[0]);
}

TEST(SummarizeKept, CountsTheTalliedRejectionsBesidesTheKeptGrasps) {
  std::vector<GraspResult> kept(2);
  kept[0].force_closure = true;
  kept[0].epsilon = 0.3;
  kept[1].rejection = "no contact";
  RejectionTally tally(1);
  tally.Add(kept[1]);
  GraspResult fc_but_colliding;
  fc_but_colliding.force_closure = true;
  fc_but_colliding.rejection = "collides with obstacle wall";
  tally.Add(fc_but_colliding);
  tally.Add(kept[1]);
  const PlanSummary s = SummarizeKept(kept, tally, 7);
  EXPECT_EQ(s.samples, 7);
  EXPECT_EQ(s.usable, 1);
  EXPECT_EQ(s.force_closure, 2);
  EXPECT_EQ(s.rejections.at("no contact"), 2);
  EXPECT_EQ(s.rejections.at("collides with obstacle"), 1);
}

TEST(ParsePlanFileInfo, ReadsBackTheSettingsAndSummaryGraspsJsonWrote) {
  RunInfo info;
  info.settings.seed = 42;
  info.settings.grasps = 17;
  info.settings.rank_by = RankBy::kVolume;
  info.settings.rejected_examples = -1;
  info.approach.p_W = Vector3d(0.1, 0.2, 0.3);
  PlanSummary summary;
  summary.samples = 9;
  summary.usable = 1;
  summary.force_closure = 2;
  summary.rejections = {{"no contact", 8}};
  summary.best_epsilon = 0.25;
  summary.interrupted = true;
  const PlanFileInfo back =
      ParsePlanFileInfo(GraspsJson(info, summary, {SomeGrasp(0)}), "grasps.json");
  EXPECT_EQ(back.settings.seed, 42u);
  EXPECT_EQ(back.settings.grasps, 17);
  EXPECT_EQ(back.settings.rank_by, RankBy::kVolume);
  EXPECT_EQ(back.settings.rejected_examples, -1);
  EXPECT_EQ(back.summary.samples, 9);
  EXPECT_EQ(back.summary.force_closure, 2);
  EXPECT_EQ(back.summary.rejections, summary.rejections);
  EXPECT_EQ(back.summary.best_epsilon, 0.25);
  EXPECT_TRUE(back.summary.interrupted);
  EXPECT_EQ(back.approach_point_W, info.approach.p_W);
}

TEST(GraspsCsv, HasAHeaderAndOneRowPerGraspWithQuotedReasons) {
  std::vector<GraspResult> g = {SomeGrasp(0), SomeGrasp(1)};
  g[1].rejection = "not force closure: a, b";
  const std::string csv = GraspsCsv(g);
  std::istringstream in(csv);
  std::string line;
  int rows = 0;
  while (std::getline(in, line)) ++rows;
  EXPECT_EQ(rows, 3);
  EXPECT_NE(csv.find("\"not force closure: a, b\""), std::string::npos);
  EXPECT_NE(csv.find(",group,group_size,natural,palm,wrap,opposition,comfort,closure,palm_gap,"
                     "gravity_load,wrench_scale\n"),
            std::string::npos);
}

TEST(FormatShakeSurfaceNote, WarnsOnlyWhenAShakenGraspsContactLiesInsideTheShapeShaken) {
  std::vector<GraspResult> g(3);
  EXPECT_EQ(FormatShakeSurfaceNote(g), "") << "nothing shaken";
  for (GraspResult& x : g) {
    x.shake = ShakeOutcome{};
    x.shake->collision_shape = "convex hull";
    x.shake->max_contact_offset_m = 0.0004;  // within the 0.5 mm of the surface
  }
  EXPECT_EQ(FormatShakeSurfaceNote(g), "") << "every contact on the hull";
  g[1].shake->max_contact_offset_m = 0.0356;
  g[2].shake->max_contact_offset_m = 0.0012;
  EXPECT_EQ(FormatShakeSurfaceNote(g),
            "2 of 3 shaken grasps have a contact up to 35.6 mm inside the convex hull the shake "
            "collides with: their verdicts are the convex hull's; shake: {collision: exact} "
            "shakes the part's own surface");
  // the exact mode's own surface gets no advice to use it
  for (GraspResult& x : g) x.shake->collision_shape = "exact mesh";
  g.resize(2);
  EXPECT_EQ(FormatShakeSurfaceNote(g),
            "1 of 2 shaken grasps has a contact up to 35.6 mm inside the exact mesh the shake "
            "collides with: its verdict is the exact mesh's");
}

}  // namespace
}  // namespace graspsim::planner
