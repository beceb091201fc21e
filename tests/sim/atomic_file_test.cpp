// The one atomic writer and the whole-file reader (sim/atomic_file.h); the writer on a full disk and in a folder it may not write:
// a clear message, the previous file intact, no temporary left. The disk is a 64 KiB tmpfs or a
// file-size limit (ulimit -f); the folder is read-only by a bind mount, or by permissions for
// the user nobody (tests run as root, for whom permissions alone would pass vacuously).

#include "sim/atomic_file.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/mount.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>

#include "sim/error.h"
#include "tests/sim/mesh_test_shapes.h"
#include "tests/sim/test_support.h"

namespace graspsim::sim {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using testing::InChild;
using testing::Mount;
using testing::TempDir;

std::string ReadAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::vector<std::string> Names(const std::string& folder) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(folder)) names.push_back(e.path().filename());
  std::sort(names.begin(), names.end());
  return names;
}

// The message of the InputError that WriteFileAtomically(path, contents) throws ("" if none).
std::string WriteError(const std::string& path, const std::string& contents) {
  try {
    WriteFileAtomically(path, contents);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(WriteFileAtomically, WritesTheWholeTextAndLeavesNoTemporary) {
  const auto dir = fs::temp_directory_path() / ("graspsim_atomic_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string path = (dir / "grasps.json").string();
  WriteFileAtomically(path, "first");
  WriteFileAtomically(path, "second version");
  EXPECT_EQ(ReadWholeFile(path), "second version");
  int files = 0;
  for (const auto& e : fs::directory_iterator(dir)) files += e.is_regular_file();
  EXPECT_EQ(files, 1);
  EXPECT_THAT([&] { WriteFileAtomically((dir / "missing" / "x.json").string(), "x"); },
              ::testing::ThrowsMessage<InputError>(::testing::HasSubstr("missing/x.json: cannot write")));
  EXPECT_EQ(ReadWholeFile(path), "second version") << "a failed write leaves the old file";
  fs::remove_all(dir);
}

TEST(ReadWholeFile, NamesAFileItCannotOpen) {
  EXPECT_THAT([] { ReadWholeFile("/nonexistent/graspsim/x.json"); },
              ::testing::ThrowsMessage<InputError>(
                  ::testing::HasSubstr("/nonexistent/graspsim/x.json: cannot open the file for reading")));
}

const std::string kOld = "the previous grasps.json\n";
const std::string kBig(1 << 20, 'x');  // 1 MiB: more than the 64 KiB disk holds

TEST(WriteFileAtomically, OnAFullDiskSaysSoKeepsTheOldFileAndLeavesNoTemporary) {
  TempDir dir;
  const std::string disk = dir.File("disk");
  fs::create_directory(disk);
  const Mount tmpfs("tmpfs", disk, "tmpfs", 0, "size=64k");
  if (!tmpfs.ok()) GTEST_SKIP() << "cannot mount a tmpfs here (" << tmpfs.error() << ")";
  const std::string path = disk + "/grasps.json";
  WriteFileAtomically(path, kOld);
  EXPECT_EQ(WriteError(path, kBig),
            path + ": cannot write (No space left on device, expected space on the device)");
  EXPECT_EQ(ReadAll(path), kOld);
  EXPECT_EQ(Names(disk), std::vector<std::string>{"grasps.json"});
}

TEST(WriteFileAtomically, OverTheFileSizeLimitSaysSoKeepsTheOldFileAndLeavesNoTemporary) {
  TempDir dir;
  const std::string path = dir.File("grasps.json");
  WriteFileAtomically(path, kOld);
  const std::string message = InChild([&] {
    const rlimit limit{64 << 10, 64 << 10};  // ulimit -f 64
    ::setrlimit(RLIMIT_FSIZE, &limit);
    ::signal(SIGXFSZ, SIG_IGN);  // write() then fails with EFBIG instead of killing us
    return WriteError(path, kBig);
  });
  EXPECT_EQ(message, path + ": cannot write (File too large, expected space on the device)");
  EXPECT_EQ(ReadAll(path), kOld);
  EXPECT_EQ(Names(dir.path()), std::vector<std::string>{"grasps.json"});
}

TEST(WriteFileAtomically, InAReadOnlyFolderSaysSoAndKeepsTheOldFile) {
  TempDir dir;
  const std::string folder = dir.File("out");
  fs::create_directory(folder);
  const std::string path = folder + "/grasps.json";
  WriteFileAtomically(path, kOld);
  const Mount bind(folder, folder, nullptr, MS_BIND, nullptr);
  if (!bind.ok()) GTEST_SKIP() << "cannot bind-mount here (" << bind.error() << ")";
  const Mount read_only(folder, folder, nullptr, MS_REMOUNT | MS_BIND | MS_RDONLY, nullptr);
  ASSERT_TRUE(read_only.ok()) << read_only.error();
  EXPECT_EQ(WriteError(path, "new"),
            path + ": cannot write (Read-only file system in folder " + folder +
                ", expected an existing writable folder)");
  EXPECT_EQ(ReadAll(path), kOld);
  EXPECT_EQ(Names(folder), std::vector<std::string>{"grasps.json"});
}

TEST(WriteFileAtomically, InAFolderTheUserMayNotWriteSaysSoAndKeepsTheOldFile) {
  TempDir dir;
  const std::string folder = dir.File("out");
  fs::create_directory(folder);
  fs::permissions(folder, fs::perms::owner_all | fs::perms::group_read | fs::perms::group_exec |
                              fs::perms::others_read | fs::perms::others_exec);
  fs::permissions(dir.path(), fs::perms::all);  // nobody must reach the folder
  const std::string path = folder + "/grasps.json";
  WriteFileAtomically(path, kOld);
  const bool root = ::geteuid() == 0;
  if (!root) fs::permissions(folder, fs::perms::owner_write, fs::perm_options::remove);
  const std::string message = InChild([&] {
    // as root, become nobody: root may write anywhere and the test would pass vacuously
    if (root && (::setgid(65534) != 0 || ::setuid(65534) != 0)) return std::string("no setuid");
    return WriteError(path, "new");
  });
  if (!root) fs::permissions(folder, fs::perms::owner_write, fs::perm_options::add);
  EXPECT_EQ(message, path + ": cannot write (Permission denied in folder " + folder +
                         ", expected an existing writable folder)");
  EXPECT_EQ(ReadAll(path), kOld);
  EXPECT_EQ(Names(folder), std::vector<std::string>{"grasps.json"});
}

// Ctrl-C while the temporary is being written: the program ends as it would (by SIGINT), the old
// file stays whole and the temporary is removed. The child writes 64 MiB; the parent sends
// SIGINT as soon as it sees the temporary (tried until one interruption lands mid-write).
TEST(WriteFileAtomically, InterruptedByCtrlCLeavesTheOldFileAndNoTemporary) {
  TempDir dir;
  const std::string path = dir.File("grasps.json");
  WriteFileAtomically(path, kOld);
  int interrupted = 0;
  for (int attempt = 0; attempt < 5 && interrupted == 0; ++attempt) {
    const pid_t pid = ::fork();
    if (pid == 0) {
      WriteFileAtomically(path, std::string(64u << 20, 'y'));
      ::_exit(0);
    }
    // wait for the temporary to appear, then interrupt
    bool seen = false;
    for (int i = 0; i < 100000 && !seen; ++i) {
      seen = Names(dir.path()).size() > 1;
      if (!seen) ::usleep(100);
    }
    if (seen) ::kill(pid, SIGINT);
    int status = 0;
    ::waitpid(pid, &status, 0);
    if (WIFSIGNALED(status) && WTERMSIG(status) == SIGINT) {
      ++interrupted;
      EXPECT_EQ(ReadAll(path), kOld);
    }
    EXPECT_EQ(Names(dir.path()), std::vector<std::string>{"grasps.json"});
    if (!interrupted) WriteFileAtomically(path, kOld);  // the write won the race: start over
  }
  EXPECT_EQ(interrupted, 1) << "no SIGINT arrived while the temporary was being written";
}

}  // namespace
}  // namespace graspsim::sim
