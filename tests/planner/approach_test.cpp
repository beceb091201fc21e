#include "planner/approach.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "sim/error.h"

namespace graspsim::planner {
namespace {

using Eigen::Vector3d;

// Axis-aligned box [-a, a] x [-b, b] x [-c, c], outward CCW winding.
sim::TriangleMesh Box(double a, double b, double c) {
  sim::TriangleMesh m;
  for (int i = 0; i < 8; ++i)
    m.vertices.emplace_back((i & 1) ? a : -a, (i & 2) ? b : -b, (i & 4) ? c : -c);
  const int f[12][3] = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                        {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  for (const auto& t : f) m.triangles.emplace_back(t[0], t[1], t[2]);
  return m;
}

Eigen::Isometry3d SomePose() {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(0.7, Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  X.translation() = Vector3d(0.3, -0.2, 0.9);
  return X;
}

TEST(NearestSurfacePoint, SnapsAPointAboveAFaceOntoThatFaceWithItsOutwardNormal) {
  const sim::TriangleMesh box = Box(0.1, 0.2, 0.05);
  const Eigen::Isometry3d X_WM = SomePose();
  const SurfacePoint s = NearestSurfacePoint(box, X_WM, X_WM * Vector3d(0.02, -0.03, 0.3));
  EXPECT_TRUE(s.p_W.isApprox(X_WM * Vector3d(0.02, -0.03, 0.05), 1e-12));
  EXPECT_TRUE(s.n_W.isApprox(X_WM.linear() * Vector3d::UnitZ(), 1e-12));
  EXPECT_NEAR(s.distance, 0.25, 1e-12);
}

TEST(NearestSurfacePoint, SnapsAnInsidePointToTheNearestFace) {
  const SurfacePoint s = NearestSurfacePoint(Box(0.1, 0.2, 0.05), Eigen::Isometry3d::Identity(),
                                             Vector3d(0.09, 0, 0.01));
  EXPECT_TRUE(s.p_W.isApprox(Vector3d(0.1, 0, 0.01), 1e-12));
  EXPECT_TRUE(s.n_W.isApprox(Vector3d::UnitX(), 1e-12));
}

TEST(NearestSurfacePoint, AveragesTheNormalsAtACorner) {
  const SurfacePoint s = NearestSurfacePoint(Box(0.1, 0.1, 0.1), Eigen::Isometry3d::Identity(),
                                             Vector3d(1, 1, 1));
  EXPECT_TRUE(s.p_W.isApprox(Vector3d(0.1, 0.1, 0.1), 1e-12));
  EXPECT_TRUE(s.n_W.isApprox(Vector3d(1, 1, 1).normalized(), 1e-9));
}

TEST(NearestSurfacePoint, RejectsAMeshWithoutTriangles) {
  EXPECT_THROW(NearestSurfacePoint({}, Eigen::Isometry3d::Identity(), Vector3d::Zero()),
               InputError);
}

TEST(ResolveApproach, PointsOppositeTheOutwardNormalWithoutTilt) {
  ApproachRequest request;
  request.point_W = Vector3d(0.01, 0.02, 0.5);
  const ApproachLine line =
      ResolveApproach(request, Box(0.1, 0.1, 0.1), Eigen::Isometry3d::Identity());
  EXPECT_TRUE(line.p_W.isApprox(Vector3d(0.01, 0.02, 0.1), 1e-12));
  EXPECT_TRUE(line.d_W.isApprox(-Vector3d::UnitZ(), 1e-12));
}

TEST(ResolveApproach, TiltAboutOnePartAxisTurnsTheDirectionByExactlyThatAngle) {
  const sim::TriangleMesh box = Box(0.1, 0.1, 0.1);
  const Eigen::Isometry3d X_WM = SomePose();
  for (double tilt : {0.1, 0.5, 1.2}) {
    for (int axis : {0, 1}) {
      ApproachRequest request;
      request.point_W = X_WM * Vector3d(0.02, 0, 0.3);
      request.tilt(axis) = tilt;
      const ApproachLine line = ResolveApproach(request, box, X_WM);
      EXPECT_NEAR(line.d_W.norm(), 1, 1e-12);
      EXPECT_NEAR(std::acos(line.d_W.dot(-line.n_W)), tilt, 1e-9);
      // the arrow turns about the part's own axis, which stays perpendicular to it
      EXPECT_NEAR(line.d_W.dot(X_WM.linear().col(axis)), 0, 1e-12);
    }
  }
}

TEST(ResolveApproach, TiltsAboutXThenY) {
  // -z turned by 90 deg about x would be +y; a smaller pair checks the composition order
  ApproachRequest request;
  request.point_W = Vector3d(0, 0, 0.3);
  request.tilt = Eigen::Vector2d(0.3, 0.4);
  const ApproachLine line = ResolveApproach(request, Box(0.1, 0.1, 0.1), Eigen::Isometry3d::Identity());
  const Vector3d expected = Eigen::AngleAxisd(0.4, Vector3d::UnitY()) *
                            (Eigen::AngleAxisd(0.3, Vector3d::UnitX()) * -Vector3d::UnitZ());
  EXPECT_TRUE(line.d_W.isApprox(expected, 1e-12));
}

TEST(ResolveApproach, KeepsAnExplicitDirectionNormalised) {
  ApproachRequest request;
  request.point_W = Vector3d(0, 0, 0.3);
  request.direction_W = Vector3d(1, 0, -2);
  const ApproachLine line =
      ResolveApproach(request, Box(0.1, 0.1, 0.1), Eigen::Isometry3d::Identity());
  EXPECT_TRUE(line.d_W.isApprox(Vector3d(1, 0, -2).normalized(), 1e-12));
}

TEST(ResolveApproach, RejectsADirectionPointingOutOfThePart) {
  ApproachRequest request;
  request.point_W = Vector3d(0, 0, 0.3);
  request.direction_W = Vector3d(0, 0, 1);
  try {
    ResolveApproach(request, Box(0.1, 0.1, 0.1), Eigen::Isometry3d::Identity());
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("points out of the part"), std::string::npos) << e.what();
  }
}

TEST(ResolveApproach, RejectsATiltOfNinetyDegreesOrMore) {
  ApproachRequest request;
  request.point_W = Vector3d(0, 0, 0.3);
  request.tilt(0) = M_PI / 2;
  EXPECT_THROW(ResolveApproach(request, Box(0.1, 0.1, 0.1), Eigen::Isometry3d::Identity()),
               InputError);
}

TEST(GcpRotation, MapsTheHalfwayVectorOntoTheApproachForRandomDirectionsAndRolls) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> g;
  std::uniform_real_distribution<double> u(0, 2 * M_PI);
  const Vector3d a_G = Vector3d(0, 1, 1).normalized();
  for (int k = 0; k < 200; ++k) {
    const Vector3d d = Vector3d(g(rng), g(rng), g(rng)).normalized();
    const double roll = u(rng);
    const Eigen::Matrix3d R = GcpRotation(d, roll);
    EXPECT_TRUE((R.transpose() * R).isApprox(Eigen::Matrix3d::Identity(), 1e-12));
    EXPECT_NEAR(R.determinant(), 1, 1e-12);
    EXPECT_TRUE((R * a_G).isApprox(d, 1e-12));
  }
}

TEST(GcpRotation, RollTurnsTheFrameAboutTheApproachByTheRollAngle) {
  const Vector3d d = Vector3d(0.2, -0.5, 0.8).normalized();
  const Eigen::Matrix3d R0 = GcpRotation(d, 0);
  for (double roll : {0.3, 2.0, 5.5}) {
    const Eigen::Matrix3d R = GcpRotation(d, roll);
    EXPECT_TRUE(R.isApprox(Eigen::AngleAxisd(roll, d) * R0, 1e-12));
  }
}

TEST(PartHeightAgainst, IsZeroOnTheTopFaceAndTheBoxHeightFromTheBottomFaceSeenFromAbove) {
  const sim::TriangleMesh box = Box(0.1, 0.1, 0.05);
  EXPECT_NEAR(PartHeightAgainst(box, Eigen::Isometry3d::Identity(), Vector3d(0, 0, 0.05),
                                -Vector3d::UnitZ()),
              0, 1e-15);
  EXPECT_NEAR(PartHeightAgainst(box, Eigen::Isometry3d::Identity(), Vector3d(0, 0, -0.05),
                                -Vector3d::UnitZ()),
              0.1, 1e-15);
}

TEST(RayCast, HitsTheNearFaceOfABoxAndMissesBesideIt) {
  const sim::TriangleMesh box = Box(0.1, 0.1, 0.1);
  const Eigen::Isometry3d X_WM = SomePose();
  const auto hit = RayCast(box, X_WM, X_WM * Vector3d(0.03, 0.02, 1), X_WM.linear() * -Vector3d::UnitZ());
  ASSERT_TRUE(hit);
  EXPECT_NEAR(*hit, 0.9, 1e-12);
  EXPECT_FALSE(RayCast(box, X_WM, X_WM * Vector3d(0.3, 0, 1), X_WM.linear() * -Vector3d::UnitZ()));
}

}  // namespace
}  // namespace graspsim::planner
