// Pictures of a hand's grips: the hand's shapes go into the scene, the rendered hand covers the
// pixels its links project to, and `graspsim grips --render` writes the files or fails cleanly.
#include "planner/render/hand_render.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>

#include "hand/kinematics.h"
#include "sim/error.h"
#include "sim/image.h"

namespace graspsim::planner {
namespace {

namespace fs = std::filesystem;
using Eigen::Vector3d;

int TotalShapes(const hand::HandModel& hand) {
  int n = 0;
  for (const hand::Link& l : hand.links()) n += static_cast<int>(l.shapes.size());
  return n;
}

// pixel (column, row) that a world point projects to with a look-at perspective camera
Eigen::Vector2d Project(const sim::Camera& c, double aspect, int width, int height,
                        const Vector3d& p_W) {
  const Vector3d f = (c.target - c.eye).normalized();
  const Vector3d u = (c.up - c.up.dot(f) * f).normalized();
  const Vector3d s = f.cross(u);
  const Vector3d d = p_W - c.eye;
  const double t = std::tan(c.fov_y_deg * std::numbers::pi / 360.0);
  const double x = d.dot(s) / (d.dot(f) * t * aspect), y = d.dot(u) / (d.dot(f) * t);
  return {(x + 1) / 2 * width, (1 - y) / 2 * height};
}

bool SameColour(const sim::Rgb8& a, const sim::Rgb8& b) {
  return std::abs(a.r - b.r) <= 2 && std::abs(a.g - b.g) <= 2 && std::abs(a.b - b.b) <= 2;
}

TEST(AddHandToScene, AddsOneCapsuleOrRssPerLinkShapeInTheGivenColour) {
  const hand::HandModel hand = hand::BuiltInHand("human");
  sim::RenderScene scene;
  const sim::Colour blue{0.1f, 0.2f, 0.9f};
  AddHandToScene(scene, hand, hand.grips()[0].q_closed, Eigen::Isometry3d::Identity(), blue);
  EXPECT_EQ(static_cast<int>(scene.capsules.size() + scene.rsses.size()), TotalShapes(hand));
  EXPECT_FALSE(scene.capsules.empty());
  EXPECT_FALSE(scene.rsses.empty());
  for (const sim::RenderCapsule& c : scene.capsules) EXPECT_EQ(c.colour, blue);
  EXPECT_THROW(AddHandToScene(scene, hand, Eigen::VectorXd::Zero(3), Eigen::Isometry3d::Identity()),
               InputError);
}

TEST(DrawHand, AddsTheSkinAsOneMeshOrTheLinksAsShapes) {
  const hand::HandModel hand = hand::BuiltInHand("human");
  const Eigen::VectorXd q = hand.grips()[0].q_closed;
  sim::RenderScene skin_scene;
  const sim::TriangleMesh skin = DrawHand(skin_scene, hand, q, Eigen::Isometry3d::Identity());
  ASSERT_EQ(skin_scene.meshes.size(), 1u);
  EXPECT_TRUE(skin_scene.capsules.empty());
  EXPECT_EQ(skin_scene.meshes[0].mesh.num_triangles(), skin.num_triangles());
  EXPECT_EQ(skin_scene.meshes[0].vertex_colours.size(), skin.vertices.size());
  EXPECT_TRUE(skin_scene.meshes[0].markers_over);  // contacts show over the skin
  HandStyle links;
  links.look = HandLook::kLinks;
  sim::RenderScene link_scene;
  EXPECT_TRUE(DrawHand(link_scene, hand, q, Eigen::Isometry3d::Identity(), links).empty());
  EXPECT_EQ(static_cast<int>(link_scene.capsules.size() + link_scene.rsses.size()), TotalShapes(hand));
  EXPECT_EQ(ParseHandLook("links"), HandLook::kLinks);
  EXPECT_THROW(ParseHandLook("mitten"), InputError);
}

TEST(SkinColours, PutANailOnTheBackOfAFingertipAndLightenThePalmSide) {
  const hand::HandModel hand = hand::BuiltInHand("human");
  const Eigen::VectorXd q = Eigen::VectorXd::Zero(hand.num_dofs());
  const Eigen::Isometry3d X_WH = Eigen::Isometry3d::Identity();
  const sim::TriangleMesh skin = hand::HandSkin(hand, X_WH, q);
  const std::vector<sim::Colour> colours = SkinColours(hand, X_WH, q, skin);
  const auto X_WL = hand::LinkPoses(hand, X_WH, q);
  const auto colour_near = [&](const std::string& link, const Vector3d& p_L) {
    const Vector3d p_W = X_WL[hand.FindLink(link)] * p_L;
    std::size_t best = 0;
    for (std::size_t v = 1; v < skin.vertices.size(); ++v)
      if ((skin.vertices[v] - p_W).norm() < (skin.vertices[best] - p_W).norm()) best = v;
    return colours[best];
  };
  // index fingertip: capsule along y from 2 to 15.8 mm at z = 0.5 mm, radius 7.2 mm (z palmar)
  const sim::Colour nail = colour_near("index_distal", Vector3d(0, 0.012, 0.0005 - 0.0076));
  const sim::Colour pad = colour_near("index_distal", Vector3d(0, 0.012, 0.0005 + 0.0076));
  EXPECT_GT(nail.z(), pad.z() + 0.05f);  // nails are pale pink, the pad is skin
  // middle proximal phalanx (radius 9 mm): the palm side lighter than the back in every channel
  const sim::Colour back = colour_near("middle_proximal", Vector3d(0, 0.03, -0.0094));
  const sim::Colour front = colour_near("middle_proximal", Vector3d(0, 0.03, 0.0094));
  EXPECT_TRUE((front.array() > back.array()).all()) << front.transpose() << " / " << back.transpose();
}

TEST(AddGcpToScene, DrawsThreeAxesAndTheApproachArrowFromTheGcp) {
  Eigen::Isometry3d X_WG = Eigen::Isometry3d::Identity();
  X_WG.translation() = Vector3d(0.1, 0.2, 0.3);
  sim::RenderScene scene;
  AddGcpToScene(scene, X_WG, 0.01);
  ASSERT_EQ(scene.arrows.size(), 4u);
  ASSERT_EQ(scene.spheres.size(), 1u);
  const sim::RenderArrow& approach = scene.arrows.back();
  const Vector3d a = Vector3d(0, 1, 1).normalized();
  EXPECT_LT((approach.direction_W.normalized() - a).norm(), 1e-12);
  EXPECT_LT((approach.p_W - approach.length * a - X_WG.translation()).norm(),
            1e-12);  // tail at GCP
  EXPECT_THROW(AddGcpToScene(scene, X_WG, 0.0), InputError);
}

TEST(RenderGrip, TheHandCoversThePixelsItsMetacarpalsProjectToAndFillsTheFrame) {
  const hand::HandModel hand = hand::BuiltInHand("human");
  const hand::Grip& grip = hand.GetGrip("Tip Pinch");
  sim::Renderer renderer(96, 96, 1);
  const sim::Image image = RenderGrip(renderer, hand, grip, GripState::kClosed);
  const sim::RenderScene scene = GripScene(hand, grip, GripState::kClosed);
  const sim::Camera camera = GripCamera(scene, hand.side(), renderer.aspect());
  sim::RenderScene empty;
  empty.background_top = scene.background_top;
  empty.background_bottom = scene.background_bottom;
  const sim::Image background = renderer.Render(empty, camera);

  // the centres of the index and middle metacarpal slabs (the back of the palm)
  const auto X_WL = hand::LinkPoses(hand, GripPicturePalmPose(), grip.q_closed);
  for (const char* name : {"index_metacarpal", "middle_metacarpal", "index_middle"}) {
    const int link = hand.FindLink(name);
    ASSERT_GE(link, 0);
    const Vector3d p_W = X_WL[link] * hand.links()[link].shapes[0].X_LS.translation();
    const Eigen::Vector2d px = Project(camera, renderer.aspect(), 96, 96, p_W);
    ASSERT_TRUE(px.x() > 1 && px.x() < 94 && px.y() > 1 && px.y() < 94) << name << px.transpose();
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        const int x = static_cast<int>(px.x()) + dx, y = static_cast<int>(px.y()) + dy;
        EXPECT_FALSE(SameColour(image.at(x, y), background.at(x, y)))
            << name << " at " << x << "," << y;
      }
  }
  // framed automatically: the drawing spans most of the image in both directions
  int min_x = 96, max_x = -1, min_y = 96, max_y = -1, covered = 0;
  for (int y = 0; y < 96; ++y)
    for (int x = 0; x < 96; ++x)
      if (!SameColour(image.at(x, y), background.at(x, y))) {
        ++covered;
        min_x = std::min(min_x, x), max_x = std::max(max_x, x);
        min_y = std::min(min_y, y), max_y = std::max(max_y, y);
      }
  EXPECT_GT(covered, 96 * 96 / 8);
  EXPECT_GT(std::max(max_x - min_x, max_y - min_y), 96 * 8 / 10);
}

TEST(GripFileStem, IsLowerCaseWithUnderscores) {
  EXPECT_EQ(GripFileStem("Tip Pinch"), "tip_pinch");
  EXPECT_EQ(GripFileStem("Prismatic 4F Pinch"), "prismatic_4f_pinch");
  EXPECT_EQ(GripFileStem("  a--b  "), "a_b");
  EXPECT_EQ(GripFileStem("--"), "grip");
}

}  // namespace
}  // namespace graspsim::planner
