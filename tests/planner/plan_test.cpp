// The pipeline on a two-finger gripper and boxes, where the answers are known by hand.
#include "planner/plan.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>

#include "hand/kinematics.h"
#include "tests/planner/test_gripper.h"
#include "sim/error.h"

namespace graspsim::planner {
namespace {

using Eigen::Isometry3d;
using Eigen::Vector3d;

// Axis-aligned box [-a, a] x [-b, b] x [-c, c] about `center`, outward CCW winding.
sim::TriangleMesh Box(double a, double b, double c, const Vector3d& center = Vector3d::Zero()) {
  sim::TriangleMesh m;
  for (int i = 0; i < 8; ++i)
    m.vertices.push_back(center + Vector3d((i & 1) ? a : -a, (i & 2) ? b : -b, (i & 4) ? c : -c));
  const int f[12][3] = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                        {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  for (const auto& t : f) m.triangles.emplace_back(t[0], t[1], t[2]);
  return m;
}

Isometry3d Translation(const Vector3d& p) {
  Isometry3d X = Isometry3d::Identity();
  X.translation() = p;
  return X;
}

using testing::Gripper;

PlanRequest BoxRequest(double half_width, double half_depth = 0.02) {
  PlanRequest r;
  r.part_mesh_P = Box(half_width, half_depth, 0.03);
  r.X_WP = Isometry3d::Identity();
  r.grip = "Pinch";
  r.approach.point_W = Vector3d(0, 0, 0.1);
  r.settings.grasps = 8;
  r.quality.torque_scale = 0.05;
  return r;
}

// signed distance from a world point to the box surface (negative inside)
double BoxDistance(const Vector3d& p, const Vector3d& half) {
  const Vector3d q = p.cwiseAbs() - half;
  return q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0);
}

// smallest signed distance between the hand's capsules/plates and the box, sampled densely on
// each shape's core (segment or rectangle) minus its radius
double HandBoxDistance(const hand::HandModel& hand, const GraspResult& g, const Vector3d& half) {
  const auto X_WL = hand::LinkPoses(hand, g.X_WH(), g.joints);
  double best = 1e9;
  for (const hand::PlacedShape& ps : hand::ShapePoses(hand, X_WL)) {
    const sim::ConvexShape& shape = hand.links()[ps.link].shapes[ps.shape].shape;
    for (int i = 0; i <= 40; ++i) {
      for (int j = 0; j <= 40; ++j) {
        Vector3d p_S;
        double radius;
        if (const auto* c = std::get_if<sim::Capsule>(&shape)) {
          if (j > 0) continue;
          p_S = Vector3d(0, 0, c->half_length() * (2.0 * i / 40 - 1));
          radius = c->radius();
        } else {
          const auto& r = std::get<sim::Rss>(shape);
          p_S = Vector3d(r.half_x() * (2.0 * i / 40 - 1), r.half_y() * (2.0 * j / 40 - 1), 0);
          radius = r.radius();
        }
        best = std::min(best, BoxDistance(ps.X_WS * p_S, half) - radius);
      }
    }
  }
  return best;
}

TEST(Planner, StartsTheOpenHandClearOfThePartWithTheGcpOnTheApproachLine) {
  const hand::HandModel hand = Gripper();
  for (double standoff : {0.0, 0.05, 0.2}) {
    PlanRequest r = BoxRequest(0.02);
    r.settings.standoff = standoff;
    const Planner planner(r, hand);
    EXPECT_TRUE(planner.approach().p_W.isApprox(Vector3d(0, 0, 0.03), 1e-12));
    EXPECT_TRUE(planner.approach().d_W.isApprox(-Vector3d::UnitZ(), 1e-12));
    EXPECT_GE(planner.start_distance(), standoff);
    const hand::Grip& grip = hand.GetGrip("Pinch");
    for (double roll : {0.0, 1.0, 2.5, 4.0}) {
      // the start pose as the planner builds it: GCP on the line, (y+z)/sqrt2 along it
      Isometry3d X_WG = Isometry3d::Identity();
      X_WG.linear() = GcpRotation(planner.approach().d_W, roll);
      X_WG.translation() = planner.approach().p_W - planner.start_distance() * planner.approach().d_W;
      GraspResult start;
      const Isometry3d X_WH = X_WG * grip.X_HG.inverse();
      start.p_WH = X_WH.translation();
      start.q_WH = Eigen::Quaterniond(X_WH.linear());
      start.joints = grip.q_open;
      EXPECT_GT(HandBoxDistance(hand, start, Vector3d(0.02, 0.02, 0.03)), 0) << standoff << " " << roll;
      EXPECT_TRUE(hand::GcpPose(grip, X_WH).translation().isApprox(X_WG.translation(), 1e-12));
    }
  }
}

TEST(Planner, PinchesABoxFromAboveWithBothFingersOnItsSides) {
  const hand::HandModel hand = Gripper();
  const Planner planner(BoxRequest(0.02), hand);
  Planner::Worker w = planner.MakeWorker();
  for (double roll : {0.0, 0.5 * M_PI}) {
    const GraspResult g = planner.RunSampleWithRoll(w, 0, roll);
    // the approach ends when the GCP reaches the top face (the palm stays 4 cm above it)
    const Vector3d gcp = hand::GcpPose(hand.GetGrip("Pinch"), g.X_WH()).translation();
    EXPECT_NEAR(gcp.z(), 0.03, 2e-4) << "roll " << roll;
    ASSERT_EQ(g.contacts.size(), 2u) << "roll " << roll;
    for (const Contact& c : g.contacts) {
      EXPECT_NEAR(BoxDistance(c.p_W, Vector3d(0.02, 0.02, 0.03)), 0, 1e-9);
      EXPECT_NEAR(c.n_W.norm(), 1, 1e-12);
      // inward: from the contact point into the box
      EXPECT_LT(BoxDistance(c.p_W + 1e-3 * c.n_W, Vector3d(0.02, 0.02, 0.03)), 0);
    }
    EXPECT_GE(HandBoxDistance(hand, g, Vector3d(0.02, 0.02, 0.03)), -1e-6);
    // two point contacts leave the rotation about the line between them free
    EXPECT_FALSE(g.force_closure);
    EXPECT_EQ(g.rejection.rfind("not force closure", 0), 0u) << g.rejection;
  }
}

TEST(Planner, StopsTheApproachAtThePartWhenALinkTouchesItFirst) {
  // a box wider than the open fingers: the fingertips land on its top face
  const hand::HandModel hand = Gripper();
  PlanRequest r = BoxRequest(0.08, 0.08);
  const Planner planner(r, hand);
  Planner::Worker w = planner.MakeWorker();
  const GraspResult g = planner.RunSampleWithRoll(w, 0, 0.0);
  const double d = HandBoxDistance(hand, g, Vector3d(0.08, 0.08, 0.03));
  EXPECT_GE(d, -1e-6);
  EXPECT_LE(d, 2e-4);
  ASSERT_FALSE(g.contacts.empty());
  for (const Contact& c : g.contacts) EXPECT_TRUE(c.n_W.isApprox(-Vector3d::UnitZ(), 1e-9));
}

TEST(Planner, LeavesEveryDofClosedOrStoppedByATouchingLinkDistalToIt) {
  const hand::HandModel hand = Gripper();
  const Planner planner(BoxRequest(0.02), hand);
  Planner::Worker w = planner.MakeWorker();
  const GraspResult g = planner.RunSampleWithRoll(w, 0, 0.3);
  const hand::Grip& grip = hand.GetGrip("Pinch");
  int stopped = 0;
  for (int j = 0; j < hand.num_dofs(); ++j) {
    if (std::abs(g.joints[j] - grip.q_closed[j]) < 1e-12) continue;
    ++stopped;
    // some link moved by this DOF touches the part
    bool touching = false;
    for (const Contact& c : g.contacts) {
      int l = hand.FindLink(c.link);
      while (l > 0 && !touching) {
        touching = hand.links()[l].parent_dof == j;
        l = hand.links()[l].parent_link;
      }
    }
    EXPECT_TRUE(touching) << hand.dofs()[j].name << " stopped at " << g.joints[j];
  }
  // the box is narrower than the closed pinch: some DOF must have been stopped by a touch
  EXPECT_GT(stopped, 0) << "every DOF reached closed: the case under test did not happen";
}

TEST(Planner, RejectsAGraspWhoseHandTouchesAnObstacle) {
  const hand::HandModel hand = Gripper();
  PlanRequest r = BoxRequest(0.02);
  // a plate above the box, between the start of the approach and the part, blocks the hand
  r.settings.standoff = 0.15;
  r.obstacles.push_back({"plate", Box(0.2, 0.2, 0.005, Vector3d(0, 0, 0.105)), Isometry3d::Identity()});
  const Planner planner(r, hand);
  Planner::Worker w = planner.MakeWorker();
  const GraspResult g = planner.RunSampleWithRoll(w, 0, 0.0);
  EXPECT_EQ(g.rejection, "collides with obstacle plate");
  EXPECT_GT(g.approach_distance, 0.0);
  // lowered to the height of the hand's start, the plate is hit before the approach begins
  r.obstacles[0].X_WB = Translation(Vector3d(0, 0, 0.08));
  const Planner high(r, hand);
  Planner::Worker w2 = high.MakeWorker();
  EXPECT_EQ(high.RunSampleWithRoll(w2, 0, 0.0).rejection,
            "collides with obstacle plate at the start of the approach");
  EXPECT_GE(HandBoxDistance(hand, g, Vector3d(0.02, 0.02, 0.03)), -1e-6);
}

TEST(Planner, RejectsAGraspThatHitsAnObstacleAlongTheAssemblyPathWithThePoseIndex) {
  const hand::HandModel hand = Gripper();
  PlanRequest r = BoxRequest(0.02);
  // a shelf whose underside is at z = 0.49; the palm's top ends at z = 0.075 (GCP on the top
  // face at 0.03, palm 4 cm behind it, 5 mm plate), so lifting the part by 0.45 (pose 5) hits it
  r.obstacles.push_back({"shelf", Box(0.3, 0.3, 0.01, Vector3d(0, 0, 0.5)), Isometry3d::Identity()});
  for (double z : {0.0, 0.1, 0.2, 0.3, 0.4, 0.45, 0.5})
    r.assembly_path.push_back(Translation(Vector3d(0, 0, z)));
  const Planner planner(r, hand);
  Planner::Worker w = planner.MakeWorker();
  EXPECT_EQ(planner.RunSampleWithRoll(w, 0, 0.0).rejection,
            "collides with obstacle shelf at path pose 5");
  r.assembly_path.resize(5);
  const Planner short_path(r, hand);
  Planner::Worker w2 = short_path.MakeWorker();
  EXPECT_EQ(short_path.RunSampleWithRoll(w2, 0, 0.0).rejection.find("collides"), std::string::npos);
}

TEST(Plan, GivesTheSameGraspsWhateverTheThreadCount) {
  const hand::HandModel hand = Gripper();
  PlanRequest r = BoxRequest(0.02);
  r.settings.grasps = 12;
  r.settings.rejected_examples = -1;  // keep every sample to compare them all
  r.settings.threads = 1;
  const PlanResult one = Plan(r, hand);
  r.settings.threads = 3;
  const PlanResult three = Plan(r, hand);
  ASSERT_EQ(one.grasps.size(), 12u);
  ASSERT_EQ(three.grasps.size(), 12u);
  for (std::size_t i = 0; i < one.grasps.size(); ++i) {
    EXPECT_EQ(one.grasps[i].id, three.grasps[i].id);
    EXPECT_EQ(one.grasps[i].p_WH, three.grasps[i].p_WH);
    EXPECT_EQ(one.grasps[i].joints, three.grasps[i].joints);
    EXPECT_EQ(one.grasps[i].epsilon, three.grasps[i].epsilon);
  }
}

// a plate just above the box, where the open hand starts: every sample is rejected at once
PlanRequest AllRejectedRequest(int grasps) {
  PlanRequest r = BoxRequest(0.02);
  r.obstacles.push_back({"plate", Box(0.2, 0.2, 0.005, Vector3d(0, 0, 0.08)), Isometry3d::Identity()});
  r.settings.grasps = grasps;
  return r;
}

RunInfo InfoOf(const PlanRequest& r, const PlanResult& result) {
  RunInfo info;
  info.scene = "box";
  info.hand = "gripper";
  info.settings = r.settings;
  info.approach = result.approach;
  info.X_WP = r.X_WP;
  return info;
}

TEST(Plan, KeepsOnlyThreeExamplesOf100000RejectedSamplesAndCountsThemAll) {
  const hand::HandModel hand = Gripper();
  PlanRequest r = AllRejectedRequest(100000);
  r.settings.threads = 2;
  r.settings.diagnose_after = 0;  // all 100,000 samples, not the early diagnosis after 500
  const PlanResult result = Plan(r, hand);
  EXPECT_EQ(result.summary.samples, 100000);
  EXPECT_EQ(result.summary.usable, 0);
  ASSERT_EQ(result.summary.rejections.size(), 1u);
  EXPECT_EQ(result.summary.rejections.at("collides with obstacle"), 100000);
  // the examples are the lowest ids, whichever thread ran them
  ASSERT_EQ(result.grasps.size(), 3u);
  std::vector<int> ids;
  for (const GraspResult& g : result.grasps) ids.push_back(g.id);
  std::sort(ids.begin(), ids.end());
  EXPECT_EQ(ids, (std::vector<int>{0, 1, 2}));
  EXPECT_EQ(result.grasps[0].rejection, "collides with obstacle plate at the start of the approach");
  // a few kilobytes of header and three grasps, not 164 MB
  EXPECT_LT(GraspsJson(InfoOf(r, result), result.summary, result.grasps).size(), 20000u);
}

TEST(Plan, KeepsEveryRejectedSampleWhenAskedTo) {
  const hand::HandModel hand = Gripper();
  PlanRequest r = AllRejectedRequest(50);
  r.settings.rejected_examples = -1;
  const PlanResult result = Plan(r, hand);
  EXPECT_EQ(result.grasps.size(), 50u);
  EXPECT_EQ(result.summary.rejections.at("collides with obstacle"), 50);
}

TEST(Plan, KeepsTheSameExamplesAndCountsWhateverTheThreadCount) {
  const hand::HandModel hand = Gripper();
  PlanRequest r = BoxRequest(0.02);
  r.settings.grasps = 40;
  r.settings.threads = 1;
  const PlanResult one = Plan(r, hand);
  r.settings.threads = 3;
  const PlanResult three = Plan(r, hand);
  ASSERT_LT(one.grasps.size(), 40u) << "every sample was kept: the case under test did not happen";
  EXPECT_EQ(GraspsJson(InfoOf(r, one), one.summary, one.grasps),
            GraspsJson(InfoOf(r, three), three.summary, three.grasps));
}

// every recorded number on the 1e-7 grid (RoundForRecord), so the file holds what was scored
bool OnTheRecordGrid(double x) { return x == RoundForRecord(x); }

// the box request with `grasps` samples, every sample kept
PlanRequest EveryBoxSample(int grasps) {
  PlanRequest r = BoxRequest(0.02);
  r.settings.grasps = grasps;
  r.settings.rejected_examples = -1;
  return r;
}

TEST(Plan, RecordsOnTheRecordGridAndScoresWhatItRecords) {
  const PlanRequest r = EveryBoxSample(30);
  const PlanResult result = Plan(r, Gripper());
  const std::vector<GraspResult> back =
      ParseGraspsJson(GraspsJson(InfoOf(r, result), result.summary, result.grasps), "grasps.json");
  ASSERT_EQ(back.size(), result.grasps.size());
  int scored = 0;
  for (std::size_t i = 0; i < back.size(); ++i) {
    const GraspResult& g = result.grasps[i];
    for (int k = 0; k < 3; ++k) EXPECT_TRUE(OnTheRecordGrid(g.p_WH[k])) << g.p_WH[k];
    for (int k = 0; k < g.joints.size(); ++k) EXPECT_TRUE(OnTheRecordGrid(g.joints[k]));
    for (const Contact& c : g.contacts)
      for (int k = 0; k < 3; ++k) {
        EXPECT_TRUE(OnTheRecordGrid(c.p_W[k])) << c.p_W[k];
        EXPECT_TRUE(OnTheRecordGrid(c.n_W[k])) << c.n_W[k];
      }
    // read back bit for bit, and re-scored from the file to the very same epsilon
    EXPECT_EQ(back[i].contacts.size(), g.contacts.size());
    EXPECT_EQ(back[i].joints, g.joints);
    if (g.contacts.empty()) continue;
    QualityParams params = r.quality;
    params.exact_nonclosure_epsilon = r.settings.exact_rejected_epsilon;
    EXPECT_EQ(EvaluateGrasp(back[i].contacts, params).epsilon, g.epsilon) << "grasp " << g.id;
    ++scored;
  }
  EXPECT_GT(scored, 0);
}

TEST(GraspsJson, WritesEachGraspOnALineOfItsOwn) {
  const PlanRequest r = EveryBoxSample(10);
  const PlanResult result = Plan(r, Gripper());
  const std::string text = GraspsJson(InfoOf(r, result), result.summary, result.grasps);
  std::size_t lines = 0;
  for (std::size_t at = text.find("\n    {\"approach_distance\""); at != std::string::npos;
       at = text.find("\n    {\"approach_distance\"", at + 1))
    ++lines;
  EXPECT_EQ(lines, result.grasps.size());
}

// a plan stopped by its cancel flag after about `after` samples (set from the progress callback)
PlanResult CancelledPlan(PlanRequest r, const hand::HandModel& hand, int after) {
  std::atomic<bool> cancel{false};
  r.settings.cancel = &cancel;
  return Plan(r, hand, [&](int done, double) { if (done >= after) cancel.store(true); });
}

TEST(Plan, ResumedFromItsWrittenFileAfterACancelGivesTheUninterruptedBytes) {
  const hand::HandModel hand = Gripper();
  // a mix of outcomes: the box between a wall that some rolls hit and a free side
  PlanRequest r = BoxRequest(0.02);
  r.obstacles.push_back({"wall", Box(0.005, 0.2, 0.2, Vector3d(0.07, 0, 0.05)), Isometry3d::Identity()});
  r.settings.grasps = 400;
  r.settings.threads = 2;
  // rounds of 50 samples: a cancel set by the progress callback (at the latest by its last call
  // of round 0) stops the next round before its first sample, however fast the samples run
  r.settings.diagnose_after = 50;
  const PlanResult full = Plan(r, hand);
  const std::string expected = GraspsJson(InfoOf(r, full), full.summary, full.grasps);

  PlanResult cut = CancelledPlan(r, hand, 20);
  ASSERT_TRUE(cut.summary.interrupted);
  ASSERT_LT(cut.summary.samples, 400);
  ASSERT_GT(cut.summary.rejections.size(), 0u);
  const std::string written = GraspsJson(InfoOf(r, cut), cut.summary, cut.grasps);
  EXPECT_NE(written.find("\"interrupted\": true"), std::string::npos);

  // what plan --resume reads back from the file
  PlanResult earlier;
  earlier.grasps = ParseGraspsJson(written, "grasps.json");
  const PlanFileInfo info = ParsePlanFileInfo(written, "grasps.json");
  earlier.summary = info.summary;
  earlier.approach.p_W = info.approach_point_W;
  EXPECT_EQ(info.settings.seed, r.settings.seed);
  EXPECT_EQ(info.settings.grasps, r.settings.grasps);
  ASSERT_TRUE(info.summary.interrupted);
  ASSERT_EQ(info.summary.samples, cut.summary.samples);
  PlanControl control;
  control.resume = &earlier;
  r.settings.threads = 1;  // the thread count may change on resume
  const PlanResult resumed = Plan(r, hand, {}, control);
  EXPECT_FALSE(resumed.summary.interrupted);
  EXPECT_EQ(GraspsJson(InfoOf(r, resumed), resumed.summary, resumed.grasps), expected);
}

TEST(Plan, RefusesToResumeARunWithAnotherApproachPoint) {
  const hand::HandModel hand = Gripper();
  const PlanRequest r = AllRejectedRequest(10);
  PlanResult earlier = CancelledPlan(r, hand, 1);
  earlier.approach.p_W += Vector3d(0.01, 0, 0);
  PlanControl control;
  control.resume = &earlier;
  try {
    Plan(r, hand, {}, control);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("approach point is not the earlier run's"), std::string::npos)
        << e.what();
  }
}

TEST(Plan, RejectsARequestWithoutALimit) {
  const hand::HandModel hand = Gripper();
  PlanRequest r = BoxRequest(0.02);
  r.settings.grasps.reset();
  EXPECT_THROW(Plan(r, hand), InputError);
  r.settings.grasps = 5;
  r.grip = "Nonexistent Grip";
  EXPECT_THROW(Plan(r, hand), InputError);
}

}  // namespace
}  // namespace graspsim::planner
