// graspsim quality CONTACTS.json: re-scores one grasp (contacts + quality parameters, read by
// planner::ParseQualityInput) from a file or standard input and prints its epsilon, volume and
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
  cmd->add_option("contacts", *path,
                  "JSON file {\"contacts\": [{\"position\": [x,y,z], \"normal\": [nx,ny,nz]}, "
                  "...], \"mu\", \"edges\", \"torque_origin\", \"torque_scale\"}, or -")
      ->required();
  cmd->add_flag("--reference", *reference,
                "use the straightforward full-hull evaluation (for checking; slower)");
  cmd->callback([path, reference] {
    const std::string file = *path == "-" ? "<stdin>" : *path;
    planner::QualityInput input = planner::ParseQualityInput(sim::ReadWholeFile(*path), file);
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
