// Tests of planner/quality.h: friction pyramids, analytic epsilon, properties, degenerate
// grasps, fast == reference, threads.

#include "planner/quality/quality.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <thread>

#include "sim/error.h"
#include "tests/planner/quality/quality_test_util.h"
#include "tests/planner/quality/random_contacts.h"

namespace graspsim::planner {
namespace {

using ::testing::HasSubstr;
using testing::CubeFaceCentreContacts;
using testing::RandomGrasp;
using testing::RandomGraspParams;

QualityParams Params(double mu, int edges, double torque_scale,
                     const Eigen::Vector3d& origin = Eigen::Vector3d::Zero()) {
  QualityParams p;
  p.mu = mu;
  p.edges = edges;
  p.torque_scale = torque_scale;
  p.torque_origin = origin;
  return p;
}

// ---------------------------------------------------------------------------------------------
// friction pyramid

TEST(FrictionConeWrenches, EdgesHaveUnitNormalComponentAndTangentialPartMu) {
  Contact c;
  c.p_W = {0.1, -0.2, 0.3};
  c.n_W = Eigen::Vector3d(0.3, -0.4, 0.8).normalized();
  const Eigen::Vector3d p_WT(0.05, 0.0, -0.1);
  const double mu = 0.7;
  const double r = 0.25;
  const std::vector<Wrench> w = FrictionConeWrenches(c, p_WT, mu, 8, r);
  ASSERT_EQ(w.size(), 8u);
  for (const Wrench& wk : w) {
    const Eigen::Vector3d f = wk.head<3>();
    EXPECT_NEAR(f.dot(c.n_W), 1.0, 1e-15);
    // the half-angle of the pyramid's edges is atan(mu), not 45 degrees (Simox's bug)
    EXPECT_NEAR((f - c.n_W).norm(), mu, 1e-15);
    EXPECT_NEAR(std::acos(f.normalized().dot(c.n_W)), std::atan(mu), 1e-12);
    const Eigen::Vector3d torque = (c.p_W - p_WT).cross(f) / r;
    EXPECT_LT((wk.tail<3>() - torque).norm(), 1e-15);
  }
}

TEST(FrictionConeWrenches, EdgesAreEvenlySpacedAroundTheNormal) {
  Contact c;
  c.n_W = Eigen::Vector3d(1.0, 2.0, -2.0).normalized();
  const int m = 6;
  const std::vector<Wrench> w = FrictionConeWrenches(c, Eigen::Vector3d::Zero(), 0.5, m, 1.0);
  for (int k = 0; k < m; ++k) {
    const Eigen::Vector3d a = w[k].head<3>() - c.n_W;
    const Eigen::Vector3d b = w[(k + 1) % m].head<3>() - c.n_W;
    EXPECT_NEAR(std::acos(a.normalized().dot(b.normalized())), 2.0 * std::numbers::pi / m, 1e-12);
  }
}

TEST(FrictionConeWrenches, NormalIsNormalisedAndZeroFrictionGivesOneWrench) {
  Contact c;
  c.n_W = {0.0, 0.0, 5.0};
  const std::vector<Wrench> w = FrictionConeWrenches(c, Eigen::Vector3d::Zero(), 0.0, 8, 1.0);
  ASSERT_EQ(w.size(), 1u);
  EXPECT_EQ(w[0].head<3>(), Eigen::Vector3d(0, 0, 1));
}

// ---------------------------------------------------------------------------------------------
// analytic cases

// Cube [-a, a]^3, contacts at the six face centres, 4 pyramid edges, torques about the centre
// divided by r. Face (axis i, side s) has p = s a e_i, n = -s e_i and (axis-aligned pyramid)
// edges f = -s e_i + rho mu e_j (j != i, rho = +-1), torque s rho (a mu / r) e_i x e_j; so with
// beta = a mu / r every wrench is (-s e_i + rho mu e_j, +-beta e_k), {i,j,k} = {1,2,3}.
// Along u* = (0, (1,1,1)/sqrt3) (a pure torque direction) the largest w.u* is beta/sqrt3, reached
// by the 12 wrenches whose torque is +beta e_k; their centroid is (0, beta/3 (1,1,1)) =
// (beta/sqrt3) u*, the foot of the origin on that supporting hyperplane, so a facet of the hull
// lies at distance beta/sqrt3 and epsilon <= beta/sqrt3. The hull's symmetry group (the 48
// symmetries of the cube) maps this facet to the 8 directions (0, (+-1,+-1,+-1)/sqrt3); that no
// other facet is nearer is what this test checks across mu and r: epsilon = mu a / (r sqrt3).
TEST(EpsilonQuality, CubeHeldAtItsSixFaceCentresHasEpsilonMuAOverRRootThree) {
  const double a = 0.05;
  for (double mu : {0.2, 0.5, 1.0}) {
    for (double r : {a, a * std::sqrt(3.0), 3.0 * a}) {
      const QualityParams params = Params(mu, 4, r);
      const double expected = mu * a / (r * std::sqrt(3.0));
      const GraspQuality fast = EvaluateGrasp(CubeFaceCentreContacts(a), params);
      const GraspQuality reference = EvaluateGraspReference(CubeFaceCentreContacts(a), params);
      EXPECT_NEAR(fast.epsilon, expected, 1e-12) << "mu " << mu << " r " << r;
      EXPECT_NEAR(reference.epsilon, expected, 1e-12) << "mu " << mu << " r " << r;
      EXPECT_TRUE(fast.force_closure);
      EXPECT_TRUE(fast.reason.empty()) << fast.reason;
    }
  }
}

// With r = r_max = a sqrt3 (the cube's corners) epsilon = mu / 3, whatever the cube's size.
TEST(EpsilonQuality, CubeWithTorqueScaleRmaxHasEpsilonMuOverThree) {
  for (double a : {0.01, 1.0, 30.0}) {
    const QualityParams params = Params(0.5, 4, a * std::sqrt(3.0));
    EXPECT_NEAR(EvaluateGrasp(CubeFaceCentreContacts(a), params).epsilon, 0.5 / 3.0, 1e-12);
  }
}

TEST(EpsilonQuality, VolumeOfTheCubeGraspMatchesTheReference) {
  QualityParams params = Params(0.5, 4, std::sqrt(3.0));
  params.need_volume = true;
  const GraspQuality fast = EvaluateGrasp(CubeFaceCentreContacts(1.0), params);
  const GraspQuality reference = EvaluateGraspReference(CubeFaceCentreContacts(1.0), params);
  EXPECT_GT(reference.volume, 0.0);
  EXPECT_NEAR(fast.volume, reference.volume, 1e-12 * reference.volume);
}

TEST(EpsilonQuality, ReportsNoVolumeUnlessAsked) {
  const GraspQuality q = EvaluateGrasp(CubeFaceCentreContacts(1.0), Params(0.5, 4, 1.0));
  EXPECT_EQ(q.volume, 0.0);
  EXPECT_TRUE(q.force_closure);
}

// Two fingers squeezing a box from one side only (all normals +z): every force pushes up, so
// the origin is outside the hull; epsilon is negative, not merely small.
TEST(EpsilonQuality, IsNegativeWhenEveryForcePushesTheSameWay) {
  std::vector<Contact> contacts;
  for (const Eigen::Vector3d& p : {Eigen::Vector3d(0.02, 0.01, -0.01),
                                   Eigen::Vector3d(-0.02, 0.01, -0.012),
                                   Eigen::Vector3d(0.0, -0.02, -0.008)}) {
    Contact c;
    c.p_W = p;
    c.n_W = Eigen::Vector3d(0.1 * p.x(), 0.1 * p.y(), 1.0).normalized();
    contacts.push_back(c);
  }
  const QualityParams params = Params(0.5, 8, 0.03);
  const GraspQuality fast = EvaluateGrasp(contacts, params);
  const GraspQuality reference = EvaluateGraspReference(contacts, params);
  EXPECT_FALSE(fast.force_closure);
  EXPECT_LT(reference.epsilon, -0.1);
  EXPECT_NEAR(fast.epsilon, reference.epsilon, 1e-12);
  EXPECT_THAT(fast.reason, HasSubstr("outside"));
}

// ---------------------------------------------------------------------------------------------
// degenerate grasps: not force closure, epsilon = volume = 0, a reason, no Qhull error

void ExpectDegenerate(const std::vector<Contact>& contacts, const QualityParams& params,
                      const std::string& reason_part) {
  QualityParams with_volume = params;
  with_volume.need_volume = true;
  for (const GraspQuality& q :
       {EvaluateGrasp(contacts, params), EvaluateGrasp(contacts, with_volume),
        EvaluateGraspReference(contacts, params)}) {
    EXPECT_FALSE(q.force_closure);
    EXPECT_EQ(q.epsilon, 0.0);
    EXPECT_EQ(q.volume, 0.0);
    EXPECT_THAT(q.reason, HasSubstr(reason_part));
  }
}

TEST(EpsilonQuality, IsZeroWhenAllContactsShareOneFace) {
  // four fingers on the top face z = 0.02 of a box, all pushing down
  std::vector<Contact> contacts;
  for (const Eigen::Vector2d& xy : {Eigen::Vector2d(0.01, 0.01), Eigen::Vector2d(-0.01, 0.02),
                                    Eigen::Vector2d(0.03, -0.01), Eigen::Vector2d(-0.02, -0.02)}) {
    Contact c;
    c.p_W = {xy.x(), xy.y(), 0.02};
    c.n_W = {0, 0, -1};
    contacts.push_back(c);
  }
  ExpectDegenerate(contacts, Params(0.5, 8, 0.05), "one hyperplane");
}

TEST(EpsilonQuality, IsZeroForTwoAntipodalContacts) {
  // a pinch across a sphere: nothing resists torsion about the line through the contacts
  std::vector<Contact> contacts(2);
  contacts[0].p_W = {0.03, 0, 0};
  contacts[0].n_W = {-1, 0, 0};
  contacts[1].p_W = {-0.03, 0, 0};
  contacts[1].n_W = {1, 0, 0};
  ExpectDegenerate(contacts, Params(0.8, 8, 0.03), "span only 5 of 6");
}

TEST(EpsilonQuality, IsZeroForFewerThanSevenWrenches) {
  // six frictionless contacts give six wrenches: no 6D hull
  ExpectDegenerate(CubeFaceCentreContacts(1.0), Params(0.0, 8, 1.0), "6 wrenches");
  ExpectDegenerate({}, Params(0.5, 8, 1.0), "0 wrenches");
}

TEST(EpsilonQuality, IsZeroForContactsOnOneLine) {
  std::vector<Contact> contacts(3);
  for (int i = 0; i < 3; ++i) {
    contacts[i].p_W = {0.01 * i, 0, 0};
    contacts[i].n_W = {0, 0, i % 2 == 0 ? 1.0 : -1.0};
  }
  ExpectDegenerate(contacts, Params(0.5, 8, 0.05), "span only 5 of 6");
}

TEST(EpsilonQuality, IsZeroWithAReasonForNonFiniteOrZeroInput) {
  std::vector<Contact> contacts = CubeFaceCentreContacts(1.0);
  contacts[3].p_W.x() = std::numeric_limits<double>::quiet_NaN();
  ExpectDegenerate(contacts, Params(0.5, 8, 1.0), "contact 3 has a non-finite position");
  contacts = CubeFaceCentreContacts(1.0);
  contacts[2].n_W = {0, std::numeric_limits<double>::infinity(), 0};
  ExpectDegenerate(contacts, Params(0.5, 8, 1.0), "contact 2 has a non-finite");
  contacts = CubeFaceCentreContacts(1.0);
  contacts[5].n_W = Eigen::Vector3d::Zero();
  ExpectDegenerate(contacts, Params(0.5, 8, 1.0), "contact 5 has a zero normal");
}

TEST(WrenchHull, CapturesQhullErrorsInsteadOfPrintingOrExiting) {
  // seven points on the hyperplane w_6 = 0: Qhull cannot build a 6D simplex
  std::vector<Wrench> flat;
  for (int i = 0; i < 7; ++i) {
    Wrench w = Wrench::Zero();
    if (i < 5) w[i] = 1.0;
    if (i == 6) w.head<5>().setConstant(-1.0);
    flat.push_back(w);
  }
  for (const WrenchHull& hull :
       {FullWrenchHull(flat, "Qt", true), FullWrenchHull(flat, "Q0", false),
        ClosestFacetWrenchHull(flat, false, Completion::kNever, 1e-10, false)}) {
    EXPECT_FALSE(hull.ok);
    EXPECT_THAT(hull.error, HasSubstr("QH6"));  // QH6154 flat simplex, or QH6214 too few
  }
}

TEST(QualityParams, InvalidValuesThrowNamingTheField) {
  const std::vector<Contact> cube = CubeFaceCentreContacts(1.0);
  auto message = [&](const QualityParams& p) {
    try {
      EvaluateGrasp(cube, p);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no exception");
  };
  EXPECT_EQ(message(Params(-0.1, 8, 1.0)), "quality mu must be a finite number >= 0 (was -0.10000000000000001)");
  EXPECT_EQ(message(Params(0.5, 2, 1.0)), "quality edges must be >= 3 (was 2)");
  EXPECT_EQ(message(Params(0.5, 8, 0.0)), "quality torque_scale must be a finite number > 0 (was 0)");
  EXPECT_THAT(message(Params(0.5, 8, 1.0, {0, std::nan(""), 0})), HasSubstr("torque_origin"));
  EXPECT_THROW(EvaluateGraspReference(cube, Params(0.5, 8, -1.0)), InputError);
}

// ---------------------------------------------------------------------------------------------
// properties on random grasps

TEST(EpsilonQuality, IsInvariantUnderPermutationOfContacts) {
  const QualityParams params = RandomGraspParams();
  std::mt19937 rng(7);
  for (int i = 0; i < 12; ++i) {
    std::vector<Contact> contacts = RandomGrasp(i, 4, 9);
    const GraspQuality q = EvaluateGrasp(contacts, params);
    std::shuffle(contacts.begin(), contacts.end(), rng);
    const GraspQuality shuffled = EvaluateGrasp(contacts, params);
    EXPECT_NEAR(shuffled.epsilon, q.epsilon, 1e-12) << "grasp " << i;
    EXPECT_EQ(shuffled.force_closure, q.force_closure);
  }
}

// A rigid motion X = (R, t) of the contacts and the torque origin maps every wrench w to
// diag(R, R) w, an isometry of wrench space, as long as the pyramid edges turn with R. They do
// for the 24 rotations of the cube (the tangent t1 follows the least-aligned coordinate axis;
// a flipped t1 maps an even pyramid onto itself); any translation is exact.
TEST(EpsilonQuality, IsInvariantUnderRigidMotionOfTheWholeGrasp) {
  std::vector<Eigen::Matrix3d> rotations;
  const int perms[6][3] = {{0, 1, 2}, {1, 2, 0}, {2, 0, 1}, {1, 0, 2}, {0, 2, 1}, {2, 1, 0}};
  for (const auto& perm : perms) {
    for (int signs = 0; signs < 8; ++signs) {
      Eigen::Matrix3d r = Eigen::Matrix3d::Zero();
      for (int k = 0; k < 3; ++k) r(perm[k], k) = (signs >> k & 1) ? -1.0 : 1.0;
      if (r.determinant() > 0) rotations.push_back(r);
    }
  }
  ASSERT_EQ(rotations.size(), 24u);
  const Eigen::Vector3d t(0.4, -1.3, 2.1);
  for (int i = 0; i < 6; ++i) {
    const std::vector<Contact> contacts = RandomGrasp(100 + i, 4, 8);
    QualityParams params = RandomGraspParams();
    params.torque_origin = {0.003, -0.002, 0.001};
    const GraspQuality q = EvaluateGrasp(contacts, params);
    for (int j = 0; j < 24; j += 5) {
      const Eigen::Matrix3d& R = rotations[j];
      std::vector<Contact> moved = contacts;
      for (Contact& c : moved) {
        c.p_W = R * c.p_W + t;
        c.n_W = R * c.n_W;
      }
      QualityParams moved_params = params;
      moved_params.torque_origin = R * params.torque_origin + t;
      const GraspQuality m = EvaluateGrasp(moved, moved_params);
      EXPECT_NEAR(m.epsilon, q.epsilon, 1e-11) << "grasp " << i << " rotation " << j;
      EXPECT_EQ(m.force_closure, q.force_closure);
    }
  }
}

// Edge k of the pyramid for mu is a convex combination of n (the mean of the edges for mu') and
// edge k for mu' > mu, and torque is linear in force: the hulls are nested. A ball about the
// origin inside the smaller hull is inside the larger one, so a positive epsilon can only grow
// (a negative one, a facet's distance outside, has no such order).
TEST(EpsilonQuality, IsNonDecreasingInMuOnceForceClosure) {
  int checked = 0;
  for (int i = 0; i < 10; ++i) {
    const std::vector<Contact> contacts = RandomGrasp(200 + i, 3, 8);
    QualityParams params = RandomGraspParams();
    double previous = -std::numeric_limits<double>::infinity();
    for (double mu : {0.1, 0.3, 0.5, 0.8, 1.2}) {
      params.mu = mu;
      const GraspQuality q = EvaluateGrasp(contacts, params);
      if (previous > 0.0) {
        EXPECT_GE(q.epsilon, previous - 1e-12) << "grasp " << i << " mu " << mu;
        EXPECT_TRUE(q.force_closure);
        ++checked;
      }
      previous = q.epsilon;
    }
  }
  EXPECT_GT(checked, 10);
}

// The 2m-edge pyramid contains the m-edge one (same edges plus the ones between), so a positive
// epsilon never decreases along 4, 8, 16, 32; and the m-edge pyramid for mu / cos(pi/m) contains
// the true cone, so the true cone's epsilon is bracketed and the gap shrinks.
TEST(EpsilonQuality, MoreConeEdgesConvergeUpwardToTheTrueCone) {
  int checked = 0;
  for (int i = 0; checked < 3 && i < 40; ++i) {
    const std::vector<Contact> contacts = RandomGrasp(400 + i, 4, 4);
    QualityParams params = RandomGraspParams();
    params.mu = 0.6;
    params.edges = 4;
    if (!EvaluateGrasp(contacts, params).force_closure) continue;
    ++checked;
    double previous = 0.0;
    double previous_gap = std::numeric_limits<double>::infinity();
    double first_gap = 0.0;
    for (int m : {4, 8, 16, 32}) {
      params.edges = m;
      params.mu = 0.6;
      const double inner = EvaluateGrasp(contacts, params).epsilon;
      params.mu = 0.6 / std::cos(std::numbers::pi / m);
      const double outer = EvaluateGrasp(contacts, params).epsilon;
      EXPECT_GE(inner, previous - 1e-12) << "grasp " << i << " edges " << m;
      EXPECT_GE(outer, inner - 1e-12);
      EXPECT_LE(outer - inner, previous_gap + 1e-12);
      previous = inner;
      previous_gap = outer - inner;
      if (m == 4) first_gap = previous_gap;
    }
    // the bracket shrinks like 1/cos(pi/m) - 1: 0.41 for 4 edges, 0.005 for 32
    EXPECT_LT(previous_gap, first_gap / 20.0) << "grasp " << i;
  }
  EXPECT_EQ(checked, 3);
}

// Scaling the part and the grasp by s scales r_max by s, so (p - c) x f / r_max is unchanged.
TEST(EpsilonQuality, WithTorqueScaleRmaxIsInvariantUnderScalingOfThePart) {
  for (int i = 0; i < 6; ++i) {
    const std::vector<Contact> contacts = RandomGrasp(300 + i, 4, 9);
    const QualityParams params = RandomGraspParams();
    const GraspQuality q = EvaluateGrasp(contacts, params);
    for (double s : {0.001, 7.0}) {
      std::vector<Contact> scaled = contacts;
      for (Contact& c : scaled) c.p_W *= s;
      QualityParams scaled_params = params;
      scaled_params.torque_scale *= s;
      EXPECT_NEAR(EvaluateGrasp(scaled, scaled_params).epsilon, q.epsilon, 1e-12);
    }
  }
}

// ---------------------------------------------------------------------------------------------
// fast == reference

TEST(EvaluateGrasp, MatchesTheReferenceOnRandomGrasps) {
  const QualityParams params = RandomGraspParams();
  QualityParams with_volume = params;
  with_volume.need_volume = true;
  QualityParams ranking = params;
  ranking.exact_nonclosure_epsilon = false;
  int closure = 0;
  for (int i = 0; i < 40; ++i) {
    const std::vector<Contact> contacts = RandomGrasp(1000 + i, 3, 9);
    const GraspQuality reference = EvaluateGraspReference(contacts, params);
    const GraspQuality fast = EvaluateGrasp(contacts, params);
    const GraspQuality full = EvaluateGrasp(contacts, with_volume);
    const GraspQuality ranked = EvaluateGrasp(contacts, ranking);
    closure += reference.force_closure;
    EXPECT_NEAR(fast.epsilon, reference.epsilon, 1e-9) << "grasp " << i;
    EXPECT_NEAR(full.epsilon, reference.epsilon, 1e-9) << "grasp " << i;
    EXPECT_NEAR(full.volume, reference.volume, 1e-9 * reference.volume) << "grasp " << i;
    EXPECT_EQ(fast.force_closure, reference.force_closure) << "grasp " << i;
    EXPECT_EQ(ranked.force_closure, reference.force_closure) << "grasp " << i;
    if (reference.force_closure) {
      EXPECT_NEAR(ranked.epsilon, reference.epsilon, 1e-9) << "grasp " << i;
    } else {
      // the cheap value is a facet that separates the origin: between the exact value and 0
      EXPECT_GE(ranked.epsilon, reference.epsilon - 1e-12) << "grasp " << i;
      EXPECT_LE(ranked.epsilon, kForceClosureTolerance) << "grasp " << i;
    }
  }
  // the set mixes both outcomes
  EXPECT_GT(closure, 5);
  EXPECT_LT(closure, 35);
}

TEST(EvaluateGrasp, GivesTheSameResultsFromSeveralThreadsAtOnce) {
  const QualityParams params = RandomGraspParams();
  QualityParams with_volume = params;
  with_volume.need_volume = true;
  constexpr int kGrasps = 24;
  std::vector<GraspQuality> serial(kGrasps);
  for (int i = 0; i < kGrasps; ++i) {
    serial[i] = EvaluateGrasp(RandomGrasp(2000 + i, 3, 8), i % 3 == 0 ? with_volume : params);
  }
  std::vector<GraspQuality> parallel(kGrasps);
  std::vector<GraspQuality> parallel_reference(kGrasps);
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t) {
    threads.emplace_back([&, t] {
      for (int i = t; i < kGrasps; i += 4) {
        parallel[i] = EvaluateGrasp(RandomGrasp(2000 + i, 3, 8), i % 3 == 0 ? with_volume : params);
        if (i % 4 == 1) parallel_reference[i] = EvaluateGraspReference(RandomGrasp(2000 + i, 3, 8), params);
      }
    });
  }
  for (std::thread& t : threads) t.join();
  for (int i = 0; i < kGrasps; ++i) {
    EXPECT_EQ(parallel[i].epsilon, serial[i].epsilon) << "grasp " << i;
    EXPECT_EQ(parallel[i].volume, serial[i].volume) << "grasp " << i;
    EXPECT_EQ(parallel[i].reason, serial[i].reason) << "grasp " << i;
    if (i % 4 == 1) {
      EXPECT_NEAR(parallel_reference[i].epsilon, serial[i].epsilon, 1e-9);
    }
  }
}

// ---------------------------------------------------------------------------------------------
// torque scale from a part's vertices

// the 8 corners of an axis-aligned box
std::vector<Eigen::Vector3d> BoxCorners(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  std::vector<Eigen::Vector3d> corners;
  for (int i = 0; i < 8; ++i) {
    corners.emplace_back(i & 1 ? hi.x() : lo.x(), i & 2 ? hi.y() : lo.y(), i & 4 ? hi.z() : lo.z());
  }
  return corners;
}

TEST(TorqueScale, OfABoxIsItsHalfDiagonalHalfExtentOrOne) {
  const std::vector<Eigen::Vector3d> box = BoxCorners({1, 2, 3}, {1.2, 2.6, 3.4});  // 0.2 x 0.6 x 0.4
  const Eigen::Vector3d centre(1.1, 2.3, 3.2);
  using Kind = QualityParams::TorqueScaleKind;
  EXPECT_NEAR(TorqueScale(box, centre, Kind::kRmax), std::sqrt(0.01 + 0.09 + 0.04), 1e-12);
  EXPECT_NEAR(TorqueScale(box, centre, Kind::kHalfBbox), 0.3, 1e-12);
  EXPECT_EQ(TorqueScale(box, centre, Kind::kOne), 1.0);
  EXPECT_THROW(TorqueScale({}, centre, Kind::kRmax), InputError);
  EXPECT_EQ(ParseTorqueScaleKind("half_bbox"), Kind::kHalfBbox);
  EXPECT_EQ(ToString(ParseTorqueScaleKind("r_max")), "r_max");
  try {
    ParseTorqueScaleKind("rmax");
    ADD_FAILURE() << "no exception";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "unknown torque scale 'rmax' (expected r_max, one or half_bbox)");
  }
}


}  // namespace
}  // namespace graspsim::planner
