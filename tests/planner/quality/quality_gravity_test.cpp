// Tests of the gravity task-wrench check in planner/quality.h.

#include <gtest/gtest.h>

#include <cmath>

#include "planner/quality/quality.h"
#include "sim/error.h"
#include "tests/planner/quality/quality_test_util.h"
#include "tests/planner/quality/random_contacts.h"

namespace graspsim::planner {
namespace {

using testing::CubeFaceCentreContacts;

QualityParams CubeParams(double mu) {
  QualityParams p;
  p.mu = mu;
  p.edges = 4;
  p.torque_scale = std::sqrt(3.0);
  return p;
}

// Cube held at its six face centres, centre of mass at the centre. A weight along e (unit) is
// held by the three faces facing -sign(e_i), with normal forces |e_i| / |e|_1 each: load
// 1 / |e|_1 >= 1/sqrt3 per newton, the least along a diagonal. Friction adds at most mu / sqrt3
// there (the support of the edges along (1,1,1)/sqrt3 is (1 + mu)/sqrt3). So with little
// friction the load is 1/sqrt3 to within mu/sqrt3.
TEST(GravityLoad, OfACubeHeldAtItsFacesIsOneOverRootThreeWithLittleFriction) {
  const double mu = 1e-3;
  const double load = MaxGravityLoad(CubeFaceCentreContacts(1.0), CubeParams(mu), {0, 0, 0});
  EXPECT_GE(load, 1.0 / std::sqrt(3.0) - 1e-12);
  EXPECT_LE(load, (1.0 + mu) / std::sqrt(3.0) + 1e-12);
}

// A 6D ball of radius epsilon lies inside the hull, and the wrench of a unit weight has norm at
// most sqrt(1 + |d|^2), d = (c - origin) / r: so the load is at least that fraction of epsilon.
TEST(GravityLoad, IsAtLeastEpsilonOverTheWrenchNormOfAUnitWeight) {
  int checked = 0;
  for (int i = 0; i < 30 && checked < 5; ++i) {
    const std::vector<Contact> contacts = testing::RandomGrasp(700 + i, 5, 8);
    const QualityParams params = testing::RandomGraspParams();
    const GraspQuality q = EvaluateGrasp(contacts, params);
    if (!q.force_closure) continue;
    ++checked;
    for (const Eigen::Vector3d& c :
         {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(0.02, -0.01, 0.005)}) {
      const double d = (c - params.torque_origin).norm() / params.torque_scale;
      const double load = MaxGravityLoad(contacts, params, c);
      EXPECT_GE(load, q.epsilon / std::sqrt(1.0 + d * d) - 1e-12) << "grasp " << i;
    }
  }
  EXPECT_EQ(checked, 5);
}

TEST(GravityLoad, IsZeroWithoutForceClosure) {
  std::vector<Contact> pinch = CubeFaceCentreContacts(1.0);
  pinch.resize(2);  // the two contacts on the x faces
  EXPECT_EQ(MaxGravityLoad(pinch, CubeParams(0.5), {0, 0, 0}), 0.0);
  EXPECT_FALSE(ResistsGravity(pinch, CubeParams(0.5), {0, 0, 0}, 0.0001, 100.0));
}

TEST(ResistsGravity, HoldsJustBelowTheMaximumLoadAndNotJustAbove) {
  const std::vector<Contact> cube = CubeFaceCentreContacts(0.05);
  QualityParams params = CubeParams(0.5);
  params.torque_scale = 0.05 * std::sqrt(3.0);
  const Eigen::Vector3d c(0.01, 0.0, -0.02);
  const double load = MaxGravityLoad(cube, params, c);
  ASSERT_GT(load, 0.0);
  const double force = 20.0;
  const double mass = force * load / 9.81;
  EXPECT_TRUE(ResistsGravity(cube, params, c, mass * (1 - 1e-9), force));
  EXPECT_FALSE(ResistsGravity(cube, params, c, mass * (1 + 1e-9), force));
  EXPECT_THROW(ResistsGravity(cube, params, c, -1.0, force), InputError);
}

// A centre of mass far from the contacts turns the weight into a large torque.
TEST(GravityLoad, ShrinksAsTheCentreOfMassMovesAway) {
  const std::vector<Contact> cube = CubeFaceCentreContacts(1.0);
  const QualityParams params = CubeParams(0.5);
  double previous = std::numeric_limits<double>::infinity();
  for (double x : {0.0, 0.5, 2.0, 8.0}) {
    const double load = MaxGravityLoad(cube, params, {x, 0.3 * x, 0.0});
    EXPECT_LT(load, previous + 1e-12) << "x " << x;
    EXPECT_GT(load, 0.0);
    previous = load;
  }
}

}  // namespace
}  // namespace graspsim::planner
