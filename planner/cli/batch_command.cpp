// graspsim batch STUDY -o DIR: a study's jobs side by side (app::RunBatch), or as a Slurm job
// array (app::SubmitSlurm), or the merged table of a batch folder (app::CollectBatch).

#include <unistd.h>

#include <CLI/CLI.hpp>
#include <climits>
#include <filesystem>
#include <iostream>

#include "planner/app/app.h"
#include "planner/app/batch.h"
#include "planner/cli/commands.h"
#include "sim/error.h"

namespace graspsim::cli {
namespace {

struct BatchOptions {
  std::string study;
  std::string out;
  std::string collect;
  int threads = 0;
  int task = -1;
  int tasks = 1;
  bool quiet = false;
  bool slurm = false;
  bool resume = false;
  app::SlurmOptions slurm_options;
};

void PrintTable(const std::vector<app::JobRow>& rows) {
  int done = 0, failed = 0, pending = 0;
  for (const app::JobRow& r : rows) {
    done += r.status == "done";
    failed += r.status == "failed";
    pending += r.status == "pending";
  }
  std::cout << "jobs:           " << rows.size() << " (" << done << " done, " << failed
            << " failed, " << pending << " pending)\n";
  for (const app::JobRow& r : rows)
    if (r.status == "failed") std::cout << "  failed " << r.id << ": " << r.error << "\n";
}

// the path of this program, for the array tasks to run the same binary
std::string SelfPath() {
  char buffer[PATH_MAX] = {};
  const ssize_t n = ::readlink("/proc/self/exe", buffer, sizeof(buffer) - 1);
  return n > 0 ? std::string(buffer, static_cast<std::size_t>(n)) : "graspsim";
}

void RunBatchCommand(BatchOptions o) {
  if (!o.collect.empty()) {
    const std::vector<app::JobRow> rows = app::CollectBatch(o.collect);
    PrintTable(rows);
    std::cout << "wrote:          " << (std::filesystem::path(o.collect) / "results.csv").string()
              << ", results.json\n";
    return;
  }
  if (o.study.empty()) throw InputError("batch: give a study file (or --collect DIR)");
  if (o.out.empty()) throw InputError("batch: give the output folder with -o DIR");
  const planner::StudySpec study = planner::LoadStudy(o.study);
  if (o.slurm) {
    if (o.slurm_options.binary.empty()) o.slurm_options.binary = SelfPath();
    o.slurm_options.resume = o.resume;
    const app::SlurmSubmission sub = app::SubmitSlurm(o.study, study, o.out, o.slurm_options);
    std::cout << "submitted:      array job " << sub.array_job << " (" << sub.task_ids.size()
              << " tasks), merge job " << sub.collect_job << "\n"
              << "logs:           " << (std::filesystem::path(o.out) / "slurm").string()
              << "/task-N.out\n";
    return;
  }
  app::BatchOptions options;
  options.threads = o.threads;
  options.task = o.task;
  options.tasks = o.tasks;
  options.cancel = &CatchInterrupts();
  const bool bar = !o.quiet;
  const int total = static_cast<int>(study.jobs.size());
  if (bar) {
    options.progress = [&](int done, int todo) {
      std::cerr << "batch " << study.name << ": " << done << " of " << todo << " jobs run"
                << (todo < total ? " (" + std::to_string(total - todo) + " finished or not ours)" : "")
                << (::isatty(2) ? "\r" : "\n") << std::flush;
    };
  }
  const app::BatchReport report = app::RunBatch(study, o.out, options);
  if (bar && ::isatty(2)) std::cerr << "\n";
  std::cout << "study:          " << o.study << " (" << study.jobs.size() << " jobs; ran "
            << report.ran << ", skipped " << report.skipped << " finished)\n";
  PrintTable(report.rows);
  if (o.task < 0)
    std::cout << "wrote:          " << (std::filesystem::path(o.out) / "results.csv").string()
              << ", results.json\n";
  if (report.interrupted) {
    std::cout << "interrupted:    rerun the same command to finish the remaining jobs\n";
    throw Exit{kExitInterrupted};
  }
}

}  // namespace

void AddBatchCommand(CLI::App& app) {
  auto o = std::make_shared<BatchOptions>();
  CLI::App* cmd = app.add_subcommand(
      "batch", "Run a study (scenes, or a template x parts x grips x approaches): one folder per "
               "job, resumable, a merged results.csv/json; --slurm submits a job array");
  cmd->add_option("study", o->study, "study file (YAML)");
  cmd->add_option("-o,--out", o->out, "batch folder (jobs/, results.csv, results.json)");
  cmd->add_option("--collect", o->collect, "merge the finished jobs of this batch folder and exit");
  cmd->add_option("--threads", o->threads, "jobs side by side (default: all cores)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--task", o->task, "run only the jobs i with i % tasks == task (a Slurm array task)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--tasks", o->tasks, "number of tasks the study is split into")
      ->check(CLI::PositiveNumber);
  cmd->add_flag("-q,--quiet", o->quiet, "no progress line");
  cmd->add_flag("--slurm", o->slurm, "submit as a Slurm job array plus a dependent merge job");
  cmd->add_flag("--resume", o->resume,
                "with --slurm: resubmit only the tasks with unfinished jobs (a local rerun "
                "always skips finished jobs)");
  cmd->add_option("--array-tasks", o->slurm_options.tasks, "array tasks for --slurm")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--partition", o->slurm_options.partition, "Slurm partition");
  cmd->add_option("--time-limit", o->slurm_options.time_limit, "Slurm time limit per task (e.g. 02:00:00)");
  cmd->add_option("--cpus", o->slurm_options.cpus_per_task, "CPUs per array task")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--mem", o->slurm_options.mem_per_task, "memory per array task (e.g. 4G)");
  cmd->add_option("--sbatch", o->slurm_options.sbatch, "the sbatch program (default: sbatch)");
  cmd->callback([o] { RunBatchCommand(*o); });
}

}  // namespace graspsim::cli
