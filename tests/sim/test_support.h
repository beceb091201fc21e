#pragma once
// Helpers shared by the sim and CLI tests: the message of an expected InputError, running a
// piece of a test in a child process (for limits, user changes and signals that must not touch
// the test runner), and mounts (a full disk, a read-only folder).

#include <sys/mount.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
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

/// A mount (a small tmpfs, a bind mount, a read-only remount), unmounted on destruction; ok()
/// is false when mounting is not permitted here (the test then skips).
class Mount {
 public:
  Mount(const std::string& source, const std::string& target, const char* type,
        unsigned long flags, const char* data)
      : target_(target), ok_(::mount(source.c_str(), target.c_str(), type, flags, data) == 0),
        error_(errno) {}
  ~Mount() {
    if (ok_) ::umount2(target_.c_str(), MNT_DETACH);
  }
  Mount(const Mount&) = delete;
  Mount& operator=(const Mount&) = delete;
  bool ok() const { return ok_; }
  std::string error() const { return std::strerror(error_); }

 private:
  std::string target_;
  bool ok_;
  int error_;
};

}  // namespace graspsim::sim::testing
