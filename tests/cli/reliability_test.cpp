// End-to-end: the real program on a full disk, in a folder it may not write, interrupted by
// Ctrl-C, and on a part in the wrong units. Each failure is a clear message and exit 2, with the
// previous output intact and no temporary left.

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/mount.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "tests/cli/cli_run.h"
#include "tests/sim/mesh_test_shapes.h"
#include "tests/sim/test_support.h"

namespace graspsim {
namespace {

namespace fs = std::filesystem;
using sim::testing::Mount;
using sim::testing::TempDir;
using ::testing::HasSubstr;

const std::string kCylinder = std::string(GRASPSIM_SOURCE_DIR) + "/scenes/cylinder.yaml";

using testing::CliRun;
using testing::Graspsim;
using testing::Slurp;

std::vector<std::string> Names(const std::string& folder) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(folder)) names.push_back(e.path().filename());
  std::sort(names.begin(), names.end());
  return names;
}

const std::string kPrevious = "{\"previous\": true}\n";

// An output folder holding a previous grasps.json and grasps.csv.
std::string PreviousOutput(const std::string& folder) {
  std::ofstream(folder + "/grasps.json") << kPrevious;
  std::ofstream(folder + "/grasps.csv") << "previous\n";
  return folder;
}

const std::string kPlan =
    "plan '" + kCylinder + "' --grasps 30 --keep-rejected --threads 1 -q --no-png -o ";

TEST(PlanCommand, OnAFullDiskExitsTwoKeepsThePreviousFilesAndLeavesNoTemporary) {
  TempDir dir;
  const std::string out = dir.File("out");
  fs::create_directory(out);
  const Mount tmpfs("tmpfs", out, "tmpfs", 0, "size=16k");  // grasps.json of 30 grasps: ~32 kB
  if (!tmpfs.ok()) GTEST_SKIP() << "cannot mount a tmpfs here (" << tmpfs.error() << ")";
  PreviousOutput(out);
  const CliRun r = Graspsim(dir, kPlan + "'" + out + "'");
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_THAT(r.err, HasSubstr(out + "/grasps.json: cannot write (No space left on device"));
  EXPECT_EQ(Slurp(out + "/grasps.json"), kPrevious);
  EXPECT_EQ(Names(out), (std::vector<std::string>{"grasps.csv", "grasps.json"}));
}

TEST(PlanCommand, IntoAReadOnlyFolderExitsTwoKeepsThePreviousFilesAndLeavesNoTemporary) {
  TempDir dir;
  const std::string out = dir.File("out");
  fs::create_directory(out);
  PreviousOutput(out);
  const Mount bind(out, out, nullptr, MS_BIND, nullptr);
  if (!bind.ok()) GTEST_SKIP() << "cannot bind-mount here (" << bind.error() << ")";
  const Mount read_only(out, out, nullptr, MS_REMOUNT | MS_BIND | MS_RDONLY, nullptr);
  ASSERT_TRUE(read_only.ok()) << read_only.error();
  const CliRun r = Graspsim(dir, kPlan + "'" + out + "'");
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_THAT(r.err, HasSubstr(out + "/grasps.json: cannot write (Read-only file system"));
  EXPECT_EQ(Slurp(out + "/grasps.json"), kPrevious);
  EXPECT_EQ(Names(out), (std::vector<std::string>{"grasps.csv", "grasps.json"}));
}

// Ctrl-C is SIGINT from the terminal; here the test sends it, a second into a 60-second plan. The
// plan stops sampling, writes what is done marked as interrupted (plan --resume continues it:
// tests/cli/plan_interrupt_slow_test.cpp) and exits with 130, leaving no temporary file.
TEST(PlanCommand, InterruptedByCtrlCWritesWhatIsDoneMarkedInterruptedExits130AndLeavesNoTemporary) {
  TempDir dir;
  const std::string out = dir.File("out");
  fs::create_directory(out);
  PreviousOutput(out);
  const pid_t pid = ::fork();
  if (pid == 0) {
    const int null = ::open("/dev/null", O_WRONLY);
    ::dup2(null, 1);
    ::dup2(null, 2);
    ::execl(GRASPSIM_BINARY, GRASPSIM_BINARY, "plan", kCylinder.c_str(), "--time", "60", "-q",
            "--no-png", "--threads", "1", "-o", out.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  std::this_thread::sleep_for(std::chrono::seconds(1));
  ASSERT_EQ(::kill(pid, SIGINT), 0);
  const auto sent = std::chrono::steady_clock::now();
  int status = 0;
  ::waitpid(pid, &status, 0);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - sent).count();
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 130)
      << "status " << status << " after " << seconds << " s";
  EXPECT_LT(seconds, 10.0) << "the plan went on sampling after the interrupt";
  const std::string written = Slurp(out + "/grasps.json");
  EXPECT_NE(written, kPrevious);
  EXPECT_THAT(written, HasSubstr("\"interrupted\": true"));
  EXPECT_EQ(Names(out), (std::vector<std::string>{"grasps.csv", "grasps.json"}));
}

// A 190 mm bottle written in metres but read as millimetres is 0.19 mm: `check` warns and names
// the likely unit; with --strict the warning is an error (exit 2).
TEST(CheckCommand, WarnsOfAPartInTheWrongUnitsAndRefusesItWithStrict) {
  TempDir dir;
  const std::string file = dir.Write(
      "bottle.stl", sim::testing::StlBinary(sim::testing::Box({0, 0, 0}, {0.06, 0.06, 0.19})));
  const CliRun warned = Graspsim(dir, "check '" + file + "' --units mm");
  EXPECT_EQ(warned.code, 0) << warned.err;
  const std::string warning =
      "part is 0.19 mm long (largest extent), under 1/20 of the hand's length (194 mm): is --units "
      "mm meant to be m? (the part would be 190 mm long)";
  EXPECT_THAT(warned.out + warned.err, HasSubstr(warning));
  const CliRun strict = Graspsim(dir, "check '" + file + "' --units mm --strict");
  EXPECT_EQ(strict.code, 2);
  EXPECT_THAT(strict.err, HasSubstr(file + ": " + warning + " (--strict)"));
  EXPECT_EQ(Graspsim(dir, "check '" + file + "' --units m --strict").code, 0);
}

}  // namespace
}  // namespace graspsim
