// graspsim serve as a program: it prints its address, and SIGINT or SIGTERM (sent here to a
// process started with fork/exec, so the signal is not ignored as in a shell's background job)
// stops it cleanly, a running plan included, with the files saved before left whole.
#include <gtest/gtest.h>
#include <httplib.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "tests/cli/cli_run.h"

namespace graspsim::cli {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
const std::string kScenes = std::string(GRASPSIM_SOURCE_DIR) + "/scenes/";

using testing::Slurp;
using testing::StartGraspsim;

// the port graspsim serve printed (0 after 60 s without it)
int WaitForPort(const std::string& log) {
  const std::regex address("open http://127\\.0\\.0\\.1:([0-9]+)/");
  for (int i = 0; i < 600; ++i) {
    std::smatch m;
    const std::string text = Slurp(log);
    if (std::regex_search(text, m, address)) return std::stoi(m[1]);
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  return 0;
}

// exit code, or -1 when it has not ended within limit_s
int WaitForExit(pid_t pid, double limit_s) {
  const auto start = std::chrono::steady_clock::now();
  while (std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() < limit_s) {
    int status = 0;
    if (::waitpid(pid, &status, WNOHANG) == pid)
      return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  ::kill(pid, SIGKILL);
  ::waitpid(pid, nullptr, 0);
  return -1;
}

json WaitForPlan(httplib::Client& c) {
  json status;
  for (int i = 0; i < 600; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    const httplib::Result r = c.Get("/api/plan");
    if (!r) continue;
    status = json::parse(r->body);
    if (status["state"] != "running") break;
  }
  return status;
}

class ServeSignal : public ::testing::TestWithParam<int> {};

TEST_P(ServeSignal, StopsARunningPlanAndExitsZeroWithTheSavedFilesWhole) {
  const fs::path dir = fs::temp_directory_path() / ("graspsim_serve_signal_" + std::to_string(GetParam()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string log = (dir / "serve.log").string();
  const pid_t pid = StartGraspsim({"serve", kScenes + "cylinder.yaml", "--port", "0", "--threads", "2", "-o",
                           (dir / "out").string()},
                          log);
  const int port = WaitForPort(log);
  ASSERT_GT(port, 0) << Slurp(log);
  httplib::Client c("127.0.0.1", port);
  c.set_read_timeout(120, 0);

  // a short plan, saved
  ASSERT_EQ(c.Post("/api/plan", R"({"grasps": 40})", "application/json")->status, 202);
  ASSERT_EQ(WaitForPlan(c)["state"], "done");
  const httplib::Result saved = c.Post("/api/save", "", "application/json");
  ASSERT_TRUE(saved);
  ASSERT_EQ(saved->status, 200) << saved->body;
  const std::string grasps = Slurp((dir / "out" / "grasps.json").string());
  const std::string scene = Slurp((dir / "out" / "scene.yaml").string());
  ASSERT_FALSE(grasps.empty());

  // a long plan running when the signal comes
  ASSERT_EQ(c.Post("/api/plan", R"({"time_s": 600})", "application/json")->status, 202);
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  ASSERT_EQ(json::parse(c.Get("/api/plan")->body)["state"], "running");
  const auto sent = std::chrono::steady_clock::now();
  ASSERT_EQ(::kill(pid, GetParam()), 0);
  const int code = WaitForExit(pid, 20);
  const double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - sent).count();
  EXPECT_EQ(code, 0) << Slurp(log);
  EXPECT_LT(took, 10.0);
  EXPECT_NE(Slurp(log).find("graspsim serve: stopped"), std::string::npos) << Slurp(log);
  std::cout << "stopped " << took << " s after the signal\n";
  // the saved files as they were, and no temporary left beside them
  EXPECT_EQ(Slurp((dir / "out" / "grasps.json").string()), grasps);
  EXPECT_EQ(Slurp((dir / "out" / "scene.yaml").string()), scene);
  for (const fs::directory_entry& e : fs::directory_iterator(dir / "out"))
    EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos) << e.path();
  fs::remove_all(dir);
}

INSTANTIATE_TEST_SUITE_P(SigintAndSigterm, ServeSignal, ::testing::Values(SIGINT, SIGTERM));

TEST(ServeCommand, RefusesABadSceneWithExitCode2AndAMessage) {
  const fs::path dir = fs::temp_directory_path() / "graspsim_serve_bad_scene";
  fs::create_directories(dir);
  const std::string log = (dir / "serve.log").string();
  const pid_t pid = StartGraspsim({"serve", (dir / "missing.yaml").string(), "--port", "0"}, log);
  EXPECT_EQ(WaitForExit(pid, 30), 2);
  EXPECT_NE(Slurp(log).find("missing.yaml"), std::string::npos) << Slurp(log);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace graspsim::cli
