// Every JSON file the grasps and quality fuzzers (tests/fuzz/grasps_fuzz.cpp, quality_fuzz.cpp)
// found trouble with, saved in tests/fuzz/regressions/grasps/, is refused with an InputError
// naming the file by ParseGraspsJson and ParseQualityInput.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "planner/results.h"
#include "sim/error.h"

namespace graspsim::planner {
namespace {

namespace fs = std::filesystem;

TEST(GraspsFuzzRegressions, EachIsRefusedWithItsNameAndTheReasonFound) {
  const std::map<std::string, std::string> reasons = {
      // a number too large for a double escaped as nlohmann's out_of_range (78k runs, 20 s)
      {"number_overflow.json",
       "number_overflow.json: not valid JSON ([json.exception.out_of_range.406] number overflow"},
  };
  int checked = 0;
  for (const fs::directory_entry& e :
       fs::directory_iterator(fs::path(GRASPSIM_SOURCE_DIR) / "tests/fuzz/regressions/grasps")) {
    const std::string name = e.path().filename().string();
    SCOPED_TRACE(name);
    std::ifstream in(e.path(), std::ios::binary);
    std::ostringstream text;
    text << in.rdbuf();
    // both JSON readers of the library share the document parser: each must refuse it alike
    std::string grasps, quality;
    try {
      ParseGraspsJson(text.str(), name);
    } catch (const InputError& error) {
      grasps = error.what();
    }
    try {
      ParseQualityInput(text.str(), name);
    } catch (const InputError& error) {
      quality = error.what();
    }
    const auto it = reasons.find(name);
    ASSERT_NE(it, reasons.end()) << "add the finding's reason to this test";
    EXPECT_THAT(grasps, ::testing::StartsWith(it->second));
    EXPECT_THAT(quality, ::testing::StartsWith(it->second));
    ++checked;
  }
  EXPECT_EQ(checked, static_cast<int>(reasons.size()));
}

TEST(GraspsFuzzSeeds, AreReadWhicheverVersionWroteThem) {
  std::map<std::string, int> versions;  // format -> seeds
  for (const fs::directory_entry& e :
       fs::directory_iterator(fs::path(GRASPSIM_SOURCE_DIR) / "tests/fuzz/seeds/grasps")) {
    SCOPED_TRACE(e.path().filename().string());
    std::ifstream in(e.path(), std::ios::binary);
    std::ostringstream text;
    text << in.rdbuf();
    EXPECT_FALSE(ParseGraspsJson(text.str(), e.path().string()).empty());
    const std::size_t at = text.str().find("\"graspsim grasps ");
    ASSERT_NE(at, std::string::npos);
    ++versions[text.str().substr(at + 1, 17)];
  }
  EXPECT_EQ(versions, (std::map<std::string, int>{{"graspsim grasps 1", 1},
                                                  {"graspsim grasps 2", 1}}));
}

}  // namespace
}  // namespace graspsim::planner
