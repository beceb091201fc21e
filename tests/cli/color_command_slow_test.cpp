// graspsim color end to end on the shipped tunnel console scene (once scene files, mesh loading
// and rendering are in the build).

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <sys/wait.h>
#include <unistd.h>
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

namespace {

namespace fs = std::filesystem;

// Runs the CLI; returns its exit code and fills *out with stdout+stderr.
int RunCli(const std::string& args, std::string* out) {
  const std::string cmd = std::string(GRASPSIM_BINARY) + " " + args + " 2>&1";
  FILE* pipe = popen(cmd.c_str(), "r");
  if (!pipe) return -1;
  char buf[4096];
  size_t n;
  out->clear();
  while ((n = fread(buf, 1, sizeof buf, pipe)) > 0) out->append(buf, n);
  const int status = pclose(pipe);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string Slurp(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

#if __has_include("planner/scene/scene.h") && __has_include("sim/mesh_io.h") && \
    __has_include("sim/renderer.h")

TEST(ColorCommand, WritesPlyCsvPngAndSuggestionsForTheTunnelConsole) {
  const fs::path dir = fs::temp_directory_path() / ("graspsim_color_test_" + std::to_string(getpid()));
  fs::remove_all(dir);
  const std::string scene = std::string(GRASPSIM_SOURCE_DIR) + "/scenes/tunnel_console.yaml";
  std::string out;
  ASSERT_EQ(RunCli("color " + scene + " --method psd -o " + dir.string(), &out), 0) << out;
  EXPECT_THAT(out, testing::HasSubstr("suggestion 1: point_P"));
  for (const char* f : {"color_psd.ply", "color_psd.csv", "color_psd.png", "suggestions.json"}) {
    EXPECT_TRUE(fs::exists(dir / f)) << f;
  }
  const std::string ply = Slurp(dir / "color_psd.ply");
  EXPECT_THAT(ply.substr(0, 400), testing::HasSubstr("property float psd\n"));
  const size_t at = ply.find("element vertex ");
  ASSERT_NE(at, std::string::npos);
  const int vertices = std::stoi(ply.substr(at + 15));
  const std::string csv = Slurp(dir / "color_psd.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), vertices + 1);
  EXPECT_THAT(csv, testing::StartsWith("vertex,x,y,z,psd\n"));
  const nlohmann::json js = nlohmann::json::parse(Slurp(dir / "suggestions.json"));
  ASSERT_FALSE(js["suggestions"].empty());
  EXPECT_EQ(js["suggestions"][0]["id"], 1);
  EXPECT_EQ(js["method"], "psd");
  EXPECT_EQ(js["suggestions"][0]["point_P"].size(), 3u);
  EXPECT_GT(js["suggestions"][0]["patch_area_m2"].get<double>(), 0.0);
  // no temporaries left behind
  for (const auto& e : fs::directory_iterator(dir)) {
    EXPECT_EQ(e.path().string().find(".tmp"), std::string::npos) << e.path();
  }
  fs::remove_all(dir);
}

TEST(ColorCommand, RejectsAnUnknownMethodAndAMissingScene) {
  std::string out;
  const std::string scene = std::string(GRASPSIM_SOURCE_DIR) + "/scenes/tunnel_console.yaml";
  EXPECT_NE(RunCli("color " + scene + " --method ec", &out), 0);
  EXPECT_THAT(out, testing::HasSubstr("--method"));
  EXPECT_EQ(RunCli("color /nonexistent/scene.yaml", &out), 2);
  EXPECT_THAT(out, testing::HasSubstr("/nonexistent/scene.yaml"));
}

#else

TEST(ColorCommand, SaysWhatIsMissingUntilScenesMeshesAndRenderingAreBuilt) {
  std::string out;
  EXPECT_EQ(RunCli("color x.yaml", &out), 2);
  EXPECT_THAT(out, testing::HasSubstr("color needs scene files"));
}

#endif

}  // namespace
