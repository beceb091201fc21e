// `graspsim grips --render` draws every grip of the human hand with its skin: one PNG per grip
// and the contact sheet (slow: nine skins, about a minute under the sanitizers; the fast suite
// checks the command's errors, tests/planner/render the pictures of one grip).
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "hand/hand_model.h"
#include "planner/render/hand_render.h"
#include "sim/image.h"
#include "tests/cli/cli_run.h"

namespace graspsim::planner {
namespace {

namespace fs = std::filesystem;

TEST(GripsRenderCommand, WritesOnePngPerGripAndTheClosedContactSheet) {
  const sim::testing::TempDir tmp;
  const fs::path dir = fs::path(tmp.File("pictures"));
  const testing::CliRun run = testing::Graspsim(
      tmp, "grips --render '" + dir.string() + "' --state closed --size 48x40 --supersample 1");
  ASSERT_EQ(run.code, 0) << run.out << run.err;
  const hand::HandModel hand = hand::BuiltInHand("human");
  for (const hand::Grip& g : hand.grips()) {
    const fs::path png = dir / (GripFileStem(g.name) + "_closed.png");
    ASSERT_TRUE(fs::exists(png)) << png;
    const sim::Image image = sim::ReadPng(png.string());
    EXPECT_EQ(image.width(), 48);
    EXPECT_EQ(image.height(), 40);
    EXPECT_FALSE(fs::exists(dir / (GripFileStem(g.name) + "_open.png")));
  }
  const sim::Image sheet = sim::ReadPng((dir / "grips_closed.png").string());
  EXPECT_GE(sheet.width(), 3 * 48);
  EXPECT_GE(sheet.height(), 3 * 40);
  EXPECT_FALSE(fs::exists(dir / "grips_open.png"));
}

}  // namespace
}  // namespace graspsim::planner
