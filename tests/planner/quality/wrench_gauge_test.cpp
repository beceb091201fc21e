// planner::WrenchGauge: the least total normal force that exerts a wrench, on an analytic grasp
// and on seeded random ones (checked against RayScales and the weights' own sums).

#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <vector>

#include "planner/quality/quality.h"
#include "planner/quality/wrench_hull.h"
#include "tests/planner/quality/random_contacts.h"

namespace graspsim::planner {
namespace {

Contact At(const Eigen::Vector3d& p, const Eigen::Vector3d& n) {
  Contact c;
  c.p_W = p;
  c.n_W = n;
  return c;
}

// A box pinched at four points of its +-x faces (y = +-b), torques about its centre.
std::vector<Contact> PinchedBox(double a, double b) {
  return {At({a, b, 0}, -Eigen::Vector3d::UnitX()), At({a, -b, 0}, -Eigen::Vector3d::UnitX()),
          At({-a, b, 0}, Eigen::Vector3d::UnitX()), At({-a, -b, 0}, Eigen::Vector3d::UnitX())};
}

Wrench Sum(const std::vector<Wrench>& wrenches, const Eigen::VectorXd& lambda) {
  Wrench w = Wrench::Zero();
  for (std::size_t k = 0; k < wrenches.size(); ++k) w += lambda[k] * wrenches[k];
  return w;
}

TEST(WrenchGauge, APinchedBoxCarriesAForceAlongItsFacesWithForceOverMuOfSqueeze) {
  QualityParams params;
  params.mu = 0.4;
  const std::vector<Wrench> edges = GraspWrenches(PinchedBox(0.03, 0.02), params);
  const WrenchGauge gauge(edges);
  ASSERT_TRUE(gauge.ok()) << gauge.error();
  // a weight of 2 N along the faces: friction carries it with at least 2 / mu of normal force
  // in all (the faces press against each other, so the normal forces cancel)
  Wrench w;
  w << 0, 0, 2, 0, 0, 0;
  EXPECT_NEAR(gauge.Gauge(w), 2 / params.mu, 1e-9);
  const Eigen::VectorXd lambda = gauge.Decompose(w);
  EXPECT_GE(lambda.minCoeff(), 0.0);
  EXPECT_NEAR(lambda.sum(), 2 / params.mu, 1e-9);
  EXPECT_LT((Sum(edges, lambda) - w).norm(), 1e-9);
  // a push along +x: the fingers on the -x face press harder, with no friction needed
  Wrench push;
  push << 1, 0, 0, 0, 0, 0;
  EXPECT_NEAR(gauge.Gauge(push), 1, 1e-9);
  // nothing is needed for no load
  EXPECT_EQ(gauge.Gauge(Wrench::Zero()), 0.0);
  EXPECT_EQ(gauge.Decompose(Wrench::Zero()).norm(), 0.0);
}

TEST(WrenchGauge, ContactsOnOneSideReachOnlyWhatTheyCanPush) {
  // three fingers under a bowl, pressing up and inwards: they lift it, they cannot pull it
  // down (not straight up: with parallel normals every edge has a normal force of 1 along z, a
  // flat set)
  const std::vector<Contact> under = {
      At({0.05, 0, 0}, Eigen::Vector3d(-0.3, 0, 1).normalized()),
      At({-0.03, 0.04, 0}, Eigen::Vector3d(0.2, -0.25, 1).normalized()),
      At({-0.03, -0.04, 0}, Eigen::Vector3d(0.2, 0.25, 1).normalized())};
  QualityParams params;
  const std::vector<Wrench> edges = GraspWrenches(under, params);
  const WrenchGauge gauge(edges);
  ASSERT_TRUE(gauge.ok()) << gauge.error();
  Wrench up, down;
  up << 0, 0, 3, 0, 0, 0;
  down << 0, 0, -3, 0, 0, 0;
  ASSERT_TRUE(gauge.Reaches(up));
  // at least the weight over the most any edge of unit normal force lifts
  double lift = 0;
  for (const Wrench& e : edges) lift = std::max(lift, e[2]);
  EXPECT_GT(gauge.Gauge(up), 3 / lift - 1e-9);
  EXPECT_LT(gauge.Gauge(up), 3.0);  // (the tilted cones lift more than 1 N per N)
  EXPECT_LT((Sum(edges, gauge.Decompose(up)) - up).norm(), 1e-9);
  EXPECT_FALSE(gauge.Reaches(down));
  EXPECT_EQ(gauge.Gauge(down), -1.0);
  EXPECT_EQ(gauge.Decompose(down).norm(), 0.0);
}

TEST(WrenchGauge, FewerThanSevenWrenchesOrAFlatSetHaveNoHull) {
  QualityParams params;
  params.mu = 0;  // one wrench per contact
  EXPECT_FALSE(WrenchGauge(GraspWrenches(PinchedBox(0.03, 0.02), params)).ok());
  std::vector<Wrench> flat(10, Wrench::Zero());
  for (int i = 0; i < 10; ++i) flat[i] << i, i * i, 0, 1, 2, 3;
  const WrenchGauge gauge(flat);
  EXPECT_FALSE(gauge.ok());
  EXPECT_FALSE(gauge.error().empty());
}

TEST(WrenchGauge, OnRandomForceClosureGraspsTheWeightsExertTheWrenchAndSumToTheRayScalesGauge) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> gauss(0, 1);
  int checked = 0;
  for (int index = 0; index < 60 && checked < 20; ++index) {
    const std::vector<Contact> contacts = testing::RandomGrasp(index, 4, 10);
    const QualityParams params = testing::RandomGraspParams();
    if (!EvaluateGrasp(contacts, params).force_closure) continue;
    ++checked;
    const std::vector<Wrench> edges = GraspWrenches(contacts, params);
    const WrenchGauge gauge(edges);
    ASSERT_TRUE(gauge.ok()) << gauge.error();
    std::vector<Wrench> directions(8);
    for (Wrench& d : directions)
      for (int k = 0; k < 6; ++k) d[k] = gauss(rng);
    std::string error;
    const std::vector<double> scale = RayScales(edges, directions, &error);
    ASSERT_EQ(scale.size(), directions.size()) << error;
    for (std::size_t i = 0; i < directions.size(); ++i) {
      const Wrench& w = directions[i];
      ASSERT_TRUE(gauge.Reaches(w));  // force closure reaches every wrench
      const double g = gauge.Gauge(w);
      EXPECT_NEAR(g, 1 / scale[i], 1e-9 * g) << "grasp " << index;
      const Eigen::VectorXd lambda = gauge.Decompose(w);
      EXPECT_GE(lambda.minCoeff(), 0.0);
      EXPECT_LE((lambda.array() > 0).count(), 6);
      EXPECT_NEAR(lambda.sum(), g, 1e-9 * g);
      EXPECT_LT((Sum(edges, lambda) - w).norm(), 1e-8 * w.norm()) << "grasp " << index;
      // homogeneous: twice the wrench, twice the force
      EXPECT_NEAR(gauge.Gauge(2 * w), 2 * g, 1e-9 * g);
    }
  }
  EXPECT_EQ(checked, 20);
}

}  // namespace
}  // namespace graspsim::planner
