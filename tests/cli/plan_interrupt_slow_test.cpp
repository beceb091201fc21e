// Ctrl-C during graspsim plan: the program (started here with fork/exec, so SIGINT is not
// ignored as in a shell's background job) writes what it has done marked interrupted, exits
// 130, and plan --resume finishes it to the bytes of an uninterrupted run.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "tests/cli/cli_run.h"

namespace graspsim::cli {
namespace {

namespace fs = std::filesystem;
const std::string kScenes = std::string(GRASPSIM_SOURCE_DIR) + "/scenes/";

using testing::ExitCode;
using testing::Slurp;

TEST(PlanInterrupt, WritesTheSamplesDoneExitsWith130AndResumesToTheUninterruptedBytes) {
  const fs::path dir = fs::temp_directory_path() / "graspsim_plan_interrupt_test";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string scene = kScenes + "cem_box.yaml";
  // 10000 samples: cem_box samples at 500 to 1700 per s on 2 cores (1700 on an idle machine,
  // where 3000 samples were done in 1.75 s, before the signal), so the plan is still running
  const std::vector<std::string> common = {"plan", scene, "--grasps", "10000", "--shake", "0",
                                           "--no-png", "-q"};

  // interrupted 2 s in: mesh preparation (under a second) done, sampling under way
  std::vector<std::string> cut_args = common;
  for (const char* a : {"--threads", "2", "-o"}) cut_args.push_back(a);
  cut_args.push_back((dir / "cut").string());
  const pid_t pid = testing::StartGraspsim(cut_args, (dir / "cut.log").string());
  std::this_thread::sleep_for(std::chrono::milliseconds(2000));
  ASSERT_EQ(::kill(pid, SIGINT), 0);
  ASSERT_EQ(ExitCode(pid), 130) << Slurp((dir / "cut.log").string());
  const nlohmann::json cut = nlohmann::json::parse(Slurp((dir / "cut" / "grasps.json").string()));
  ASSERT_TRUE(cut["interrupted"].get<bool>());
  const int done = cut["summary"]["samples"].get<int>();
  ASSERT_LT(done, 10000) << "the plan ended before the signal: the case under test did not happen";
  std::cout << "interrupted after " << done << " of 10000 samples\n";

  // resumed on another thread count
  const std::string resume = std::string(GRASPSIM_BINARY) + " plan --resume " +
                             (dir / "cut").string() + " --shake 0 --no-png -q --threads 1 > " +
                             (dir / "resume.log").string() + " 2>&1";
  ASSERT_EQ(std::system(resume.c_str()), 0) << Slurp((dir / "resume.log").string());

  std::string full = std::string(GRASPSIM_BINARY);
  for (const std::string& a : common) full += " '" + a + "'";
  full += " --threads 2 -o " + (dir / "full").string() + " > /dev/null";
  ASSERT_EQ(std::system(full.c_str()), 0);
  const std::string expected = Slurp((dir / "full" / "grasps.json").string());
  ASSERT_FALSE(expected.empty());
  EXPECT_TRUE(Slurp((dir / "cut" / "grasps.json").string()) == expected)
      << "resumed grasps.json differs from the uninterrupted run's";
  EXPECT_TRUE(Slurp((dir / "cut" / "grasps.csv").string()) ==
              Slurp((dir / "full" / "grasps.csv").string()));
}

}  // namespace
}  // namespace graspsim::cli
