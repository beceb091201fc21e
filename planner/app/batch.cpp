// graspsim batch: a study's jobs side by side, each written whole into its own folder; the
// merged table; the Slurm job array.
#include "planner/app/batch.h"

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <iomanip>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "planner/app/app.h"
#include "planner/parallel.h"
#include "sim/atomic_file.h"
#include "sim/error.h"

namespace graspsim::app {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

json OptionalNumber(const std::optional<double>& v) { return v ? json(*v) : json(); }

json RowJson(const JobRow& r) {
  return {{"id", r.id},
          {"part", r.part},
          {"grip", r.grip},
          {"approach", r.approach},
          {"samples", r.samples},
          {"force_closure", r.force_closure},
          {"usable", r.usable},
          {"best_epsilon", OptionalNumber(r.best_epsilon)},
          {"best_volume", OptionalNumber(r.best_volume)},
          {"shaken", r.shaken},
          {"shake_passes", r.shake_passes},
          {"seconds", r.seconds},
          {"status", r.status},
          {"error", r.error}};
}

// a job.json written by RunJob; a file that cannot be read counts as not finished
std::optional<JobRow> ReadRow(const fs::path& path) {
  std::error_code ec;
  if (!fs::exists(path, ec)) return std::nullopt;
  try {
    const json j = json::parse(sim::ReadWholeFile(path.string()));
    JobRow r;
    r.id = j.at("id").get<std::string>();
    r.part = j.at("part").get<std::string>();
    r.grip = j.at("grip").get<std::string>();
    r.approach = j.at("approach").get<std::string>();
    r.samples = j.at("samples").get<int>();
    r.force_closure = j.at("force_closure").get<int>();
    r.usable = j.at("usable").get<int>();
    if (!j.at("best_epsilon").is_null()) r.best_epsilon = j["best_epsilon"].get<double>();
    if (!j.at("best_volume").is_null()) r.best_volume = j["best_volume"].get<double>();
    r.shaken = j.at("shaken").get<int>();
    r.shake_passes = j.at("shake_passes").get<int>();
    r.seconds = j.at("seconds").get<double>();
    r.status = j.at("status").get<std::string>();
    r.error = j.at("error").get<std::string>();
    return r;
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

JobRow PendingRow(const planner::StudyJob& job) {
  JobRow r;
  r.id = job.id;
  r.part = job.part;
  r.grip = job.grip;
  r.approach = job.approach;
  return r;
}

std::string HostName() {
  char name[256] = {};
  if (::gethostname(name, sizeof(name) - 1) != 0) return "host";
  return name;
}

// one job, planned into a private folder renamed into place when whole; an interrupted job
// leaves nothing behind
JobRow RunJob(const planner::StudyJob& job, const fs::path& jobs_dir,
              const std::atomic<bool>* cancel) {
  const auto start = std::chrono::steady_clock::now();
  JobRow row = PendingRow(job);
  const fs::path final_dir = jobs_dir / job.id;
  const fs::path tmp = jobs_dir / ("." + job.id + "." + HostName() + "." + std::to_string(::getpid()));
  std::error_code ec;
  fs::remove_all(tmp, ec);
  fs::create_directories(tmp, ec);
  if (ec) throw InputError(tmp.string() + ": cannot create the job folder (" + ec.message() + ")");
  try {
    const SceneMeshes meshes = PrepareSceneMeshes(job.scene);
    planner::SceneSpec scene = job.scene;
    scene.planner.cancel = cancel;
    const PlannedScene plan = PlanScene(scene, meshes);
    if (plan.result.summary.interrupted) {
      fs::remove_all(tmp, ec);
      return row;
    }
    WritePlanFiles(plan, tmp.string());
    const planner::PlanSummary& s = plan.result.summary;
    row.samples = s.samples;
    row.force_closure = s.force_closure;
    row.usable = s.usable;
    row.best_epsilon = s.best_epsilon;
    row.best_volume = s.best_volume;
    for (const planner::GraspResult& g : plan.result.grasps) {
      if (!g.shake) continue;
      ++row.shaken;
      row.shake_passes += g.shake->passed;
    }
    row.status = s.usable > 0 ? "done" : "failed";
    if (s.usable == 0) {
      std::string most;
      int n = 0;
      for (const auto& [reason, count] : s.rejections)
        if (count > n) most = reason, n = count;
      row.error = "no usable grasp in " + std::to_string(s.samples) + " samples" +
                  (most.empty() ? "" : " (most: " + most + ")");
    }
  } catch (const std::exception& e) {
    if (cancel && cancel->load()) {
      fs::remove_all(tmp, ec);
      return row;
    }
    row.status = "failed";
    row.error = e.what();
  }
  row.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  sim::WriteFileAtomically((tmp / "job.json").string(), RowJson(row).dump(2) + "\n");
  fs::remove_all(final_dir, ec);  // only a stale copy of the same job can be there
  fs::rename(tmp, final_dir, ec);
  if (ec) throw InputError(final_dir.string() + ": cannot move the finished job into place (" +
                           ec.message() + ")");
  return row;
}

json JobsJson(const planner::StudySpec& study) {
  json jobs = json::array();
  for (const planner::StudyJob& j : study.jobs)
    jobs.push_back({{"id", j.id}, {"part", j.part}, {"grip", j.grip}, {"approach", j.approach}});
  return {{"format", "graspsim batch 1"}, {"study", study.name}, {"jobs", jobs}};
}

// writes dir/jobs.json, or checks that the one there lists the same jobs
void ClaimFolder(const planner::StudySpec& study, const fs::path& dir, bool write) {
  const fs::path path = dir / "jobs.json";
  const json mine = JobsJson(study);
  std::error_code ec;
  if (fs::exists(path, ec)) {
    json there;
    try {
      there = json::parse(sim::ReadWholeFile(path.string()));
    } catch (const json::exception& e) {
      throw InputError(path.string() + ": not a batch folder's job list (" + e.what() + ")");
    }
    if (there.value("jobs", json()) != mine["jobs"])
      throw InputError(path.string() + ": the folder holds another study's jobs (was \"" +
                       there.value("study", std::string("?")) + "\", expected \"" + study.name +
                       "\" with the same jobs): choose another -o");
    return;
  }
  if (!write)
    throw InputError(path.string() + ": missing (expected the job list the submission writes)");
  fs::create_directories(dir / "jobs", ec);
  if (ec) throw InputError(dir.string() + ": cannot create the batch folder (" + ec.message() + ")");
  sim::WriteFileAtomically(path.string(), mine.dump(2) + "\n");
}

std::string ShellQuote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

// runs a command, returns its standard output; throws InputError with its output on failure
std::string Run(const std::string& command) {
  FILE* pipe = ::popen((command + " 2>&1").c_str(), "r");
  if (!pipe) throw InputError(command + ": cannot start");
  std::string out;
  char buffer[4096];
  while (std::size_t n = std::fread(buffer, 1, sizeof(buffer), pipe)) out.append(buffer, n);
  const int status = ::pclose(pipe);
  if (status != 0) throw InputError(command + ": failed (" + out + ")");
  return out;
}

// "12345" or "12345;cluster" -> "12345"
std::string JobId(const std::string& parsable) {
  std::string id;
  for (char c : parsable) {
    if (c == ';' || c == '\n') break;
    id += c;
  }
  return id;
}

}  // namespace

std::string JobTableCsv(const std::vector<JobRow>& rows) {
  const auto csv = [](const std::string& s) {
    if (s.find_first_of(",\"\n") == std::string::npos) return s;
    std::string out = "\"";
    for (char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
    return out + "\"";
  };
  const auto num = [](const std::optional<double>& v) {
    if (!v) return std::string();
    std::ostringstream s;
    s << std::setprecision(17) << *v;
    return s.str();
  };
  std::ostringstream out;
  out << "id,part,grip,approach,samples,force_closure,usable,best_epsilon,best_volume,shaken,"
         "shake_passes,seconds,status,error\n";
  for (const JobRow& r : rows) {
    out << csv(r.id) << "," << csv(r.part) << "," << csv(r.grip) << "," << csv(r.approach) << ","
        << r.samples << "," << r.force_closure << "," << r.usable << "," << num(r.best_epsilon)
        << "," << num(r.best_volume) << "," << r.shaken << "," << r.shake_passes << ","
        << std::fixed << std::setprecision(3) << r.seconds << std::defaultfloat << ","
        << r.status << "," << csv(r.error) << "\n";
  }
  return out.str();
}

std::string JobTableJson(const std::vector<JobRow>& rows) {
  json list = json::array();
  for (const JobRow& r : rows) list.push_back(RowJson(r));
  return list.dump(2) + "\n";
}

std::vector<JobRow> CollectBatch(const std::string& dir) {
  const fs::path path = fs::path(dir) / "jobs.json";
  json jobs;
  try {
    jobs = json::parse(sim::ReadWholeFile(path.string())).at("jobs");
  } catch (const json::exception& e) {
    throw InputError(path.string() + ": not a batch folder's job list (" + e.what() + ")");
  }
  std::vector<JobRow> rows;
  for (const json& j : jobs) {
    JobRow pending;
    pending.id = j.value("id", "");
    pending.part = j.value("part", "");
    pending.grip = j.value("grip", "");
    pending.approach = j.value("approach", "");
    const std::optional<JobRow> done = ReadRow(fs::path(dir) / "jobs" / pending.id / "job.json");
    rows.push_back(done ? *done : pending);
  }
  sim::WriteFileAtomically((fs::path(dir) / "results.csv").string(), JobTableCsv(rows));
  sim::WriteFileAtomically((fs::path(dir) / "results.json").string(), JobTableJson(rows));
  return rows;
}

BatchReport RunBatch(const planner::StudySpec& study, const std::string& dir,
                     const BatchOptions& options) {
  if (options.tasks < 1 || options.task >= options.tasks)
    throw InputError("batch: --task must be in [0, " + std::to_string(options.tasks - 1) +
                     "] (was " + std::to_string(options.task) + ")");
  const fs::path root(dir);
  ClaimFolder(study, root, options.task < 0);
  BatchReport report;
  std::vector<int> todo;
  for (int i = 0; i < static_cast<int>(study.jobs.size()); ++i) {
    if (options.task >= 0 && i % options.tasks != options.task) continue;
    if (ReadRow(root / "jobs" / study.jobs[i].id / "job.json")) {
      ++report.skipped;
      continue;
    }
    todo.push_back(i);
  }

  planner::MapSettings map;
  map.max_count = static_cast<int>(todo.size());
  map.threads = ThreadCount(options.threads);
  map.cancel = options.cancel;
  map.progress_period_s = 0.2;
  int shown = -1;
  if (options.progress) {
    map.progress = [&](int done, double) {
      if (done == shown) return;
      shown = done;
      options.progress(done, static_cast<int>(todo.size()));
    };
  }
  const std::function<int()> make = [] { return 0; };
  const std::function<std::optional<JobRow>(int&, int)> run =
      [&](int&, int k) -> std::optional<JobRow> {
    return RunJob(study.jobs[todo[k]], root / "jobs", options.cancel);
  };
  const planner::FilteredMap<JobRow> ran = planner::DeterministicFilterMap(map, make, run);
  report.ran = ran.end;
  report.interrupted = ran.cancelled || (options.cancel && options.cancel->load());

  // the table over every job of the study (this task's share when one task of many)
  for (const planner::StudyJob& job : study.jobs) {
    const std::optional<JobRow> row = ReadRow(root / "jobs" / job.id / "job.json");
    report.rows.push_back(row ? *row : PendingRow(job));
  }
  if (options.task < 0) {
    sim::WriteFileAtomically((root / "results.csv").string(), JobTableCsv(report.rows));
    sim::WriteFileAtomically((root / "results.json").string(), JobTableJson(report.rows));
  }
  return report;
}

SlurmSubmission SubmitSlurm(const std::string& study_path, const planner::StudySpec& study,
                            const std::string& dir, const SlurmOptions& o) {
  if (o.tasks < 1) throw InputError("batch: --tasks must be >= 1 (was " + std::to_string(o.tasks) + ")");
  std::error_code ec;
  const fs::path root = fs::absolute(dir, ec);
  ClaimFolder(study, root, true);
  const int tasks = std::min<int>(o.tasks, std::max<std::size_t>(1, study.jobs.size()));
  // only tasks with an unfinished job are submitted (a resubmission after a killed task)
  std::set<int> wanted;
  int finished = 0;
  for (int i = 0; i < static_cast<int>(study.jobs.size()); ++i) {
    if (!ReadRow(root / "jobs" / study.jobs[i].id / "job.json")) wanted.insert(i % tasks);
    else ++finished;
  }
  if (wanted.empty()) throw InputError(root.string() + ": every job is finished (nothing to submit)");
  if (finished > 0 && !o.resume)
    throw InputError(root.string() + ": " + std::to_string(finished) +
                     " jobs are already finished here (was submitted before, expected --resume "
                     "to resubmit only the unfinished ones)");
  fs::create_directories(root / "slurm", ec);

  SlurmSubmission sub;
  std::string array;
  for (int t : wanted) {
    sub.task_ids.push_back(t);
    array += (array.empty() ? "" : ",") + std::to_string(t);
  }
  const std::string study_abs = fs::absolute(study_path, ec).string();
  std::ostringstream script;
  script << "#!/bin/bash\n"
         << "#SBATCH --job-name=graspsim-" << study.name << "\n"
         << "#SBATCH --array=" << array << "\n"
         << "#SBATCH --cpus-per-task=" << o.cpus_per_task << "\n"
         << "#SBATCH --output=" << (root / "slurm" / "task-%a.out").string() << "\n";
  if (!o.partition.empty()) script << "#SBATCH --partition=" << o.partition << "\n";
  if (!o.time_limit.empty()) script << "#SBATCH --time=" << o.time_limit << "\n";
  if (!o.mem_per_task.empty()) script << "#SBATCH --mem=" << o.mem_per_task << "\n";
  script << "# each task runs every " << tasks << "th job of the study, starting at its index\n"
         << "exec " << ShellQuote(o.binary) << " batch " << ShellQuote(study_abs) << " -o "
         << ShellQuote(root.string()) << " --task \"$SLURM_ARRAY_TASK_ID\" --tasks " << tasks
         << " --threads " << o.cpus_per_task << "\n";
  sub.script = (root / "slurm" / "batch.sbatch").string();
  sim::WriteFileAtomically(sub.script, script.str());
  std::ostringstream collect;
  collect << "#!/bin/bash\n"
          << "#SBATCH --job-name=graspsim-" << study.name << "-collect\n"
          << "#SBATCH --output=" << (root / "slurm" / "collect.out").string() << "\n";
  if (!o.partition.empty()) collect << "#SBATCH --partition=" << o.partition << "\n";
  collect << "exec " << ShellQuote(o.binary) << " batch --collect " << ShellQuote(root.string())
          << "\n";
  const std::string collect_script = (root / "slurm" / "collect.sbatch").string();
  sim::WriteFileAtomically(collect_script, collect.str());

  sub.array_job = JobId(Run(o.sbatch + " --parsable " + ShellQuote(sub.script)));
  sub.collect_job = JobId(Run(o.sbatch + " --parsable --dependency=afterany:" + sub.array_job +
                              " " + ShellQuote(collect_script)));
  return sub;
}

}  // namespace graspsim::app
