// sim::DynamicsWorld: bodies on exact static meshes, joints with servos, determinism.
#include "sim/dynamics_world.h"

#include <BulletDynamics/ConstraintSolver/btTypedConstraint.h>
#include <BulletDynamics/Dynamics/btRigidBody.h>

#include <gtest/gtest.h>

#include <cmath>
#include <latch>
#include <thread>
#include <variant>
#include <vector>

#include "sim/error.h"
#include "sim/primitive_distance.h"
#include "sim/triangle_mesh.h"
#include "tests/sim/mesh_test_shapes.h"

namespace graspsim::sim {
namespace {

using Eigen::Isometry3d;
using Eigen::Vector3d;

// Axis-aligned box [-a, a]^2 x [-c, c] about the origin, outward winding.
TriangleMesh Box(double a, double c) {
  TriangleMesh m;
  for (int i = 0; i < 8; ++i)
    m.vertices.emplace_back(i & 1 ? a : -a, i & 2 ? a : -a, i & 4 ? c : -c);
  m.triangles = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                 {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  return m;
}

Isometry3d At(const Vector3d& p) {
  Isometry3d X = Isometry3d::Identity();
  X.translation() = p;
  return X;
}

// A capsule (radius 1 cm, lying along x) of 0.1 kg, `height` above the origin.
BodyParams Capsule(double height) {
  BodyParams b;
  Isometry3d X_BS = Isometry3d::Identity();
  X_BS.linear() = Eigen::AngleAxisd(M_PI / 2, Vector3d::UnitY()).toRotationMatrix();
  b.shapes.push_back({sim::Capsule(0.01, 0.02), X_BS});
  b.mass = 0.1;
  b.inertia_B = Vector3d(1e-4, 1e-4, 1e-4);
  b.X_WB = At(Vector3d(0, 0, height));
  return b;
}

TEST(DynamicsWorld, DropsACapsuleOntoAStaticMeshWhereItRestsOnTheSurface) {
  DynamicsWorld w({1.0 / 240, 20});
  const int table = w.AddStaticMesh(CollisionMesh::Build(Box(0.1, 0.05)), Isometry3d::Identity(), 0.5, 1, 2);
  BodyParams cb = Capsule(0.1); cb.group = 2; cb.mask = 1;
  const int capsule = w.AddBody(cb);
  w.SetBodyAcceleration(capsule, Vector3d(0, 0, -9.81));
  for (int s = 0; s < 480; ++s) w.Step();
  // resting on the top face z = 0.05: the capsule's axis one radius above it
  EXPECT_NEAR(w.BodyPose(capsule).translation().z(), 0.06, 1e-3);
  EXPECT_LT(w.BodyVelocity(capsule).norm(), 1e-3);
  const auto pairs = w.TouchingPairs(1e-4);
  ASSERT_EQ(pairs.size(), 1u);
  EXPECT_EQ(pairs[0], std::make_pair(table, capsule));
}

// The capsule resting on the box's top (its weight N = m g on the contact) after 0.25 s of a
// torque about its own axis (x, in the contact plane), the table's rolling friction `rolling`
// (the capsule's friction 1, so the contact's rolling resistance is `rolling` x N): its spin
// about x (rad/s).
double SpinUnderTorque(double rolling, double torque_nm) {
  DynamicsWorld w({1.0 / 240, 20});
  w.AddStaticMesh(CollisionMesh::Build(Box(0.1, 0.05)), Isometry3d::Identity(), 1, 1, 2, 0,
                  rolling);
  BodyParams cb = Capsule(0.06);  // resting: its axis a radius above the top z = 0.05
  cb.group = 2;
  cb.mask = 1;
  const int capsule = w.AddBody(cb);
  w.SetBodyAcceleration(capsule, Vector3d(0, 0, -9.81));
  for (int s = 0; s < 60; ++s) w.Step();  // settle
  w.SetBodyTorque(capsule, Vector3d(torque_nm, 0, 0));
  const Isometry3d before = w.BodyPose(capsule);
  for (int s = 0; s < 60; ++s) w.Step();
  const Isometry3d after = w.BodyPose(capsule);
  return Eigen::AngleAxisd(before.linear().transpose() * after.linear()).angle() / 0.25;
}

TEST(DynamicsWorld, RollingFrictionHoldsATorqueBelowItsLimitAndYieldsAbove) {
  // limit L = 5 mm x m g = 0.0049 N m. A torque tau rolls the capsule (without slip: friction 1)
  // about its contact line, I_c = 1e-4 + m r^2 = 1.1e-4 kg m^2, by (tau - L) t^2 / (2 I_c) in t:
  // its mean spin over t = 0.25 s is (tau - L) t / (2 I_c)
  const double limit = 0.005 * 0.1 * 9.81, i_c = 1.1e-4, t = 0.25;
  const auto rolling_spin = [&](double net_torque) { return net_torque * t / (2 * i_c); };
  // without rolling friction half the limit rolls it freely
  EXPECT_NEAR(SpinUnderTorque(0, 0.5 * limit), rolling_spin(0.5 * limit), 0.1 * rolling_spin(0.5 * limit));
  // with it, held: a creep under 1/20 of that (the iterative solver's, 0.10 rad/s measured)
  EXPECT_LT(SpinUnderTorque(0.005, 0.5 * limit), rolling_spin(0.5 * limit) / 20);
  // and twice the limit rolls it by the torque above the limit
  EXPECT_NEAR(SpinUnderTorque(0.005, 2 * limit), rolling_spin(limit), 0.15 * rolling_spin(limit));
}

TEST(DynamicsWorld, RejectsANegativeOrNonFiniteFrictionOfAStaticMesh) {
  DynamicsWorld w({1.0 / 240, 20});
  const auto box = CollisionMesh::Build(Box(0.1, 0.05));
  EXPECT_THROW(w.AddStaticMesh(box, Isometry3d::Identity(), -1), InputError);
  EXPECT_THROW(w.AddStaticMesh(box, Isometry3d::Identity(), 1, 1, -1, std::nan("")), InputError);
  EXPECT_THROW(w.AddStaticMesh(box, Isometry3d::Identity(), 1, 1, -1, 0, -0.001), InputError);
}

TEST(DynamicsWorld, DriveTurnsTheChildToItsTargetAboutTheJointAxis) {
  DynamicsWorld w({1.0 / 240, 20});
  BodyParams b = Capsule(0.0);
  const int body = w.AddBody(b);
  JointParams j;
  j.parent = -1;
  j.child = body;
  j.X_WJ = Isometry3d::Identity();
  j.X_WJ.linear() = Eigen::AngleAxisd(M_PI / 2, Vector3d::UnitY()).toRotationMatrix();  // J.x = -z of W
  j.axes[3].lower = -1;
  j.axes[3].upper = 1;
  j.axes[3].drive = JointAxis::Drive{0.3, 0.0, 1.0, 1.0, 0.02};
  w.AddJoint(j);
  for (int s = 0; s < 240; ++s) w.Step();
  EXPECT_NEAR(w.JointPosition(0, 3), 0.3, 1e-3);
  const Eigen::AngleAxisd turn(w.BodyPose(body).linear());
  EXPECT_NEAR(turn.angle(), 0.3, 1e-3);
  EXPECT_NEAR(turn.axis().dot(Vector3d(0, 0, -1)), 1.0, 1e-6);
}

TEST(DynamicsWorld, LinearDriveMovesTheChildAlongTheJointAxisToItsTarget) {
  DynamicsWorld w({1.0 / 240, 20});
  const int body = w.AddBody(Capsule(0.0));
  JointParams j;
  j.child = body;
  j.X_WJ.linear() = Eigen::AngleAxisd(M_PI / 2, Vector3d::UnitY()).toRotationMatrix();  // J.x = -z of W
  j.axes[0].lower = -0.05;
  j.axes[0].upper = 0.05;
  j.axes[0].drive = JointAxis::Drive{0.02, 0.0, 100.0, 10.0, 0.02};
  w.AddJoint(j);
  // (Bullet's motor creeps over the last 1% of the way: 0.01984 m after 1 s, 0.02 after 3 s)
  for (int s = 0; s < 720; ++s) w.Step();
  EXPECT_NEAR(w.JointPosition(0, 0), 0.02, 1e-4);
  EXPECT_NEAR(w.BodyPose(body).translation().z(), -0.02, 1e-4);
  EXPECT_NEAR(w.BodyPose(body).translation().head<2>().norm(), 0.0, 1e-9);
}

// A 0.1 kg capsule on a slider along x, pulled along -x by a 9.81 m/s^2 field (0.981 N) and
// pushed along +x by its drive's 2 N feed-forward, capped at max_effort: the joint's index.
int AddSlider(DynamicsWorld& w, double max_effort) {
  const int body = w.AddBody(Capsule(0.0));
  JointParams j;
  j.child = body;
  j.axes[0].lower = -0.05;
  j.axes[0].upper = 0.05;
  j.axes[0].drive = JointAxis::Drive{0.0, 2.0, 1.0, max_effort, 0.02};
  w.SetBodyAcceleration(body, Vector3d(-9.81, 0, 0));
  return w.AddJoint(j);
}

// The slider's offset after 1 s.
double SliderOffset(double max_effort) {
  DynamicsWorld w({1.0 / 240, 20});
  const int joint = AddSlider(w, max_effort);
  for (int s = 0; s < 240; ++s) w.Step();
  return w.JointPosition(joint, 0);
}

TEST(DynamicsWorld, LinearDrivePushesWithItsFeedForwardForceButNeverBeyondItsMaxEffort) {
  EXPECT_NEAR(SliderOffset(3.0), 0.05, 1e-3);    // 2 N > 0.981 N: pushed to the upper stop
  EXPECT_NEAR(SliderOffset(0.5), -0.05, 1e-3);   // capped at 0.5 N: the field wins
}

TEST(DynamicsWorld, JointDriveFeedForwardCanBeSetAxisByAxis) {
  // the slider's 2 N feed-forward replaced by 0.5 N: the 0.981 N field wins; by 1.5 N: the drive
  DynamicsWorld w({1.0 / 240, 20});
  const int joint = AddSlider(w, 3.0);
  w.SetJointDriveFeedforward(joint, 0, 0.5);
  for (int s = 0; s < 240; ++s) w.Step();
  EXPECT_NEAR(w.JointPosition(joint, 0), -0.05, 1e-3);
  w.SetJointDriveFeedforward(joint, 0, 1.5);
  for (int s = 0; s < 240; ++s) w.Step();
  EXPECT_NEAR(w.JointPosition(joint, 0), 0.05, 1e-3);
  // an undriven axis, a joint that does not exist, a non-finite value
  EXPECT_THROW(w.SetJointDriveFeedforward(joint, 1, 1.0), InputError);
  EXPECT_THROW(w.SetJointDriveFeedforward(joint + 1, 0, 1.0), InputError);
  EXPECT_THROW(w.SetJointDriveFeedforward(-1, 0, 1.0), InputError);
  EXPECT_THROW(w.SetJointDriveFeedforward(joint, 0, std::nan("")), InputError);
}

// 40 capsules, each hinged to the world and turned by its drive for 0.25 s: the angles reached.
std::vector<double> DrivenAngles() {
  DynamicsWorld w({1.0 / 240, 20});
  constexpr int kBodies = 40;
  for (int i = 0; i < kBodies; ++i) {
    JointParams j;
    j.child = w.AddBody(Capsule(0.05 * i));
    j.parent = -1;
    j.X_WJ = At(Vector3d(0, 0, 0.05 * i));
    j.axes[3].lower = -1;
    j.axes[3].upper = 1;
    j.axes[3].drive = JointAxis::Drive{0.3, 0.0, 1.0, 1.0, 0.02};
    w.AddJoint(j);
  }
  for (int s = 0; s < 60; ++s) w.Step();
  std::vector<double> angles;
  for (int i = 0; i < kBodies; ++i) angles.push_back(w.JointPosition(i, 3));
  return angles;
}

// Bullet's one-body constraints hang on btTypedConstraint::getFixedBody(), one static body
// for the whole program whose constraint list every world would append to
TEST(DynamicsWorld, JointsToTheWorldLeaveBulletsProgramWideFixedBodyAlone) {
  const int before = btTypedConstraint::getFixedBody().getNumConstraintRefs();
  DynamicsWorld w({1.0 / 240, 20});
  JointParams j;
  j.child = w.AddBody(Capsule(0.0));
  w.AddJoint(j);
  EXPECT_EQ(btTypedConstraint::getFixedBody().getNumConstraintRefs(), before);
}

// Each world has its own anchor for joints to the world, so worlds built on several threads at once neither race
// (the TSan build runs this test) nor differ from one built alone
TEST(DynamicsWorld, WorldsWithJointsToTheWorldBuiltOnSeveralThreadsAtOnceGiveTheSameMotion) {
  const std::vector<double> alone = DrivenAngles();
  EXPECT_NEAR(alone.front(), 0.3, 0.05);  // on its way to the drive's target
  constexpr int kThreads = 4, kWorlds = 10;
  std::vector<std::vector<std::vector<double>>> angles(kThreads);
  std::latch start(kThreads);  // all threads build their first world at once
  std::vector<std::thread> pool;
  for (int t = 0; t < kThreads; ++t)
    pool.emplace_back([&angles, &start, t] {
      start.arrive_and_wait();
      for (int i = 0; i < kWorlds; ++i) angles[t].push_back(DrivenAngles());
    });
  for (std::thread& t : pool) t.join();
  for (const auto& worlds : angles) {
    ASSERT_EQ(worlds.size(), static_cast<size_t>(kWorlds));
    for (const std::vector<double>& a : worlds) EXPECT_EQ(a, alone);
  }
}

// A base capsule with one capsule link hinged about its own x axis 3 cm along +y of the base.
ArticulationParams Arm(double height) {
  ArticulationParams a;
  a.base = Capsule(height);
  ArticulationLink l;
  l.X_WL = At(Vector3d(0, 0.03, height));
  l.axis_L = Vector3d::UnitX();
  l.mass = 0.02;
  l.inertia_L = Vector3d(2e-5, 2e-5, 2e-5);
  l.shapes = a.base.shapes;
  a.links.push_back(l);
  return a;
}

TEST(DynamicsWorld, ArticulationMovesAsOneBodyUnderAnAccelerationFieldOnEveryPart) {
  DynamicsWorld w({1.0 / 240, 20});
  const int base = w.AddArticulation(Arm(0.5));
  const Vector3d a(0, 0, -2.0);
  w.SetBodyAcceleration(base, a);
  w.SetBodyAcceleration(base + 1, a);
  for (int s = 0; s < 240; ++s) w.Step();
  // free fall for 1 s (semi-implicit Euler: a t^2 (n + 1) / (2 n) with n = 240 steps)
  const double fall = 0.5 * 2.0 * (241.0 / 240.0);
  EXPECT_NEAR(w.BodyPose(base).translation().z(), 0.5 - fall, 1e-6);
  EXPECT_NEAR(w.BodyPose(base + 1).translation().z(), 0.5 - fall, 1e-6);
  EXPECT_NEAR(w.BodyPose(base + 1).translation().y(), 0.03, 1e-9);  // the joint did not turn
  EXPECT_NEAR(w.LinkJointAngle(base + 1), 0.0, 1e-9);
  EXPECT_DOUBLE_EQ(w.BodyMass(base + 1), 0.02);
}

TEST(DynamicsWorld, ArticulationDriveTurnsTheLinkToWhereItsTorqueVanishes) {
  DynamicsWorld w({1.0 / 240, 20});
  ArticulationParams a = Arm(0.5);
  // tau = 0.05 + 0.5 (0.2 - q) vanishes at q = 0.3 (no load: the base is free, the link light)
  a.links[0].drive = JointAxis::Drive{0.2, 0.05, 0.5, 1.0, 0.02};
  const int base = w.AddArticulation(a);
  for (int s = 0; s < 480; ++s) w.Step();
  EXPECT_NEAR(w.LinkJointAngle(base + 1), 0.3, 2e-3);
  const Eigen::AngleAxisd turn(w.BodyPose(base).linear().transpose() *
                               w.BodyPose(base + 1).linear());
  EXPECT_NEAR(turn.angle(), 0.3, 2e-3);
  EXPECT_NEAR(turn.axis().x(), 1.0, 1e-6);
}

TEST(DynamicsWorld, DriveTimeConstantSetsHowFastAnUnloadedLinkTurnsButNotWhereItStops) {
  // the same drive as above (tau = 0.05 + 0.5 (0.2 - q), at rest at q = 0.3), once with its
  // time constant and once set 10x: the unloaded link turns at most at tau / (stiffness T),
  // 0.15 / (0.5 x 0.2) = 1.5 rad/s for the slow one at the start (0.075 rad in 0.05 s), while
  // the fast one has nearly arrived; both end where the torque vanishes
  const auto run = [](double time_constant, int steps) {
    DynamicsWorld w({1.0 / 240, 20});
    ArticulationParams a = Arm(0.5);
    a.links[0].drive = JointAxis::Drive{0.2, 0.05, 0.5, 1.0, 0.02};
    const int base = w.AddArticulation(a);
    w.SetDriveTimeConstants(time_constant);
    for (int s = 0; s < steps; ++s) w.Step();
    return w.LinkJointAngle(base + 1);
  };
  const double fast = run(0.02, 12), slow = run(0.2, 12);
  EXPECT_GT(fast, 0.25);
  EXPECT_LT(slow, 0.075 + 1e-3);
  EXPECT_GT(slow, 0.5 * 0.075);
  EXPECT_NEAR(run(0.2, 2400), 0.3, 2e-3);
  DynamicsWorld w({1.0 / 240, 20});
  EXPECT_THROW(w.SetDriveTimeConstants(0), InputError);
  EXPECT_THROW(w.SetDriveTimeConstants(std::nan("")), InputError);
}

TEST(DynamicsWorld, ArticulationDrivesEachJointOfAThreeAxisChainAtOnePivot) {
  // an MCP-like joint: two massless links without shapes, then the bone; each joint driven in
  // turn must reach where its drive's torque vanishes (q = 0.066 / 2 = 0.033) while the others
  // stay (Bullet drops a motor whose links have no collider in any island: they get one)
  const Vector3d axes[3] = {Vector3d::UnitZ(), Vector3d::UnitX(), Vector3d::UnitY()};
  for (int driven = 0; driven < 3; ++driven) {
    DynamicsWorld w({1.0 / 480, 40});
    ArticulationParams a;
    a.base = Capsule(0);
    a.base.mass = 1e4;
    a.base.inertia_B = Vector3d::Constant(1e2);
    for (int i = 0; i < 3; ++i) {
      ArticulationLink l;
      l.parent = i - 1;
      l.X_WL = At(Vector3d(0, 0.03, 0));
      l.axis_L = axes[i];
      l.mass = i == 2 ? 0.01 : 1e-5;
      l.inertia_L = Vector3d::Constant(l.mass * 1e-3);
      if (i == 2) l.shapes.push_back({sim::Capsule(0.008, 0.02), At(Vector3d(0, 0.02, 0))});
      if (i == driven) l.drive = JointAxis::Drive{0, 0.066, 2.0, 1.0, 0.02};
      a.links.push_back(l);
    }
    const int base = w.AddArticulation(a);
    for (int s = 0; s < 48; ++s) w.Step();
    for (int i = 0; i < 3; ++i)
      EXPECT_NEAR(w.LinkJointAngle(base + 1 + i), i == driven ? 0.033 : 0.0, 1e-3)
          << "driven " << driven << ", joint " << i;
  }
}

TEST(DynamicsWorld, ArticulationLinkRestsOnAStaticMesh) {
  DynamicsWorld w({1.0 / 240, 20});
  w.AddStaticMesh(CollisionMesh::Build(Box(0.1, 0.05)), Isometry3d::Identity(), 0.5);
  const int base = w.AddArticulation(Arm(0.08));
  for (int b : {base, base + 1}) w.SetBodyAcceleration(b, Vector3d(0, 0, -9.81));
  for (int s = 0; s < 480; ++s) w.Step();
  // both capsules (radius 1 cm) lie on the top face z = 0.05
  EXPECT_NEAR(w.BodyPose(base).translation().z(), 0.06, 1e-3);
  EXPECT_NEAR(w.BodyPose(base + 1).translation().z(), 0.06, 1e-3);
  const auto pairs = w.TouchingPairs(0.5e-3);
  EXPECT_EQ(pairs.size(), 2u);
}

TEST(DynamicsWorld, RejectsAnArticulationLinkWhoseParentComesLater) {
  DynamicsWorld w({1.0 / 240, 20});
  ArticulationParams a = Arm(0.5);
  a.links[0].parent = 0;
  try {
    w.AddArticulation(a);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("link 0 parent"), std::string::npos) << e.what();
  }
  a = Arm(0.5);
  a.links[0].axis_L = Vector3d(1, 1, 0);
  EXPECT_THROW(w.AddArticulation(a), InputError);
  a = Arm(0.5);
  a.base.mass = 0;
  EXPECT_THROW(w.AddArticulation(a), InputError);
}

}  // namespace
}  // namespace graspsim::sim

namespace graspsim::sim {
namespace {

// A tilted capsule and an RSS dropped onto the wavy floor and left to fall for 1 s: their
// shapes, poses and speeds.
struct Dropped {
  std::vector<BodyShape> shapes;
  std::vector<Isometry3d> X_WB;
  std::vector<double> speed;
};
Dropped DropOnWavyFloor(bool reference) {
  DynamicsWorld w({1.0 / 240, 20, reference});
  w.AddStaticMesh(CollisionMesh::Build(testing::WavyFloor()), Isometry3d::Identity(), 0.5, 1, 2);
  BodyParams c = Capsule(0.03);
  c.X_WB.linear() = Eigen::AngleAxisd(0.3, Vector3d(1, 1, 0).normalized()).toRotationMatrix();
  c.group = 2;
  c.mask = 1;
  BodyParams r = c;
  r.shapes = {{Rss(0.005, 0.02, 0.01), Isometry3d::Identity()}};
  r.X_WB.translation() = Vector3d(0.05, -0.04, 0.04);
  const int bodies[2] = {w.AddBody(c), w.AddBody(r)};
  for (int b : bodies) w.SetBodyAcceleration(b, Vector3d(0, 0, -9.81));
  for (int s = 0; s < 240; ++s) w.Step();
  Dropped d;
  for (int i = 0; i < 2; ++i) {
    d.shapes.push_back((i ? r : c).shapes[0]);
    d.X_WB.push_back(w.BodyPose(bodies[i]));
    d.speed.push_back(w.BodyVelocity(bodies[i]).norm());
  }
  return d;
}

// Signed distance (m) of `shape` on a body at X_WB from the triangles of `mesh`: the exact
// minimum over them (its core stays clear of the mesh here).
double SignedDistance(const BodyShape& shape, const Isometry3d& X_WB, const TriangleMesh& mesh) {
  const Isometry3d X_SW = (X_WB * shape.X_BS).inverse();
  double d = 1e9;
  for (const auto& t : mesh.triangles) {
    const Vector3d a = X_SW * mesh.vertices[t[0]], b = X_SW * mesh.vertices[t[1]],
                   c = X_SW * mesh.vertices[t[2]];
    if (const auto* capsule = std::get_if<sim::Capsule>(&shape.shape)) {
      const Vector3d e(0, 0, capsule->half_length());
      d = std::min(d, SegmentTriangleClosest(-e, e, a, b, c).distance - capsule->radius());
    } else {
      const auto& rss = std::get<Rss>(shape.shape);
      d = std::min(d, RectangleTriangleClosest(rss.half_x(), rss.half_y(), a, b, c).distance -
                          rss.radius());
    }
  }
  return d;
}

TEST(DynamicsWorld, PrimitivesDroppedOnAFineMeshLieOnItAsWithBulletsOwnAlgorithm) {
  // the analytic contacts are GJK's up to its micrometre tolerance and keep the deepest one
  // (tests/sim/primitive_mesh_algorithm_test.cpp); the bodies roll a little differently on the
  // waves (both still roll slowly at 1 s, and on for seconds, with Bullet's own too), but both
  // lie on the surface, neither sunk into it, close to where the other does
  const TriangleMesh floor = testing::WavyFloor();
  const Dropped fast = DropOnWavyFloor(false), reference = DropOnWavyFloor(true);
  for (const Dropped* d : {&fast, &reference})
    for (int i = 0; i < 2; ++i) {
      EXPECT_LT(d->speed[i], 0.05) << i;
      const double gap = SignedDistance(d->shapes[i], d->X_WB[i], floor);
      EXPECT_LT(gap, 5e-5) << i;   // touching the floor
      EXPECT_GT(gap, -2e-4) << i;  // not sunk into it
    }
  for (int i = 0; i < 2; ++i)
    EXPECT_LT((fast.X_WB[i].translation() - reference.X_WB[i].translation()).norm(), 3e-3) << i;
}

TEST(DynamicsWorld, HullOfManyPointsFallsAsBulletsHullShapeOnAMesh) {
  // a ball of 2000 random points on a 3 cm sphere: its support by climbing equals the brute
  // force one up to ties, which random points do not have
  std::vector<Vector3d> points;
  unsigned state = 12345;
  const auto uniform = [&] { state = state * 1664525u + 1013904223u; return state / 4294967296.0; };
  while (points.size() < 2000) {
    const Vector3d v(2 * uniform() - 1, 2 * uniform() - 1, 2 * uniform() - 1);
    if (v.norm() > 0.1 && v.norm() < 1) points.push_back(0.03 * v.normalized());
  }
  const auto drop = [&](bool reference) {
    DynamicsWorld w({1.0 / 240, 20, reference});
    w.AddStaticMesh(CollisionMesh::Build(Box(0.1, 0.05)), Isometry3d::Identity(), 0.5, 1, 2);
    BodyParams b;
    b.hull = PrepareHull(points, 0.0005);
    b.mass = 0.1;
    b.inertia_B = Vector3d::Constant(0.4 * 0.1 * 0.03 * 0.03);
    b.X_WB = At(Vector3d(0.01, 0, 0.1));
    b.group = 2;
    b.mask = 1;
    const int ball = w.AddBody(b);
    w.SetBodyAcceleration(ball, Vector3d(0, 0, -9.81));
    for (int s = 0; s < 240; ++s) w.Step();
    return w.BodyPose(ball);
  };
  const Isometry3d fast = drop(false), reference = drop(true);
  EXPECT_NEAR(fast.translation().z(), 0.08, 1e-3);  // resting on the box's top z = 0.05
  EXPECT_LT((fast.translation() - reference.translation()).norm(), 1e-9);
}

}  // namespace
}  // namespace graspsim::sim
