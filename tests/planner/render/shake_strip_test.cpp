// Shake strips: three pictures of a shaken grasp side by side, the part drawn where the test
// moved it and the hand where it was, seen across the slip; the verdict's short form; a strip
// that cannot be written names its file and leaves nothing behind.
#include "planner/render/shake_strip.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>

#include "sim/error.h"
#include "tests/planner/render/strip_pictures.h"
#include "tests/planner/shake/pad_hand.h"

namespace graspsim::planner {
namespace {

namespace fs = std::filesystem;
using Eigen::Isometry3d;
using Eigen::Vector3d;

ShakeMoment Moment(const char* label, double t_s, const Vector3d& moved) {
  ShakeMoment m;
  m.label = label;
  m.t_s = t_s;
  m.phase = "+y";
  m.D_W = Isometry3d::Identity();
  m.D_W.translation() = moved;
  m.slip_m = moved.norm();
  return m;
}

// The pad hand's grasp of the 40 mm box as the shake leaves it when the box slides out along +y.
GraspResult ShakenPadGrasp() {
  GraspResult g = PadGrasp();
  g.quality.mu = 0.5;
  ShakeOutcome o;
  o.verdict = "slipped under gravity along palm +y at 0.950 s";
  o.failed_phase = "+y";
  o.time_to_fall_s = 0.95;
  o.slip_m = 0.011;
  o.strip_frames = {Moment("start", 0.8, Vector3d::Zero()),
                    Moment("fell", 0.95, Vector3d(0, 0.011, 0)),
                    Moment("after fall", 1.05, Vector3d(0, 0.045, 0))};
  g.shake = o;
  return g;
}

PlanRequest PadBoxRequest() {
  PlanRequest request;
  request.part_mesh_P = Box(0.02);
  return request;
}

TEST(RenderShakeStrip, DrawsThreeCaptionedPicturesSideBySideWithThePartWhereTheTestMovedIt) {
  sim::Renderer renderer(200, 150, 1);
  const GraspResult g = ShakenPadGrasp();
  const sim::Image strip = RenderShakeStrip(renderer, PadBoxRequest(), PadHand(), g,
                                            -Vector3d::UnitZ());
  // three pictures in a row with 8 px gaps, two caption lines under them (4 + 11 + 9 px)
  EXPECT_EQ(strip.width(), 3 * (200 + 8) + 8);
  EXPECT_EQ(strip.height(), 8 + 150 + 24 + 8);
  // the first is the grasp's own picture (drawn as grasped) from the strip's camera
  sim::Renderer own(200, 150, 1);
  GraspPictureOptions look;
  look.view_direction_W =
      ShakeStripViewDirection(PadBoxRequest(), PadHand(), g, -Vector3d::UnitZ());
  const sim::Image grasped =
      RenderGrasp(own, PadBoxRequest(), PadHand(), g, -Vector3d::UnitZ(), look);
  const sim::Image start = Picture(strip, 0, 200, 150);
  EXPECT_EQ(DifferingPixels(start, grasped), 0);
  // the hand and the camera are the same in all three: what differs is the part, more the
  // farther it moved
  const int fell = DifferingPixels(start, Picture(strip, 1, 200, 150));
  const int after = DifferingPixels(start, Picture(strip, 2, 200, 150));
  EXPECT_GT(fell, 100);
  EXPECT_GT(after, fell);
}

TEST(ShakeStripViewDirection, LooksSquareToTheSlipAndTheApproachOrAsTheGraspsViewWhenStill) {
  const GraspResult g = ShakenPadGrasp();  // slides along +y, approached along -z
  const Vector3d chosen =
      ChooseGraspView(PadBoxRequest(), PadHand(), g,
                      sim::ViewDirection(sim::View::kIso, -Vector3d::UnitZ()))
          .direction_W;
  const Vector3d side = ShakeStripViewDirection(PadBoxRequest(), PadHand(), g, -Vector3d::UnitZ());
  EXPECT_NEAR(std::abs(side.x()), 1, 1e-12);  // from the side, across the slip
  EXPECT_GE(side.dot(chosen), 0);            // on the side the grasp's view looks from
  GraspResult still = g;
  for (ShakeMoment& m : still.shake->strip_frames) m.D_W = Isometry3d::Identity();
  EXPECT_EQ(ShakeStripViewDirection(PadBoxRequest(), PadHand(), still, -Vector3d::UnitZ()), chosen);
}

TEST(RenderShakeStrip, NeedsTheShakesRecordedMoments) {
  sim::Renderer renderer(64, 48, 1);
  GraspResult g = ShakenPadGrasp();
  g.shake->strip_frames.clear();
  try {
    RenderShakeStrip(renderer, PadBoxRequest(), PadHand(), g, -Vector3d::UnitZ());
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("grasp 7 has no recorded shake moments"),
              std::string::npos)
        << e.what();
  }
}

TEST(ShakeShortVerdict, SaysHowInWhichTrialAndWhenOrHowLittleItSlipped) {
  EXPECT_EQ(ShakeShortVerdict(*ShakenPadGrasp().shake), "slipped in +y at 0.950 s");
  ShakeOutcome held;
  held.passed = true;
  held.verdict = "held (largest slip 1.2 mm, 0.8 deg)";
  held.slip_m = 0.00123;
  held.slip_angle_rad = 0.8 * 3.14159265358979 / 180;
  EXPECT_EQ(ShakeShortVerdict(held), "held, 1.2 mm 0.8 deg");
  EXPECT_EQ(ShakeMomentCaption(ShakenPadGrasp().shake->strip_frames[1]),
            "fell  0.950 s  trial +y\nslip 11.0 mm  0.0 deg");
}

TEST(WriteShakeStrips, NamesEachStripByRankAndIdAndRecordsTheName) {
  const fs::path dir = fs::temp_directory_path() / ("graspsim_strips_" + std::to_string(getpid()));
  fs::create_directories(dir);
  std::vector<GraspResult> grasps = {PadGrasp(), ShakenPadGrasp()};  // the first not shaken
  ShakeStripSettings settings;
  settings.width = 80;
  settings.height = 60;
  settings.supersample = 1;
  const std::vector<std::string> written = WriteShakeStrips(
      dir.string(), PadBoxRequest(), PadHand(), grasps, {0, 1}, -Vector3d::UnitZ(), settings);
  ASSERT_EQ(written.size(), 1u);
  EXPECT_EQ(written[0], (dir / "shake_02_id7.png").string());
  EXPECT_EQ(grasps[1].shake->strip, "shake_02_id7.png");
  EXPECT_GE(sim::ReadPng(written[0]).width(), 3 * 80);
  fs::remove_all(dir);
}

TEST(WriteShakeStrips, NamesTheFileItCannotWriteAndLeavesNothingBehind) {
  const fs::path dir = fs::temp_directory_path() / ("graspsim_no_such_" + std::to_string(getpid()));
  fs::remove_all(dir);
  std::vector<GraspResult> grasps = {ShakenPadGrasp()};
  ShakeStripSettings settings;
  settings.width = 64;
  settings.height = 48;
  settings.supersample = 1;
  try {
    WriteShakeStrips(dir.string(), PadBoxRequest(), PadHand(), grasps, {0}, -Vector3d::UnitZ(),
                     settings);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find((dir / "shake_01_id7.png").string()), std::string::npos)
        << e.what();
  }
  EXPECT_FALSE(fs::exists(dir));
  EXPECT_EQ(grasps[0].shake->strip, "");  // no name for a strip that was not written
}

}  // namespace
}  // namespace graspsim::planner
