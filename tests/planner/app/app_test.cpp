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
#include <thread>

#include "planner/render/shake_strip.h"
#include "planner/results.h"
#include "planner/shake/shake.h"
#include "sim/atomic_file.h"
#include "sim/error.h"
#include "sim/image.h"
#include "tests/planner/render/strip_pictures.h"
#include "tests/planner/shake/pad_hand.h"
#include "tests/planner/shake/same_outcome.h"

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

TEST(ShakeStrip, AGraspWithOpenedFingersGetsThreeDistinctPicturesOfItsFall) {
  // the two-pad hand's grasp of a 40 mm box with both pads opened 12 mm off its faces
  planner::GraspResult g = planner::PadGrasp();
  g.joints << -0.3, 0.3;
  planner::ShakePart part;
  part.mesh = planner::Box(0.02);
  part.mass = 0.2;
  planner::ShakeParams params;
  params.mode = planner::ShakeMode::kExactMesh;
  params.timestep_s = 1.0 / 240;
  params.duration_s = 0.3;
  params.oscillation_s = 0;
  params.record_strip = true;
  g.shake = planner::ShakeTestReport(planner::PadHand(), g, part, params).outcome;
  ASSERT_FALSE(g.shake->passed);
  const fs::path dir = fs::temp_directory_path() / ("graspsim_strip_" + std::to_string(getpid()));
  fs::create_directories(dir);
  std::vector<planner::GraspResult> grasps = {g};
  planner::PlanRequest request;
  request.part_mesh_P = part.mesh;
  planner::ShakeStripSettings settings;
  settings.width = 160;
  settings.height = 120;
  settings.supersample = 1;
  const std::vector<std::string> written = planner::WriteShakeStrips(
      dir.string(), request, planner::PadHand(), grasps, {0}, -Eigen::Vector3d::UnitZ(), settings);
  ASSERT_EQ(written.size(), 1u);
  const sim::Image strip = sim::ReadPng(written[0]);
  fs::remove_all(dir);
  EXPECT_EQ(grasps[0].shake->strip, "shake_01_id7.png");
  EXPECT_EQ(strip.width(), 3 * (160 + 8) + 8);
  EXPECT_EQ(strip.height(), 8 + 120 + 24 + 8);
  // start, fall, after the fall (the box on the far pad): the same hand and camera, the box
  // moved 11 and 12 mm in the last two
  const sim::Image start = planner::Picture(strip, 0, 160, 120);
  EXPECT_GT(planner::DifferingPixels(start, planner::Picture(strip, 1, 160, 120)), 50);
  EXPECT_GT(planner::DifferingPixels(start, planner::Picture(strip, 2, 160, 120)), 50);
  const std::vector<planner::ShakeMoment>& m = grasps[0].shake->strip_frames;
  EXPECT_LT(m[0].t_s, m[1].t_s);
  EXPECT_LT(m[1].t_s, m[2].t_s);
}

TEST(ShakeGrasps, RecordsTheStripsMomentsWithoutChangingAnyOutcomeBitForBit) {
  // the shipped cylinder's two best grasps (hull mode, short trials): the CLI's shake, which
  // records the strip, against the one-grasp report, which does not
  planner::SceneSpec scene = planner::LoadScene(kScenes + "cylinder.yaml");
  scene.planner.grasps = 40;
  scene.shake.params.duration_s = 0.1;
  scene.shake.params.oscillation_s = 0.2;
  const SceneMeshes meshes = PrepareSceneMeshes(scene);
  PlannedScene plan = PlanScene(scene, meshes);
  const std::vector<int> shaken =
      ShakeGrasps(scene, meshes, plan.hand, plan.request.X_WP, plan.result.grasps, 2, 1);
  ASSERT_EQ(shaken.size(), 2u);
  for (int i : shaken) {
    const planner::ShakeOutcome& recorded = *plan.result.grasps[i].shake;
    EXPECT_EQ(recorded.strip_frames.size(), 3u);
    planner::GraspResult g = plan.result.grasps[i];
    g.shake.reset();
    const planner::ShakeReport quiet =
        ShakeGraspReport(scene, meshes, plan.hand, plan.request.X_WP, g, 0);
    EXPECT_TRUE(quiet.outcome.strip_frames.empty());
    planner::ExpectBitwiseSameOutcome(recorded, quiet.outcome);
  }
}

TEST(WritePlanFiles, WritesAShakeStripOfEveryShakenGraspAndNamesItInGraspsJson) {
  planner::SceneSpec scene = planner::LoadScene(kScenes + "cylinder.yaml");
  scene.planner.grasps = 40;
  scene.shake.enabled = true;
  scene.shake.top = 2;
  scene.shake.params.duration_s = 0.05;
  scene.shake.params.oscillation_s = 0;
  scene.output.top = 2;
  scene.output.csv = false;
  scene.render.width = 160;
  scene.render.height = 120;
  scene.render.supersample = 1;
  scene.render.hand_skin = false;  // the link shapes: the skin is 70 s of this test under ASan
  const PlannedScene plan = PlanScene(scene, PrepareSceneMeshes(scene));
  const fs::path dir = fs::temp_directory_path() / ("graspsim_strips_" + std::to_string(getpid()));
  fs::remove_all(dir);
  const std::vector<std::string> written = WritePlanFiles(plan, dir.string());
  const std::vector<planner::GraspResult> back =
      planner::ParseGraspsJson(sim::ReadWholeFile(written.front()), written.front());
  int strips = 0;
  for (std::size_t i = 0; i < back.size(); ++i) {
    if (!back[i].shake) continue;
    const std::string name = planner::ShakeStripName(static_cast<int>(i) + 1, back[i].id);
    EXPECT_EQ(back[i].shake->strip, name) << i;
    ASSERT_EQ(back[i].shake->strip_frames.size(), 3u) << i;
    EXPECT_EQ(back[i].shake->strip_frames[0].label, "start");
    // half the scene's render size per picture
    EXPECT_EQ(sim::ReadPng((dir / name).string()).width(), 3 * (80 + 8) + 8) << i;
    EXPECT_THAT(written, ::testing::Contains((dir / name).string()));
    ++strips;
  }
  EXPECT_TRUE(fs::exists(dir / "contact_sheet.png"));
  fs::remove_all(dir);
  EXPECT_EQ(strips, 2);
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
