// Every file of assimp-testmodels' invalid/ folder (empty files, out-of-range indices, a 309-byte
// OFF whose header claims 353535235358 vertices) is refused with an InputError naming the file.
// Each load runs in a child process under a memory limit (2 GiB of address space, except under
// ASan, whose shadow memory needs more) and a generous 60 s alarm, so that a regression fails
// this test instead of taking the machine's memory.

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <map>

#include "sim/error.h"
#include "sim/mesh_io.h"
#include "tests/sim/test_support.h"
#include "sim/sanitizers.h"

namespace graspsim::sim {
namespace {

namespace fs = std::filesystem;
const fs::path kInvalid = "/usr/share/assimp/models/invalid";

constexpr bool kLimitAddressSpace = !GRASPSIM_SANITIZED;  // sim/sanitizers.h

// What a load in a child process came to: "refused: <message>", "loaded", "other: <what>", or
// "killed by signal N" (the alarm, or the memory limit's std::bad_alloc escaping as abort).
std::string LoadInChild(const std::string& path) {
  return testing::InChild([&] {
    if (kLimitAddressSpace) {
      const rlimit limit{2ull << 30, 2ull << 30};
      ::setrlimit(RLIMIT_AS, &limit);
    }
    ::alarm(60);
    try {
      LoadMesh(path);
      return std::string("loaded");
    } catch (const InputError& e) {
      return std::string("refused: ") + e.what();
    } catch (const std::exception& e) {
      return std::string("other: ") + e.what();
    }
  });
}

TEST(AssimpInvalidModels, EachIsRefusedWithItsPathAndOurReason) {
  if (!fs::is_directory(kInvalid)) GTEST_SKIP() << "assimp-testmodels is not installed";
  // the reason for the files whose defect is known (readme.txt of the folder)
  const std::map<std::string, std::string> reasons = {
      {"OutOfMemory.off",
       "OutOfMemory.off:2: OFF file: header declares more than the file can hold (was "
       "353535235358 vertices and 6 faces"},
      {"malformed.obj", "OBJ file: cannot read face corner '0' as a vertex number"},
      {"malformed2.obj", "malformed2.obj:23: OBJ file: face has 0 corners (was 'f'"},
      {"emptyIrrMesh.xml", "cannot read the XML file (assimp: "},
      {"readme.txt", "readme.txt: not a mesh format graspsim reads (was '.txt', expected STL"},
  };
  std::vector<fs::path> files;
  for (const fs::directory_entry& e : fs::directory_iterator(kInvalid)) files.push_back(e.path());
  std::sort(files.begin(), files.end());
  int refused = 0, empty = 0;
  for (const fs::path& file : files) {
    SCOPED_TRACE(file.string());
    const std::string outcome = LoadInChild(file.string());
    ASSERT_THAT(outcome, ::testing::StartsWith("refused: " + file.string()));
    ++refused;
    if (file.stem() == "empty") {
      EXPECT_THAT(outcome, ::testing::HasSubstr(": file is empty (expected a mesh)"));
      ++empty;
    }
    if (const auto it = reasons.find(file.filename().string()); it != reasons.end()) {
      EXPECT_THAT(outcome, ::testing::HasSubstr(it->second));
    }
  }
  EXPECT_EQ(refused, static_cast<int>(files.size()));
  EXPECT_EQ(empty, 10);
  EXPECT_GE(refused, 15);  // the folder of assimp 5.2.5
}

}  // namespace
}  // namespace graspsim::sim
