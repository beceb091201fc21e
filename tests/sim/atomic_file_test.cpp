// The one atomic writer and the whole-file reader.
#include "sim/atomic_file.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "sim/error.h"

namespace graspsim::sim {
namespace {

namespace fs = std::filesystem;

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
              testing::ThrowsMessage<InputError>(testing::HasSubstr("missing/x.json: cannot write")));
  EXPECT_EQ(ReadWholeFile(path), "second version") << "a failed write leaves the old file";
  fs::remove_all(dir);
}

TEST(ReadWholeFile, NamesAFileItCannotOpen) {
  EXPECT_THAT([] { ReadWholeFile("/nonexistent/graspsim/x.json"); },
              testing::ThrowsMessage<InputError>(
                  testing::HasSubstr("/nonexistent/graspsim/x.json: cannot open the file for reading")));
}

}  // namespace
}  // namespace graspsim::sim
