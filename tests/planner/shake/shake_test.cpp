// The shake test on a two-pad hand and a box, where the answers follow from statics: a box
// squeezed between two opposing pads holds when friction can carry its weight and falls when it
// cannot (the squeeze capped by the joints' torque), opened or one-sided grasps fall, a heavier
// box slips more, and the test is deterministic whatever the thread count.
#include "planner/shake/shake.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "hand/hand_model.h"
#include "hand/kinematics.h"
#include "planner/shake/shake_rig.h"
#include "tests/planner/shake/pad_hand.h"
#include "tests/planner/shake/same_outcome.h"
#include "sim/error.h"

namespace graspsim::planner {
namespace {

ShakePart BoxPart(double mass) {
  ShakePart p;
  p.mesh = Box(0.02);
  p.mass = mass;
  return p;
}

ShakeParams FastParams(double mu) {
  ShakeParams p;
  p.mode = ShakeMode::kExactMesh;
  p.timestep_s = 1.0 / 240;
  p.mu = mu;
  p.duration_s = 0.3;
  p.oscillation_s = 0.5;
  return p;
}

ShakeParams LinksParams(double mu) {
  ShakeParams p = FastParams(mu);
  p.mode = ShakeMode::kExactLinks;
  p.timestep_s = kLinksTimestep;
  p.solver_iterations = kLinksSolverIterations;
  return p;
}

TEST(ShakeTest, BoxSqueezedWithAmpleFrictionHoldsInAllSixDirections) {
  // squeeze 1.4 m (g + a) / mu = 5.2 N, carried by friction 2 mu (F/2) = 4.1 N > m g = 2 N
  const ShakeReport r = ShakeTestReport(PadHand(), PadGrasp(), BoxPart(0.2), FastParams(0.8));
  ASSERT_EQ(r.phases.size(), 7u);
  for (const ShakePhase& ph : r.phases) EXPECT_FALSE(ph.fell_at_s) << ph.name;
  EXPECT_TRUE(r.outcome.passed) << r.outcome.verdict;
  EXPECT_FALSE(r.outcome.time_to_fall_s);
  EXPECT_EQ(r.outcome.verdict.rfind("held", 0), 0u) << r.outcome.verdict;
  // the joints yield a little under the load along the pads (2 N at 1 N m / rad on a 40 mm arm)
  EXPECT_LT(r.outcome.slip_m, 0.005);
  EXPECT_LT(r.outcome.slip_angle_rad, 0.1);
  EXPECT_EQ(r.outcome.contacts_planned, 2);
  EXPECT_EQ(r.outcome.contacts_touching_at_end, 2);
  // the fingers' strength gives each trial the squeeze its load needs
  EXPECT_EQ(r.outcome.strength_limited_trials, 0);
  for (const ShakePhase& ph : r.phases) EXPECT_DOUBLE_EQ(ph.grip_needed_n, ph.squeeze_n) << ph.name;
  EXPECT_EQ(r.outcome.collision_shape, "exact mesh");
  EXPECT_LT(r.outcome.max_contact_offset_m, 1e-9);  // the contacts lie on the box's faces
  EXPECT_NEAR(r.outcome.squeeze_n, 1.4 * 0.2 * (9.81 + 5) / 0.8, 1e-9);
}

TEST(ShakeTest, BoxFallsWhenFrictionCannotCarryItsWeight) {
  // the squeeze 1.4 m (g + a) / mu = 207 N is capped by the joints: 70% of 1 N m / 40 mm =
  // 17.5 N per pad, so friction carries at most 2 mu 17.5 N = 1.75 N of the weight m g = 4.9 N
  const ShakeParams p = FastParams(0.05);
  const ShakeReport r = ShakeTestReport(PadHand(), PadGrasp(), BoxPart(0.5), p);
  EXPECT_FALSE(r.outcome.passed);
  ASSERT_TRUE(r.outcome.time_to_fall_s);
  // gravity along the pads' axis (palm x) is carried by the pads' normal force, not friction
  EXPECT_FALSE(r.phases[0].fell_at_s);
  EXPECT_FALSE(r.phases[1].fell_at_s);
  // along y the weight must be carried by friction: it slides off
  ASSERT_TRUE(r.phases[2].fell_at_s);
  EXPECT_TRUE(r.phases[3].fell_at_s);
  EXPECT_DOUBLE_EQ(*r.outcome.time_to_fall_s, *r.phases[2].fell_at_s);
  EXPECT_EQ(r.outcome.failed_phase, "+y");
  EXPECT_FALSE(r.outcome.while_squeezing);
  EXPECT_GT(r.outcome.slip_direction_H.y(), 0.9);  // it slides along the gravity, palm +y
  EXPECT_NE(r.outcome.verdict.find("slipped under gravity along palm +y"), std::string::npos)
      << r.outcome.verdict;
  // net acceleration >= (m g - 2.5 N) / m = 4.8 m/s^2 after the ramp (a bound that also holds
  // for 1.75 N): falls 10 mm within sqrt(2 * 0.01 / 4.8) + ramp < 0.11 s of gravity
  const double t_gravity = *r.phases[2].fell_at_s - r.phases[2].start_s - p.settle_s;
  EXPECT_GT(t_gravity, 0);
  EXPECT_LT(t_gravity, std::sqrt(2 * p.slip_m / 4.8) + p.ramp_s);
  EXPECT_GE(r.outcome.slip_m, p.slip_m);
  // and the verdict says why: the +y trial's load needs 1.4 m g / mu = 137 N of squeeze, the
  // joints' strength gives 2 x 17.5 N
  EXPECT_NEAR(r.phases[2].grip_needed_n, 1.4 * 0.5 * 9.81 / 0.05, 1.0);
  EXPECT_NEAR(r.phases[2].squeeze_n, 35.0, 0.5);
  EXPECT_GE(r.outcome.strength_limited_trials, 2);  // +y and -y at least
  EXPECT_EQ(r.outcome.grip_needed_n, std::max_element(r.phases.begin(), r.phases.end(),
                                                      [](const ShakePhase& a, const ShakePhase& b) {
                                                        return a.grip_needed_n < b.grip_needed_n;
                                                      })->grip_needed_n);
  EXPECT_NE(r.outcome.verdict.find("the fingers' strength gives 35.0 N"), std::string::npos)
      << r.outcome.verdict;
}

TEST(ShakeTest, EachTrialIsSqueezedAsHardAsItsLoadNeedsAtTheContacts) {
  // a person's grip for the load at each digit (ShakeParams::grip_safety): gravity along the
  // pads' axis is carried by their normal forces, so the far pad only has to stay on (a squeeze
  // of m g); across it by friction with the 40% margin at each pad (1.4 m g / mu); the shake
  // adds its amplitude (1.4 m (g + a) / mu)
  // (the links mode with its grip for each trial alone: ShakeParams::task_grip off)
  for (const ShakeMode mode : {ShakeMode::kExactMesh, ShakeMode::kExactLinks}) {
    ShakeParams p = mode == ShakeMode::kExactMesh ? FastParams(0.8) : LinksParams(0.8);
    p.task_grip = false;
    const double m = 0.2;
    const ShakeReport r = ShakeTestReport(PadHand(), PadGrasp(), BoxPart(m), p);
    ASSERT_EQ(r.phases.size(), 7u);
    EXPECT_NEAR(r.phases[0].squeeze_n, m * 9.81, 1e-6) << r.phases[0].name;
    EXPECT_NEAR(r.phases[1].squeeze_n, m * 9.81, 1e-6) << r.phases[1].name;
    for (int k = 2; k < 6; ++k)
      EXPECT_NEAR(r.phases[k].squeeze_n, 1.4 * m * 9.81 / 0.8, 1e-6) << r.phases[k].name;
    EXPECT_NEAR(r.phases[6].squeeze_n, 1.4 * m * (9.81 + 5) / 0.8, 1e-6);
    EXPECT_DOUBLE_EQ(r.outcome.squeeze_n, r.phases[6].squeeze_n);
    // twice the mass, twice the grip (the caps are far)
    const ShakeReport heavy = ShakeTestReport(PadHand(), PadGrasp(), BoxPart(2 * m), p);
    for (int k = 0; k < 7; ++k)
      EXPECT_NEAR(heavy.phases[k].squeeze_n, 2 * r.phases[k].squeeze_n, 1e-6) << r.phases[k].name;
  }
}

TEST(ShakeLinks, TheGripIsSetForTheWholeTestsLargestLoad) {
  // a person grips for the task (ShakeParams::task_grip): every trial presses the squeeze of the
  // test's largest field, the shake's 1.4 m (g + a) / mu, also the trials of gravity alone
  const ShakeParams p = LinksParams(0.8);
  ASSERT_TRUE(p.task_grip);
  const double m = 0.2;
  const ShakeReport r = ShakeTestReport(PadHand(), PadGrasp(), BoxPart(m), p);
  ASSERT_EQ(r.phases.size(), 7u);
  for (const ShakePhase& ph : r.phases)
    EXPECT_NEAR(ph.squeeze_n, 1.4 * m * (9.81 + 5) / 0.8, 1e-6) << ph.name;
  EXPECT_TRUE(r.outcome.passed) << r.outcome.verdict;
}

TEST(ShakeLinks, DrivesThatFollowTheLoadHoldThePartStillerThanTheirStiffnessAlone) {
  // gravity along the pads' axis: the near pad pushes the weight back at once instead of
  // yielding until its stiffness does (ShakeParams::follow_load)
  ShakeParams p = LinksParams(0.8);
  const ShakeReport follow = ShakeTestReport(PadHand(), PadGrasp(), BoxPart(0.5), p);
  p.follow_load = false;
  const ShakeReport stiff = ShakeTestReport(PadHand(), PadGrasp(), BoxPart(0.5), p);
  EXPECT_TRUE(follow.outcome.passed) << follow.outcome.verdict;
  EXPECT_LT(follow.phases[0].slip_m, 0.5 * stiff.phases[0].slip_m);
  EXPECT_LT(follow.phases[1].slip_m, 0.5 * stiff.phases[1].slip_m);
}

TEST(ShakeTest, GripReflexTightensTheSqueezeAfterASlip) {
  // a grip below the slip force (grip_safety 0.9: friction carries 90% of the weight), its load
  // held by the drives' stiffness (follow_load off), lets the box slide under gravity across the
  // pads at about 0.1 g; the reflex (links mode), quickened here to 20 ms and a 20 ms rise,
  // raises the squeeze to 70% of the caps and the slide beyond the slip that set it off is cut,
  // where without it the box falls. (At grip_safety 1, at the slip force, the box now stays:
  // its creep there was the pads rolling, which the patch's rolling resistance stops.)
  ShakeParams p = LinksParams(0.3);
  p.grip_safety = 0.9;
  p.reflex_latency_s = 0.02;
  p.reflex_rise_s = 0.02;
  p.follow_load = false;
  p.duration_s = 1.0;
  p.oscillation_s = 0;
  const ShakeReport reflex = ShakeTestReport(PadHand(), PadGrasp(), BoxPart(0.2), p);
  p.grip_reflex = false;
  const ShakeReport steady = ShakeTestReport(PadHand(), PadGrasp(), BoxPart(0.2), p);
  EXPECT_EQ(steady.outcome.reflex_trials, 0);
  EXPECT_GE(reflex.outcome.reflex_trials, 1);
  for (std::size_t k = 0; k < reflex.phases.size(); ++k) {
    const ShakePhase& a = reflex.phases[k];
    if (!a.reflex_at_s) continue;
    // set off by a slip once gravity acted, never during the squeeze
    EXPECT_GT(*a.reflex_at_s, a.start_s + p.settle_s) << a.name;
    EXPECT_LT(a.slip_m - p.reflex_slip_m, 0.75 * (steady.phases[k].slip_m - p.reflex_slip_m))
        << a.name;
  }
}

TEST(ShakeTest, SqueezeBeyondTheJointCapsIsScaledDownAsAWhole) {
  // a 200 N squeeze asked for: each pad's joint (1 N m on a 40 mm arm) may give 70% of its cap
  // to it, 17.5 N per pad, so the squeeze is 35 N; clamping each joint alone would report 200 N
  ShakeParams p = FastParams(0.8);
  p.min_grip_force_n = 200;
  const ShakeReport r = ShakeTestReport(PadHand(), PadGrasp(), BoxPart(0.2), p);
  EXPECT_NEAR(r.outcome.squeeze_n, 2 * 0.7 * 1.0 / 0.04, 1e-6);
  EXPECT_TRUE(r.outcome.passed) << r.outcome.verdict;
}

TEST(ShakeTest, RecordsThePartsMotionRelativeToThePalmWithoutChangingTheOutcome) {
  const ShakeParams quiet = FastParams(0.05);
  ShakeParams recorded = quiet;
  recorded.record_period_s = 0.05;
  const ShakeReport a = ShakeTestReport(PadHand(), PadGrasp(), BoxPart(0.5), quiet);
  const ShakeReport b = ShakeTestReport(PadHand(), PadGrasp(), BoxPart(0.5), recorded);
  EXPECT_TRUE(a.trajectory.empty());
  EXPECT_EQ(a.outcome.verdict, b.outcome.verdict);
  EXPECT_EQ(a.outcome.slip_m, b.outcome.slip_m);
  ASSERT_FALSE(b.trajectory.empty());
  // each phase starts at the grasp (no motion) and its frames are in time order
  for (std::size_t i = 0; i < b.phases.size(); ++i) {
    const auto first = std::find_if(b.trajectory.begin(), b.trajectory.end(),
                                    [&](const ShakeFrame& f) { return f.phase == static_cast<int>(i); });
    ASSERT_NE(first, b.trajectory.end()) << b.phases[i].name;
    EXPECT_DOUBLE_EQ(first->t_s, b.phases[i].start_s);
    EXPECT_TRUE(first->D_W.isApprox(Eigen::Isometry3d::Identity(), 1e-12));
  }
  for (std::size_t k = 1; k < b.trajectory.size(); ++k)
    EXPECT_GE(b.trajectory[k].t_s, b.trajectory[k - 1].t_s);
  // the phase +y falls: its last frame is the fall, the box moved more than the slip limit along
  // palm +y (the palm is the world frame here), and gravity pointed that way
  const ShakePhase& fell = b.phases[2];
  ASSERT_TRUE(fell.fell_at_s);
  const ShakeFrame* last = nullptr;
  for (const ShakeFrame& f : b.trajectory)
    if (f.phase == 2) last = &f;
  ASSERT_NE(last, nullptr);
  EXPECT_DOUBLE_EQ(last->t_s, *fell.fell_at_s);
  EXPECT_GT(last->D_W.translation().y(), recorded.slip_m);
  EXPECT_GT(last->gravity_W.y(), 0);
  // about one frame per period (plus each phase's first and last)
  const double timeline = b.phases.back().start_s + recorded.settle_s + recorded.oscillation_s;
  EXPECT_LE(b.trajectory.size(), timeline / recorded.record_period_s + 2 * b.phases.size());
}

GraspResult OpenedPadGrasp() {
  GraspResult g = PadGrasp();
  g.joints << -0.3, 0.3;  // both pads 12 mm off the faces
  return g;
}

TEST(ShakeTest, RecordingTheStripsMomentsLeavesEveryOutcomeBitwiseTheSame) {
  for (ShakeMode mode : {ShakeMode::kExactMesh, ShakeMode::kConvexHull}) {
    ShakeParams quiet = FastParams(0.8);
    quiet.mode = mode;
    ShakeParams recorded = quiet;
    recorded.record_strip = true;
    for (const GraspResult& g : {PadGrasp(), OpenedPadGrasp()}) {
      const ShakeReport a = ShakeTestReport(PadHand(), g, BoxPart(0.2), quiet);
      const ShakeReport b = ShakeTestReport(PadHand(), g, BoxPart(0.2), recorded);
      ExpectBitwiseSameOutcome(a.outcome, b.outcome);
      ASSERT_EQ(a.phases.size(), b.phases.size());
      for (std::size_t i = 0; i < a.phases.size(); ++i) {
        EXPECT_EQ(a.phases[i].slip_m, b.phases[i].slip_m) << i;
        EXPECT_EQ(a.phases[i].fell_at_s, b.phases[i].fell_at_s) << i;
        EXPECT_EQ(a.phases[i].contacts_touching_at_end, b.phases[i].contacts_touching_at_end) << i;
      }
      EXPECT_TRUE(a.outcome.strip_frames.empty());
      EXPECT_EQ(b.outcome.strip_frames.size(), 3u);
      EXPECT_TRUE(b.trajectory.empty());  // only the three moments are kept
    }
  }
}

TEST(ShakeTest, StripOfAHeldGraspIsTheStartTheLargestSlipAndTheEndOfTheTest) {
  ShakeParams p = FastParams(0.8);
  p.record_strip = true;
  const ShakeReport r = ShakeTestReport(PadHand(), PadGrasp(), BoxPart(0.2), p);
  ASSERT_TRUE(r.outcome.passed) << r.outcome.verdict;
  const std::vector<ShakeMoment>& m = r.outcome.strip_frames;
  ASSERT_EQ(m.size(), 3u);
  EXPECT_EQ(m[0].label, "start");
  EXPECT_EQ(m[0].t_s, 0.0);
  EXPECT_EQ(m[0].phase, "+x");
  EXPECT_TRUE(m[0].D_W.isApprox(Eigen::Isometry3d::Identity(), 1e-15));
  EXPECT_EQ(m[1].label, "worst");
  EXPECT_EQ(m[1].t_s, r.outcome.worst_time_s);
  // the largest slip or turn of the test, whichever is nearer its limit
  EXPECT_TRUE(m[1].slip_m == r.outcome.slip_m || m[1].slip_angle_rad == r.outcome.slip_angle_rad);
  EXPECT_NEAR(m[1].D_W.translation().norm(), m[1].slip_m, 1e-12);  // the palm is the world here
  EXPECT_EQ(m[2].label, "end");
  EXPECT_EQ(m[2].phase, "oscillate");
  EXPECT_NEAR(m[2].t_s, r.phases.back().start_s + p.settle_s + p.oscillation_s, 1e-9);
}

TEST(ShakeTest, StripOfAFailedGraspIsItsFailingTrialsStartItsFallAndThePartAfterIt) {
  ShakeParams p = FastParams(0.8);
  p.record_strip = true;
  const ShakeReport r = ShakeTestReport(PadHand(), OpenedPadGrasp(), BoxPart(0.2), p);
  ASSERT_FALSE(r.outcome.passed);
  ASSERT_TRUE(r.outcome.time_to_fall_s);
  const std::vector<ShakeMoment>& m = r.outcome.strip_frames;
  ASSERT_EQ(m.size(), 3u);
  const ShakePhase& failed = r.phases[0];  // +x: nothing holds the box that way
  EXPECT_EQ(m[0].label, "start");
  EXPECT_EQ(m[0].phase, r.outcome.failed_phase);
  EXPECT_EQ(m[0].t_s, failed.start_s);
  EXPECT_EQ(m[1].label, "fell");
  EXPECT_EQ(m[1].t_s, *r.outcome.time_to_fall_s);
  EXPECT_GT(m[1].slip_m, p.slip_m);
  // run on unjudged for strip_after_fall_s: the box has fallen along palm +x onto the far pad,
  // which stood 12 mm off its face and yields a little under it (its squeeze is m g here)
  EXPECT_EQ(m[2].label, "after fall");
  EXPECT_NEAR(m[2].t_s, m[1].t_s + p.strip_after_fall_s, 1e-9);
  EXPECT_GE(m[2].slip_m, m[1].slip_m);
  EXPECT_GT(m[2].D_W.translation().x(), 0.011);
  EXPECT_LT(m[2].D_W.translation().x(), 0.015);
  EXPECT_GT(m[2].D_W.translation().x(), m[1].D_W.translation().x());
}

TEST(ShakeTest, GraspWhoseFingersAreOpenedFalls) {
  // the planned grasp with both joints opened by 0.3 rad
  const ShakeParams p = FastParams(0.8);
  const ShakeReport r = ShakeTestReport(PadHand(), OpenedPadGrasp(), BoxPart(0.2), p);
  EXPECT_FALSE(r.outcome.passed);
  ASSERT_TRUE(r.outcome.time_to_fall_s);
  // the first direction the palm cannot carry (+x: away from the pads' gap, nothing there)
  ASSERT_TRUE(r.phases[0].fell_at_s);
  const double t_gravity = *r.phases[0].fell_at_s - r.phases[0].start_s - p.settle_s;
  EXPECT_LT(t_gravity, std::sqrt(2 * p.slip_m / p.gravity) + p.ramp_s);  // free fall
  for (int i = 2; i < 5; ++i) EXPECT_TRUE(r.phases[i].fell_at_s) << r.phases[i].name;
  EXPECT_LT(r.outcome.contacts_touching_at_end, 2);
}

TEST(ShakeTest, HeavierPartSlipsMoreWithTheSameGrasp) {
  // squeeze grows with the weight until the joints' torque caps it (25 N per pad): the 0.2 kg
  // box is held, the 3 kg one (needs 2 mu F >= m g = 29 N, has 25 N) is not
  const ShakeParams p = FastParams(0.5);
  const ShakeOutcome light = ShakeTest(PadHand(), PadGrasp(), BoxPart(0.2), p);
  const ShakeOutcome heavy = ShakeTest(PadHand(), PadGrasp(), BoxPart(3.0), p);
  EXPECT_TRUE(light.passed) << light.verdict;
  EXPECT_FALSE(heavy.passed) << heavy.verdict;
  EXPECT_GT(heavy.slip_m, light.slip_m);
  EXPECT_GT(heavy.squeeze_n, light.squeeze_n);
}

TEST(ShakeTest, OneSidedContactPushesThePartOutOfTheHand) {
  // only the left pad touches (the right one opened by 0.3 rad): its squeeze shoves the part
  // away along +x, slowly while the fingers close gently in the settle, and out of the hand
  // within 0.1 s once gravity acts and the drives follow at their holding speed
  GraspResult g = PadGrasp();
  g.joints << 0.0, 0.3;
  g.contacts.pop_back();
  const ShakeParams p = FastParams(0.8);
  const ShakeReport r = ShakeTestReport(PadHand(), g, BoxPart(0.2), p);
  EXPECT_FALSE(r.outcome.passed);
  EXPECT_EQ(r.outcome.failed_phase, "+x");
  ASSERT_TRUE(r.outcome.time_to_fall_s.has_value());
  EXPECT_LT(*r.outcome.time_to_fall_s, p.settle_s + 0.1) << r.outcome.verdict;
  // the left pad pushes the part along +x, away from itself
  EXPECT_GT(r.outcome.slip_direction_H.x(), 0.9);
}

TEST(ShakeTest, HullReferenceModeHoldsTheConvexBoxToo) {
  ShakeParams p = FastParams(0.8);
  p.mode = ShakeMode::kConvexHull;
  p.max_finger_force_n = 30;
  const ShakeReport r = ShakeTestReport(PadHand(), PadGrasp(), BoxPart(0.2), p);
  EXPECT_TRUE(r.outcome.passed) << r.outcome.verdict;
  EXPECT_EQ(r.outcome.collision_shape, "convex hull");
  EXPECT_LT(r.outcome.max_contact_offset_m, 1e-9);  // a box is its own hull
}

TEST(ShakeTest, IsDeterministic) {
  const ShakeParams p = FastParams(0.3);
  const ShakeOutcome a = ShakeTest(PadHand(), PadGrasp(), BoxPart(0.3), p);
  const ShakeOutcome b = ShakeTest(PadHand(), PadGrasp(), BoxPart(0.3), p);
  EXPECT_EQ(a.passed, b.passed);
  EXPECT_EQ(a.slip_m, b.slip_m);  // bitwise
  EXPECT_EQ(a.slip_angle_rad, b.slip_angle_rad);
  EXPECT_EQ(a.time_to_fall_s, b.time_to_fall_s);
  EXPECT_EQ(a.verdict, b.verdict);
}

// The links mode (ShakeMode::kExactLinks): each pad its own body on three drives capped by its
// joint through J^T. Pushing along x at the contact, 40 mm above the joint, the 1 N m joint
// holds 25 N; along z (8 mm of lever) and y (none) the pad's bones carry 100 N.
TEST(ShakeLinks, CapsEachDriveByItsJointOverItsLever) {
  const GraspResult g = PadGrasp();
  const hand::HandModel& hand = PadHand();
  shake_internal::PreparedHand h;
  h.model = &hand;
  h.X_WL = hand::LinkPoses(hand, Eigen::Isometry3d::Identity(), g.joints);
  const int left = 1;
  const std::vector<int> one = {0, 1, 0}, two = {0, 2, 0};
  const Eigen::Vector3d p(-0.02, 0, 0);
  EXPECT_NEAR(shake_internal::LinkForceCap(h, one, left, p, Eigen::Vector3d::UnitX(), ShakeParams{}),
              1.0 / 0.04, 1e-9);
  // two contact links share the joint: each gets half of it
  EXPECT_NEAR(shake_internal::LinkForceCap(h, two, left, p, Eigen::Vector3d::UnitX(), ShakeParams{}),
              0.5 / 0.04, 1e-9);
  EXPECT_EQ(shake_internal::LinkForceCap(h, one, left, p, Eigen::Vector3d::UnitY(), ShakeParams{}),
            shake_internal::kLinkForceCeiling);
  ShakeParams weak;
  weak.other_torque_nm = 0.2;
  EXPECT_NEAR(shake_internal::LinkForceCap(h, one, left, p, Eigen::Vector3d::UnitX(), weak), 5.0, 1e-9);
}

TEST(ShakeLinks, BoxSqueezedWithAmpleFrictionHoldsWithEveryContactOnTheMesh) {
  // squeeze 1.4 m (g + a) / mu = 5.2 N, carried by friction 2 mu (F/2) = 4.1 N > m g = 2 N
  const ShakeReport r = ShakeTestReport(PadHand(), PadGrasp(), BoxPart(0.2), LinksParams(0.8));
  ASSERT_EQ(r.phases.size(), 7u);
  EXPECT_TRUE(r.outcome.passed) << r.outcome.verdict;
  EXPECT_LT(r.outcome.slip_m, 0.005);
  EXPECT_EQ(r.outcome.contacts_touching_at_end, 2);
  EXPECT_EQ(r.outcome.collision_shape, "exact mesh");
  EXPECT_LT(r.outcome.max_contact_offset_m, 1e-9);
  EXPECT_NEAR(r.outcome.squeeze_n, 1.4 * 0.2 * (9.81 + 5) / 0.8, 1e-9);
}

TEST(ShakeLinks, BoxFallsWhereFrictionAtTheCappedSqueezeCannotCarryItsWeight) {
  // 207 N asked, 70% of the 25 N cap given (17.5 N a pad): friction carries 1.75 N of 4.9 N
  const ShakeReport r = ShakeTestReport(PadHand(), PadGrasp(), BoxPart(0.5), LinksParams(0.05));
  EXPECT_NEAR(r.outcome.squeeze_n, 2 * 0.7 * 25, 1e-9);
  EXPECT_FALSE(r.outcome.passed);
  // along the pads' axis the normal force carries it, within the 25 N cap
  EXPECT_FALSE(r.phases[0].fell_at_s);
  EXPECT_FALSE(r.phases[1].fell_at_s);
  EXPECT_TRUE(r.phases[2].fell_at_s);
  EXPECT_EQ(r.outcome.failed_phase, "+y");
  EXPECT_GT(r.outcome.slip_direction_H.y(), 0.9);
}

TEST(ShakeLinks, HeavierPartSlipsMoreAndOpenedOrOneSidedGraspsFall) {
  const ShakeParams p = LinksParams(0.5);
  // 0.2 kg held; 3 kg needs 2 mu F >= 29 N of a squeeze capped at 35 N: 17.5 N
  const ShakeOutcome light = ShakeTest(PadHand(), PadGrasp(), BoxPart(0.2), p);
  const ShakeOutcome heavy = ShakeTest(PadHand(), PadGrasp(), BoxPart(3.0), p);
  EXPECT_TRUE(light.passed) << light.verdict;
  EXPECT_FALSE(heavy.passed) << heavy.verdict;
  EXPECT_GT(heavy.slip_m, light.slip_m);
  // pads 12 mm off the faces: an unloaded drive advances at most 70% of its 2 mm hold span
  const ShakeReport opened = ShakeTestReport(PadHand(), OpenedPadGrasp(), BoxPart(0.2), p);
  EXPECT_FALSE(opened.outcome.passed);
  ASSERT_TRUE(opened.phases[0].fell_at_s);
  EXPECT_EQ(opened.outcome.contacts_touching_at_end, 0);
  // only the left pad touches: it pushes the hand away from the part, which leaves along +x
  GraspResult one = PadGrasp();
  one.joints << 0.0, 0.3;
  one.contacts.pop_back();
  const ShakeReport r = ShakeTestReport(PadHand(), one, BoxPart(0.2), p);
  EXPECT_FALSE(r.outcome.passed);
  EXPECT_EQ(r.outcome.failed_phase, "+x");
  EXPECT_GT(r.outcome.slip_direction_H.x(), 0.9);
}

// ShakeGrasps on 1 and on 3 threads, expected bitwise equal and equal to one test per grasp;
// returns the 1-thread reports.
std::vector<ShakeReport> ExpectTheSameOnOneAndThreeThreads(const ShakeHands& hands,
                                                           const std::vector<GraspResult>& grasps,
                                                           const ShakePart& part,
                                                           const ShakeParams& p) {
  const std::vector<ShakeReport> one = ShakeGrasps(hands, grasps, part, p, 1);
  const std::vector<ShakeReport> three = ShakeGrasps(hands, grasps, part, p, 3);
  EXPECT_EQ(one.size(), grasps.size());
  EXPECT_EQ(three.size(), grasps.size());
  for (std::size_t i = 0; i < grasps.size() && i < one.size() && i < three.size(); ++i) {
    EXPECT_EQ(one[i].outcome.passed, three[i].outcome.passed) << i;
    EXPECT_EQ(one[i].outcome.slip_m, three[i].outcome.slip_m) << i;  // bitwise
    EXPECT_EQ(one[i].outcome.slip_angle_rad, three[i].outcome.slip_angle_rad) << i;
    EXPECT_EQ(one[i].outcome.verdict, three[i].outcome.verdict) << i;
    // and each is what a single test of that grasp gives
    EXPECT_EQ(one[i].outcome.slip_m, ShakeTest(hands, grasps[i], part, p).slip_m) << i;
  }
  return one;
}

TEST(ShakeTest, ShakesManyGraspsTheSameWhateverTheThreadCount) {
  std::vector<GraspResult> grasps;
  for (int i = 0; i < 5; ++i) {
    GraspResult g = PadGrasp();
    g.id = i;
    g.joints << -0.05 * i, 0.0;  // the left pad opened more and more
    grasps.push_back(g);
  }
  const std::vector<ShakeReport> one =
      ExpectTheSameOnOneAndThreeThreads(PadHand(), grasps, BoxPart(0.3), FastParams(0.5));
  ASSERT_EQ(one.size(), grasps.size());
  // the grasp as planned holds; opened by 0.2 rad (8 mm off the face) it does not
  EXPECT_TRUE(one[0].outcome.passed) << one[0].outcome.verdict;
  EXPECT_FALSE(one[4].outcome.passed) << one[4].outcome.verdict;
}

TEST(ShakeLinks, ShakesManyGraspsTheSameWhateverTheThreadCount) {
  std::vector<GraspResult> grasps;
  for (int i = 0; i < 3; ++i) {
    GraspResult g = PadGrasp();
    g.id = i;
    g.joints << -0.075 * i, 0.0;
    grasps.push_back(g);
  }
  // (at the exact mode's coarser step, which the pads' solver also holds: a quarter of the cost)
  ShakeParams p = LinksParams(0.5);
  p.timestep_s = kExactTimestep;
  p.solver_iterations = 40;
  const std::vector<ShakeReport> one =
      ExpectTheSameOnOneAndThreeThreads(PadHand(), grasps, BoxPart(0.3), p);
  ASSERT_EQ(one.size(), grasps.size());
  EXPECT_TRUE(one[0].outcome.passed) << one[0].outcome.verdict;
  EXPECT_FALSE(one[2].outcome.passed) << one[2].outcome.verdict;  // 6 mm off the face
}

TEST(ShakeTest, RejectsJointsThatDoNotMatchTheHand) {
  GraspResult g = PadGrasp();
  g.joints = Eigen::VectorXd::Zero(3);
  try {
    ShakeTest(PadHand(), g, BoxPart(0.2), FastParams(0.8));
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("3 joint values"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("2 DOFs"), std::string::npos) << e.what();
  }
}

TEST(ShakeTest, RejectsAContactOnAnUnknownLink) {
  GraspResult g = PadGrasp();
  g.contacts[1].link = "thumb_distal";
  try {
    ShakeTest(PadHand(), g, BoxPart(0.2), FastParams(0.8));
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("contacts[1].link"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("thumb_distal"), std::string::npos) << e.what();
  }
}

TEST(ShakeTest, RejectsAPartWithoutMass) {
  EXPECT_THROW(ShakeTest(PadHand(), PadGrasp(), BoxPart(0), FastParams(0.8)), InputError);
  EXPECT_THROW(ShakeTest(PadHand(), PadGrasp(), BoxPart(NAN), FastParams(0.8)), InputError);
  ShakePart empty;
  empty.mass = 1;
  EXPECT_THROW(ShakeTest(PadHand(), PadGrasp(), empty, FastParams(0.8)), InputError);
}

TEST(ShakeTest, RejectsBadThreadCountsAndParameters) {
  EXPECT_THROW(ShakeGrasps(PadHand(), {PadGrasp()}, BoxPart(0.2), FastParams(0.8), 0), InputError);
  ShakeParams p = FastParams(0.8);
  p.bone_mass_fraction = 0.5;
  try {
    ShakeTest(PadHand(), PadGrasp(), BoxPart(0.2), p);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("bone_mass_fraction"), std::string::npos) << e.what();
  }
}

// ---- two hands ----------------------------------------------------------------------------

// A bar 40 cm long along y with a 40 x 40 mm section, centred on the origin.
ShakePart BarPart(double mass) {
  ShakePart p;
  p.mesh = Box(0.02);
  for (Eigen::Vector3d& v : p.mesh.vertices) v.y() *= 10;
  p.mass = mass;
  return p;
}

// The pad hand pinching the bar's x faces at y: its palm at (0, y, 0).
HandGrasp PadHandAt(double y) {
  const GraspResult one = PadGrasp();
  HandGrasp h;
  h.p_WH = Eigen::Vector3d(0, y, 0);
  h.joints = one.joints;
  h.contacts = one.contacts;
  for (Contact& c : h.contacts) c.p_W.y() = y;
  return h;
}

// Two pad hands pinching the bar at y = +-y: the first in the grasp's own fields, contacts the
// union (as the pair planner writes it).
GraspResult BarPair(double y) {
  GraspResult g;
  g.id = 3;
  g.pair = HandPair{PadHandAt(y), PadHandAt(-y), 0.1};
  g.p_WH = g.pair->first.p_WH;
  g.q_WH = g.pair->first.q_WH;
  g.joints = g.pair->first.joints;
  g.contacts = g.pair->first.contacts;
  g.contacts.insert(g.contacts.end(), g.pair->second.contacts.begin(),
                    g.pair->second.contacts.end());
  return g;
}

// The pair with its second hand taken away: the first hand's grasp alone.
GraspResult FirstHandAlone(const GraspResult& pair) {
  GraspResult g = pair;
  g.pair.reset();
  g.contacts = pair.pair->first.contacts;
  return g;
}

ShakeParams DefaultModeParams(double mu) {
  ShakeParams p;  // the default mode, the convex hull, at its default time step
  p.mu = mu;
  p.duration_s = 0.3;
  p.oscillation_s = 0.5;
  return p;
}

TEST(ShakeTwoHands, BarPinchedByTwoHandsHoldsWhereEitherHandAloneLetsItTurn) {
  // one pinch 15 cm from the centre of mass is an axle: the bar's weight turns it about the
  // line between the pads; two pinches 30 cm apart resist that turn with their friction
  const GraspResult pair = BarPair(0.15);
  for (ShakeMode mode : {ShakeMode::kConvexHull, ShakeMode::kExactMesh}) {
    const ShakeParams p = mode == ShakeMode::kConvexHull ? DefaultModeParams(0.8) : FastParams(0.8);
    const ShakeReport both = ShakeTestReport({PadHand(), &PadHand()}, pair, BarPart(0.3), p);
    EXPECT_TRUE(both.outcome.passed) << both.outcome.verdict;
    EXPECT_EQ(both.outcome.contacts_planned, 4);
    EXPECT_EQ(both.outcome.contacts_touching_at_end, 4);
    const ShakeReport alone = ShakeTestReport(PadHand(), FirstHandAlone(pair), BarPart(0.3), p);
    EXPECT_FALSE(alone.outcome.passed) << alone.outcome.verdict;
    EXPECT_EQ(alone.outcome.contacts_planned, 2);
    ASSERT_TRUE(alone.outcome.time_to_fall_s);
  }
}

TEST(ShakeTwoHands, SqueezeOfBothHandsIsBalancedTogether) {
  // exact mode: the total squeeze is the part's, whatever the number of hands
  const ShakeParams p = FastParams(0.8);
  const ShakeReport both = ShakeTestReport({PadHand(), &PadHand()}, BarPair(0.15), BarPart(0.3), p);
  EXPECT_NEAR(both.outcome.squeeze_n, 1.4 * 0.3 * (9.81 + 5) / 0.8, 1e-9);
  // hull mode: every contact link of both hands presses with the full spring force (symmetric)
  const ShakeReport hull =
      ShakeTestReport({PadHand(), &PadHand()}, BarPair(0.15), BarPart(0.3), DefaultModeParams(0.8));
  EXPECT_NEAR(hull.outcome.squeeze_n, 4 * 30.0, 1e-9);
}

TEST(ShakeTwoHands, ShakesPairsTheSameWhateverTheThreadCount) {
  std::vector<GraspResult> pairs;
  for (int i = 0; i < 4; ++i) {
    GraspResult g = BarPair(0.05 + 0.04 * i);
    g.id = i;
    pairs.push_back(g);
  }
  const std::vector<ShakeReport> one = ExpectTheSameOnOneAndThreeThreads(
      {PadHand(), &PadHand()}, pairs, BarPart(0.5), DefaultModeParams(0.5));
  ASSERT_EQ(one.size(), pairs.size());
}

TEST(ShakeTwoHands, RejectsAPairWithoutItsSecondHandAndAOneHandGraspWithTwo) {
  try {
    ShakeTest(PadHand(), BarPair(0.15), BarPart(0.3), FastParams(0.8));
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("grasp 3 is a two-hand grasp"), std::string::npos)
        << e.what();
  }
  EXPECT_THROW(ShakeTest({PadHand(), &PadHand()}, PadGrasp(), BoxPart(0.2), FastParams(0.8)),
               InputError);
}

TEST(ShakeTwoHands, NamesTheSecondHandsContactOnAnUnknownLink) {
  GraspResult g = BarPair(0.15);
  g.pair->second.contacts[0].link = "thumb_distal";
  try {
    ShakeTest({PadHand(), &PadHand()}, g, BarPart(0.3), FastParams(0.8));
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("grasp 3 second hand pair.second.contacts[0].link"),
              std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("thumb_distal"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace graspsim::planner
