// The shake test: a box squeezed between two opposing pads holds when friction can carry its
// weight (2 mu F > m g) and falls when it cannot; a hand that only touches holds nothing.
#include "planner/shake/shake.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "hand/hand_model.h"
#include "sim/error.h"

namespace graspsim::planner {
namespace {

// Palm below the box (15 mm gap), two one-link fingers whose capsule pads (radius 8 mm, along
// y) touch the faces x = -20 mm and x = +20 mm of a 40 mm box centred on the origin.
const char* kPadHand = R"(name: pads
units: mm
links:
  - name: palm
    finger: palm
    shapes:
      - rss: {radius: 5, half_x: 30, half_y: 10}
        position: [0, 0, -40]
  - name: left
    finger: left
    parent: palm
    joint:
      name: left_joint
      position: [-28, 0, 0]
      dofs:
        - {name: left_q, axis: [0, 1, 0], limits_deg: [-10, 10]}
    shapes:
      - capsule: {radius: 8, from: [0, -10, 0], to: [0, 10, 0]}
  - name: right
    finger: right
    parent: palm
    joint:
      name: right_joint
      position: [28, 0, 0]
      dofs:
        - {name: right_q, axis: [0, 1, 0], limits_deg: [-10, 10]}
    shapes:
      - capsule: {radius: 8, from: [0, -10, 0], to: [0, 10, 0]}
)";

sim::TriangleMesh Box(double h) {
  sim::TriangleMesh m;
  for (int i = 0; i < 8; ++i)
    m.vertices.emplace_back(i & 1 ? h : -h, i & 2 ? h : -h, i & 4 ? h : -h);
  m.triangles = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                 {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  return m;
}

GraspResult PadGrasp() {
  GraspResult g;
  g.id = 7;
  g.joints = Eigen::VectorXd::Zero(2);
  Contact a, b;
  a.p_W = {-0.02, 0, 0};
  a.n_W = {1, 0, 0};
  a.link = "left";
  b.p_W = {0.02, 0, 0};
  b.n_W = {-1, 0, 0};
  b.link = "right";
  g.contacts = {a, b};
  return g;
}

ShakePart BoxPart(double mass) {
  ShakePart p;
  p.mesh = Box(0.02);
  p.mass = mass;
  return p;
}

ShakeParams FastParams(double mu, double force) {
  ShakeParams p;
  p.mu = mu;
  p.max_finger_force_n = force;
  p.duration_s = 0.3;
  p.oscillation_s = 0.5;
  return p;
}

TEST(ShakeTest, BoxSqueezedWithAmpleFrictionHoldsInAllSixDirections) {
  const hand::HandModel hand = hand::ParseHand(kPadHand, "pads.yaml");
  // 2 mu F = 2 * 0.8 * 30 N = 48 N against m g = 1.96 N
  const ShakeReport r = ShakeTestReport(hand, PadGrasp(), BoxPart(0.2), FastParams(0.8, 30));
  ASSERT_EQ(r.phases.size(), 7u);
  for (const ShakePhase& ph : r.phases) EXPECT_FALSE(ph.fell_at_s) << ph.name;
  EXPECT_TRUE(r.outcome.passed);
  EXPECT_FALSE(r.outcome.time_to_fall_s);
  EXPECT_LT(r.outcome.slip_m, 0.002);
  EXPECT_LT(r.outcome.slip_angle_rad, 0.05);
}

TEST(ShakeTest, BoxFallsWhenFrictionCannotCarryItsWeight) {
  const hand::HandModel hand = hand::ParseHand(kPadHand, "pads.yaml");
  // 2 mu F = 2 * 0.05 * 10 N = 1 N against m g = 4.9 N
  const ShakeParams p = FastParams(0.05, 10);
  const ShakeReport r = ShakeTestReport(hand, PadGrasp(), BoxPart(0.5), p);
  EXPECT_FALSE(r.outcome.passed);
  ASSERT_TRUE(r.outcome.time_to_fall_s);
  // gravity along the pads' axis (palm x) is carried by the pads' normal force, not friction
  EXPECT_FALSE(r.phases[0].fell_at_s);
  EXPECT_FALSE(r.phases[1].fell_at_s);
  // along y the weight must be carried by friction: it slides off
  ASSERT_TRUE(r.phases[2].fell_at_s);
  EXPECT_TRUE(r.phases[3].fell_at_s);
  EXPECT_DOUBLE_EQ(*r.outcome.time_to_fall_s, *r.phases[2].fell_at_s);
  // net acceleration >= (m g - 2 mu F) / m = 7.8 m/s^2 after the ramp: falls 10 mm within
  // sqrt(2 * 0.01 / 7.8) + ramp < 0.11 s of gravity
  const double t_gravity = *r.phases[2].fell_at_s - r.phases[2].start_s - p.settle_s;
  EXPECT_GT(t_gravity, 0);
  EXPECT_LT(t_gravity, std::sqrt(2 * p.slip_m / 7.8) + p.ramp_s);
  EXPECT_GE(r.outcome.slip_m, p.slip_m);
}

TEST(ShakeTest, GraspWithoutContactsFallsAtOnce) {
  // the pads hover 1 mm off the faces: no contact, no squeeze
  std::string text = kPadHand;
  text.replace(text.find("[-28, 0, 0]"), 11, "[-29, 0, 0]");
  text.replace(text.find("[28, 0, 0]"), 10, "[29, 0, 0]");
  const hand::HandModel hand = hand::ParseHand(text, "pads.yaml");
  GraspResult g = PadGrasp();
  g.contacts.clear();
  const ShakeParams p = FastParams(0.8, 30);
  const ShakeReport r = ShakeTestReport(hand, g, BoxPart(0.2), p);
  EXPECT_FALSE(r.outcome.passed);
  ASSERT_TRUE(r.outcome.time_to_fall_s);
  // the first direction that the pads cannot carry (+y) drops it in free fall: after the
  // ramp it moves at least as fast as from rest at full g
  ASSERT_TRUE(r.phases[2].fell_at_s);
  EXPECT_DOUBLE_EQ(*r.outcome.time_to_fall_s, *r.phases[2].fell_at_s);
  const double t_gravity = *r.phases[2].fell_at_s - r.phases[2].start_s - p.settle_s;
  EXPECT_LT(t_gravity, std::sqrt(2 * p.slip_m / p.gravity) + p.ramp_s);
  // and every direction but the one onto the palm (-z: it lands 15 mm lower, beyond the limit)
  for (int i = 2; i < 6; ++i) EXPECT_TRUE(r.phases[i].fell_at_s) << r.phases[i].name;
}

TEST(ShakeTest, IsDeterministic) {
  const hand::HandModel hand = hand::ParseHand(kPadHand, "pads.yaml");
  const ShakeParams p = FastParams(0.3, 5);
  const ShakeOutcome a = ShakeTest(hand, PadGrasp(), BoxPart(0.3), p);
  const ShakeOutcome b = ShakeTest(hand, PadGrasp(), BoxPart(0.3), p);
  EXPECT_EQ(a.passed, b.passed);
  EXPECT_EQ(a.slip_m, b.slip_m);  // bitwise
  EXPECT_EQ(a.slip_angle_rad, b.slip_angle_rad);
  EXPECT_EQ(a.time_to_fall_s, b.time_to_fall_s);
}

TEST(ShakeTest, RejectsJointsThatDoNotMatchTheHand) {
  const hand::HandModel hand = hand::ParseHand(kPadHand, "pads.yaml");
  GraspResult g = PadGrasp();
  g.joints = Eigen::VectorXd::Zero(3);
  try {
    ShakeTest(hand, g, BoxPart(0.2), FastParams(0.8, 30));
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("3 joint values"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("2 DOFs"), std::string::npos) << e.what();
  }
}

TEST(ShakeTest, RejectsAContactOnAnUnknownLink) {
  const hand::HandModel hand = hand::ParseHand(kPadHand, "pads.yaml");
  GraspResult g = PadGrasp();
  g.contacts[1].link = "thumb_distal";
  EXPECT_THROW(ShakeTest(hand, g, BoxPart(0.2), FastParams(0.8, 30)), InputError);
}

TEST(ShakeTest, RejectsAPartWithoutMass) {
  const hand::HandModel hand = hand::ParseHand(kPadHand, "pads.yaml");
  EXPECT_THROW(ShakeTest(hand, PadGrasp(), BoxPart(0), FastParams(0.8, 30)), InputError);
  EXPECT_THROW(ShakeTest(hand, PadGrasp(), BoxPart(NAN), FastParams(0.8, 30)), InputError);
  ShakePart empty;
  empty.mass = 1;
  EXPECT_THROW(ShakeTest(hand, PadGrasp(), empty, FastParams(0.8, 30)), InputError);
}

}  // namespace
}  // namespace graspsim::planner
