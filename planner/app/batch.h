#pragma once
// graspsim batch: a study's jobs (planner/scene/study.h) run side by side, each in its own
// folder, resumable; a merged table over the jobs; the same jobs as a Slurm job array.
//
//   DIR/jobs.json            the study's job ids in order (written once; --collect reads it)
//   DIR/jobs/<id>/           a finished job: grasps.json, grasps.csv, job.json (its table row);
//                            written in DIR/jobs/.<id>.<pid> and renamed, so a folder is whole
//   DIR/results.csv, .json   one row per job, in study order
//   DIR/slurm/               the sbatch scripts and one log per array task (--slurm)
//
// A job whose folder exists is finished (done or failed) and skipped by a rerun; an interrupted
// or killed job leaves no folder and is run again.

#include <atomic>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "planner/scene/study.h"

namespace graspsim::app {

/// One job's row of the merged table.
struct JobRow {
  std::string id, part, grip, approach;
  int samples = 0;
  int force_closure = 0;
  int usable = 0;
  std::optional<double> best_epsilon;
  std::optional<double> best_volume;
  int shaken = 0;
  int shake_passes = 0;
  double seconds = 0;
  /// "done" (a usable grasp), "failed" (error says why: a bad mesh, no usable grasp, ...) or
  /// "pending" (not run yet, interrupted or its task was killed)
  std::string status = "pending";
  std::string error;
};

struct BatchOptions {
  int threads = 0;  ///< jobs run side by side (0 = all cores); each job plans on one thread
  /// run only the jobs i with i % tasks == task (a Slurm array task); task < 0 runs them all
  int task = -1;
  int tasks = 1;
  const std::atomic<bool>* cancel = nullptr;  ///< set: no further job starts, running ones stop
  /// (jobs finished, jobs to run this time) after each job, from the calling thread
  std::function<void(int, int)> progress;
};

struct BatchReport {
  std::vector<JobRow> rows;  ///< every job of the study, in order
  int ran = 0;               ///< jobs run this time
  int skipped = 0;           ///< already finished before
  bool interrupted = false;
};

/// Runs the study's unfinished jobs (of this task) into dir and writes the merged table of
/// every job. Job failures are rows; throws InputError only when dir cannot be written or holds
/// another study.
BatchReport RunBatch(const planner::StudySpec& study, const std::string& dir,
                     const BatchOptions& options);

/// The merged table from dir alone (jobs.json and each job.json), also written as
/// results.csv and results.json. Throws InputError when dir holds no study.
std::vector<JobRow> CollectBatch(const std::string& dir);

/// The table as CSV (header + one row per job) and as JSON (an array of objects).
std::string JobTableCsv(const std::vector<JobRow>& rows);
std::string JobTableJson(const std::vector<JobRow>& rows);

/// Slurm settings for `batch --slurm`.
struct SlurmOptions {
  int tasks = 3;               ///< array tasks (each runs every tasks-th job)
  std::string partition;       ///< empty: the cluster's default
  std::string time_limit;      ///< sbatch --time, e.g. "02:00:00"; empty: the partition's
  int cpus_per_task = 1;
  std::string mem_per_task;    ///< sbatch --mem, e.g. "4G"; empty: the default
  std::string binary;          ///< the graspsim program the tasks run (absolute path)
  std::string sbatch = "sbatch";
  /// a folder with finished jobs is resubmitted only when set (the unfinished tasks' jobs)
  bool resume = false;
};

/// What was submitted.
struct SlurmSubmission {
  std::string array_job;           ///< the array's job id
  std::string collect_job;         ///< the dependent merge job's id
  std::vector<int> task_ids;       ///< array indices submitted (only those with unfinished jobs)
  std::string script;              ///< DIR/slurm/batch.sbatch
};

/// Writes dir/jobs.json and the sbatch scripts, then submits an array of the tasks that still
/// have unfinished jobs and a merge job depending on it (afterany). Throws InputError when
/// sbatch fails (its message), no job is left to run, or some jobs are finished and
/// options.resume is not set (nothing is submitted then).
SlurmSubmission SubmitSlurm(const std::string& study_path, const planner::StudySpec& study,
                            const std::string& dir, const SlurmOptions& options);

}  // namespace graspsim::app
