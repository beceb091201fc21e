// The shipped two-hand scene through the one library call every front end uses: the tunnel
// console gripped on both side rims, where neither hand alone finds force closure.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <functional>
#include <set>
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

TEST(TunnelConsoleTwoHandsScene, RefusesToResumeOrRunOnATimeBudgetWithAMessage) {
  planner::SceneSpec scene = planner::LoadScene(kScenes + "tunnel_console_two_hands.yaml");
  const SceneMeshes meshes = PrepareSceneMeshes(scene);
  scene.planner.grasps.reset();
  scene.planner.time_s = 10;
  EXPECT_THAT(ErrorOf([&] { PlanScene(scene, meshes); }),
              AllOf(StartsWith(scene.file + ":"), HasSubstr("planner.grasps: a two-hand plan needs")));
  scene.planner.grasps = 10;
  const planner::PlanResult earlier;
  planner::PlanControl control;
  control.resume = &earlier;
  EXPECT_THAT(ErrorOf([&] { PlanScene(scene, meshes, {}, control); }),
              AllOf(StartsWith(scene.file + ":"),
                    HasSubstr("a two-hand plan cannot be resumed: its grasps.json keeps only the "
                              "pairs")));
}

// The scene planned with `grasps` samples per hand on two threads, no pictures.
PlannedScene PlanTwoHandScene(const std::string& file, int grasps, bool shake = false) {
  planner::SceneSpec scene = planner::LoadScene(kScenes + file);
  scene.planner.grasps = grasps;
  scene.planner.threads = 2;
  scene.output.png = false;
  scene.shake.enabled = shake;
  scene.shake.top = 3;
  return PlanScene(scene, PrepareSceneMeshes(scene));
}

// One hand of a pair as a one-hand grasp (the pair with the other hand taken away).
planner::GraspResult OneHandOf(const planner::GraspResult& pair, bool first) {
  const planner::HandGrasp& h = first ? pair.pair->first : pair.pair->second;
  planner::GraspResult g = pair;
  g.pair.reset();
  g.p_WH = h.p_WH;
  g.q_WH = h.q_WH;
  g.joints = h.joints;
  g.contacts = h.contacts;
  return g;
}

// The shipped beam's best pair (the scene's 200 samples per hand), the beam at 1 kg, in a scene's
// default mode (links) and the hull mode: neither carries the scene's 9 kg (measured: the top 10
// pairs all slip, README "Two-hand grasps"), 1 kg they can with both hands, not with one.
TEST(BeamTwoHandsScene, BestPairHoldsALightBeamInTheShakeWhereEitherOfItsHandsAloneDropsIt) {
  const PlannedScene plan = PlanTwoHandScene("beam_two_hands.yaml", 200);
  ASSERT_TRUE(plan.second.has_value());
  ASSERT_FALSE(plan.result.grasps.empty());
  const planner::GraspResult& best = plan.result.grasps.front();
  ASSERT_TRUE(best.usable()) << best.rejection;
  ASSERT_TRUE(best.pair.has_value());
  const SceneMeshes meshes = PrepareSceneMeshes(plan.scene);
  planner::ShakeParams links = plan.scene.shake.params;
  links.mu = best.quality.mu;
  ASSERT_EQ(links.mode, planner::ShakeMode::kExactLinks);  // a scene's default mode
  planner::ShakeParams hull = links;  // the reference mode, at its own step
  hull.mode = planner::ShakeMode::kConvexHull;
  hull.timestep_s = planner::DefaultTimestep(hull.mode);
  hull.solver_iterations = planner::DefaultSolverIterations(hull.mode);
  const planner::ShakePart part = planner::ShakePartFromMesh(
      meshes.part_P, plan.request.X_WP, 1.0, plan.scene.part.p_PCm, 1000);
  for (const planner::ShakeParams& params : {links, hull}) {
    const planner::ShakeOutcome both =
        planner::ShakeTest({plan.hand, &plan.second->hand}, best, part, params);
    const planner::ShakeOutcome first =
        planner::ShakeTest(plan.hand, OneHandOf(best, true), part, params);
    const planner::ShakeOutcome second =
        planner::ShakeTest(plan.second->hand, OneHandOf(best, false), part, params);
    std::cout << "mode " << static_cast<int>(params.mode) << ": both hands: " << both.verdict
              << "\nfirst alone: " << first.verdict << "\nsecond alone: " << second.verdict << "\n";
    EXPECT_TRUE(both.passed) << both.verdict;
    EXPECT_FALSE(first.passed) << first.verdict;
    EXPECT_FALSE(second.passed) << second.verdict;
  }
}

TEST(BeamTwoHandsScene, ShakeEnabledInTheSceneShakesThePairsAndWritesTheVerdicts) {
  const PlannedScene plan = PlanTwoHandScene("beam_two_hands.yaml", 20, true);
  int shaken = 0;
  for (const planner::GraspResult& g : plan.result.grasps) {
    if (!g.shake) continue;
    ++shaken;
    EXPECT_TRUE(g.pair.has_value());
    EXPECT_FALSE(g.shake->verdict.empty());
  }
  ASSERT_GE(plan.result.summary.usable, 1);
  EXPECT_EQ(shaken, std::min(3, plan.result.summary.usable));
  const fs::path dir =
      fs::temp_directory_path() / ("graspsim_two_hands_shake_" + std::to_string(::getpid()));
  WritePlanFiles(plan, dir.string());
  const nlohmann::json doc =
      nlohmann::json::parse(sim::ReadWholeFile((dir / "grasps.json").string()));
  ASSERT_TRUE(doc["grasps"][0].contains("shake"));
  EXPECT_EQ(doc["grasps"][0]["shake"]["passed"], plan.result.grasps[0].shake->passed);
  // graspsim shake on the written file: the same outcomes, on another thread count
  PlanFile file = ReadPlanFile((dir / "grasps.json").string());
  const SceneMeshes meshes = PrepareSceneMeshes(file.scene);
  const std::vector<int> again =
      ShakeGrasps(file.scene, meshes, SceneHand(file.scene), file.X_WP, file.grasps, 3, 1);
  ASSERT_EQ(static_cast<int>(again.size()), shaken);
  for (int i : again) {
    ASSERT_TRUE(plan.result.grasps[i].shake.has_value());
    EXPECT_EQ(file.grasps[i].shake->passed, plan.result.grasps[i].shake->passed) << i;
    EXPECT_EQ(file.grasps[i].shake->verdict, plan.result.grasps[i].shake->verdict) << i;
  }
  // plan --resume of the written two-hand plan is refused, naming the scene and why
  EXPECT_THAT(ErrorOf([&] { ReadPlanToResume(dir.string()); }),
              AllOf(StartsWith(file.scene.file + ":"), HasSubstr("cannot be resumed")));
  fs::remove_all(dir);
}

TEST(TunnelConsoleTwoHandsScene, BestPairsAreShakenWithBothHandsTheSameOnOneThreadAsOnTwo) {
  const PlannedScene plan = PlanTwoHandScene("tunnel_console_two_hands.yaml", 60);
  ASSERT_FALSE(plan.result.grasps.empty());
  const planner::GraspResult& best = plan.result.grasps.front();
  ASSERT_TRUE(best.usable()) << best.rejection;
  ASSERT_TRUE(best.pair.has_value());
  const SceneMeshes meshes = PrepareSceneMeshes(plan.scene);
  std::vector<planner::GraspResult> one = plan.result.grasps, two = plan.result.grasps;
  const std::vector<int> a =
      ShakeGrasps(plan.scene, meshes, plan.hand, plan.request.X_WP, one, 2, 1);
  const std::vector<int> b =
      ShakeGrasps(plan.scene, meshes, plan.hand, plan.request.X_WP, two, 2, 2);
  ASSERT_EQ(a, b);
  ASSERT_EQ(a.size(), 2u);
  for (int i : a) {
    ASSERT_TRUE(one[i].shake && two[i].shake);
    std::cout << "console pair " << one[i].id << ": " << one[i].shake->verdict << "\n";
    EXPECT_EQ(one[i].shake->slip_m, two[i].shake->slip_m) << i;  // bitwise
    EXPECT_EQ(one[i].shake->slip_angle_rad, two[i].shake->slip_angle_rad) << i;
    EXPECT_EQ(one[i].shake->verdict, two[i].shake->verdict) << i;
  }
  // every contact link of both hands is in the test
  std::set<std::string> first, second;
  for (const planner::Contact& c : best.pair->first.contacts) first.insert(c.link);
  for (const planner::Contact& c : best.pair->second.contacts) second.insert(c.link);
  EXPECT_EQ(one[0].shake->contacts_planned, static_cast<int>(first.size() + second.size()));
  // the same as the one-grasp report the browser's replay asks for
  const planner::ShakeReport r =
      ShakeGraspReport(plan.scene, meshes, plan.hand, plan.request.X_WP, best, 0);
  EXPECT_EQ(r.outcome.verdict, one[0].shake->verdict);
}

}  // namespace
}  // namespace graspsim::app
