// Poses that would scale a part to nothing: a zero quaternion or a zero rotation axis is refused
// with its line, never normalised into a rotation the user did not write.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>

#include "planner/scene/scene.h"
#include "sim/error.h"

namespace graspsim::planner {
namespace {

using ::testing::StartsWith;

std::string ErrorOf(const std::string& text) {
  try {
    ParseScene(text, "t.yaml", std::string(GRASPSIM_SOURCE_DIR) + "/scenes");
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

TEST(ScenePose, AZeroQuaternionIsAnErrorNotARotation) {
  EXPECT_THAT(ErrorOf("part:\n  mesh: meshes/cylinder.stl\n  pose:\n    quaternion: [0, 0, 0, 0]\n"),
              StartsWith("t.yaml:4: part.pose.quaternion: expected a unit quaternion"));
}

TEST(ScenePose, AZeroRotationAxisIsAnErrorNotARotation) {
  const std::string e = ErrorOf(
      "part:\n  mesh: meshes/cylinder.stl\n  pose:\n    axis: [0, 0, 0]\n    angle_deg: 30\n");
  EXPECT_THAT(e, StartsWith("t.yaml:4: part.pose.axis: "));
}

}  // namespace
}  // namespace graspsim::planner
