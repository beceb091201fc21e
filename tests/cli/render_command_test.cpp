// End-to-end tests of `graspsim render` on the shipped scenes.

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "sim/image.h"

namespace graspsim {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

struct CliRun {
  int code;
  std::string output;  // stdout and stderr
};

CliRun Graspsim(const std::string& args) {
  const std::string command = std::string(GRASPSIM_BINARY) + " " + args + " 2>&1";
  FILE* pipe = popen(command.c_str(), "r");
  CliRun run{-1, ""};
  if (pipe == nullptr) return run;
  std::array<char, 4096> buffer;
  std::size_t n;
  while ((n = fread(buffer.data(), 1, buffer.size(), pipe)) > 0) run.output.append(buffer.data(), n);
  const int status = pclose(pipe);
  run.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return run;
}

std::string Scene(const std::string& name) {
  return std::string(GRASPSIM_SOURCE_DIR) + "/scenes/" + name + ".yaml";
}

class RenderCommand : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("graspsim_render_cli_" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()) + "_" +
            std::to_string(getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string Path(const std::string& name) const { return (dir_ / name).string(); }
  fs::path dir_;
};

TEST_F(RenderCommand, DrawsTheHandAsItsSkinOrItsLinksAsAsked) {
  const std::string base = "render " + Scene("cylinder") + " --size 160x120 --view iso -o ";
  const CliRun skin = Graspsim(base + Path("skin.png"));
  const CliRun links = Graspsim(base + Path("links.png") + " --hand links");
  ASSERT_EQ(skin.code, 0) << skin.output;
  ASSERT_EQ(links.code, 0) << links.output;
  EXPECT_NE(sim::ReadPng(Path("skin.png")), sim::ReadPng(Path("links.png")));
  const CliRun bad = Graspsim(base + Path("bad.png") + " --hand mitten");
  EXPECT_NE(bad.code, 0);
  EXPECT_THAT(bad.output, HasSubstr("--hand"));
  EXPECT_FALSE(fs::exists(Path("bad.png")));
}

TEST_F(RenderCommand, DrawsTheCylinderSceneAtTheRequestedSize) {
  const CliRun run = Graspsim("render " + Scene("cylinder") + " -o " + Path("c.png") +
                           " --size 160x120 --view iso");
  ASSERT_EQ(run.code, 0) << run.output;
  EXPECT_THAT(run.output, HasSubstr("wrote " + Path("c.png") + " (160 x 120, iso view, approach arrow, open hand)"));
  const sim::Image image = sim::ReadPng(Path("c.png"));
  ASSERT_EQ(image.width(), 160);
  ASSERT_EQ(image.height(), 120);
  // the part is framed with the open hand above it: its steel blue (blue above red) covers a
  // good share of the picture, and the arrow's red shows somewhere
  int red = 0, part = 0;
  for (int y = 0; y < 120; ++y) {
    for (int x = 0; x < 160; ++x) {
      const sim::Rgb8 p = image.at(x, y);
      red += p.r > 150 && p.g < 80 && p.b < 80;
      part += p.b > p.r + 15 && p.b > 100;
    }
  }
  EXPECT_GT(part, 160 * 120 / 50) << "the part";
  EXPECT_GT(red, 5) << "the approach arrow";
  int skin = 0;
  for (int y = 0; y < 120; ++y) {
    for (int x = 0; x < 160; ++x) {
      const sim::Rgb8 p = image.at(x, y);
      skin += p.r > p.g + 20 && p.g > p.b + 10 && p.r > 150 && p.b > 60;
    }
  }
  EXPECT_GT(skin, 200) << "the open hand";
  const sim::Rgb8 corner = image.at(1, 1);
  EXPECT_LT(std::abs(corner.r - corner.b), 20) << "neutral background";
}

TEST_F(RenderCommand, GivesTheSameBytesEveryTime) {
  for (const char* name : {"a.png", "b.png"}) {
    ASSERT_EQ(Graspsim("render " + Scene("cem_box") + " -o " + Path(name) + " --size 96x72").code, 0);
  }
  std::ifstream a(Path("a.png"), std::ios::binary), b(Path("b.png"), std::ios::binary);
  std::stringstream sa, sb;
  sa << a.rdbuf();
  sb << b.rdbuf();
  EXPECT_EQ(sa.str(), sb.str());
  EXPECT_GT(sa.str().size(), 1000u);
}

TEST_F(RenderCommand, EveryViewRenders) {
  // the link shapes, not the skin: the views are under test here, and each skin costs seconds
  // under the sanitizers
  for (const char* view : {"approach", "iso", "front", "side", "top"}) {
    const CliRun run = Graspsim("render " + Scene("cylinder") + " -o " + Path("t.png") +
                             " --size 64x48 --supersample 1 --hand links --view " + view);
    EXPECT_EQ(run.code, 0) << view << ": " << run.output;
  }
}

TEST_F(RenderCommand, RejectsABadSizeAndNamesIt) {
  const CliRun run = Graspsim("render " + Scene("cylinder") + " -o " + Path("x.png") + " --size 12xbig");
  EXPECT_EQ(run.code, 2);
  EXPECT_THAT(run.output, HasSubstr("--size: expected WIDTHxHEIGHT"));
  EXPECT_FALSE(fs::exists(Path("x.png")));
}

TEST_F(RenderCommand, RejectsAMissingSceneWithItsName) {
  const CliRun run = Graspsim("render " + Path("nope.yaml") + " -o " + Path("x.png"));
  EXPECT_EQ(run.code, 2);
  EXPECT_THAT(run.output, HasSubstr("nope.yaml"));
  EXPECT_FALSE(fs::exists(Path("x.png")));
}

TEST_F(RenderCommand, RejectsAnUnknownView) {
  const CliRun run = Graspsim("render " + Scene("cylinder") + " --view back");
  EXPECT_NE(run.code, 0);
  EXPECT_THAT(run.output, HasSubstr("back"));
}

}  // namespace
}  // namespace graspsim
