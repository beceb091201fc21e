// graspsim plan on a shipped scene: the files do not depend on the thread count.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace graspsim::cli {
namespace {

const std::string kScenes = std::string(GRASPSIM_SOURCE_DIR) + "/scenes/";

std::string Slurp(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

TEST(PlanCommand, WritesIdenticalGraspFilesWithOneAndTwoThreads) {
  const auto dir = std::filesystem::temp_directory_path() / "graspsim_plan_threads_test";
  std::filesystem::remove_all(dir);
  std::string files[2];
  for (int threads : {1, 2}) {
    const auto out = dir / std::to_string(threads);
    const std::string cmd = std::string(GRASPSIM_BINARY) + " plan " + kScenes +
                            "cylinder.yaml --grasps 24 --no-png -q --threads " +
                            std::to_string(threads) + " -o " + out.string() + " > /dev/null";
    ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
    files[threads - 1] = Slurp((out / "grasps.json").string());
    EXPECT_EQ(Slurp((out / "grasps.csv").string()).empty(), false);
  }
  EXPECT_FALSE(files[0].empty());
  EXPECT_EQ(files[0], files[1]);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace graspsim::cli
