// Scene writer: yaml-cpp reads the original text into a node tree, the chosen keys are replaced
// and the paths rebased, and the tree is emitted again (block style, short lists in flow style).

#include "planner/scene/scene_writer.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <initializer_list>
#include <vector>

#include "sim/error.h"

namespace graspsim::planner {
namespace {

namespace fs = std::filesystem;

// a number as a plain scalar of 12 significant digits (0.025, not 0.025000000000000001)
YAML::Node Num(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.12g", v);
  return YAML::Node(std::string(text));
}

// a flow-style list of numbers ([x, y, z])
YAML::Node FlowList(std::initializer_list<double> values) {
  YAML::Node list(YAML::NodeType::Sequence);
  for (double v : values) list.push_back(Num(v));
  list.SetStyle(YAML::EmitterStyle::Flow);
  return list;
}

// a relative path of the original folder made relative to the new one (absolute paths stay)
void Rebase(YAML::Node node, const fs::path& from, const fs::path& to) {
  if (!node || !node.IsScalar()) return;
  const fs::path p = node.as<std::string>();
  if (p.is_absolute()) return;
  const fs::path target = fs::weakly_canonical(fs::absolute(from / p));
  const fs::path relative = target.lexically_relative(fs::weakly_canonical(fs::absolute(to)));
  node = relative.empty() ? target.string() : relative.string();
}

// the mapping under key, made one when absent or not a mapping
YAML::Node Section(YAML::Node root, const char* key) {
  if (!root[key] || !root[key].IsMap()) root[key] = YAML::Node(YAML::NodeType::Map);
  return root[key];
}

// one hand's choices: side, size and hand file into `hand` (the hand section, or second_hand),
// grip and approach into `owner` (the scene, or second_hand)
void WriteHand(YAML::Node hand, YAML::Node owner, const HandChoices& c, double unit,
               const fs::path& from, const fs::path& to) {
  constexpr double kRadToDeg = 180.0 / 3.14159265358979323846;
  Rebase(hand["file"], from, to);
  hand["side"] = c.side == hand::Side::kLeft ? "left" : "right";
  if (!c.percentile.empty()) {
    hand["size"] = c.percentile;
  } else if (c.length_m || c.breadth_m) {
    YAML::Node size(YAML::NodeType::Map);
    if (c.length_m) size["hand_length_mm"] = Num(*c.length_m * 1e3);
    if (c.breadth_m) size["hand_breadth_mm"] = Num(*c.breadth_m * 1e3);
    hand["size"] = size;
  } else {
    hand.remove("size");
  }
  if (!c.grip.empty()) owner["grip"] = c.grip;

  YAML::Node approach(YAML::NodeType::Map);
  approach["point"] = FlowList({c.p_PA.x() / unit, c.p_PA.y() / unit, c.p_PA.z() / unit});
  if (c.direction_P)
    approach["direction"] = FlowList({c.direction_P->x(), c.direction_P->y(), c.direction_P->z()});
  else
    approach["tilt_deg"] = FlowList({c.tilt.x() * kRadToDeg, c.tilt.y() * kRadToDeg});
  owner["approach"] = approach;
}

}  // namespace

std::string RewriteScene(const std::string& yaml_text, const std::string& name_for_messages,
                         LengthUnit units, const SceneChoices& c, const std::string& from_dir,
                         const std::string& to_dir) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    throw InputError(name_for_messages + ": not valid YAML (" + e.msg + ")");
  }
  if (!root.IsMap()) throw InputError(name_for_messages + ": expected a mapping of scene keys");
  const double unit = MetresPerUnit(units);

  if (!c.name.empty()) root["name"] = c.name;
  const fs::path from(from_dir), to(to_dir);
  if (root["part"] && root["part"].IsMap()) Rebase(root["part"]["mesh"], from, to);
  if (root["obstacles"] && root["obstacles"].IsSequence())
    for (YAML::Node o : root["obstacles"])
      if (o.IsMap()) Rebase(o["mesh"], from, to);
  if (root["output"] && root["output"].IsMap()) Rebase(root["output"]["dir"], from, to);

  WriteHand(Section(root, "hand"), root, c, unit, from, to);
  if (c.second_hand && root["second_hand"] && root["second_hand"].IsMap())
    WriteHand(root["second_hand"], root["second_hand"], *c.second_hand, unit, from, to);

  YAML::Node planner = Section(root, "planner");
  planner["seed"] = c.seed;
  if (c.grasps) {
    planner["grasps"] = *c.grasps;
    planner.remove("time_s");
  } else if (c.time_s) {
    planner["time_s"] = Num(*c.time_s);
    planner.remove("grasps");
  }

  YAML::Emitter out;
  out << root;
  if (!out.good()) throw InputError(name_for_messages + ": cannot write the scene (" +
                                    out.GetLastError() + ")");
  return std::string(out.c_str()) + "\n";
}

}  // namespace graspsim::planner
