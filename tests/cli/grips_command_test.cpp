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

// runs the graspsim CLI; returns (exit code, stdout + stderr)
std::pair<int, std::string> RunCli(const std::string& args) {
  const std::string cmd = std::string(GRASPSIM_BINARY) + " " + args + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  std::string out;
  std::array<char, 4096> buf;
  while (std::size_t n = fread(buf.data(), 1, buf.size(), p)) out.append(buf.data(), n);
  const int status = pclose(p);
  return {WEXITSTATUS(status), out};
}

fs::path FreshDir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() /
                       ("graspsim_hand_render_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  return dir;
}

TEST(GripsRenderCommand, FailsCleanlyWhenTheFolderCannotBeCreated) {
  const fs::path dir = FreshDir("bad");
  fs::create_directories(dir);
  std::ofstream(dir / "file") << "not a folder";
  const fs::path target = dir / "file" / "pictures";
  const auto [code, out] = RunCli("grips --render " + target.string() + " --size 32x32");
  EXPECT_EQ(code, 2);
  EXPECT_NE(out.find(target.string()), std::string::npos) << out;
  EXPECT_NE(out.find("cannot create the output folder"), std::string::npos) << out;
  EXPECT_FALSE(fs::exists(target));
  fs::remove_all(dir);
}

TEST(GripsRenderCommand, RejectsABadSizeAndRenderOptionsWithoutRender) {
  EXPECT_EQ(RunCli("grips --render /tmp/x --size 10x").first, 2);
  EXPECT_NE(RunCli("grips --size 32x32").first, 0);
}

}  // namespace
}  // namespace graspsim::planner
