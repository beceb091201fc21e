#include "sim/atomic_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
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


// removes the temporary unless released
class TemporaryFile {
 public:
  explicit TemporaryFile(std::string path) : path_(std::move(path)) {}
  ~TemporaryFile() {
    if (!path_.empty()) ::unlink(path_.c_str());
  }
  void Release() { path_.clear(); }

 private:
  std::string path_;
};

}  // namespace

void WriteFileAtomically(const std::string& path, const std::string& contents) {
  const std::filesystem::path target(path);
  if (target.filename().empty()) {
    throw InputError(path, 0, "cannot write (was a folder name, expected a file name)");
  }
  // O_EXCL makes the temporary's name ours alone; mode 0666 lets the umask decide as usual
  static std::atomic<unsigned> counter{0};
  std::string temp_name;
  int fd = -1;
  for (int attempt = 0; attempt < 100 && fd < 0; ++attempt) {
    std::string name(".");
    name += target.filename().string();
    name += '.';
    name += std::to_string(::getpid());
    name += '.';
    name += std::to_string(counter++);
    name += ".tmp";
    temp_name = (target.parent_path() / name).string();
    fd = ::open(temp_name.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd < 0 && errno != EEXIST) break;
  }
  if (fd < 0) {
    const std::string folder =
        target.parent_path().empty() ? std::string(".") : target.parent_path().string();
    throw InputError(path, 0, "cannot write (" + std::string(std::strerror(errno)) + " in folder " +
                              folder + ", expected an existing writable folder)");
  }
  TemporaryFile guard(temp_name);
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
  if (std::rename(temp_name.c_str(), path.c_str()) != 0) {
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
