// graspsim quality CONTACTS.json: re-scores one grasp (contacts + quality parameters) from a file
// or standard input and prints its epsilon, volume and force closure as JSON.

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
#include "sim/error.h"

namespace graspsim::cli {
namespace {

using nlohmann::json;

std::string Shown(const json& value) {
  std::string text = value.dump();
  return text.size() > 40 ? text.substr(0, 37) + "..." : text;
}

// value[key] of an object; throws naming `where` when missing.
const json& Member(const json& object, const std::string& key, const std::string& file,
                   const std::string& where) {
  auto it = object.find(key);
  if (it == object.end()) {
    throw InputError(file, 0, where + ": missing key \"" + key + "\"");
  }
  return *it;
}

double Number(const json& value, const std::string& file, const std::string& where) {
  if (!value.is_number()) {
    throw InputError(file, 0, where + ": expected a number (was " + Shown(value) + ")");
  }
  const double x = value.get<double>();
  if (!std::isfinite(x)) {
    throw InputError(file, 0, where + ": expected a finite number (was " + Shown(value) + ")");
  }
  return x;
}

Eigen::Vector3d Vector3(const json& value, const std::string& file, const std::string& where) {
  bool ok = value.is_array() && value.size() == 3;
  for (std::size_t i = 0; ok && i < 3; ++i) {
    ok = value[i].is_number() && std::isfinite(value[i].get<double>());
  }
  if (!ok) {
    throw InputError(file, 0, where + ": expected 3 numbers (was " + Shown(value) + ")");
  }
  return {value[0].get<double>(), value[1].get<double>(), value[2].get<double>()};
}

struct GraspInput {
  std::vector<planner::Contact> contacts;
  planner::QualityParams params;
};

// Reads {"contacts": [{"position", "normal"[, "link"]}...], "mu", "edges", "torque_origin",
// "torque_scale"}; other keys (a whole grasp record from grasps.json) are ignored.
GraspInput ParseGrasp(const std::string& text, const std::string& file) {
  json root;
  try {
    root = json::parse(text);
  } catch (const json::parse_error& e) {
    throw InputError(file, 0, std::string("not valid JSON: ") + e.what());
  }
  if (!root.is_object()) {
    throw InputError(file, 0, "expected a JSON object with \"contacts\" (was " + Shown(root) + ")");
  }
  GraspInput input;
  const json& contacts = Member(root, "contacts", file, "grasp");
  if (!contacts.is_array()) {
    throw InputError(file, 0, "contacts: expected an array (was " + Shown(contacts) + ")");
  }
  for (std::size_t i = 0; i < contacts.size(); ++i) {
    const std::string where = "contacts[" + std::to_string(i) + "]";
    const json& c = contacts[i];
    if (!c.is_object()) {
      throw InputError(file, 0, where + ": expected an object with position and normal (was " +
                                    Shown(c) + ")");
    }
    planner::Contact contact;
    contact.p_W = Vector3(Member(c, "position", file, where), file, where + ".position");
    contact.n_W = Vector3(Member(c, "normal", file, where), file, where + ".normal");
    if (!(contact.n_W.norm() > 1e-12)) {
      throw InputError(file, 0, where + ".normal: expected a non-zero vector (was [0,0,0])");
    }
    if (auto link = c.find("link"); link != c.end() && link->is_string()) {
      contact.link = link->get<std::string>();
    }
    input.contacts.push_back(contact);
  }
  planner::QualityParams& p = input.params;
  p.mu = Number(Member(root, "mu", file, "grasp"), file, "mu");
  if (p.mu < 0.0) throw InputError(file, 0, "mu: expected a number >= 0 (was " + Shown(root["mu"]) + ")");
  const json& edges = Member(root, "edges", file, "grasp");
  if (!edges.is_number_integer() || edges.get<long long>() < 3 || edges.get<long long>() > 4096) {
    throw InputError(file, 0, "edges: expected an integer from 3 to 4096 (was " + Shown(edges) + ")");
  }
  p.edges = static_cast<int>(edges.get<long long>());
  p.torque_origin = Vector3(Member(root, "torque_origin", file, "grasp"), file, "torque_origin");
  p.torque_scale = Number(Member(root, "torque_scale", file, "grasp"), file, "torque_scale");
  if (p.torque_scale <= 0.0) {
    throw InputError(file, 0, "torque_scale: expected a number > 0 (was " +
                                  Shown(root["torque_scale"]) + ")");
  }
  return input;
}

std::string ReadAll(const std::string& path) {
  if (path == "-") {
    return std::string(std::istreambuf_iterator<char>(std::cin), std::istreambuf_iterator<char>());
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, 0, "cannot open the file for reading");
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace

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
    GraspInput input = ParseGrasp(ReadAll(*path), file);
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
