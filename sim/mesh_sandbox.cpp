#include "sim/mesh_sandbox.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <new>

#include "sim/error.h"

#include "sim/sanitizers.h"

namespace graspsim::sim {
namespace {

// What the child sends first.
enum Status : char { kMesh = 'M', kInputError = 'E', kOutOfMemory = 'B', kOtherError = 'X' };

bool WriteAll(int fd, const void* data, std::size_t n) {
  const char* p = static_cast<const char*>(data);
  while (n > 0) {
    const ssize_t w = ::write(fd, p, n);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) return false;
    p += w;
    n -= static_cast<std::size_t>(w);
  }
  return true;
}

void SendText(int fd, Status status, const std::string& text) {
  const std::uint64_t n = text.size();
  WriteAll(fd, &status, 1) && WriteAll(fd, &n, sizeof n) && WriteAll(fd, text.data(), n);
}

// The child: limits, load, send, _exit (no destructors or atexit handlers of the parent's state).
[[noreturn]] void Child(int fd, const SandboxLimits& limits, std::size_t parent_address_space,
                        const std::function<TriangleMesh()>& load) {
  if (!GRASPSIM_SANITIZED && limits.memory_bytes > 0) {
    const rlim_t bytes = parent_address_space + limits.memory_bytes;
    const rlimit as{bytes, bytes};
    ::setrlimit(RLIMIT_AS, &as);
  }
  const rlim_t cpu = static_cast<rlim_t>(std::ceil(limits.cpu_seconds));
  const rlimit cpu_limit{cpu, cpu + 1};  // SIGXCPU, then SIGKILL a second later
  ::setrlimit(RLIMIT_CPU, &cpu_limit);
  ::signal(SIGXCPU, SIG_DFL);
  // a fault in the importer ends the child by its signal, which the parent reports as the
  // importer's crash: the sanitizers' and libFuzzer's handlers (inherited from the parent) would
  // turn it into an abort, which under the sanitizers means a finding in our own code. Debian's
  // assimp is not instrumented, and ASan's allocator makes some of its reads of freed or
  // uninitialised memory fault where glibc's does not (the OBJ importer on
  // tests/fuzz/regressions/mesh/obj_importer_segv_under_asan.obj)
  ::signal(SIGSEGV, SIG_DFL);
  ::signal(SIGBUS, SIG_DFL);
  try {
    const TriangleMesh mesh = load();
    const Status status = kMesh;
    const std::uint64_t nv = mesh.vertices.size(), nt = mesh.triangles.size();
    WriteAll(fd, &status, 1) && WriteAll(fd, &nv, sizeof nv) && WriteAll(fd, &nt, sizeof nt) &&
        WriteAll(fd, mesh.vertices.data(), nv * sizeof(mesh.vertices[0])) &&
        WriteAll(fd, mesh.triangles.data(), nt * sizeof(mesh.triangles[0]));
  } catch (const InputError& e) {
    SendText(fd, kInputError, e.what());
  } catch (const std::bad_alloc&) {
    SendText(fd, kOutOfMemory, "");
  } catch (const std::exception& e) {
    SendText(fd, kOtherError, e.what());
  } catch (...) {
    SendText(fd, kOtherError, "unknown exception");
  }
  ::close(fd);
  ::_exit(0);
}

// Bytes of address space this process has mapped (VmSize), 0 when unknown.
std::size_t AddressSpaceBytes() {
  std::ifstream statm("/proc/self/statm");
  std::size_t pages = 0;
  if (!(statm >> pages)) return 0;
  return pages * static_cast<std::size_t>(::sysconf(_SC_PAGESIZE));
}

// Reads from the child with a wall-clock deadline; false at end of file or when time is up.
class ChildReader {
 public:
  ChildReader(int fd, std::chrono::steady_clock::time_point deadline)
      : fd_(fd), deadline_(deadline) {}
  bool Read(void* data, std::size_t n) {
    char* p = static_cast<char*>(data);
    while (n > 0) {
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
          deadline_ - std::chrono::steady_clock::now());
      if (left.count() <= 0) {
        timed_out_ = true;
        return false;
      }
      pollfd pfd{fd_, POLLIN, 0};
      const int ready = ::poll(&pfd, 1, static_cast<int>(std::min<long long>(left.count(), 1000)));
      if (ready < 0 && errno == EINTR) continue;
      if (ready <= 0) continue;
      const ssize_t r = ::read(fd_, p, n);
      if (r < 0 && errno == EINTR) continue;
      if (r <= 0) return false;
      p += r;
      n -= static_cast<std::size_t>(r);
    }
    return true;
  }
  bool timed_out() const { return timed_out_; }

 private:
  int fd_;
  std::chrono::steady_clock::time_point deadline_;
  bool timed_out_ = false;
};

std::string Seconds(double s) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%g s", s);
  return buffer;
}

std::string MiB(std::size_t bytes) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.0f MiB", static_cast<double>(bytes) / (1 << 20));
  return buffer;
}

[[noreturn]] [[gnu::noinline]] void Fail(const std::string& path, const std::string& what) {
  std::string message = path;
  message += ": ";
  message += what;
  throw InputError(message);
}

}  // namespace

TriangleMesh RunInSandbox(const std::string& path, const std::string& format,
                          const SandboxLimits& limits, const std::function<TriangleMesh()>& load) {
  int fds[2];
  if (::pipe2(fds, O_CLOEXEC) != 0) {
    Fail(path, "cannot start the importer (pipe: " + std::string(std::strerror(errno)) + ")");
  }
  const std::size_t address_space = AddressSpaceBytes();
  std::fflush(nullptr);  // nothing buffered may be written twice
  const pid_t pid = ::fork();
  if (pid < 0) {
    const int e = errno;
    ::close(fds[0]);
    ::close(fds[1]);
    Fail(path, "cannot start the importer (fork: " + std::string(std::strerror(e)) + ")");
  }
  if (pid == 0) {
    ::close(fds[0]);
    Child(fds[1], limits, address_space, load);
  }
  ::close(fds[1]);
  const auto deadline =
      std::chrono::steady_clock::now() +
      std::chrono::duration_cast<std::chrono::steady_clock::duration>(
          std::chrono::duration<double>(4 * limits.cpu_seconds + 10));
  ChildReader reader(fds[0], deadline);
  char status = 0;
  TriangleMesh mesh;
  std::string text;
  bool complete = false;
  if (reader.Read(&status, 1)) {
    if (status == kMesh) {
      std::uint64_t nv = 0, nt = 0;
      if (reader.Read(&nv, sizeof nv) && reader.Read(&nt, sizeof nt)) {
        mesh.vertices.resize(nv);
        mesh.triangles.resize(nt);
        complete = reader.Read(mesh.vertices.data(), nv * sizeof(mesh.vertices[0])) &&
                   reader.Read(mesh.triangles.data(), nt * sizeof(mesh.triangles[0]));
      }
    } else {
      std::uint64_t n = 0;
      if (reader.Read(&n, sizeof n) && n < (1u << 20)) {
        text.resize(n);
        complete = reader.Read(text.data(), n);
      }
    }
  }
  ::close(fds[0]);
  if (reader.timed_out()) ::kill(pid, SIGKILL);
  int wstatus = 0;
  while (::waitpid(pid, &wstatus, 0) < 0 && errno == EINTR) {
  }
  const std::string what = "the " + format + " importer";
  if (WIFSIGNALED(wstatus) || reader.timed_out()) {
    const int sig = WIFSIGNALED(wstatus) ? WTERMSIG(wstatus) : SIGKILL;
    if (sig == SIGXCPU || (sig == SIGKILL && !reader.timed_out())) {
      Fail(path, what + " ran out of time (more than " + Seconds(std::ceil(limits.cpu_seconds)) +
                     " of CPU time; the file is malformed or too large)");
    }
    if (reader.timed_out()) {
      Fail(path, what + " ran out of time (more than " + Seconds(4 * limits.cpu_seconds + 10) +
                     " of wall-clock time; the file is malformed or too large)");
    }
    if (GRASPSIM_SANITIZED && sig == SIGABRT) {
      std::fprintf(stderr, "%s: %s aborted (sanitizer report above)\n", path.c_str(),
                   what.c_str());
      std::abort();
    }
    Fail(path, what + " crashed on this file (signal " + std::to_string(sig) + ": " +
                   strsignal(sig) + "; the file is malformed)");
  }
  if (!complete) Fail(path, what + " ended without a result (the file is malformed)");
  switch (status) {
    case kMesh:
      return mesh;
    case kInputError:
      throw InputError(text);
    case kOutOfMemory:
      Fail(path, what + " ran out of memory (limit " + MiB(limits.memory_bytes) +
                     "; see GRASPSIM_MEMORY_LIMIT)");
    default:
      Fail(path, "cannot read the " + format + " file (" + text + ")");
  }
}

}  // namespace graspsim::sim
