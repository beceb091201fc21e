// shake_internal::LoadGrip, the links mode's least-force grip: contact forces that hold the
// part's load with the least total normal force, each inside its narrowed friction cone.
#include <gtest/gtest.h>

#include <vector>

#include "planner/shake/shake_rig.h"

namespace graspsim::planner::shake_internal {
namespace {

using Eigen::Vector3d;

// A 0.3 kg box (centre of mass at the origin) pinched at four points of its +-x faces.
struct Pinch {
  std::vector<Vector3d> p_W = {{0.03, 0.02, 0}, {0.03, -0.02, 0}, {-0.03, 0.02, 0}, {-0.03, -0.02, 0}};
  std::vector<Vector3d> u_W = {-Vector3d::UnitX(), -Vector3d::UnitX(), Vector3d::UnitX(),
                               Vector3d::UnitX()};
  double mass = 0.3;
};

void ExpectHolds(const Pinch& pinch, const std::vector<Vector3d>& f_W, const Vector3d& a_W,
                 double mu) {
  Vector3d force = Vector3d::Zero(), torque = Vector3d::Zero();
  for (std::size_t i = 0; i < f_W.size(); ++i) {
    force += f_W[i];
    torque += pinch.p_W[i].cross(f_W[i]);
    const double fn = f_W[i].dot(pinch.u_W[i]);
    EXPECT_GE(fn, -1e-12) << "contact " << i << " pulls";
    EXPECT_LE((f_W[i] - fn * pinch.u_W[i]).norm(), mu * fn + 1e-9) << "contact " << i;
  }
  // the contacts hold the part against its load m a: they exert -m a, no torque about the
  // centre of mass
  EXPECT_LT((force + pinch.mass * a_W).norm(), 1e-9);
  EXPECT_LT(torque.norm(), 1e-9);
}

TEST(LoadGrip, HoldsTheWeightAlongTheFacesWithTheWeightOverMuOfNormalForce) {
  const Pinch pinch;
  const double mu = 0.5 / 1.4;  // the cones narrowed by the grip's safety margin
  const LoadGrip grip(pinch.p_W, pinch.u_W, mu, pinch.mass, Vector3d::Zero());
  ASSERT_TRUE(grip.ok());
  const Vector3d g(0, 0, -9.81);
  ASSERT_TRUE(grip.Reaches(g));
  std::vector<Vector3d> f_W;
  grip.Forces(g, f_W);
  ASSERT_EQ(f_W.size(), 4u);
  ExpectHolds(pinch, f_W, g, mu);
  double normal = 0;
  for (std::size_t i = 0; i < f_W.size(); ++i) normal += f_W[i].dot(pinch.u_W[i]);
  EXPECT_NEAR(normal, pinch.mass * 9.81 / mu, 1e-9);  // friction carries m g at the cone's edge
  // along the pads' axis the near face pushes the weight, with no friction needed
  const Vector3d gx(9.81, 0, 0);
  grip.Forces(gx, f_W);
  ExpectHolds(pinch, f_W, gx, mu);
  normal = 0;
  for (std::size_t i = 0; i < f_W.size(); ++i) normal += f_W[i].dot(pinch.u_W[i]);
  EXPECT_NEAR(normal, pinch.mass * 9.81, 1e-9);
  // no field, no force; twice the mass of field, twice the forces
  grip.Forces(Vector3d::Zero(), f_W);
  for (const Vector3d& f : f_W) EXPECT_EQ(f.norm(), 0.0);
  std::vector<Vector3d> twice;
  grip.Forces(2 * g, twice);
  grip.Forces(g, f_W);
  for (std::size_t i = 0; i < f_W.size(); ++i) EXPECT_LT((twice[i] - 2 * f_W[i]).norm(), 1e-9);
}

TEST(LoadGrip, AnOffCentreLoadIsHeldWithItsTorqueToo) {
  // the centre of mass 1 cm off the pinch's middle: the pads must hold the weight's moment too
  const Pinch pinch;
  const double mu = 0.5 / 1.4;
  const Vector3d c(0, 0.01, 0.005);
  const LoadGrip grip(pinch.p_W, pinch.u_W, mu, pinch.mass, c);
  ASSERT_TRUE(grip.ok());
  Pinch about_c = pinch;
  for (Vector3d& p : about_c.p_W) p -= c;
  for (const Vector3d& g : {Vector3d(0, 0, -9.81), Vector3d(0, 9.81, 0), Vector3d(3, -4, 8)}) {
    ASSERT_TRUE(grip.Reaches(g));
    std::vector<Vector3d> f_W;
    grip.Forces(g, f_W);
    ExpectHolds(about_c, f_W, g, mu);
  }
}

TEST(LoadGrip, ContactsThatCannotHoldAFieldDoNotReachIt) {
  // three pads under a 0.3 kg part, pressing up and a little inwards: they hold it against a
  // field that pushes it down onto them, not one that pulls it off
  const std::vector<Vector3d> p_W = {{0.05, 0, 0}, {-0.03, 0.04, 0}, {-0.03, -0.04, 0}};
  const std::vector<Vector3d> u_W = {Vector3d(-0.3, 0, 1).normalized(),
                                     Vector3d(0.2, -0.25, 1).normalized(),
                                     Vector3d(0.2, 0.25, 1).normalized()};
  const LoadGrip grip(p_W, u_W, 0.5, 0.3, Vector3d(0, 0, 0.01));
  ASSERT_TRUE(grip.ok());
  EXPECT_TRUE(grip.Reaches(Vector3d(0, 0, -9.81)));
  EXPECT_FALSE(grip.Reaches(Vector3d(0, 0, 9.81)));
}

}  // namespace
}  // namespace graspsim::planner::shake_internal
