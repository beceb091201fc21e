#pragma once
// Running the real graspsim program in the CLI tests: exit code, stdout and stderr.

#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "tests/sim/mesh_test_shapes.h"

namespace graspsim::testing {

struct CliRun {
  int code = -1;  ///< exit status; -1 when the program died of a signal
  std::string out, err;
};

/// The whole file at `path` ("" when it cannot be read).
inline std::string Slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// Runs `graspsim <args>` (args quoted for the shell by the caller) with stdout and stderr
/// captured in files of `dir`.
inline CliRun Graspsim(const sim::testing::TempDir& dir, const std::string& args) {
  const std::string out = dir.File("stdout.txt"), err = dir.File("stderr.txt");
  const std::string command =
      std::string("'") + GRASPSIM_BINARY + "' " + args + " > '" + out + "' 2> '" + err + "'";
  const int status = std::system(command.c_str());
  CliRun r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = Slurp(out);
  r.err = Slurp(err);
  return r;
}

/// Starts `graspsim <args>` with fork/exec (so SIGINT reaches it: a shell's background job
/// ignores it), stdout and stderr to the file `log`; returns its pid.
inline pid_t StartGraspsim(const std::vector<std::string>& args, const std::string& log) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    std::vector<char*> argv;
    std::string binary = GRASPSIM_BINARY;
    argv.push_back(binary.data());
    std::vector<std::string> copy = args;
    for (std::string& a : copy) argv.push_back(a.data());
    argv.push_back(nullptr);
    if (!std::freopen(log.c_str(), "w", stdout) || !std::freopen(log.c_str(), "a", stderr)) _exit(99);
    ::execv(binary.c_str(), argv.data());
    _exit(98);
  }
  return pid;
}

/// Waits for a started program: its exit code, or 128 + the signal that ended it.
inline int ExitCode(pid_t pid) {
  int status = 0;
  ::waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

}  // namespace graspsim::testing
