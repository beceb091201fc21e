// The shipped two-hand scene through the one library call every front end uses: the tunnel
// console gripped on both side rims, where neither hand alone finds force closure.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "planner/app/app.h"
#include "sim/atomic_file.h"
#include "sim/error.h"

namespace graspsim::app {
namespace {

namespace fs = std::filesystem;

const std::string kScenes = std::string(GRASPSIM_SOURCE_DIR) + "/scenes/";

TEST(TunnelConsoleTwoHandsScene, FindsForceClosurePairsWhereEachHandAloneHasNoneAndWritesBoth) {
  planner::SceneSpec scene = planner::LoadScene(kScenes + "tunnel_console_two_hands.yaml");
  scene.planner.grasps = 60;
  scene.planner.threads = 2;
  scene.output.png = false;
  const SceneMeshes meshes = PrepareSceneMeshes(scene);
  const PlannedScene plan = PlanScene(scene, meshes);
  ASSERT_TRUE(plan.second.has_value());
  std::cout << planner::FormatTwoHandSummary(plan.second->info)
            << planner::FormatSummary(plan.result.summary);
  EXPECT_EQ(plan.second->hand.side(), hand::Side::kLeft);
  EXPECT_EQ(plan.second->info.first.force_closure, 0);
  EXPECT_EQ(plan.second->info.second.force_closure, 0);
  ASSERT_GE(plan.result.summary.usable, 1);
  const planner::GraspResult& best = plan.result.grasps.front();
  ASSERT_TRUE(best.usable());
  ASSERT_TRUE(best.pair.has_value());
  EXPECT_GT(best.pair->hand_gap, scene.second_hand->pairs.clearance);
  // the hands hold opposite rims: the left hand's palm on the left (-y) side
  EXPECT_LT(best.pair->second.p_WH.y(), 0);
  EXPECT_GT(best.pair->first.p_WH.y(), 0);

  const fs::path dir = fs::temp_directory_path() / ("graspsim_two_hands_" + std::to_string(::getpid()));
  const std::vector<std::string> written = WritePlanFiles(plan, dir.string());
  const nlohmann::json doc = nlohmann::json::parse(sim::ReadWholeFile((dir / "grasps.json").string()));
  ASSERT_TRUE(doc.contains("two_hands"));
  EXPECT_EQ(doc["two_hands"]["first_alone"]["force_closure"], 0);
  const nlohmann::json& g = doc["grasps"][0];
  ASSERT_EQ(g["hands"].size(), 2u);
  EXPECT_EQ(g["contacts"].size(), g["hands"][0]["contacts"].size() + g["hands"][1]["contacts"].size());
  const std::string csv = sim::ReadWholeFile((dir / "grasps.csv").string());
  EXPECT_NE(csv.substr(0, csv.find('\n')).find("hand2_px"), std::string::npos);
  fs::remove_all(dir);
}

TEST(TunnelConsoleTwoHandsScene, RefusesToShakeResumeOrRunOnATimeBudgetWithAMessage) {
  planner::SceneSpec scene = planner::LoadScene(kScenes + "tunnel_console_two_hands.yaml");
  scene.shake.enabled = true;
  const SceneMeshes meshes = PrepareSceneMeshes(scene);
  try {
    PlanScene(scene, meshes);
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("two-hand grasps are not shaken yet"), std::string::npos)
        << e.what();
  }
  scene.shake.enabled = false;
  scene.planner.grasps.reset();
  scene.planner.time_s = 10;
  try {
    PlanScene(scene, meshes);
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()).rfind(scene.file + ":", 0), 0u) << e.what();
    EXPECT_NE(std::string(e.what()).find("planner.grasps: a two-hand plan needs"), std::string::npos)
        << e.what();
  }
  scene.planner.grasps = 10;
  const planner::PlanResult earlier;
  planner::PlanControl control;
  control.resume = &earlier;
  try {
    PlanScene(scene, meshes, {}, control);
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("two-hand plans cannot be resumed yet"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace graspsim::app
