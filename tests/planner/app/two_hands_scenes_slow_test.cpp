// The shipped two-hand scene through the one library call every front end uses: the tunnel
// console gripped on both side rims, where neither hand alone finds force closure.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>

#include "planner/app/app.h"
#include "sim/atomic_file.h"
#include "sim/error.h"

namespace graspsim::app {
namespace {

namespace fs = std::filesystem;
using ::testing::AllOf;
using ::testing::HasSubstr;
using ::testing::StartsWith;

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

// the message of the InputError f throws, or "no error"
std::string ErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

TEST(TunnelConsoleTwoHandsScene, RefusesToShakeResumeOrRunOnATimeBudgetWithAMessage) {
  planner::SceneSpec scene = planner::LoadScene(kScenes + "tunnel_console_two_hands.yaml");
  const SceneMeshes meshes = PrepareSceneMeshes(scene);
  scene.shake.enabled = true;
  EXPECT_THAT(ErrorOf([&] { PlanScene(scene, meshes); }),
              HasSubstr("two-hand grasps are not shaken yet"));
  scene.shake.enabled = false;
  scene.planner.grasps.reset();
  scene.planner.time_s = 10;
  EXPECT_THAT(ErrorOf([&] { PlanScene(scene, meshes); }),
              AllOf(StartsWith(scene.file + ":"), HasSubstr("planner.grasps: a two-hand plan needs")));
  scene.planner.grasps = 10;
  const planner::PlanResult earlier;
  planner::PlanControl control;
  control.resume = &earlier;
  EXPECT_THAT(ErrorOf([&] { PlanScene(scene, meshes, {}, control); }),
              HasSubstr("two-hand plans cannot be resumed yet"));
}

}  // namespace
}  // namespace graspsim::app
