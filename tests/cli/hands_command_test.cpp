// `graspsim hands` and `graspsim grips` end to end: output names the counts, grips and ranges.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>

namespace {

// runs the graspsim CLI with `args`; returns (exit code, stdout)
std::pair<int, std::string> RunCli(const std::string& args) {
  const std::string cmd = std::string(GRASPSIM_BINARY) + " " + args + " 2>/dev/null";
  FILE* p = popen(cmd.c_str(), "r");
  std::string out;
  std::array<char, 4096> buf;
  while (std::size_t n = fread(buf.data(), 1, buf.size(), p)) out.append(buf.data(), n);
  const int status = pclose(p);
  return {WEXITSTATUS(status), out};
}

TEST(HandsCommand, ListsTheHumanHandWithItsCounts) {
  const auto [code, out] = RunCli("hands");
  EXPECT_EQ(code, 0);
  EXPECT_NE(out.find("human: 32 DOF (28 independent), 19 joints, 19 bones, 9 grips"),
            std::string::npos) << out;
}

TEST(HandsCommand, WritesJson) {
  const auto [code, out] = RunCli("hands --json");
  ASSERT_EQ(code, 0);
  const auto j = nlohmann::json::parse(out);
  ASSERT_EQ(j.size(), 1u);
  EXPECT_EQ(j[0]["dofs"], 32);
  EXPECT_EQ(j[0]["bones"], 19);
}

TEST(GripsCommand, ListsNineGripsWithClosingOrderAndPerDofRanges) {
  const auto [code, out] = RunCli("grips --json");
  ASSERT_EQ(code, 0);
  const auto j = nlohmann::json::parse(out);
  ASSERT_EQ(j.size(), 9u);
  for (const auto& g : j) {
    EXPECT_EQ(g["finger_order"].size(), 5u) << g["name"];
    EXPECT_EQ(g["fingers"]["thumb"].size(), 6u) << g["name"];
    EXPECT_EQ(g["fingers"]["little"].size(), 7u) << g["name"];
  }
  const auto [code2, text] = RunCli("grips --hand human");
  EXPECT_EQ(code2, 0);
  EXPECT_NE(text.find("closing order: index -> thumb -> middle -> ring -> little"), std::string::npos);
}

TEST(GripsCommand, RejectsAnUnknownHandWithExitCode2) {
  EXPECT_EQ(RunCli("grips --hand robot").first, 2);
}

}  // namespace
