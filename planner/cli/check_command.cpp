// graspsim check SCENE|MESH: loads, repairs and orients every mesh (the part and obstacles of a
// scene, or one mesh file) and reports what was found and done, as text or one JSON object.
// Exit 0 when every mesh is usable, 1 when one is not, 2 when a file cannot be read.

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cctype>
#include <filesystem>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "hand/hand_model.h"
#include "planner/app/app.h"
#include "planner/cli/commands.h"
#include "planner/scene/scene.h"
#include "sim/error.h"
#include "sim/mesh_io.h"

namespace graspsim::cli {
namespace {

using nlohmann::json;

bool IsSceneFile(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char ch) { return static_cast<char>(std::tolower(ch)); });
  return ext == ".yaml" || ext == ".yml";
}

struct CheckOptions {
  std::string input;
  bool json = false;
  std::string units;
  bool strict = false;
};

// Prints a read error (JSON on stdout when asked, the message on stderr) and exits with 2.
[[noreturn]] void FailBadInput(const CheckOptions& o, const std::string& kind,
                               const std::string& message) {
  if (o.json) {
    std::cout
        << json{{"file", o.input}, {"kind", kind}, {"usable", false}, {"error", message}}.dump(2)
        << "\n";
  }
  std::cerr << "graspsim: error: " << message << "\n";
  throw Exit{kExitBadInput};
}

void RunCheck(const CheckOptions& o) {
  std::vector<app::MeshCheck> checks;
  double hand_length = hand::HandSize{}.length_m;  // a mesh alone: the built-in hand's
  std::string unit_setting = "--units";
  json head;
  std::string title;
  if (IsSceneFile(o.input)) {
    if (!o.units.empty()) {
      FailBadInput(o, "scene",
                   "--units applies to mesh files; a scene file sets its own (units: and "
                   "mesh_units: keys)");
    }
    planner::SceneSpec scene;
    try {
      scene = planner::LoadScene(o.input);
    } catch (const InputError& e) {
      FailBadInput(o, "scene", e.what());
    }
    head = {{"file", o.input},
            {"kind", "scene"},
            {"name", scene.name},
            {"units", planner::UnitName(scene.units)}};
    title = "scene '" + scene.name + "': " + o.input + " (units " + planner::UnitName(scene.units) +
            ", " + std::to_string(scene.obstacles.size()) +
            (scene.obstacles.size() == 1 ? " obstacle)" : " obstacles)");
    checks = app::CheckSceneMeshes(scene);
    hand_length = app::SceneHand(scene).size().length_m;
    unit_setting = "mesh_units";
  } else {
    double scale = 1;
    const std::string unit = o.units.empty() ? "m" : o.units;
    try {
      scale = sim::UnitScale(unit);
    } catch (const InputError& e) {
      FailBadInput(o, "mesh", std::string("--units: ") + e.what());
    }
    checks.push_back(app::CheckMeshFile("mesh", "", o.input, scale));
  }
  const auto read = [](const app::MeshCheck& c) { return c.prepared.has_value(); };
  const bool read_all = std::all_of(checks.begin(), checks.end(), read);
  const bool usable = std::all_of(checks.begin(), checks.end(),
                                  [](const app::MeshCheck& c) { return c.usable(); });
  // the part's size against the hand: a warning, or with --strict an error
  std::vector<std::string> scale_warnings(checks.size());
  for (std::size_t i = 0; i < checks.size(); ++i) {
    scale_warnings[i] = app::MeshScaleWarning(checks[i], hand_length, unit_setting).value_or("");
  }
  const bool implausible = std::any_of(scale_warnings.begin(), scale_warnings.end(),
                                       [](const std::string& w) { return !w.empty(); });
  // each message once: in the JSON report, or on stderr beside the text report
  if (o.json) {
    json j;
    if (head.is_null()) {
      j = json::parse(app::MeshCheckJson(checks.front()));
      j["kind"] = "mesh";
      if (!scale_warnings.front().empty()) j["scale_warning"] = scale_warnings.front();
    } else {
      j = head;
      j["usable"] = usable;
      j["meshes"] = json::array();
      for (std::size_t i = 0; i < checks.size(); ++i) {
        json m = json::parse(app::MeshCheckJson(checks[i]));
        if (!scale_warnings[i].empty()) m["scale_warning"] = scale_warnings[i];
        j["meshes"].push_back(m);
      }
    }
    std::cout << j.dump(2) << "\n";
  } else {
    if (!title.empty()) std::cout << title << "\n";
    for (const app::MeshCheck& c : checks) std::cout << app::MeshCheckText(c);
    for (const app::MeshCheck& c : checks) {
      if (!c.prepared) {
        std::cerr << "graspsim: error: " << c.error << "\n";
      } else if (!c.usable()) {
        std::cerr << "graspsim: error: " << c.path
                  << ": not usable: no triangle with area is left after repair\n";
      }
    }
  }
  for (std::size_t i = 0; i < checks.size(); ++i) {
    if (scale_warnings[i].empty()) continue;
    std::cerr << "graspsim: " << (o.strict ? "error: " : "warning: ") << checks[i].path << ": "
              << scale_warnings[i] << (o.strict ? " (--strict)" : "") << "\n";
  }
  if (!read_all || (o.strict && implausible)) throw Exit{kExitBadInput};
  if (!usable) throw Exit{kExitUnusable};
}

}  // namespace

void AddCheckCommand(CLI::App& app) {
  auto options = std::make_shared<CheckOptions>();
  CLI::App* cmd = app.add_subcommand(
      "check",
      "Load, repair and orient the meshes of a scene file (.yaml/.yml) or one mesh file (any "
      "format assimp reads) and report what was found and fixed. Exit 0 when usable, 1 when a "
      "mesh is not usable, 2 when a file cannot be read.");
  cmd->add_option("input", options->input, "scene file (.yaml, .yml) or mesh file")->required();
  cmd->add_flag("--json", options->json, "print the report as one JSON object on stdout");
  cmd->add_option("--units", options->units,
                  "length unit of a mesh file's coordinates: m, cm, mm or inch (default m; "
                  "scene files say their own)");
  cmd->add_flag("--strict", options->strict,
                "a part under 1/20 or over 20 times the hand's length is an error (exit 2), not "
                "a warning");
  // every core, within one program-wide TBB limit as the other commands have: without one,
  // Embree's device (mesh orientation) sets its own and TBB warned "The number of workers is
  // currently limited to 1" on stderr
  cmd->callback([options] { app::WithThreads(0, [&] { RunCheck(*options); }); });
}

}  // namespace graspsim::cli
