// graspsim batch as a library call: a broken mesh among good ones is a failed row and the study
// goes on; a rerun skips finished jobs and redoes unfinished ones; the table does not depend on
// how many jobs run side by side.

#include "planner/app/batch.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>

#include "sim/atomic_file.h"
#include "sim/error.h"

namespace graspsim::app {
namespace {

namespace fs = std::filesystem;
const std::string kScenes = std::string(GRASPSIM_SOURCE_DIR) + "/scenes";

// a study of the cylinder template over two good copies of its mesh and one broken mesh
fs::path MakeStudy(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / name;
  fs::remove_all(dir);
  fs::create_directories(dir / "parts");
  fs::copy_file(kScenes + "/meshes/cylinder.stl", dir / "parts" / "a_cylinder.stl");
  fs::copy_file(kScenes + "/meshes/cylinder.stl", dir / "parts" / "c_cylinder.stl");
  std::ofstream(dir / "parts" / "b_broken.stl") << "solid broken\n  facet normal 0 0 1\n  garbage\n";
  std::ofstream(dir / "study.yaml") << "name: mixed\n"
                                    << "template: " << kScenes << "/cylinder.yaml\n"
                                    << "parts: {glob: \"parts/*.stl\", units: m}\n"
                                    << "planner: {grasps: 12, seed: 5}\nshake: 0\n";
  return dir;
}

TEST(RunBatch, RecordsABrokenMeshAsAFailedJobAndFinishesTheOthers) {
  const fs::path dir = MakeStudy("graspsim_batch_broken_test");
  const planner::StudySpec study = planner::LoadStudy((dir / "study.yaml").string());
  ASSERT_EQ(study.jobs.size(), 3u);
  BatchOptions options;
  options.threads = 2;
  const BatchReport report = RunBatch(study, (dir / "out").string(), options);
  EXPECT_EQ(report.ran, 3);
  ASSERT_EQ(report.rows.size(), 3u);
  EXPECT_EQ(report.rows[1].status, "failed");
  EXPECT_NE(report.rows[1].error.find("b_broken.stl"), std::string::npos) << report.rows[1].error;
  for (int i : {0, 2}) {
    EXPECT_EQ(report.rows[i].status, "done") << report.rows[i].error;
    EXPECT_EQ(report.rows[i].samples, 12);
    EXPECT_GT(report.rows[i].usable, 0);
    EXPECT_TRUE(fs::exists(dir / "out" / "jobs" / report.rows[i].id / "grasps.json"));
  }
  // the two copies of one mesh give the same numbers
  EXPECT_EQ(report.rows[0].best_epsilon, report.rows[2].best_epsilon);
  const std::string csv = sim::ReadWholeFile((dir / "out" / "results.csv").string());
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 4);
  EXPECT_NE(csv.find(",failed,"), std::string::npos);
  // no private job folder is left behind
  for (const auto& e : fs::directory_iterator(dir / "out" / "jobs"))
    EXPECT_NE(e.path().filename().string()[0], '.') << e.path();
}

TEST(RunBatch, RerunSkipsFinishedJobsAndRedoesAMissingOneWithTheSameTable) {
  const fs::path dir = MakeStudy("graspsim_batch_rerun_test");
  const planner::StudySpec study = planner::LoadStudy((dir / "study.yaml").string());
  const std::string out = (dir / "out").string();
  BatchOptions options;
  options.threads = 1;
  const BatchReport first = RunBatch(study, out, options);
  ASSERT_EQ(first.ran, 3);
  const std::string json = sim::ReadWholeFile(out + "/jobs/" + first.rows[0].id + "/grasps.json");

  const BatchReport again = RunBatch(study, out, options);
  EXPECT_EQ(again.ran, 0);
  EXPECT_EQ(again.skipped, 3);

  // a job without its folder (its task killed) is run again, the others are not
  fs::remove_all(out + "/jobs/" + first.rows[0].id);
  options.threads = 2;
  const BatchReport redo = RunBatch(study, out, options);
  EXPECT_EQ(redo.ran, 1);
  EXPECT_EQ(redo.skipped, 2);
  EXPECT_EQ(sim::ReadWholeFile(out + "/jobs/" + first.rows[0].id + "/grasps.json"), json);
  // the same table but for the jobs' times (the redone job's differs)
  std::vector<JobRow> redo_rows = redo.rows, first_rows = first.rows;
  for (JobRow& r : redo_rows) r.seconds = 0;
  for (JobRow& r : first_rows) r.seconds = 0;
  EXPECT_EQ(JobTableJson(redo_rows), JobTableJson(first_rows));
  for (std::size_t i = 0; i < first.rows.size(); ++i) {
    EXPECT_EQ(redo.rows[i].status, first.rows[i].status);
    EXPECT_EQ(redo.rows[i].best_epsilon, first.rows[i].best_epsilon);
    EXPECT_EQ(redo.rows[i].usable, first.rows[i].usable);
  }
}

TEST(RunBatch, SplitIntoTasksGivesTheSameTableAsOneRun) {
  const fs::path dir = MakeStudy("graspsim_batch_tasks_test");
  const planner::StudySpec study = planner::LoadStudy((dir / "study.yaml").string());
  const BatchReport whole = RunBatch(study, (dir / "whole").string(), {});
  const std::string split = (dir / "split").string();
  // the submission writes the job list; each task only runs its share
  fs::create_directories(split + "/jobs");
  fs::copy_file((dir / "whole" / "jobs.json"), split + "/jobs.json");
  for (int task = 0; task < 2; ++task) {
    BatchOptions options;
    options.task = task;
    options.tasks = 2;
    const BatchReport part = RunBatch(study, split, options);
    EXPECT_EQ(part.ran, task == 0 ? 2 : 1);
    EXPECT_FALSE(fs::exists(split + "/results.csv")) << "a task wrote the shared table";
  }
  const std::vector<JobRow> merged = CollectBatch(split);
  ASSERT_EQ(merged.size(), whole.rows.size());
  for (std::size_t i = 0; i < merged.size(); ++i) {
    EXPECT_EQ(merged[i].status, whole.rows[i].status);
    EXPECT_EQ(merged[i].best_epsilon, whole.rows[i].best_epsilon);
    EXPECT_EQ(merged[i].samples, whole.rows[i].samples);
  }
}

TEST(RunBatch, RefusesAFolderHoldingAnotherStudy) {
  const fs::path dir = MakeStudy("graspsim_batch_other_test");
  const planner::StudySpec study = planner::LoadStudy((dir / "study.yaml").string());
  fs::create_directories(dir / "out");
  std::ofstream(dir / "out" / "jobs.json") << R"({"study": "other", "jobs": [{"id": "x"}]})";
  EXPECT_THROW(RunBatch(study, (dir / "out").string(), {}), InputError);
}

}  // namespace
}  // namespace graspsim::app
