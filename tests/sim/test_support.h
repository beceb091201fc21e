#pragma once
// Helpers shared by the sim tests: the message of an expected InputError, and running a piece
// of a test in a child process (for limits, user changes and signals that must not touch the
// test runner).

#include <sys/wait.h>
#include <unistd.h>

#include <functional>
#include <string>

#include "sim/error.h"

namespace graspsim::sim::testing {

/// The message of the InputError that `f` throws ("" when it throws nothing).
template <typename F>
std::string ErrorOf(F f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

/// Runs `body` in a forked child and returns the text it returned, or "killed by signal N"
/// when the child died of a signal.
inline std::string InChild(const std::function<std::string()>& body) {
  int fds[2];
  if (::pipe(fds) != 0) return "pipe failed";
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::close(fds[0]);
    const std::string out = body();
    [[maybe_unused]] const ssize_t n = ::write(fds[1], out.data(), out.size());
    ::_exit(0);
  }
  ::close(fds[1]);
  std::string out;
  char buffer[4096];
  for (ssize_t n; (n = ::read(fds[0], buffer, sizeof buffer)) > 0;) out.append(buffer, n);
  ::close(fds[0]);
  int status = 0;
  ::waitpid(pid, &status, 0);
  if (WIFSIGNALED(status)) return "killed by signal " + std::to_string(WTERMSIG(status));
  return out;
}

}  // namespace graspsim::sim::testing
