// The size of grasps.json on a whole plan of a shipped scene (300 samples: 51 s under ASan,
// so in the slow suite; the reader and writer's round trips are in app_test and results_test).
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <iostream>
#include <string>

#include "planner/app/app.h"
#include "planner/results.h"
#include "sim/atomic_file.h"

namespace graspsim::app {
namespace {

TEST(WritePlanFiles, TakesAtMost1100BytesPerUsableHumanHandGraspAndReadsBackToTheSameBytes) {
  // the shipped human-hand scene, 300 samples: 75 usable, 6 contacts and 32 joints each; the
  // file (head and rejected examples included) measured 1,819 B per usable grasp in version 1
  // and 1,041 B in version 2 (scenes/cylinder.yaml, seed 1)
  planner::SceneSpec scene = planner::LoadScene(std::string(GRASPSIM_SOURCE_DIR) + "/scenes/cylinder.yaml");
  scene.planner.grasps = 300;
  scene.output.png = false;
  scene.output.csv = false;
  const PlannedScene plan = PlanScene(scene, PrepareSceneMeshes(scene));
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / ("graspsim_bytes_" + std::to_string(getpid()));
  const std::string path = WritePlanFiles(plan, dir.string()).front();
  const std::string text = sim::ReadWholeFile(path);
  std::filesystem::remove_all(dir);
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

}  // namespace
}  // namespace graspsim::app
