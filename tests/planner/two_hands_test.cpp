// Two-hand grasps on a bar held by two grippers: each gripper alone pinches the bar between two
// antipodal contacts (never force closure: nothing resists a turn about the line between them),
// two of them apart along the bar hold it.
#include "planner/two_hands.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <variant>

#include "hand/kinematics.h"
#include "planner/quality/quality.h"
#include "planner/sampling.h"
#include "sim/error.h"
#include "tests/planner/test_gripper.h"
#include "tests/planner/test_meshes.h"

namespace graspsim::planner {
namespace {

using Eigen::Isometry3d;
using Eigen::Matrix3d;
using Eigen::Vector3d;

// a bar 40 cm long, 4 cm deep and 6 cm tall about the origin; a gripper from above at p_W
PlanRequest BarRequest(const Vector3d& p_W, int grasps) {
  PlanRequest r;
  r.part_mesh_P = testing::Box(0.2, 0.02, 0.03);
  r.grip = "Pinch";
  r.approach.point_W = p_W;
  r.settings.grasps = grasps;
  r.settings.rejected_examples = -1;  // keep every pair to look at them all
  r.quality.torque_scale = 0.2;
  return r;
}

TwoHandResult PlanBar(double first_x, double second_x, int grasps, const TwoHandSettings& pairs,
                      int threads = 1) {
  const hand::HandModel gripper = testing::Gripper();
  PlanRequest first = BarRequest(Vector3d(first_x, 0, 0.1), grasps);
  PlanRequest second = BarRequest(Vector3d(second_x, 0, 0.1), grasps);
  first.settings.threads = threads;
  return PlanTwoHands(first, gripper, second, gripper, pairs);
}

int Usable(const PlanResult& r) {
  int n = 0;
  for (const GraspResult& g : r.grasps) n += g.usable();
  return n;
}

TEST(TwoHands, FindForceClosureOnABarWhereNeitherHandAloneDoes) {
  TwoHandSettings pairs;
  pairs.exhaustive = true;
  const TwoHandResult r = PlanBar(0.1, -0.1, 16, pairs);
  EXPECT_EQ(r.first.force_closure, 0);
  EXPECT_EQ(r.second.force_closure, 0);
  ASSERT_GT(r.first_candidates, 0);
  ASSERT_GT(r.second_candidates, 0);
  EXPECT_GT(Usable(r.pairs), 0);
  const GraspResult& best = r.pairs.grasps.front();
  ASSERT_TRUE(best.usable());
  ASSERT_TRUE(best.pair);
  EXPECT_GT(best.epsilon, 0);
  EXPECT_EQ(best.contacts.size(), best.pair->first.contacts.size() + best.pair->second.contacts.size());
  EXPECT_GT(best.pair->hand_gap, pairs.clearance);
}

// An upper bound (m) on the distance between two hands, independent of sim::ShapeDistance:
// the closest pair of points sampled on their shapes' cores (segments, rectangles; spacing
// under 2 mm on the gripper) minus the radii. The true gap is at most this and at least this
// minus the sampling spacing.
double SampledHandGap(const hand::HandModel& hand, const HandGrasp& a, const HandGrasp& b) {
  struct Sample {
    Vector3d p;
    double r;
  };
  const auto samples = [&](const HandGrasp& g) {
    std::vector<Sample> out;
    for (const hand::PlacedShape& ps :
         hand::ShapePoses(hand, hand::LinkPoses(hand, g.X_WH(), g.joints))) {
      const sim::ConvexShape& shape = hand.links()[ps.link].shapes[ps.shape].shape;
      if (const auto* c = std::get_if<sim::Capsule>(&shape)) {
        for (int i = 0; i <= 40; ++i)
          out.push_back({ps.X_WS * Vector3d(0, 0, c->half_length() * (2.0 * i / 40 - 1)), c->radius()});
      } else {
        const auto& r = std::get<sim::Rss>(shape);
        for (int i = 0; i <= 40; ++i)
          for (int j = 0; j <= 20; ++j)
            out.push_back({ps.X_WS * Vector3d(r.half_x() * (2.0 * i / 40 - 1),
                                              r.half_y() * (2.0 * j / 20 - 1), 0),
                           r.radius()});
      }
    }
    return out;
  };
  const std::vector<Sample> sa = samples(a), sb = samples(b);
  double best = 1e9;
  for (const Sample& x : sa)
    for (const Sample& y : sb) best = std::min(best, (x.p - y.p).norm() - x.r - y.r);
  return best;
}

TEST(TwoHands, RejectPairsWhoseHandsTouchAndKeepOnlyPairsThatClearEachOther) {
  // both grippers aimed at one spot: most pairs overlap, a few stack one above the other
  TwoHandSettings pairs;
  pairs.exhaustive = true;
  const TwoHandResult r = PlanBar(0.1, 0.1, 12, pairs);
  ASSERT_GT(r.first_candidates, 0);
  ASSERT_GT(r.pairs.summary.rejections.count("hands touch each other"), 0u);
  const hand::HandModel gripper = testing::Gripper();
  constexpr double kSpacing = 2e-3;
  int touching = 0;
  for (const GraspResult& g : r.pairs.grasps) {
    ASSERT_TRUE(g.pair);
    const double sampled = SampledHandGap(gripper, g.pair->first, g.pair->second);
    if (g.rejection == "hands touch each other") {
      ++touching;
      EXPECT_LT(sampled, pairs.clearance + kSpacing) << g.id;
    } else {
      EXPECT_GE(sampled, pairs.clearance) << g.id;
    }
  }
  EXPECT_GT(touching, 0);
}

TEST(TwoHands, HandGapIsNegativeForOverlappingHandsAndTheDistanceForSeparatedOnes) {
  const hand::HandModel gripper = testing::Gripper();
  // closed, the fingers lean inwards: the palm plates are the outermost shapes along x
  const Eigen::VectorXd q = gripper.GetGrip("Pinch").q_closed;
  Isometry3d X_WH = Isometry3d::Identity();
  const auto at = [&](double x) {
    X_WH.translation() = Vector3d(x, 0, 0);
    return hand::LinkPoses(gripper, X_WH, q);
  };
  EXPECT_LT(HandGap(gripper, at(0), gripper, at(0.01)), 0);
  // the palm plates (half extent 0.035 + 0.005 radius along x) are the nearest shapes 0.5 m apart
  EXPECT_NEAR(HandGap(gripper, at(0), gripper, at(0.5)), 0.5 - 2 * 0.04, 1e-9);
}

TEST(TwoHands, ScoreTheUnionOnTheHullOfTheConcatenatedContacts) {
  TwoHandSettings pairs;
  pairs.exhaustive = true;
  const TwoHandResult r = PlanBar(0.1, -0.1, 12, pairs);
  int checked = 0;
  for (const GraspResult& g : r.pairs.grasps) {
    if (!g.usable()) continue;
    std::vector<Contact> all = g.pair->first.contacts;
    all.insert(all.end(), g.pair->second.contacts.begin(), g.pair->second.contacts.end());
    ASSERT_EQ(all.size(), g.contacts.size());
    const GraspQuality q = EvaluateGraspReference(all, g.quality);
    EXPECT_NEAR(q.epsilon, g.epsilon, 1e-9);
    // and from the grasps.json record alone, as `graspsim quality` reads it
    const std::string json = GraspsJson(RunInfo{}, Summarize({g}), {g});
    const std::size_t at = json.find("\"grasps\"");
    ASSERT_NE(at, std::string::npos);
    const std::vector<GraspResult> back = ParseGraspsJson(json, "pair.json");
    ASSERT_EQ(back.size(), 1u);
    ASSERT_TRUE(back[0].pair);
    EXPECT_EQ(back[0].pair->second.joints, g.pair->second.joints);
    EXPECT_EQ(back[0].pair->first.contacts.size(), g.pair->first.contacts.size());
    const GraspQuality again = EvaluateGraspReference(back[0].contacts, back[0].quality);
    EXPECT_NEAR(again.epsilon, g.epsilon, 1e-9);
    ++checked;
  }
  EXPECT_GT(checked, 0);
}

TEST(TwoHands, GiveTheSamePairsWhateverTheThreadCount) {
  TwoHandSettings pairs;
  pairs.candidates = 4;
  pairs.refine = 2;
  const TwoHandResult one = PlanBar(0.1, -0.1, 12, pairs, 1);
  const TwoHandResult three = PlanBar(0.1, -0.1, 12, pairs, 3);
  ASSERT_EQ(one.pairs.grasps.size(), three.pairs.grasps.size());
  ASSERT_GT(one.pairs.grasps.size(), 0u);
  EXPECT_EQ(one.pairs.summary.samples, three.pairs.summary.samples);
  for (std::size_t i = 0; i < one.pairs.grasps.size(); ++i) {
    const GraspResult& a = one.pairs.grasps[i];
    const GraspResult& b = three.pairs.grasps[i];
    EXPECT_EQ(a.id, b.id);
    EXPECT_EQ(a.epsilon, b.epsilon);
    EXPECT_EQ(a.rejection, b.rejection);
    EXPECT_EQ(a.pair->second.p_WH, b.pair->second.p_WH);
    EXPECT_EQ(a.pair->second.joints, b.pair->second.joints);
  }
}

TEST(TwoHands, FindTheBestPairOfExhaustivePairingFromTheMostPromisingOnes) {
  // 20 samples per hand: exhaustive pairing scores every candidate pair, the promising one
  // 4 x 4 of them and then coordinate ascent from the best 2
  TwoHandSettings all;
  all.exhaustive = true;
  TwoHandSettings promising;
  promising.candidates = 4;
  promising.refine = 2;
  const TwoHandResult e = PlanBar(0.12, -0.09, 20, all);
  const TwoHandResult p = PlanBar(0.12, -0.09, 20, promising);
  ASSERT_GT(Usable(e.pairs), 0);
  ASSERT_GT(Usable(p.pairs), 0);
  EXPECT_LT(p.pairs.summary.samples, e.pairs.summary.samples);
  EXPECT_EQ(p.pairs.grasps.front().id, e.pairs.grasps.front().id);
  EXPECT_EQ(p.pairs.grasps.front().epsilon, e.pairs.grasps.front().epsilon);
}

// The mirror image about the world's yz plane (x -> -x) of a palm pose, for a hand mirrored
// about its palm's x axis (hand::MirrorHand): X' = S X M.
Isometry3d Mirrored(const Isometry3d& X) {
  const Matrix3d S = Vector3d(-1, 1, 1).asDiagonal();
  Isometry3d out = Isometry3d::Identity();
  out.linear() = S * X.linear() * S;
  out.translation() = S * X.translation();
  return out;
}

TEST(TwoHands, GiveMirroredBestPairsForMirroredHandsAndApproachesOnASymmetricPart) {
  // the first gripper at x = +0.1, its mirror image at x = -0.1; second-hand sample i is the
  // mirror image of first-hand sample i, so pair (i, j) mirrors to pair (j, i)
  const int n = 12;
  const hand::HandModel right = testing::Gripper();
  const hand::HandModel left = hand::MirrorHand(right);
  PlanRequest first = BarRequest(Vector3d(0.1, 0, 0.1), n);
  PlanRequest second = BarRequest(Vector3d(-0.1, 0, 0.1), n);
  TwoHandSettings pairs;
  pairs.exhaustive = true;
  const Planner p1(first, right), p2(second, left);
  const Vector3d d2 = p2.approach().d_W;
  const Matrix3d R0 = p2.StartPalmPose(0).linear();
  for (int i = 0; i < n; ++i) {
    const double roll = DrawSample(first.settings.seed, i).roll;
    const Isometry3d target = Mirrored(p1.StartPalmPose(roll));
    const Eigen::AngleAxisd turn(target.linear() * R0.transpose());
    const double mirrored = turn.angle() * (turn.axis().dot(d2) >= 0 ? 1 : -1);
    ASSERT_TRUE(p2.StartPalmPose(mirrored).isApprox(target, 1e-9)) << "roll " << roll;
    pairs.first_rolls.push_back(roll);
    pairs.second_rolls.push_back(mirrored);
  }
  const TwoHandResult r = PlanTwoHands(first, right, second, left, pairs);
  std::map<int, const GraspResult*> by_id;
  for (const GraspResult& g : r.pairs.grasps) by_id[g.id] = &g;
  ASSERT_GT(Usable(r.pairs), 2);
  for (int k = 0; k < 3; ++k) {
    const GraspResult& g = r.pairs.grasps[k];
    ASSERT_TRUE(g.usable());
    const int mirror_id = g.pair->second.id * n + g.pair->first.id;
    ASSERT_TRUE(by_id.count(mirror_id)) << "pair " << g.id;
    const GraspResult& m = *by_id[mirror_id];
    EXPECT_TRUE(m.usable());
    EXPECT_NEAR(m.epsilon, g.epsilon, 1e-9 + 1e-6 * g.epsilon);
    EXPECT_TRUE(m.pair->first.X_WH().isApprox(Mirrored(g.pair->second.X_WH()), 1e-6));
    EXPECT_TRUE(m.pair->second.X_WH().isApprox(Mirrored(g.pair->first.X_WH()), 1e-6));
  }
}

TEST(TwoHands, RejectRequestsThatDoNotShareThePartOrTheQuality) {
  const hand::HandModel gripper = testing::Gripper();
  PlanRequest first = BarRequest(Vector3d(0.1, 0, 0.1), 4);
  PlanRequest second = BarRequest(Vector3d(-0.1, 0, 0.1), 4);
  second.quality.torque_scale = 0.1;
  EXPECT_THROW(PlanTwoHands(first, gripper, second, gripper, {}), InputError);
  second = BarRequest(Vector3d(-0.1, 0, 0.1), 4);
  first.settings.grasps.reset();
  first.settings.time_s = 1.0;
  EXPECT_THROW(PlanTwoHands(first, gripper, second, gripper, {}), InputError);
}

}  // namespace
}  // namespace graspsim::planner
