// Grasp pictures: the chosen view sees contacts the fixed view misses, a finger between a contact
// and the eye hides it, a large part does not shrink the framing, a two-hand grasp draws both
// hands, rejected grasps are drawn only when asked and then carry their reason.
#include "planner/render/grasp_render.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>

#include "../test_meshes.h"
#include "hand/kinematics.h"

namespace graspsim::planner {
namespace {

namespace fs = std::filesystem;
using Eigen::Isometry3d;
using Eigen::Vector3d;

// A hand far from the origin, so it hides nothing near the part at the origin.
GraspResult GraspWithHandAway(const hand::HandModel& hand, std::vector<Contact> contacts) {
  GraspResult g;
  g.grip = hand.grips()[0].name;
  g.joints = hand.grips()[0].q_open;
  g.p_WH = Vector3d(1.0, 1.0, 1.0);
  g.contacts = std::move(contacts);
  g.quality.mu = 0.5;
  return g;
}

PlanRequest BoxRequest(double half_size) {
  PlanRequest request;
  request.part_mesh_P = testing::Box(half_size, half_size, half_size);
  return request;
}

// contacts on the three faces of a 10 cm cube that face away from the iso eye (+x, -y, +z):
// outward normals -x, +y and -z (the normals n_W point into the part)
std::vector<Contact> ContactsAwayFromIso() {
  return {{Vector3d(-0.05, 0.01, 0.0), Vector3d::UnitX(), "a"},
          {Vector3d(0.0, 0.05, 0.01), -Vector3d::UnitY(), "b"},
          {Vector3d(0.01, 0.0, -0.05), Vector3d::UnitZ(), "c"}};
}

int VisibleFrom(const PlanRequest& request, const hand::HandModel& hand, const GraspResult& g,
                const Vector3d& view_dir_W) {
  sim::TriangleMesh part_W = request.part_mesh_P;
  for (Vector3d& v : part_W.vertices) v = request.X_WP * v;
  int n = 0;
  for (const Contact& c : g.contacts)
    n += ContactVisible(c, view_dir_W, hand, g.X_WH(), g.joints, part_W);
  return n;
}

TEST(ChooseGraspView, SeesMoreContactsThanTheFixedIsoViewOnAGraspBuiltForIt) {
  const hand::HandModel hand = hand::BuiltInHand("human");
  const PlanRequest request = BoxRequest(0.05);
  const GraspResult g = GraspWithHandAway(hand, ContactsAwayFromIso());
  const Vector3d iso = sim::ViewDirection(sim::View::kIso, -Vector3d::UnitZ());
  ASSERT_EQ(VisibleFrom(request, hand, g, iso), 0);
  const GraspView chosen = ChooseGraspView(request, hand, g, iso);
  EXPECT_GE(chosen.visible_contacts, 2);
  EXPECT_EQ(VisibleFrom(request, hand, g, chosen.direction_W), chosen.visible_contacts);
  EXPECT_GT(chosen.spread, 0.0);
  // the same input gives the same view
  EXPECT_EQ(ChooseGraspView(request, hand, g, iso).direction_W, chosen.direction_W);
}

TEST(ChooseGraspView, LooksFromBelowOnlyWhenThatIsWhereTheContactsShow) {
  const hand::HandModel hand = hand::BuiltInHand("human");
  const PlanRequest request = BoxRequest(0.05);
  const Vector3d iso = sim::ViewDirection(sim::View::kIso, -Vector3d::UnitZ());
  // a contact on the top face: seen from above
  const GraspResult top = GraspWithHandAway(hand, {{Vector3d(0, 0, 0.05), -Vector3d::UnitZ(), "a"}});
  const GraspView from_above = ChooseGraspView(request, hand, top, iso);
  EXPECT_EQ(from_above.visible_contacts, 1);
  EXPECT_GT(-from_above.direction_W.z(), 0.1);  // the eye is above the horizon
  // a contact on the bottom face: the one view that sees it is from below
  const GraspResult bottom =
      GraspWithHandAway(hand, {{Vector3d(0, 0, -0.05), Vector3d::UnitZ(), "a"}});
  const GraspView from_below = ChooseGraspView(request, hand, bottom, iso);
  EXPECT_EQ(from_below.visible_contacts, 1);
  EXPECT_LT(-from_below.direction_W.z(), 0);
}

TEST(ContactVisible, IsFalseWhenTheHandLiesBetweenTheContactAndTheEye) {
  // a contact 1 mm in front of the palm (palm z is palmar), on a part in front of the palm:
  // seen from behind the hand, the palm is in the way; with the hand moved off, it is not
  const hand::HandModel hand = hand::BuiltInHand("human");
  const Eigen::VectorXd q = hand.grips()[0].q_open;
  const Vector3d p(0.0, 0.0, 0.0125);
  const Contact c{p, Vector3d::UnitZ(), "part"};
  const Vector3d from_behind = Vector3d(0.1, 0.0, 1.0).normalized();  // looks towards +z
  const sim::TriangleMesh nothing;
  EXPECT_FALSE(ContactVisible(c, from_behind, hand, Isometry3d::Identity(), q, nothing));
  Isometry3d away = Isometry3d::Identity();
  away.translation() = Vector3d(0.5, 0, 0);
  EXPECT_TRUE(ContactVisible(c, from_behind, hand, away, q, nothing));
  // and a contact never shows from the side its surface faces away from
  EXPECT_FALSE(ContactVisible(c, -from_behind, hand, away, q, nothing));
}

TEST(GraspFramingPoints, FrameTheHandAndThePartNearItNotAWholeLargePart) {
  const hand::HandModel hand = hand::BuiltInHand("human");
  const std::vector<Vector3d> hand_W{Vector3d(0, 0, 0.01), Vector3d(0.1, 0.05, 0.1)};
  const GraspResult g = GraspWithHandAway(hand, {{Vector3d(0, 0, 0), Vector3d::UnitZ(), "a"}});
  const auto extent = [](const std::vector<Vector3d>& points) {
    Vector3d lo = Vector3d::Constant(1e9), hi = -lo;
    for (const Vector3d& p : points) {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
    return (hi - lo).norm();
  };
  // a 2 m cube under the hand: the framing stays within the hand's bounds grown by the radius
  PlanRequest large;
  large.part_mesh_P = testing::Box(1.0, 1.0, 1.0, Vector3d(0, 0, -1.0));
  const std::vector<Vector3d> near = GraspFramingPoints(large, hand_W, g, 0.06);
  EXPECT_LT(extent(near), Vector3d(0.22, 0.17, 0.22).norm() + 1e-9);
  EXPECT_GT(extent(near), extent(hand_W));  // the part near the hand is in the frame
  // a small part is framed whole
  const PlanRequest small = BoxRequest(0.03);
  const std::vector<Vector3d> whole = GraspFramingPoints(small, hand_W, g, 0.06);
  for (const Vector3d& v : small.part_mesh_P.vertices)
    EXPECT_NE(std::find(whole.begin(), whole.end(), v), whole.end());
}

TEST(GraspScene, DrawsTheSecondHandOfATwoHandGraspWhenItIsGiven) {
  const hand::HandModel right = hand::BuiltInHand("human");
  const hand::HandModel left = hand::BuiltInHand("human", hand::Side::kLeft);
  PlanRequest request;
  request.part_mesh_P.vertices = {{0, 0, 0}, {0.1, 0, 0}, {0, 0.1, 0}};
  request.part_mesh_P.triangles = {{0, 1, 2}};
  GraspResult g;
  g.joints = Eigen::VectorXd::Zero(right.num_dofs());
  // the hand is drawn as its collision primitives: capsules and RSS
  const auto count = [](const sim::RenderScene& r) { return r.capsules.size() + r.rsses.size(); };
  const HandLook links = HandLook::kLinks;
  const std::size_t one = count(GraspScene(request, right, g, nullptr, links));
  ASSERT_GT(one, 0u);
  HandPair pair;
  pair.second.joints = Eigen::VectorXd::Zero(left.num_dofs());
  pair.second.p_WH = Eigen::Vector3d(0.5, 0, 0);
  g.pair = pair;
  EXPECT_EQ(count(GraspScene(request, right, g, nullptr, links)), one) << "no second hand model given";
  sim::RenderScene hand_only;
  AddHandToScene(hand_only, left, pair.second.joints, pair.second.X_WH());
  const sim::RenderScene both = GraspScene(request, right, g, &left, links);
  ASSERT_EQ(count(both), one + count(hand_only));
  // the second hand's primitives sit where its palm is, half a metre from the first's
  ASSERT_FALSE(hand_only.capsules.empty());
  EXPECT_TRUE(both.capsules.back().X_WS.isApprox(hand_only.capsules.back().X_WS));
  EXPECT_GT(both.capsules.back().X_WS.translation().x(), 0.3);
  // as skin: one mesh per hand
  const std::size_t part_and_obstacles = 1;
  EXPECT_EQ(GraspScene(request, right, g, &left).meshes.size(), part_and_obstacles + 2);
}

class SnapshotFolder : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("graspsim_snapshots_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::vector<std::string> Files() const {
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(dir_)) names.push_back(e.path().filename());
    std::sort(names.begin(), names.end());
    return names;
  }
  fs::path dir_;
};

GraspResult RejectedGrasp(const hand::HandModel& hand) {
  GraspResult g = GraspWithHandAway(hand, ContactsAwayFromIso());
  g.p_WH = Vector3d(0, -0.12, 0);
  g.rejection = "collides with obstacle table";
  return g;
}

SnapshotSettings SmallPictures() {
  SnapshotSettings s;
  s.width = 160;
  s.height = 120;
  s.supersample = 1;
  return s;
}

// pixels of the top rows that are strongly red (the rejection band)
int RedPixelsInTopRows(const sim::Image& image, int rows) {
  int n = 0;
  for (int y = 0; y < rows; ++y)
    for (int x = 0; x < image.width(); ++x) {
      const sim::Rgb8 p = image.at(x, y);
      n += p.r > 120 && p.g < 90 && p.b < 90;
    }
  return n;
}

TEST_F(SnapshotFolder, DrawNoRejectedHandByDefault) {
  const hand::HandModel hand = hand::BuiltInHand("human");
  const std::vector<std::string> written = WriteGraspSnapshots(
      dir_.string(), BoxRequest(0.05), hand, {RejectedGrasp(hand)}, -Vector3d::UnitZ(), SmallPictures());
  ASSERT_EQ(written.size(), 1u);
  EXPECT_EQ(Files(), std::vector<std::string>{"contact_sheet.png"});
  // it says why, on a dark band, not as a rejected grasp's red label
  const sim::Image sheet = sim::ReadPng(written[0]);
  EXPECT_EQ(RedPixelsInTopRows(sheet, 10), 0);
}

TEST_F(SnapshotFolder, DrawRejectedGraspsLabelledWithTheirReasonWhenAsked) {
  const hand::HandModel hand = hand::BuiltInHand("human");
  SnapshotSettings settings = SmallPictures();
  settings.rejected = true;
  const std::vector<std::string> written = WriteGraspSnapshots(
      dir_.string(), BoxRequest(0.05), hand, {RejectedGrasp(hand)}, -Vector3d::UnitZ(), settings);
  EXPECT_EQ(Files(), (std::vector<std::string>{"contact_sheet.png", "grasp_01_id0.png"}));
  const sim::Image picture = sim::ReadPng((dir_ / "grasp_01_id0.png").string());
  EXPECT_GT(RedPixelsInTopRows(picture, 8), picture.width() * 4);
  // the label holds the reason's text: white glyph pixels inside the band
  int white = 0;
  for (int y = 0; y < 12; ++y)
    for (int x = 0; x < picture.width(); ++x) {
      const sim::Rgb8 p = picture.at(x, y);
      white += p.r > 230 && p.g > 230 && p.b > 230;
    }
  EXPECT_GT(white, 20);
}

TEST(LabelRejected, WritesTheReasonOnARedBandAcrossTheTop) {
  sim::Image image(200, 100, {200, 200, 200});
  const sim::Image before = image;
  LabelRejected(image, "no contact");
  EXPECT_EQ(RedPixelsInTopRows(image, 8), 200 * 8 - [&] {
    int white = 0;
    for (int y = 0; y < 8; ++y)
      for (int x = 0; x < 200; ++x) white += image.at(x, y).r > 230 && image.at(x, y).g > 230;
    return white;
  }());
  for (int x = 0; x < 200; ++x) EXPECT_EQ(image.at(x, 99), before.at(x, 99));  // below: as was
  sim::Image other(200, 100, {200, 200, 200});
  LabelRejected(other, "not force closure");
  EXPECT_NE(other, image);  // the text differs with the reason
}

}  // namespace
}  // namespace graspsim::planner
