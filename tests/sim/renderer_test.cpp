#include "sim/renderer.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "sim/colormap.h"
#include "sim/error.h"

namespace graspsim::sim {
namespace {

using Eigen::Vector3d;
using ::testing::HasSubstr;

constexpr double kPi = std::numbers::pi;

// An axis-aligned box centred on the origin with the given half extents, wound outward.
TriangleMesh Box(const Vector3d& h) {
  TriangleMesh m;
  for (int k = 0; k < 8; ++k) {
    m.vertices.emplace_back((k & 1 ? 1 : -1) * h.x(), (k & 2 ? 1 : -1) * h.y(),
                            (k & 4 ? 1 : -1) * h.z());
  }
  const int faces[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                           {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& f : faces) {
    m.triangles.emplace_back(f[0], f[1], f[2]);
    m.triangles.emplace_back(f[0], f[2], f[3]);
  }
  return m;
}

// A square [-1, 1]^2 in the plane z = 0 as an n x n grid of vertices.
TriangleMesh Grid(int n) {
  TriangleMesh m;
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) m.vertices.emplace_back(-1 + 2.0 * i / (n - 1), -1 + 2.0 * j / (n - 1), 0);
  }
  for (int j = 0; j + 1 < n; ++j) {
    for (int i = 0; i + 1 < n; ++i) {
      const int a = j * n + i;
      m.triangles.emplace_back(a, a + 1, a + n + 1);
      m.triangles.emplace_back(a, a + n + 1, a + n);
    }
  }
  return m;
}

Rgb8 ToRgb8(const Colour& c) {
  return {static_cast<std::uint8_t>(std::lround(c.x() * 255)),
          static_cast<std::uint8_t>(std::lround(c.y() * 255)),
          static_cast<std::uint8_t>(std::lround(c.z() * 255))};
}

int Difference(Rgb8 a, Rgb8 b) {
  return std::max({std::abs(a.r - b.r), std::abs(a.g - b.g), std::abs(a.b - b.b)});
}

RenderScene PlainScene(const Colour& background) {
  RenderScene scene;
  scene.background_top = scene.background_bottom = background;
  return scene;
}

// Camera on +z looking down at the origin with +y up (so +x is to the right).
Camera FromAbove(double height) {
  Camera camera;
  camera.eye = {0, 0, height};
  camera.target = {0, 0, 0};
  camera.up = {0, 1, 0};
  camera.fov_y_deg = 30;
  return camera;
}

TEST(Renderer, UnitCubeSeenFromAbovePutsItsTopFaceWherePerspectiveSays) {
  const Colour background{0.9f, 0.9f, 0.9f};
  const Colour red{0.8f, 0.3f, 0.2f};
  RenderScene scene = PlainScene(background);
  RenderMesh cube;
  cube.mesh = Box({0.5, 0.5, 0.5});
  cube.colour = red;
  scene.meshes.push_back(cube);
  const int w = 80, h = 60;
  Renderer renderer(w, h, 2);
  const Image image = renderer.Render(scene, FromAbove(5));
  ASSERT_EQ(image.width(), w);
  ASSERT_EQ(image.height(), h);

  // the top face (z = 0.5, 4.5 below the eye) spans +-0.5 / 4.5 / tan(15 deg) of half the height
  const double half = 0.5 / 4.5 / std::tan(15 * kPi / 180) * h / 2;
  int inside = 0, outside = 0;
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const double dx = std::abs(x + 0.5 - w / 2.0), dy = std::abs(y + 0.5 - h / 2.0);
      const Rgb8 p = image.at(x, y);
      if (dx < half - 1 && dy < half - 1) {
        ++inside;
        // facing the camera, the face shows its own colour
        EXPECT_LE(Difference(p, ToRgb8(red)), 8) << "at " << x << ", " << y;
      } else if (dx > half + 1 || dy > half + 1) {
        ++outside;
        EXPECT_EQ(p, ToRgb8(background)) << "at " << x << ", " << y;
      }
    }
  }
  EXPECT_GT(inside, 200);
  EXPECT_GT(outside, 3000);
}

TEST(Renderer, OutlinesDrawDarkLinesOnTheSilhouetteOnlyWhenAsked) {
  RenderScene scene = PlainScene({1, 1, 1});
  RenderMesh cube;
  cube.mesh = Box({0.5, 0.5, 0.5});
  cube.colour = {0.9f, 0.9f, 0.9f};
  scene.meshes.push_back(cube);
  const int w = 80, h = 60;
  Renderer renderer(w, h, 2);
  const Image outlined = renderer.Render(scene, FromAbove(5));
  scene.meshes[0].outline = false;
  const Image plain = renderer.Render(scene, FromAbove(5));
  // the silhouette column: the top face's right edge (see the cube test above)
  const double half = 0.5 / 4.5 / std::tan(15 * kPi / 180) * h / 2;
  const int edge = static_cast<int>(std::floor(w / 2.0 + half));
  int darkest_outlined = 255, darkest_plain = 255;
  for (int x = edge - 1; x <= edge + 1; ++x) {
    darkest_outlined = std::min<int>(darkest_outlined, outlined.at(x, h / 2).g);
    darkest_plain = std::min<int>(darkest_plain, plain.at(x, h / 2).g);
  }
  EXPECT_LT(darkest_outlined, 140);
  EXPECT_GT(darkest_plain, 200);
  EXPECT_EQ(outlined.at(w / 2, h / 2), plain.at(w / 2, h / 2)) << "no lines inside the face";
}

TEST(Renderer, ColourMappedPlaneShowsTheMapFromLeftToRight) {
  const Colour background{1, 1, 1};
  RenderScene scene = PlainScene(background);
  const int n = 11;
  RenderMesh plane;
  plane.mesh = Grid(n);
  std::vector<double> values;
  for (const Vector3d& p : plane.mesh.vertices) values.push_back(p.x());  // low left, high right
  const ColorMap map = ColorMap::Viridis();
  plane.vertex_colours = MapScalars(values, map, -1, 1);
  scene.meshes.push_back(plane);
  const int w = 120, h = 90;
  Renderer renderer(w, h, 2);
  const double height = 5;
  const Image image = renderer.Render(scene, FromAbove(height));

  // column of world x on the plane: x / (height * tan(fov_x / 2)) of half the width
  const double tan_half_x = std::tan(15 * kPi / 180) * w / h;
  const auto column = [&](double x) {
    return static_cast<int>(std::floor(w / 2.0 + x / (height * tan_half_x) * w / 2.0));
  };
  for (double x : {-0.8, -0.4, 0.0, 0.4, 0.8}) {
    const Rgb8 expected = map.Rgb((x + 1) / 2);
    for (int y : {h / 2 - 5, h / 2, h / 2 + 5}) {
      EXPECT_LE(Difference(image.at(column(x), y), expected), 10) << "x " << x << " row " << y;
    }
  }
  // left of the plane's edge and above it: background
  EXPECT_EQ(image.at(column(-1.0) - 3, h / 2), ToRgb8(background));
  EXPECT_EQ(image.at(w / 2, 2), ToRgb8(background));
}

RenderScene BusyScene() {
  RenderScene scene;
  RenderMesh part;
  part.mesh = Box({0.05, 0.03, 0.02});
  scene.meshes.push_back(part);
  RenderMesh glass;
  glass.mesh = Box({0.1, 0.1, 0.004});
  glass.X_WM.translation() = Vector3d(0, 0, -0.03);
  glass.opacity = 0.5f;
  glass.shading = Shading::kFlat;
  scene.meshes.push_back(glass);
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Vector3d(0, 0, 0.06);
  X.linear() = Eigen::AngleAxisd(1.2, Vector3d::UnitY()).toRotationMatrix();
  scene.capsules.push_back({Capsule(0.008, 0.02), X});
  X.translation() = Vector3d(0.03, 0.02, 0.09);
  scene.rsses.push_back({Rss(0.01, 0.03, 0.02), X});
  scene.spheres.push_back({Vector3d(0.05, 0, 0), 0.004});
  scene.cones.push_back(FrictionCone({0.05, 0, 0}, {-1, 0, 0}, 0.5, 0.025));
  scene.arrows.push_back({Vector3d(0, 0, 0.02), Vector3d(0, 0, -1), 0.08});
  return scene;
}

TEST(Renderer, RenderingTwiceGivesIdenticalBytes) {
  const RenderScene scene = BusyScene();
  Renderer a(160, 120, 3);
  const Camera camera = FrameScene(scene, View::kIso, a.aspect());
  const Image first = a.Render(scene, camera);
  EXPECT_EQ(a.Render(scene, camera), first);
  Renderer b(160, 120, 3);
  EXPECT_EQ(b.Render(scene, camera), first) << "a second renderer gives the same bytes";
}

TEST(Renderer, FlippedWindingLooksTheSameWithTwoSidedLighting) {
  RenderScene scene = PlainScene({1, 1, 1});
  RenderMesh cube;
  cube.mesh = Box({0.5, 0.3, 0.2});
  cube.shading = Shading::kFlat;
  scene.meshes.push_back(cube);
  Renderer renderer(96, 72, 2);
  const Camera camera = FrameScene(scene, View::kIso, renderer.aspect());
  const Image outward = renderer.Render(scene, camera);
  for (Eigen::Vector3i& t : scene.meshes[0].mesh.triangles) std::swap(t[1], t[2]);
  const Image inward = renderer.Render(scene, camera);
  int worst = 0;
  for (int y = 0; y < outward.height(); ++y) {
    for (int x = 0; x < outward.width(); ++x) {
      worst = std::max(worst, Difference(outward.at(x, y), inward.at(x, y)));
    }
  }
  EXPECT_LE(worst, 2);
}

TEST(Renderer, NearerOpaqueItemsHideFartherOnes) {
  RenderScene scene = PlainScene({1, 1, 1});
  RenderMesh back;
  back.mesh = Box({0.5, 0.5, 0.1});
  back.colour = {0.1f, 0.2f, 0.9f};
  scene.meshes.push_back(back);
  scene.spheres.push_back({Vector3d(0, 0, 0.5), 0.2, Colour(0.9f, 0.1f, 0.1f)});
  Renderer renderer(64, 64, 1);
  const Image image = renderer.Render(scene, FromAbove(4));
  const Rgb8 centre = image.at(32, 32);
  EXPECT_GT(centre.r, 150);
  EXPECT_LT(centre.b, 80);
  const Rgb8 side = image.at(32 + 10, 32);
  EXPECT_GT(side.b, 150);
}

TEST(Renderer, MarkersShowOverAMeshThatLetsThemButNotOverOthers) {
  // a red sphere inside a blue slab (a contact under a finger's skin), and a second one under
  // a grey plate drawn plainly (the part hiding a contact on its far side)
  RenderScene scene = PlainScene({1, 1, 1});
  RenderMesh skin;
  skin.mesh = Box({0.3, 0.3, 0.3});
  skin.X_WM.translation() = Vector3d(-0.5, 0, 0);
  skin.colour = {0.1f, 0.2f, 0.9f};
  scene.meshes.push_back(skin);
  RenderMesh plate;
  plate.mesh = Box({0.3, 0.3, 0.05});
  plate.X_WM.translation() = Vector3d(0.5, 0, 0.4);
  plate.colour = {0.5f, 0.5f, 0.5f};
  plate.markers_over = true;  // a plate that lets markers over it, itself behind a plain one
  scene.meshes.push_back(plate);
  RenderMesh lid = plate;
  lid.X_WM.translation() = Vector3d(0.5, 0, 0.6);
  lid.markers_over = false;
  scene.meshes.push_back(lid);
  scene.spheres.push_back({Vector3d(-0.5, 0, 0), 0.1, Colour(0.9f, 0.1f, 0.1f)});
  scene.spheres.push_back({Vector3d(0.5, 0, 0.2), 0.1, Colour(0.9f, 0.1f, 0.1f)});
  Renderer renderer(96, 96, 1);
  Camera camera = FromAbove(6);
  const auto red = [](Rgb8 p) { return p.r > 150 && p.b < 100; };
  const auto pixel = [&](const Image& image, const Vector3d& p_W) {
    // straight down from above: x to the right, y up, 30 degree field of view
    const double half = (camera.eye.z() - p_W.z()) * std::tan(15 * kPi / 180);
    return image.at(static_cast<int>(48 + 48 * p_W.x() / half), static_cast<int>(48 - 48 * p_W.y() / half));
  };
  Image plain = renderer.Render(scene, camera);
  EXPECT_FALSE(red(pixel(plain, Vector3d(-0.5, 0, 0.3))));  // hidden inside the slab
  scene.meshes[0].markers_over = true;
  const Image over = renderer.Render(scene, camera);
  EXPECT_TRUE(red(pixel(over, Vector3d(-0.5, 0, 0.3))));    // shows over it
  EXPECT_FALSE(red(pixel(over, Vector3d(0.5, 0, 0.65))));   // the plain lid still hides one
  EXPECT_EQ(pixel(over, Vector3d(-0.5, 0.25, 0.3)), pixel(plain, Vector3d(-0.5, 0.25, 0.3)));
}

TEST(Renderer, SeeThroughItemsBlendWithWhatIsBehind) {
  RenderScene scene = PlainScene({1, 1, 1});
  RenderMesh glass;
  glass.mesh = Grid(2);
  glass.colour = {0.2f, 0.4f, 0.6f};
  scene.meshes.push_back(glass);
  Renderer renderer(32, 32, 1);
  const Rgb8 opaque = renderer.Render(scene, FromAbove(5)).at(16, 16);
  scene.meshes[0].opacity = 0.5f;
  const Rgb8 half = renderer.Render(scene, FromAbove(5)).at(16, 16);
  // half the surface's own colour over white
  EXPECT_NEAR(half.r, (opaque.r + 255) / 2.0, 1.5);
  EXPECT_NEAR(half.g, (opaque.g + 255) / 2.0, 1.5);
  EXPECT_NEAR(half.b, (opaque.b + 255) / 2.0, 1.5);
}

TEST(Renderer, BackgroundFadesFromTopToBottomColour) {
  RenderScene scene;
  scene.background_top = {1, 1, 1};
  scene.background_bottom = {0, 0, 0};
  Renderer renderer(10, 100, 1);
  const Image image = renderer.Render(scene, FromAbove(1));
  EXPECT_GT(image.at(5, 0).r, 245);
  EXPECT_LT(image.at(5, 99).r, 10);
  EXPECT_NEAR(image.at(5, 50).r, 127, 4);
}

TEST(Renderer, RejectsBadSizesMeshesAndCameras) {
  EXPECT_THROW(Renderer(0, 10), InputError);
  EXPECT_THROW(Renderer(10, 10, 5), InputError);
  EXPECT_THROW(Renderer(8000, 100, 3), InputError);
  Renderer renderer(16, 16, 1);
  RenderScene scene;
  RenderMesh broken;
  broken.mesh.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  broken.mesh.triangles = {{0, 1, 3}};
  scene.meshes.push_back(broken);
  EXPECT_THAT([&] { renderer.Render(scene, FromAbove(3)); },
              ::testing::ThrowsMessage<InputError>(
                  HasSubstr("render mesh 0: triangle 0 has a vertex index out of range")));
  scene.meshes[0].mesh.triangles = {{0, 1, 2}};
  scene.meshes[0].vertex_colours = {{1, 0, 0}};
  EXPECT_THAT([&] { renderer.Render(scene, FromAbove(3)); },
              ::testing::ThrowsMessage<InputError>(HasSubstr("(was 1 colours for 3 vertices)")));
  scene.meshes[0].vertex_colours.clear();
  Camera same;
  same.eye = same.target;
  EXPECT_THROW(renderer.Render(scene, same), InputError);
}

TEST(AddShape, DrawsCapsulesAndRssLikeTheirOwnItems) {
  RenderScene via_shapes, direct;
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Vector3d(0.1, 0, 0);
  AddShape(via_shapes, Capsule(0.01, 0.02), X);
  AddShape(via_shapes, Rss(0.005, 0.02, 0.01), Eigen::Isometry3d::Identity(), {0, 0, 1});
  direct.capsules.push_back({Capsule(0.01, 0.02), X});
  direct.rsses.push_back({Rss(0.005, 0.02, 0.01), Eigen::Isometry3d::Identity(), {0, 0, 1}});
  ASSERT_EQ(via_shapes.capsules.size(), 1u);
  ASSERT_EQ(via_shapes.rsses.size(), 1u);
  Renderer renderer(48, 32, 1);
  const Camera camera = FrameScene(direct, View::kIso, renderer.aspect());
  EXPECT_EQ(renderer.Render(via_shapes, camera), renderer.Render(direct, camera));
}

TEST(FramePoints, FitsEveryPointTightlyInsideTheMargin) {
  std::vector<Vector3d> points;
  for (int k = 0; k < 8; ++k) {
    points.emplace_back((k & 1 ? 2.0 : -1.0), (k & 2 ? 0.5 : -0.3), (k & 4 ? 0.2 : -0.1));
  }
  const double aspect = 4.0 / 3.0, margin = 0.05;
  for (View view : {View::kIso, View::kFront, View::kSide, View::kTop}) {
    const Camera camera = FramePoints(points, ViewDirection(view, {}), aspect, 30, margin);
    const Vector3d f = (camera.target - camera.eye).normalized();
    EXPECT_NEAR((f - ViewDirection(view, {})).norm(), 0, 1e-12) << ViewName(view);
    const Vector3d right = f.cross(camera.up).normalized();
    const Vector3d up = right.cross(f);
    const double ty = std::tan(15 * kPi / 180), tx = ty * aspect;
    double most = 0;
    for (const Vector3d& p : points) {
      const Vector3d q = p - camera.eye;
      const double depth = q.dot(f);
      ASSERT_GT(depth, 0);
      const double nx = q.dot(right) / depth / tx, ny = q.dot(up) / depth / ty;
      EXPECT_LE(std::abs(nx), 1 - 2 * margin + 1e-6) << ViewName(view);
      EXPECT_LE(std::abs(ny), 1 - 2 * margin + 1e-6) << ViewName(view);
      most = std::max({most, std::abs(nx), std::abs(ny)});
    }
    EXPECT_GT(most, 1 - 2 * margin - 0.02) << ViewName(view) << " is framed loosely";
  }
}

TEST(FrameScene, ApproachViewLooksAlongTheApproachTurnedTowardsTheIsoEye) {
  RenderScene scene;
  RenderMesh cube;
  cube.mesh = Box({0.5, 0.5, 0.5});
  scene.meshes.push_back(cube);
  const Vector3d iso_eye = Vector3d(1, -1, 1).normalized();
  for (const Vector3d& approach :
       {Vector3d(0.2, -0.1, -1).normalized(), Vector3d(0, 0, -1), Vector3d(-iso_eye)}) {
    const Camera camera = FrameScene(scene, View::kApproach, 1.0, approach);
    const Vector3d look = (camera.target - camera.eye).normalized();
    EXPECT_NEAR(std::acos(std::clamp(look.dot(approach), -1.0, 1.0)) * 180 / kPi,
                kApproachViewTurnDeg, 1e-9);
    // the eye moves towards the iso side, unless the approach already comes from there
    if (approach.dot(iso_eye) > -0.999) {
      EXPECT_GT(-look.dot(iso_eye), -approach.dot(iso_eye));
    }
  }
  EXPECT_THROW(FrameScene(scene, View::kApproach, 1.0, Vector3d::Zero()), InputError);
}

TEST(View, NamesRoundTripAndUnknownNamesAreListed) {
  for (View view : {View::kApproach, View::kIso, View::kFront, View::kSide, View::kTop}) {
    EXPECT_EQ(ParseView(ViewName(view)), view);
  }
  EXPECT_THAT([] { ParseView("back"); },
              ::testing::ThrowsMessage<InputError>(
                  HasSubstr("(was \"back\", expected approach, iso, front, side or top)")));
}

TEST(FrictionCone, OpensOutOfThePartWithHalfAngleAtanMu) {
  const RenderCone cone = FrictionCone({1, 2, 3}, {0, 0, -2}, 0.5, 0.01);
  EXPECT_DOUBLE_EQ(cone.half_angle, std::atan(0.5));
  EXPECT_NEAR((cone.axis_W - Vector3d::UnitZ()).norm(), 0, 1e-15);
  EXPECT_EQ(cone.p_W, Vector3d(1, 2, 3));
  EXPECT_THROW(FrictionCone({0, 0, 0}, {0, 0, 1}, -0.1, 0.01), InputError);
  EXPECT_THROW(FrictionCone({0, 0, 0}, {0, 0, 0}, 0.5, 0.01), InputError);
}

}  // namespace
}  // namespace graspsim::sim
