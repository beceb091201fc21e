// graspsim shake GRASPS.json [--top N] [--scene SCENE]: the dynamic shake test (planner/shake.h)
// of the best usable grasps of a plan; prints a table and writes the outcomes back into
// GRASPS.json (atomically), leaving everything else in the file as it was.

#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <memory>
#include <nlohmann/json.hpp>
#include <numbers>
#include <optional>
#include <sstream>
#include <string>

#include "planner/cli/commands.h"
#include "planner/results.h"
#include "planner/scene/scene.h"
#include "planner/app/scene_plan.h"
#include "planner/shake/shake.h"
#include "sim/error.h"

namespace graspsim::cli {
namespace {

using nlohmann::json;

struct ShakeOptions {
  std::string grasps;
  std::string scene;
  std::optional<int> top;
};

std::string ReadText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open the file");
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

// The scene named in the file: as given (relative to the working folder, as `graspsim plan`
// records it), else relative to the grasps file's folder.
std::string ResolveScene(const std::string& recorded, const std::string& grasps_path) {
  namespace fs = std::filesystem;
  if (recorded.empty()) throw InputError(grasps_path + ": \"scene\" is missing: give --scene");
  if (fs::exists(recorded)) return recorded;
  const fs::path beside = fs::path(grasps_path).parent_path() / recorded;
  if (!fs::path(recorded).is_absolute() && fs::exists(beside)) return beside.string();
  throw InputError(grasps_path + ": scene '" + recorded + "' not found: give --scene");
}

Eigen::Isometry3d PartPose(const json& doc, const std::string& path) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  if (!doc.contains("part_pose")) return X;
  const json& pose = doc["part_pose"];
  try {
    const auto p = pose.at("position").get<std::vector<double>>();
    const auto q = pose.at("quaternion_wxyz").get<std::vector<double>>();
    if (p.size() != 3 || q.size() != 4) throw std::runtime_error("size");
    X.translation() = Eigen::Vector3d(p[0], p[1], p[2]);
    X.linear() = Eigen::Quaterniond(q[0], q[1], q[2], q[3]).normalized().toRotationMatrix();
  } catch (const std::exception&) {
    throw InputError(path + ": part_pose: expected {position: [x, y, z], quaternion_wxyz: "
                     "[w, x, y, z]} (was " + pose.dump().substr(0, 60) + ")");
  }
  if (!X.matrix().allFinite()) throw InputError(path + ": part_pose: not finite");
  return X;
}

std::string Fixed(double v, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

void Run(const ShakeOptions& o) {
  const std::string text = ReadText(o.grasps);
  json doc;
  try {
    doc = json::parse(text);
  } catch (const json::parse_error& e) {
    throw InputError(o.grasps + ": not valid JSON (" + e.what() + ")");
  }
  std::vector<planner::GraspResult> grasps = planner::ParseGraspsJson(text, o.grasps);
  if (!doc.contains("grasps") || !doc["grasps"].is_array() || doc["grasps"].size() != grasps.size())
    throw InputError(o.grasps + ": grasps: expected an array");

  const std::string scene_path = !o.scene.empty()
                                     ? o.scene
                                     : ResolveScene(doc.value("scene", std::string()), o.grasps);
  const planner::SceneSpec scene = planner::LoadScene(scene_path);
  const hand::HandModel hand = planner::SceneHand(scene);
  const sim::TriangleMesh mesh_O = planner::LoadPartMesh(scene.part.mesh, scene.part.mesh_scale);
  // the planner's part: its mass (1 kg when the scene gives none) and centre of mass
  const planner::ShakePart part = planner::ShakePartFromMesh(
      mesh_O, PartPose(doc, o.grasps), scene.part.mass.value_or(1.0), scene.part.p_PCm, 1000);
  const int top = o.top ? *o.top : scene.shake.top;

  std::cout << "scene:   " << scene_path << " (part " << Fixed(part.mass, 3) << " kg, hand "
            << hand.name() << ")\n";
  std::cout << "shake:   " << scene.shake.duration_s << " s per direction (+-x, +-y, +-z of the "
            << "palm), " << scene.shake.oscillation_s << " s oscillation, finger force "
            << scene.shake.max_finger_force_n << " N, limits " << Fixed(scene.shake.slip * 1e3, 1)
            << " mm / " << Fixed(scene.shake.slip_angle * 180 / std::numbers::pi, 1) << " deg\n";
  std::cout << "   id   epsilon  passed  slip_mm  slip_deg  time_to_fall_s\n";
  int shaken = 0, passed = 0;
  for (std::size_t i = 0; i < grasps.size() && shaken < top; ++i) {
    planner::GraspResult& g = grasps[i];
    if (!g.usable()) continue;
    const planner::ShakeParams params = planner::ShakeParamsFrom(scene.shake, g.quality.mu);
    g.shake = planner::ShakeTest(hand, g, part, params);
    ++shaken;
    passed += g.shake->passed;
    char line[160];
    std::snprintf(line, sizeof line, "%5d  %8.5f  %6s  %7.2f  %8.2f  %14s\n", g.id, g.epsilon,
                  g.shake->passed ? "yes" : "no", g.shake->slip_m * 1e3,
                  g.shake->slip_angle_rad * 180 / std::numbers::pi,
                  g.shake->time_to_fall_s ? Fixed(*g.shake->time_to_fall_s, 3).c_str() : "-");
    std::cout << line;
    // the outcome as the planner's writer serialises it
    const json one = json::parse(planner::GraspsJson(planner::RunInfo{}, planner::Summarize({g}), {g}));
    doc["grasps"][i]["shake"] = one.at("grasps").at(0).at("shake");
  }
  if (shaken == 0) {
    std::cout << "no usable grasp to shake\n";
    throw Exit{kExitUnusable};
  }
  planner::WriteFileAtomically(o.grasps, doc.dump(2) + "\n");
  std::cout << "passed:  " << passed << " of " << shaken << "\nwrote:   " << o.grasps << "\n";
}

}  // namespace

void AddShakeCommand(CLI::App& app) {
  auto options = std::make_shared<ShakeOptions>();
  CLI::App* cmd = app.add_subcommand(
      "shake", "Shake test of the best grasps in Bullet: slip and time to fall, into grasps.json");
  cmd->add_option("grasps", options->grasps, "grasps.json written by graspsim plan")->required();
  cmd->add_option("--top", options->top, "how many of the best usable grasps (default: the scene's shake.top)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--scene", options->scene, "scene file (default: the one grasps.json records)");
  cmd->callback([options] { Run(*options); });
}

}  // namespace graspsim::cli
