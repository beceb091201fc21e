// Tests of the grasp distance and the grouping of distinct grasps (planner/grouping.h).
#include "planner/grouping.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "sim/error.h"

namespace graspsim::planner {
namespace {

using Eigen::Vector3d;

constexpr double kL = 0.2;  // hand length (m)

GraspResult At(int id, const Vector3d& p, double angle, double epsilon,
               std::vector<std::string> links = {"palm", "index_distal"}) {
  GraspResult g;
  g.id = id;
  g.p_WH = p;
  g.q_WH = Eigen::Quaterniond(Eigen::AngleAxisd(angle, Vector3d::UnitZ()));
  g.joints = Eigen::VectorXd::Zero(4);
  for (const std::string& l : links) {
    Contact c;
    c.link = l;
    g.contacts.push_back(c);
  }
  g.epsilon = epsilon;
  g.force_closure = true;
  return g;
}

TEST(GraspDistance, IsThePalmTravelForAPureTranslation) {
  EXPECT_NEAR(GraspDistance(At(0, Vector3d::Zero(), 0, 1), At(1, Vector3d(0.03, 0, 0.04), 0, 1), kL),
              0.05, 1e-12);
}

TEST(GraspDistance, IsTheRotationAngleTimesTheHandLengthForAPureRotation) {
  EXPECT_NEAR(GraspDistance(At(0, Vector3d::Zero(), 0.1, 1), At(1, Vector3d::Zero(), 0.4, 1), kL),
              0.3 * kL, 1e-12);
}

TEST(GraspDistance, CountsJointAnglesAtHalfAHandLengthAndTouchingLinksAtAWholeOne) {
  GraspResult a = At(0, Vector3d::Zero(), 0, 1), b = a;
  b.joints << 0.2, 0.2, 0.2, 0.2;  // rms difference 0.2 rad
  EXPECT_NEAR(GraspDistance(a, b, kL), 0.5 * kL * 0.2, 1e-12);
  // {palm, index_distal} vs {palm, thumb_distal}: 1 common of 3 -> Jaccard distance 2/3
  GraspResult c = At(1, Vector3d::Zero(), 0, 1, {"palm", "thumb_distal"});
  EXPECT_NEAR(GraspDistance(a, c, kL), kL * 2.0 / 3.0, 1e-12);
  EXPECT_EQ(GraspDistance(a, a, kL), 0.0);
  EXPECT_EQ(GraspDistance(a, c, kL), GraspDistance(c, a, kL));
}

TEST(GraspDistance, ThrowsForJointVectorsOfDifferentSizes) {
  GraspResult a = At(0, Vector3d::Zero(), 0, 1), b = a;
  b.joints.resize(3);
  EXPECT_THROW(GraspDistance(a, b, kL), InputError);
}

// a fan of grasps: rolls 2 degrees apart round a circle of radius 5 cm, plus rejected ones
std::vector<GraspResult> Fan() {
  std::vector<GraspResult> out;
  for (int i = 0; i < 90; ++i) {
    const double a = i * 2 * M_PI / 180;
    GraspResult g = At(i, 0.05 * Vector3d(std::cos(a), std::sin(a), 0), a,
                       0.1 + 0.05 * std::sin(3 * a) + 1e-4 * i);
    if (i % 7 == 3) g.rejection = "not force closure";
    out.push_back(g);
  }
  return out;
}

TEST(GroupGrasps, LeadersArePairwiseFartherThanTheDistanceAndMembersWithinItOfTheirLeader) {
  std::vector<GraspResult> grasps = Fan();
  RankGrasps(grasps, RankBy::kEpsilon);
  const double distance = 0.04;
  GroupGrasps(grasps, kL, distance);
  const std::vector<int> leaders = GroupLeaders(grasps, 1000);
  ASSERT_GE(leaders.size(), 3u) << "the fan spans 180 degrees: several groups expected";
  EXPECT_EQ(static_cast<int>(leaders.size()), CountGroups(grasps));
  EXPECT_EQ(leaders.front(), 0) << "the best grasp leads group 1";
  for (std::size_t a = 0; a < leaders.size(); ++a)
    for (std::size_t b = a + 1; b < leaders.size(); ++b)
      EXPECT_GE(GraspDistance(grasps[leaders[a]], grasps[leaders[b]], kL), distance);
  int members = 0;
  for (const GraspResult& g : grasps) {
    if (!g.usable()) {
      EXPECT_EQ(g.group, 0);
      EXPECT_EQ(g.group_size, 0);
      continue;
    }
    ++members;
    ASSERT_GE(g.group, 1);
    EXPECT_LT(GraspDistance(grasps[leaders[g.group - 1]], g, kL), distance);
    EXPECT_EQ(g.group_size, static_cast<int>(std::count_if(grasps.begin(), grasps.end(),
                                                           [&](const GraspResult& h) {
                                                             return h.group == g.group;
                                                           })));
  }
  EXPECT_EQ(members, 90 - 13);
}

TEST(GroupGrasps, GivesTheSameGroupsWhateverTheOrderTheGraspsCameIn) {
  std::vector<GraspResult> a = Fan();
  RankGrasps(a, RankBy::kEpsilon);
  GroupGrasps(a, kL, 0.03);
  std::vector<GraspResult> b = Fan();
  std::shuffle(b.begin(), b.end(), std::mt19937(7));
  RankGrasps(b, RankBy::kEpsilon);
  GroupGrasps(b, kL, 0.03);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].id, b[i].id);
    EXPECT_EQ(a[i].group, b[i].group);
    EXPECT_EQ(a[i].group_size, b[i].group_size);
  }
}

TEST(GroupGrasps, PutsNearCopiesInOneGroupAndThrowsForANonPositiveDistance) {
  std::vector<GraspResult> grasps = {At(0, Vector3d::Zero(), 0, 0.2),
                                     At(1, Vector3d(0.001, 0, 0), 0.01, 0.1),
                                     At(2, Vector3d(0.5, 0, 0), 0, 0.15)};
  RankGrasps(grasps, RankBy::kEpsilon);
  GroupGrasps(grasps, kL, 0.04);
  EXPECT_EQ(grasps[0].id, 0);
  EXPECT_EQ(grasps[0].group, 1);
  EXPECT_EQ(grasps[0].group_size, 2);
  EXPECT_EQ(grasps[1].id, 2);
  EXPECT_EQ(grasps[1].group, 2);
  EXPECT_EQ(grasps[2].group, 1);
  EXPECT_EQ(GroupLeaders(grasps, 1), std::vector<int>{0});
  EXPECT_EQ(GroupLeaders(grasps, 5), (std::vector<int>{0, 1}));
  EXPECT_THROW(GroupGrasps(grasps, kL, 0.0), InputError);
}

}  // namespace
}  // namespace graspsim::planner
