// Hand-file errors name the file, the line and what was expected.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>

#include "hand/hand_model.h"
#include "sim/error.h"

namespace graspsim::hand {
namespace {

const std::string kHead = R"(name: toy
units: mm
links:
  - name: palm
  - name: a
    finger: f
    parent: palm
    joint:
      name: ja
      dofs:
        - {name: qa, axis: [0, 0, 1], limits_deg: [-90, 90]}
)";  // 11 lines

std::string ErrorOf(const std::string& text) {
  try {
    ParseHand(text, "toy.yaml");
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(HandFile, AcceptsAMinimalHand) {
  const HandModel m = ParseHand(kHead, "toy.yaml");
  EXPECT_EQ(m.num_dofs(), 1);
  EXPECT_EQ(m.num_links(), 2);
}

TEST(HandFile, ReportsAnUnknownKeyWithItsLine) {
  const std::string e = ErrorOf(kHead + "colour: red\n");
  EXPECT_NE(e.find("toy.yaml:12:"), std::string::npos) << e;
  EXPECT_NE(e.find("unknown key 'colour'"), std::string::npos) << e;
}

TEST(HandFile, ReportsABadNumberWithItsLine) {
  std::string t = kHead;
  t.replace(t.find("[-90, 90]"), 9, "[-90, ninety]");
  const std::string e = ErrorOf(t);
  EXPECT_NE(e.find("toy.yaml:11:"), std::string::npos) << e;
  EXPECT_NE(e.find("was 'ninety', expected a number"), std::string::npos) << e;
}

TEST(HandFile, ReportsReversedLimits) {
  std::string t = kHead;
  t.replace(t.find("[-90, 90]"), 9, "[90, -90]");
  const std::string e = ErrorOf(t);
  EXPECT_NE(e.find("toy.yaml:11:"), std::string::npos) << e;
  EXPECT_NE(e.find("limits reversed"), std::string::npos) << e;
}

TEST(HandFile, ReportsAnUnknownParentLink) {
  const std::string e = ErrorOf(kHead + R"(  - name: b
    parent: hand
    joint:
      name: jb
      dofs:
        - {name: qb, axis: [1, 0, 0], limits_deg: [0, 10]}
)");
  EXPECT_NE(e.find("toy.yaml:13:"), std::string::npos) << e;
  EXPECT_NE(e.find("unknown parent link 'hand'"), std::string::npos) << e;
}

// A joint loop (b's parent is c, c's parent is b) cannot be written: a parent must be listed
// earlier, so the loop is refused at the first link naming a later one.
TEST(HandFile, RefusesAJointLoopAtTheLinkWhoseParentComesLater) {
  const std::string e = ErrorOf(kHead + R"(  - name: b
    parent: c
    joint:
      name: jb
      dofs:
        - {name: qb, axis: [1, 0, 0], limits_deg: [0, 10]}
  - name: c
    parent: b
    joint:
      name: jc
      dofs:
        - {name: qc, axis: [1, 0, 0], limits_deg: [0, 10]}
)");
  EXPECT_EQ(e, "toy.yaml:13: unknown parent link 'c' (expected a link listed earlier)");
  // a link that is its own parent is the shortest loop
  const std::string self = ErrorOf(kHead + R"(  - name: b
    parent: b
    joint:
      name: jb
      dofs:
        - {name: qb, axis: [1, 0, 0], limits_deg: [0, 10]}
)");
  EXPECT_EQ(self, "toy.yaml:13: unknown parent link 'b' (expected a link listed earlier)");
}

TEST(HandFile, ReportsAGripVectorOfTheWrongLength) {
  const std::string e = ErrorOf(kHead + R"(grips:
  - name: G
    finger_order: [f]
    gcp: {position: [0, 0, 0]}
    open_deg: [0, 0]
    closed_deg: [10]
)");
  EXPECT_NE(e.find("toy.yaml:16:"), std::string::npos) << e;
  EXPECT_NE(e.find("has 2 values (expected 1)"), std::string::npos) << e;
}

TEST(HandFile, ReportsAGripAngleOutsideTheLimits) {
  const std::string e = ErrorOf(kHead + R"(grips:
  - name: G
    finger_order: [f]
    gcp: {position: [0, 0, 0]}
    open_deg: [0]
    closed_deg: {f: [120]}
)");
  EXPECT_NE(e.find("toy.yaml:17:"), std::string::npos) << e;
  EXPECT_NE(e.find("qa outside limits (was 120 deg, expected -90 .. 90)"), std::string::npos) << e;
}

TEST(HandFile, ReportsAnUnknownFingerInTheClosingOrder) {
  const std::string e = ErrorOf(kHead + R"(grips:
  - name: G
    finger_order: [f, pinky]
    gcp: {position: [0, 0, 0]}
    open_deg: [0]
    closed_deg: [1]
)");
  EXPECT_NE(e.find("toy.yaml:14:"), std::string::npos) << e;
  EXPECT_NE(e.find("unknown finger 'pinky'"), std::string::npos) << e;
}

TEST(HandFile, ReportsYamlSyntaxErrorsWithTheirLine) {
  const std::string e = ErrorOf(kHead + "grips: [\n");
  EXPECT_NE(e.find("toy.yaml:"), std::string::npos) << e;
  EXPECT_NE(e.find("YAML syntax error"), std::string::npos) << e;
}

TEST(HandFile, ReportsAMissingFile) {
  EXPECT_THROW(LoadHand("/nonexistent/hand.yaml"), InputError);
}

}  // namespace
}  // namespace graspsim::hand

namespace graspsim::hand {
namespace {

TEST(HandFile, TheReadmeExampleIsAValidHandFile) {
  std::ifstream in(std::string(GRASPSIM_SOURCE_DIR) + "/README.md");
  std::stringstream s;
  s << in.rdbuf();
  const std::string text = s.str();
  const auto section = text.find("### Hand file format (YAML)");
  ASSERT_NE(section, std::string::npos);
  const auto begin = text.find("```yaml\n", section) + 8;
  const auto end = text.find("```", begin);
  const HandModel m = ParseHand(text.substr(begin, end - begin), "README.md");
  EXPECT_EQ(m.num_dofs(), 3);
  EXPECT_EQ(m.num_links(), 4);  // palm, the intermediate index_mcp_abd link, two bones
  const Grip& g = m.GetGrip("Tip Pinch");
  EXPECT_NEAR(g.q_closed[2], 22.5 * M_PI / 180, 1e-12);
}

}  // namespace
}  // namespace graspsim::hand

namespace graspsim::hand {
namespace {

TEST(HandFile, MalformedInputIsAlwaysAnInputErrorNeverACrash) {
  const std::vector<std::string> bad = {
      "",
      "[1, 2]",
      "name: x\nlinks: 5\n",
      "name: x\nlinks:\n  - 7\n",
      "name: x\nlinks:\n  - name: [a, b]\n",
      "name: x\nlinks:\n  - name: p\n    shapes:\n      - capsule: {radius: -1, half_length: 1}\n",
      "name: x\nlinks:\n  - name: p\n    shapes:\n      - rss: {radius: 1, half_x: -1, half_y: 1}\n",
      "name: x\nlinks:\n  - name: p\n    shapes:\n      - {capsule: {radius: 1, from: [0, 0]}}\n",
      "name: x\nlinks:\n  - name: p\n    shapes:\n      - {}\n",
      "name: x\n? [a]\n: b\nlinks:\n  - name: p\n",
      "name: x\nunits: inch\nlinks:\n  - name: p\n",
      "name: x\nlinks:\n  - name: p\n  - name: p\n    parent: p\n    joint: {name: j, dofs: [{name: q, axis: [0, 0, 0], limits_deg: [0, 1]}]}\n",
      "name: x\nlinks:\n  - name: p\n  - name: c\n    parent: p\n    joint: {name: j, dofs: [{name: q, axis: [1, 0, 0], limits_deg: [0, 1], coupling: {dof: q, ratio: 1}}]}\n",
      "name: x\nlinks:\n  - name: p\nallowed_contacts: [[p, p]]\n",
      "name: x\nlinks:\n  - name: p\ngrips:\n  - {name: g, finger_order: [], gcp: {position: [0, 0, 0], approach: [0, 0, 1], x_axis: [0, 0, 2]}, open_deg: [], closed_deg: []}\n",
  };
  for (const std::string& t : bad) {
    try {
      ParseHand(t, "bad.yaml");
      ADD_FAILURE() << "accepted:\n" << t;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("bad.yaml"), std::string::npos) << e.what();
    } catch (const std::exception& e) {
      ADD_FAILURE() << "not an InputError: " << e.what() << "\n" << t;
    }
  }
}

}  // namespace
}  // namespace graspsim::hand
