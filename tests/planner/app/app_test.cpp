// The library calls every front end shares: threads bound every stage, the one mesh recipe
// names what it cannot use, suggested approaches resolve, the hand follows the scene.
#include "planner/app/app.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>
#include <unistd.h>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <thread>

#include "planner/results.h"
#include "sim/atomic_file.h"
#include "sim/error.h"

namespace graspsim::app {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

const std::string kScenes = std::string(GRASPSIM_SOURCE_DIR) + "/scenes/";

TEST(WithThreads, BoundsEveryParallelLoopInsideIt) {
  for (int n : {1, 2}) {
    std::atomic<int> running{0}, most{0};
    WithThreads(n, [&] {
      EXPECT_EQ(tbb::this_task_arena::max_concurrency(), n);
      tbb::parallel_for(0, 64, [&](int) {
        const int now = ++running;
        int seen = most.load();
        while (now > seen && !most.compare_exchange_weak(seen, now)) {
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(2));
        --running;
      });
    });
    EXPECT_LE(most.load(), n) << "threads " << n;
    EXPECT_GE(most.load(), 1);
  }
  EXPECT_EQ(ThreadCount(3), 3);
  EXPECT_GE(ThreadCount(0), 1);
}

// a copy of the cylinder scene in a temporary folder, with `edit` applied to its text
class SceneCopy {
 public:
  explicit SceneCopy(const std::string& from, const std::string& replace = "",
                     const std::string& with = "")
      : dir_(fs::temp_directory_path() / ("graspsim_app_test_" + std::to_string(::getpid()))) {
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    fs::copy(kScenes + "meshes", dir_ / "meshes");
    std::string text = sim::ReadWholeFile(kScenes + from);
    if (!replace.empty()) {
      const std::size_t at = text.find(replace);
      EXPECT_NE(at, std::string::npos) << replace;
      if (at != std::string::npos) text.replace(at, replace.size(), with);
    }
    std::ofstream(dir_ / from) << text;
    path_ = (dir_ / from).string();
  }
  ~SceneCopy() { fs::remove_all(dir_); }
  const std::string& path() const { return path_; }
  fs::path dir() const { return dir_; }

 private:
  fs::path dir_;
  std::string path_;
};

TEST(PrepareSceneMeshes, NamesTheSceneLineAndFileOfAnUnusableObstacle) {
  SceneCopy copy("cylinder.yaml");
  std::ofstream(copy.dir() / "meshes" / "table.stl") << "solid broken\nendsolid broken\n";
  const planner::SceneSpec scene = planner::LoadScene(copy.path());
  ASSERT_EQ(scene.obstacles.size(), 1u);
  EXPECT_THAT([&] { PrepareSceneMeshes(scene); },
              testing::ThrowsMessage<InputError>(testing::AllOf(
                  HasSubstr(copy.path() + ":" + std::to_string(scene.obstacles[0].line) +
                            ": obstacle 'table': "),
                  HasSubstr("table.stl"))));
  // check reports the same mesh without throwing
  const std::vector<MeshCheck> checks = CheckSceneMeshes(scene);
  ASSERT_EQ(checks.size(), 2u);
  EXPECT_TRUE(checks[0].usable());
  EXPECT_FALSE(checks[1].usable());
  EXPECT_EQ(checks[1].role, "obstacle");
  EXPECT_EQ(checks[1].name, "table");
}

TEST(SceneApproach, ResolvesAColouringSuggestionToItsPointOnThePart) {
  SceneCopy copy("cylinder.yaml", "point: [0.005, 0, 0.150]", "suggested: 1");
  const planner::SceneSpec scene = planner::LoadScene(copy.path());
  ASSERT_TRUE(scene.approach.has_value());
  ASSERT_EQ(scene.approach->kind, planner::ApproachSpec::Kind::kSuggested);
  const SceneMeshes meshes = PrepareSceneMeshes(scene);
  const ColorResult colour = ColorScene(scene, meshes);
  ASSERT_FALSE(colour.suggestions.empty());
  const planner::ApproachRequest a = SceneApproach(scene, meshes);
  EXPECT_LT((a.point_W - scene.part.X_WP * colour.suggestions[0].p_P).norm(), 1e-12);
  // and a plan runs from it
  planner::SceneSpec small = scene;
  small.planner.grasps = 4;
  const PlannedScene plan = PlanScene(small, meshes);
  EXPECT_EQ(plan.result.summary.samples, 4);
  // a suggestion that does not exist is named with its line
  planner::SceneSpec missing = scene;
  missing.approach->suggested = 1000;
  EXPECT_THAT([&] { SceneApproach(missing, meshes); },
              testing::ThrowsMessage<InputError>(HasSubstr("approach.suggested")));
}

TEST(SceneHand, FollowsTheScenesSideAndSize) {
  planner::SceneSpec scene = planner::LoadScene(kScenes + "cylinder.yaml");
  const hand::HandModel right = SceneHand(scene);
  scene.hand.choice.side = hand::Side::kLeft;
  scene.hand.choice.length_m = 0.166;
  const hand::HandModel left = SceneHand(scene);
  EXPECT_EQ(right.side(), hand::Side::kRight);
  EXPECT_EQ(left.side(), hand::Side::kLeft);
  EXPECT_NEAR(left.size().length_m, 0.166, 1e-12);
  // breadth scales with the length when not given
  EXPECT_NEAR(left.size().breadth_m / right.size().breadth_m, 0.166 / right.size().length_m, 1e-12);
}

TEST(PlanScene, ShakesTheBestGraspsWhenTheSceneAsks) {
  planner::SceneSpec scene = planner::LoadScene(kScenes + "cylinder.yaml");
  scene.planner.grasps = 40;  // the seated Spherical Grip is force closure at about 1 roll in 4
  scene.shake.enabled = true;
  scene.shake.top = 2;
  scene.shake.params.duration_s = 0.05;
  scene.shake.params.oscillation_s = 0;
  const PlannedScene plan = PlanScene(scene, PrepareSceneMeshes(scene));
  int shaken = 0, usable = 0;
  for (const planner::GraspResult& g : plan.result.grasps) {
    usable += g.usable();
    shaken += g.shake.has_value();
    if (g.shake) {
      EXPECT_TRUE(g.usable());
    }
  }
  ASSERT_GE(usable, 2) << "the case needs two usable grasps";
  EXPECT_EQ(shaken, 2);
}

TEST(WritePlanFiles, TakesAtMost1100BytesPerUsableHumanHandGraspAndReadsBackToTheSameBytes) {
  // the shipped human-hand scene, 300 samples: 75 usable, 6 contacts and 32 joints each; the
  // file (head and rejected examples included) measured 1,819 B per usable grasp in version 1
  // and 1,041 B in version 2 (scenes/cylinder.yaml, seed 1)
  planner::SceneSpec scene = planner::LoadScene(kScenes + "cylinder.yaml");
  scene.planner.grasps = 300;
  scene.output.png = false;
  scene.output.csv = false;
  const PlannedScene plan = PlanScene(scene, PrepareSceneMeshes(scene));
  const fs::path dir = fs::temp_directory_path() / ("graspsim_bytes_" + std::to_string(getpid()));
  const std::string path = WritePlanFiles(plan, dir.string()).front();
  const std::string text = sim::ReadWholeFile(path);
  fs::remove_all(dir);
  const int usable = plan.result.summary.usable;
  ASSERT_GE(usable, 50) << "the measure needs many usable grasps";
  const double per_usable = static_cast<double>(text.size()) / usable;
  std::cout << text.size() << " B for " << usable << " usable grasps: " << per_usable
            << " B per usable grasp\n";
  EXPECT_LE(per_usable, 1100);
  // what the file holds is what was planned, and writing it again gives the same bytes
  const std::vector<planner::GraspResult> back = planner::ParseGraspsJson(text, path);
  ASSERT_EQ(back.size(), plan.result.grasps.size());
  for (std::size_t i = 0; i < back.size(); ++i) {
    const planner::GraspResult& a = plan.result.grasps[i];
    EXPECT_EQ(back[i].p_WH, a.p_WH) << i;
    EXPECT_EQ(back[i].joints, a.joints) << i;
    ASSERT_EQ(back[i].contacts.size(), a.contacts.size()) << i;
    for (std::size_t k = 0; k < a.contacts.size(); ++k) {
      EXPECT_EQ(back[i].contacts[k].p_W, a.contacts[k].p_W) << i << " " << k;
      EXPECT_EQ(back[i].contacts[k].n_W, a.contacts[k].n_W) << i << " " << k;
    }
    EXPECT_EQ(back[i].epsilon, a.epsilon) << i;
  }
  EXPECT_EQ(planner::WithShakeOutcomes(text, path, {}), text);
}

TEST(OutputDir, IsTheGivenFolderElseTheScenesElseOutSlashName) {
  planner::SceneSpec scene;
  scene.name = "demo";
  EXPECT_EQ(OutputDir(scene, "x/y"), "x/y");
  EXPECT_EQ(OutputDir(scene), "out/demo");
  scene.output.dir = "/tmp/here";
  EXPECT_EQ(OutputDir(scene), "/tmp/here");
}

}  // namespace
}  // namespace graspsim::app
