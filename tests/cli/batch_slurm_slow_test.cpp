// graspsim batch --slurm on a one-node Slurm cluster this test starts itself (root, Debian's
// slurm-wlm and munge; tests/cli/one_node_slurm.sh) and stops afterwards: the three shipped
// scenes x three grips as an array of 3 tasks, one task cancelled partway, --resume, and the
// merged table equals a local run's (times aside).
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>

namespace graspsim::cli {
namespace {

namespace fs = std::filesystem;
const std::string kSource = GRASPSIM_SOURCE_DIR;

std::string Slurp(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

// runs a shell command, returns (exit code, output)
std::pair<int, std::string> Shell(const std::string& command) {
  const std::string out = (fs::temp_directory_path() / "graspsim_slurm_shell.out").string();
  const int rc = std::system((command + " > " + out + " 2>&1").c_str());
  return {WIFEXITED(rc) ? WEXITSTATUS(rc) : -1, Slurp(out)};
}

// the table without its times (they differ run to run)
nlohmann::json TableWithoutTimes(const std::string& path) {
  nlohmann::json rows = nlohmann::json::parse(Slurp(path));
  for (auto& r : rows) r.erase("seconds");
  return rows;
}

class OneNodeSlurm : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("graspsim_slurm_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    const auto [rc, out] = Shell(kSource + "/tests/cli/one_node_slurm.sh start " + (dir_ / "cluster").string());
    if (rc != 0) {
      // in CI (scripts/setup installed Slurm, the run is root) the cluster must start: a skip
      // there would pass without testing anything
      const char* ci = std::getenv("CI");
      if (ci && std::string(ci) == "true") FAIL() << "the Slurm daemons did not start: " << out;
      GTEST_SKIP() << "the Slurm daemons cannot start here: " << out;
    }
    started_ = true;
    env_ = "SLURM_CONF=" + (dir_ / "cluster" / "slurm.conf").string() + " ";
  }
  void TearDown() override {
    if (started_) Shell(env_ + "scancel --user=root; " + kSource + "/tests/cli/one_node_slurm.sh stop " + (dir_ / "cluster").string());
  }
  // waits until the cluster has no job left (10 minutes at most)
  void WaitUntilIdle() {
    for (int i = 0; i < 600; ++i) {
      if (Shell(env_ + "squeue -h").second.empty()) return;
      std::this_thread::sleep_for(std::chrono::seconds(1));
    }
    FAIL() << "jobs still queued after 10 minutes: " << Shell(env_ + "squeue").second;
  }
  fs::path dir_;
  std::string env_;
  bool started_ = false;
};

TEST_F(OneNodeSlurm, AnArrayWithOneTaskCancelledAndResumedGivesTheLocalTable) {
  const std::string study = (dir_ / "study.yaml").string();
  std::ofstream(study) << "name: shipped\n"
                       << "scenes: [" << kSource << "/scenes/cylinder.yaml, " << kSource
                       << "/scenes/cem_box.yaml, " << kSource << "/scenes/tunnel_console.yaml]\n"
                       << "grips: [Spherical Grip, Cylindrical Power Grip, Tip Pinch]\n"
                       << "planner: {grasps: 30, seed: 2}\nshake: 0\n";
  const std::string bin = GRASPSIM_BINARY;
  const auto local = Shell(bin + " batch " + study + " -o " + (dir_ / "local").string() + " -q --threads 2");
  ASSERT_EQ(local.first, 0) << local.second;

  const std::string out = (dir_ / "slurm").string();
  const auto submit = Shell(env_ + bin + " batch " + study + " -o " + out + " --slurm --array-tasks 3");
  ASSERT_EQ(submit.first, 0) << submit.second;
  const std::size_t at = submit.second.find("array job ");
  ASSERT_NE(at, std::string::npos) << submit.second;
  const std::string array = submit.second.substr(at + 10, submit.second.find(' ', at + 10) - at - 10);

  // task 1 (jobs 1, 4, 7) is cancelled once its first job is finished
  bool cancelled = false;
  for (int i = 0; i < 600 && !cancelled; ++i) {
    for (const auto& e : fs::directory_iterator(out + "/jobs")) {
      if (e.path().filename().string().rfind("0001-", 0) == 0) {
        Shell(env_ + "scancel " + array + "_1");
        cancelled = true;
      }
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
  }
  ASSERT_TRUE(cancelled) << "task 1 never finished a job";
  WaitUntilIdle();
  const nlohmann::json after_cancel = nlohmann::json::parse(Slurp(out + "/results.json"));
  int pending = 0;
  for (const auto& r : after_cancel) pending += r["status"] == "pending";
  ASSERT_GT(pending, 0) << "task 1 finished every job before it was cancelled: the case did not happen";

  const auto again = Shell(env_ + bin + " batch " + study + " -o " + out + " --slurm --array-tasks 3 --resume");
  ASSERT_EQ(again.first, 0) << again.second;
  EXPECT_NE(again.second.find("(1 tasks)"), std::string::npos) << again.second;
  WaitUntilIdle();
  EXPECT_EQ(TableWithoutTimes(out + "/results.json"),
            TableWithoutTimes((dir_ / "local" / "results.json").string()));
}

}  // namespace
}  // namespace graspsim::cli
