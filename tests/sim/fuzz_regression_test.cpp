// Every input the fuzzers of tests/fuzz found trouble with (tests/fuzz/regressions/mesh/, saved
// as plain files under their format's extension) is refused with an InputError naming the file.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "sim/error.h"
#include "sim/mesh_io.h"

namespace graspsim::sim {
namespace {

namespace fs = std::filesystem;

TEST(MeshFuzzRegressions, EachIsRefusedWithItsPathAndTheReasonFound) {
  // what each finding did before it was fixed, and what the user gets now
  // (two reasons: the first in a plain build, the second under the sanitizers)
  const std::map<std::string, std::vector<std::string>> reasons = {
      // assimp 5.2.5 loops for minutes on a COLLADA <p> index list holding "1." (fuzzer, 89 runs)
      {"collada_index_list_hang.dae", {"the COLLADA importer ran out of time (more than 1 s"}},
      // a mutated Blender OBJ export (fuzzer, 666 runs): assimp 5.2.5's OBJ importer finds no
      // mesh in it with glibc's allocator and faults with ASan's; under the sanitizers that
      // aborted the fuzzer until the sandbox's child left faults to the default handler
      {"obj_importer_segv_under_asan.obj",
       {"OBJ file has no triangles", "the OBJ importer crashed on this file (signal 11"}},
  };
  const fs::path folder = fs::path(GRASPSIM_SOURCE_DIR) / "tests/fuzz/regressions/mesh";
  int checked = 0;
  for (const fs::directory_entry& e : fs::directory_iterator(folder)) {
    const std::string path = e.path().string();
    SCOPED_TRACE(path);
    LoadOptions options;
    options.time_limit_s = 1;
    std::string message;
    try {
      LoadMesh(path, options);
    } catch (const InputError& error) {
      message = error.what();
    }
    EXPECT_THAT(message, ::testing::StartsWith(path + ": "));
    const auto it = reasons.find(e.path().filename().string());
    ASSERT_NE(it, reasons.end()) << "add the finding's reason to this test";
    std::vector<::testing::Matcher<std::string>> any;
    for (const std::string& reason : it->second) any.push_back(::testing::HasSubstr(reason));
    EXPECT_THAT(message, ::testing::AnyOfArray(any));
    ++checked;
  }
  EXPECT_EQ(checked, static_cast<int>(reasons.size()));
}

}  // namespace
}  // namespace graspsim::sim
