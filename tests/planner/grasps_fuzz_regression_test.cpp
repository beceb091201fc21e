// Every grasps.json the grasps fuzzer (tests/fuzz/grasps_fuzz.cpp) found trouble with, saved in
// tests/fuzz/regressions/grasps/, is refused with an InputError naming the file.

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
    std::string message;
    try {
      ParseGraspsJson(text.str(), name);
    } catch (const InputError& error) {
      message = error.what();
    }
    const auto it = reasons.find(name);
    ASSERT_NE(it, reasons.end()) << "add the finding's reason to this test";
    EXPECT_THAT(message, ::testing::StartsWith(it->second));
    ++checked;
  }
  EXPECT_EQ(checked, static_cast<int>(reasons.size()));
}

}  // namespace
}  // namespace graspsim::planner
