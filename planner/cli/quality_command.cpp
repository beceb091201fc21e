// graspsim quality CONTACTS.json: re-scores one grasp (contacts + quality parameters, read by
// planner::ParseQualityInput, or with --grasp K the K-th grasp of a grasps.json, read by
// planner::ParseGraspsJson) from a file or standard input and prints its epsilon, volume and
// force closure as JSON.

#include <CLI/CLI.hpp>
#include <cmath>
#include <fstream>
#include <iostream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "planner/cli/commands.h"
#include "planner/quality/quality.h"
#include "planner/results.h"
#include "sim/atomic_file.h"
#include "sim/error.h"

namespace graspsim::cli {

void AddQualityCommand(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "quality",
      "Score one grasp from a contacts file (or - for standard input): prints epsilon, volume, "
      "force_closure and reason as JSON");
  auto path = std::make_shared<std::string>();
  auto reference = std::make_shared<bool>(false);
  auto grasp = std::make_shared<int>(0);
  cmd->add_option("contacts", *path,
                  "JSON file {\"contacts\": [{\"position\": [x,y,z], \"normal\": [nx,ny,nz]}, "
                  "...], \"mu\", \"edges\", \"torque_origin\", \"torque_scale\"}, or -")
      ->required();
  cmd->add_flag("--reference", *reference,
                "use the straightforward full-hull evaluation (for checking; slower)");
  cmd->add_option("--grasp", *grasp,
                  "the file is a grasps.json (either version): score its K-th grasp (1 = best)")
      ->check(CLI::PositiveNumber);
  cmd->callback([path, reference, grasp] {
    const std::string file = *path == "-" ? "<stdin>" : *path;
    const std::string text = sim::ReadWholeFile(*path);
    planner::QualityInput input;
    if (*grasp > 0) {
      std::vector<planner::GraspResult> grasps = planner::ParseGraspsJson(text, file);
      if (*grasp > static_cast<int>(grasps.size()))
        throw InputError(file + ": --grasp " + std::to_string(*grasp) + ": expected 1 to " +
                         std::to_string(grasps.size()) + " (the grasps in the file)");
      input = {std::move(grasps[*grasp - 1].contacts), grasps[*grasp - 1].quality};
      planner::ValidateQualityParams(input.params);
    } else {
      input = planner::ParseQualityInput(text, file);
    }
    input.params.need_volume = true;
    input.params.exact_nonclosure_epsilon = true;
    const planner::GraspQuality q =
        *reference ? planner::EvaluateGraspReference(input.contacts, input.params)
                   : planner::EvaluateGrasp(input.contacts, input.params);
    nlohmann::ordered_json out;
    out["epsilon"] = q.epsilon;
    out["volume"] = q.volume;
    out["force_closure"] = q.force_closure;
    out["reason"] = q.reason;
    std::cout << out.dump() << "\n";
  });
}

}  // namespace graspsim::cli
