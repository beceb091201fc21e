#pragma once
// Running the real graspsim program in the CLI tests: exit code, stdout and stderr.

#include <sys/wait.h>

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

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

}  // namespace graspsim::testing
