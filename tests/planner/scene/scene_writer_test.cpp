// Writing a session's choices back into a scene file: what is written reads back as the choices,
// in the file's units, with the paths still naming the same meshes, and every other key kept.
#include "planner/scene/scene_writer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "sim/atomic_file.h"
#include "sim/error.h"
#include "tests/sim/mesh_test_shapes.h"

namespace graspsim::planner {
namespace {

namespace fs = std::filesystem;
const std::string kScenes = std::string(GRASPSIM_SOURCE_DIR) + "/scenes/";

SceneChoices Choices() {
  SceneChoices c;
  c.name = "cem_box";
  c.side = hand::Side::kLeft;
  c.percentile = "p5_female";
  c.grip = "Diagonal Power Grip";
  c.p_PA = {0.012, -0.02, 0.025};
  c.tilt = {10 * M_PI / 180, -4 * M_PI / 180};
  c.seed = 42;
  c.grasps = 321;
  return c;
}

TEST(RewriteScene, WritesTheChoicesSoTheSceneReadsThemBackInItsUnits) {
  sim::testing::TempDir out;
  const std::string from = kScenes + "cem_box.yaml";
  const SceneSpec original = LoadScene(from);
  const std::string text = RewriteScene(sim::ReadWholeFile(from), from, original.units, Choices(),
                                        kScenes, out.path());
  // millimetres in a millimetre file, 12 significant digits
  EXPECT_NE(text.find("point: [12, -20, 25]"), std::string::npos) << text;
  EXPECT_NE(text.find("tilt_deg: [10, -4]"), std::string::npos) << text;
  const std::string path = out.Write("scene.yaml", text);
  const SceneSpec s = LoadScene(path);
  EXPECT_EQ(s.name, "cem_box");
  EXPECT_EQ(s.grip, "Diagonal Power Grip");
  EXPECT_EQ(s.hand.choice.side, hand::Side::kLeft);
  EXPECT_EQ(s.hand.percentile, "p5_female");
  ASSERT_TRUE(s.approach);
  EXPECT_TRUE(s.approach->p_PA.isApprox(Eigen::Vector3d(0.012, -0.02, 0.025), 1e-12));
  EXPECT_NEAR(s.approach->tilt.x(), 10 * M_PI / 180, 1e-12);
  EXPECT_NEAR(s.approach->tilt.y(), -4 * M_PI / 180, 1e-12);
  EXPECT_EQ(s.planner.seed, 42u);
  ASSERT_TRUE(s.planner.grasps);
  EXPECT_EQ(*s.planner.grasps, 321);
  EXPECT_FALSE(s.planner.time_s);
}

TEST(RewriteScene, RebasesRelativePathsAndKeepsEveryOtherKey) {
  sim::testing::TempDir out;
  const std::string from = kScenes + "cem_box.yaml";
  const SceneSpec original = LoadScene(from);
  const std::string path = out.Write(
      "scene.yaml", RewriteScene(sim::ReadWholeFile(from), from, original.units, Choices(),
                                 kScenes, out.path()));
  const SceneSpec s = LoadScene(path);
  EXPECT_EQ(fs::canonical(s.part.mesh), fs::canonical(original.part.mesh));
  ASSERT_EQ(s.obstacles.size(), original.obstacles.size());
  for (std::size_t i = 0; i < s.obstacles.size(); ++i) {
    EXPECT_EQ(s.obstacles[i].name, original.obstacles[i].name);
    EXPECT_EQ(fs::canonical(s.obstacles[i].mesh), fs::canonical(original.obstacles[i].mesh));
    EXPECT_TRUE(s.obstacles[i].X_WB.isApprox(original.obstacles[i].X_WB, 1e-12));
  }
  ASSERT_EQ(s.assembly_path.size(), original.assembly_path.size());
  for (std::size_t i = 0; i < s.assembly_path.size(); ++i)
    EXPECT_TRUE(s.assembly_path[i].isApprox(original.assembly_path[i], 1e-12)) << i;
  EXPECT_EQ(s.part.mass, original.part.mass);
  EXPECT_EQ(s.quality.mu, original.quality.mu);
  EXPECT_EQ(s.color.params.method, original.color.params.method);
}

TEST(RewriteScene, ReplacesASuggestedApproachAndKeepsATimeBudgetWhenNoCountIsGiven) {
  sim::testing::TempDir dir;
  const std::string mesh = kScenes + "meshes/cylinder.stl";
  const std::string text = "part: {mesh: " + mesh + "}\napproach: {suggested: 2}\nplanner: {grasps: 5}\n";
  SceneChoices c = Choices();
  c.grasps.reset();
  c.time_s = 2.5;
  c.percentile.clear();
  c.length_m = 0.2;
  const std::string path = dir.Write(
      "scene.yaml", RewriteScene(text, "inline.yaml", LengthUnit::kMetre, c, dir.path(), dir.path()));
  const SceneSpec s = LoadScene(path);
  ASSERT_TRUE(s.approach);
  EXPECT_EQ(s.approach->kind, ApproachSpec::Kind::kPoint);
  ASSERT_TRUE(s.planner.time_s);
  EXPECT_EQ(*s.planner.time_s, 2.5);
  EXPECT_FALSE(s.planner.grasps);
  ASSERT_TRUE(s.hand.choice.length_m);
  EXPECT_NEAR(*s.hand.choice.length_m, 0.2, 1e-12);
  EXPECT_EQ(s.part.mesh, mesh);  // absolute paths stay
}

TEST(RewriteScene, WritesTheSecondHandsChoicesAndKeepsItsPairingKeys) {
  sim::testing::TempDir out;
  const std::string from = kScenes + "tunnel_console_two_hands.yaml";
  const SceneSpec original = LoadScene(from);
  SceneChoices c = Choices();
  c.name = "tunnel_console_two_hands";
  c.percentile.clear();
  c.length_m = 0.189;
  c.breadth_m = 0.087;
  c.grip = "Cylindrical Power Grip";
  c.p_PA = original.approach->p_PA;
  c.direction_P = original.approach->direction_P;  // the first hand keeps its explicit direction
  HandChoices& second = c.second_hand.emplace();
  second.side = hand::Side::kLeft;
  second.percentile = "p95_male";
  second.grip = "Tip Pinch";
  second.p_PA = {0.25, -0.1, 0.148};
  second.tilt = {0, 12 * M_PI / 180};
  const std::string path = out.Write(
      "scene.yaml", RewriteScene(sim::ReadWholeFile(from), from, original.units, c, kScenes, out.path()));
  const SceneSpec s = LoadScene(path);
  ASSERT_TRUE(s.approach && s.approach->direction_P);
  EXPECT_TRUE(s.approach->direction_P->isApprox(*original.approach->direction_P, 1e-12));
  EXPECT_LT(s.approach->direction_P->z(), 0);
  ASSERT_TRUE(s.second_hand);
  EXPECT_EQ(s.second_hand->hand.choice.side, hand::Side::kLeft);
  EXPECT_EQ(s.second_hand->hand.percentile, "p95_male");
  EXPECT_EQ(s.second_hand->grip, "Tip Pinch");
  EXPECT_TRUE(s.second_hand->approach.p_PA.isApprox(Eigen::Vector3d(0.25, -0.1, 0.148), 1e-12));
  EXPECT_FALSE(s.second_hand->approach.direction_P);
  EXPECT_NEAR(s.second_hand->approach.tilt.y(), 12 * M_PI / 180, 1e-12);
  // the pairing keys stay
  EXPECT_EQ(s.second_hand->pairs.candidates, original.second_hand->pairs.candidates);
  EXPECT_EQ(s.second_hand->pairs.refine, original.second_hand->pairs.refine);
  // without second-hand choices the section is left as it was
  c.second_hand.reset();
  const SceneSpec kept = LoadScene(out.Write(
      "kept.yaml", RewriteScene(sim::ReadWholeFile(from), from, original.units, c, kScenes, out.path())));
  ASSERT_TRUE(kept.second_hand && kept.second_hand->approach.direction_P);
  EXPECT_TRUE(kept.second_hand->approach.direction_P->isApprox(*original.second_hand->approach.direction_P, 1e-12));
  EXPECT_EQ(kept.second_hand->grip, "Cylindrical Power Grip");
}

TEST(RewriteScene, RefusesTextThatIsNotAMappingNamingTheFile) {
  try {
    RewriteScene("- just\n- a list\n", "list.yaml", LengthUnit::kMetre, Choices(), ".", ".");
    FAIL() << "a list was rewritten";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "list.yaml: expected a mapping of scene keys");
  }
  EXPECT_THROW(RewriteScene("a: [1, 2", "bad.yaml", LengthUnit::kMetre, Choices(), ".", "."),
               InputError);
}

}  // namespace
}  // namespace graspsim::planner
