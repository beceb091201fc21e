#include "sim/atomic_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <csignal>
#include <mutex>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <sstream>

#include "sim/error.h"

namespace graspsim::sim {
namespace {

// Temporaries being written, for the signal handler to remove on Ctrl-C (SIGINT), SIGTERM and
// SIGHUP: fixed slots the handler may read without locks. A slot is 0 free, 1 being filled,
// 2 holding a live temporary's path.
constexpr int kSlots = 64;
constexpr std::size_t kPathBytes = 4096;
struct Slot {
  std::atomic<int> state{0};
  char path[kPathBytes];
};
Slot g_slots[kSlots];

extern "C" void RemoveTemporariesAndReraise(int sig) {
  for (Slot& slot : g_slots) {
    if (slot.state.load() == 2) ::unlink(slot.path);
  }
  ::signal(sig, SIG_DFL);
  ::raise(sig);
}

// Installs the handler for the signals the program leaves at their default (once).
void InstallSignalCleanup() {
  static std::once_flag once;
  std::call_once(once, [] {
    for (const int sig : {SIGINT, SIGTERM, SIGHUP}) {
      struct sigaction old {};
      if (::sigaction(sig, nullptr, &old) != 0 || old.sa_handler != SIG_DFL) continue;
      struct sigaction action {};
      action.sa_handler = RemoveTemporariesAndReraise;
      sigemptyset(&action.sa_mask);
      ::sigaction(sig, &action, nullptr);
    }
  });
}

// Removes the temporary unless released, also when a signal ends the program meanwhile: the
// name is registered for the signal handler before the file is created.
class TemporaryFile {
 public:
  TemporaryFile() { InstallSignalCleanup(); }
  ~TemporaryFile() {
    if (created_) ::unlink(path_.c_str());
    Free();
  }
  TemporaryFile(const TemporaryFile&) = delete;
  TemporaryFile& operator=(const TemporaryFile&) = delete;
  /// Creates `path` exclusively (O_EXCL); returns the descriptor or -1 with errno set.
  int Create(const std::string& path) {
    Free();
    path_ = path;
    if (path_.size() < kPathBytes) {
      for (int i = 0; i < kSlots; ++i) {
        int expected = 0;
        if (g_slots[i].state.compare_exchange_strong(expected, 1)) {
          std::memcpy(g_slots[i].path, path_.c_str(), path_.size() + 1);
          g_slots[i].state.store(2);
          slot_ = i;
          break;
        }
      }
    }
    const int fd = ::open(path_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    const int open_errno = errno;
    created_ = fd >= 0;
    if (!created_) Free();  // not ours (EEXIST) or not made
    errno = open_errno;
    return fd;
  }
  const std::string& path() const { return path_; }
  void Release() {
    created_ = false;
    Free();
  }

 private:
  void Free() {
    if (slot_ >= 0) g_slots[slot_].state.store(0);
    slot_ = -1;
  }
  std::string path_;
  bool created_ = false;
  int slot_ = -1;
};

}  // namespace

void WriteFileAtomically(const std::string& path, const std::string& contents) {
  const std::filesystem::path target(path);
  if (target.filename().empty()) {
    throw InputError(path, 0, "cannot write (was a folder name, expected a file name)");
  }
  // O_EXCL makes the temporary's name ours alone; mode 0666 lets the umask decide as usual
  static std::atomic<unsigned> counter{0};
  TemporaryFile guard;
  int fd = -1;
  for (int attempt = 0; attempt < 100 && fd < 0; ++attempt) {
    std::string name(".");
    name += target.filename().string();
    name += '.';
    name += std::to_string(::getpid());
    name += '.';
    name += std::to_string(counter++);
    name += ".tmp";
    fd = guard.Create((target.parent_path() / name).string());
    if (fd < 0 && errno != EEXIST) break;
  }
  if (fd < 0) {
    const std::string folder =
        target.parent_path().empty() ? std::string(".") : target.parent_path().string();
    throw InputError(path, 0, "cannot write (" + std::string(std::strerror(errno)) + " in folder " +
                              folder + ", expected an existing writable folder)");
  }
  const char* data = contents.data();
  std::size_t left = contents.size();
  while (left > 0) {
    const ssize_t n = ::write(fd, data, left);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const std::string reason = n < 0 ? std::strerror(errno) : "nothing written";
      ::close(fd);
      throw InputError(path, 0, "cannot write (" + reason + ", expected space on the device)");
    }
    data += n;
    left -= static_cast<std::size_t>(n);
  }
  const bool synced = ::fsync(fd) == 0;
  const int sync_errno = errno;
  if (::close(fd) != 0 || !synced) {
    throw InputError(path, 0, "cannot write (" + std::string(std::strerror(synced ? errno : sync_errno)) +
                              ", expected space on the device)");
  }
  if (std::rename(guard.path().c_str(), path.c_str()) != 0) {
    throw InputError(path, 0, "cannot replace the file (" + std::string(std::strerror(errno)) + ")");
  }
  guard.Release();
}

std::string ReadWholeFile(const std::string& path) {
  if (path == "-") {
    return std::string(std::istreambuf_iterator<char>(std::cin), std::istreambuf_iterator<char>());
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, 0, "cannot open the file for reading");
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace graspsim::sim
