// `graspsim hands` and `graspsim grips`: what is built in, with DOF counts, sizes and ranges;
// `graspsim grips --render DIR` draws every grip open and closed (planner/hand_render.h).

#include <CLI/CLI.hpp>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <nlohmann/json.hpp>

#include "planner/render/hand_render.h"
#include "sim/error.h"

#include "hand/hand_model.h"
#include "hand/kinematics.h"
#include "planner/cli/commands.h"

namespace graspsim::cli {
namespace {

constexpr double kRadToDeg = 180.0 / 3.14159265358979323846;

void PrintHands(bool json) {
  nlohmann::json out = nlohmann::json::array();
  for (const std::string& name : hand::BuiltInHandNames()) {
    const hand::HandModel m = hand::BuiltInHand(name);
    int coupled = 0;
    for (const hand::Dof& d : m.dofs()) coupled += d.coupled_to >= 0 ? 1 : 0;
    if (json) {
      out.push_back({{"name", name},
                     {"file", hand::BuiltInHandPath(name)},
                     {"dofs", m.num_dofs()},
                     {"independent_dofs", m.num_dofs() - coupled},
                     {"joints", m.num_joints()},
                     {"bones", m.num_bones()},
                     {"grips", m.grips().size()},
                     {"sides", {"right", "left"}},
                     {"default_size_m", {{"length", m.size().length_m}, {"breadth", m.size().breadth_m}}}});
    } else {
      std::cout << name << ": " << m.num_dofs() << " DOF (" << m.num_dofs() - coupled
                << " independent), " << m.num_joints() << " joints, " << m.num_bones()
                << " bones, " << m.grips().size() << " grips; right or left; default size "
                << m.size().length_m * 1000 << " x " << m.size().breadth_m * 1000
                << " mm (length x breadth)\n  file: " << hand::BuiltInHandPath(name) << "\n";
    }
  }
  if (json) std::cout << out.dump(2) << "\n";
}

void PrintGrips(const std::string& name, bool json) {
  const hand::HandModel m = hand::BuiltInHand(name);
  nlohmann::json out = nlohmann::json::array();
  for (const hand::Grip& g : m.grips()) {
    const Eigen::Vector3d a = hand::ApproachDirection(g.X_HG);
    const Eigen::Vector3d p = g.X_HG.translation();
    nlohmann::json fingers = nlohmann::json::object();
    for (const std::string& f : m.fingers()) {
      nlohmann::json dofs = nlohmann::json::array();
      for (int j : hand::FingerDofs(m, f))
        dofs.push_back({{"dof", m.dofs()[j].name},
                        {"open_deg", g.q_open[j] * kRadToDeg},
                        {"closed_deg", g.q_closed[j] * kRadToDeg}});
      fingers[f] = dofs;
    }
    if (json) {
      out.push_back({{"name", g.name},
                     {"description", g.description},
                     {"finger_order", g.finger_order},
                     {"gcp_position_m", {p.x(), p.y(), p.z()}},
                     {"approach", {a.x(), a.y(), a.z()}},
                     {"fingers", fingers}});
      continue;
    }
    std::cout << g.name << "\n  " << g.description << "\n  closing order: ";
    for (std::size_t k = 0; k < g.finger_order.size(); ++k)
      std::cout << (k ? " -> " : "") << g.finger_order[k];
    std::cout << std::fixed << std::setprecision(0) << "\n  GCP (mm, palm frame): " << p.x() * 1000
              << " " << p.y() * 1000 << " " << p.z() * 1000 << std::setprecision(2)
              << ", approach " << a.x() << " " << a.y() << " " << a.z() << "\n"
              << std::setprecision(0);
    for (const std::string& f : m.fingers()) {
      std::cout << "  " << std::left << std::setw(7) << f << std::right << ":";
      for (int j : hand::FingerDofs(m, f)) {
        const double o = g.q_open[j] * kRadToDeg, c = g.q_closed[j] * kRadToDeg;
        if (std::abs(o) < 0.5 && std::abs(c) < 0.5) continue;
        std::string dof = m.dofs()[j].name.substr(f.size() + 1);
        std::cout << " " << dof << " " << o << ".." << c;
      }
      std::cout << "\n";
    }
    std::cout.unsetf(std::ios::fixed);
  }
  if (json) std::cout << out.dump(2) << "\n";
}

struct GripRenderOptions {
  std::string dir;
  std::string side = "right";
  std::string size = "320x320";
  std::string state = "both";
  std::string view = "radial";
  int supersample = 3;
};

void RenderGrips(const std::string& name, const GripRenderOptions& o) {
  const auto [width, height] = ParseSize(o.size, "--size");
  const hand::HandModel m =
      hand::BuiltInHand(name, o.side == "left" ? hand::Side::kLeft : hand::Side::kRight);
  std::vector<planner::GripState> states;
  if (o.state != "closed") states.push_back(planner::GripState::kOpen);
  if (o.state != "open") states.push_back(planner::GripState::kClosed);
  const std::vector<std::string> written =
      planner::WriteGripPictures(o.dir, m, states, width, height, o.supersample,
                                 planner::ParseGripView(o.view));
  std::cout << "graspsim grips: wrote " << written.size() << " PNG files (" << width << " x "
            << height << ", " << o.side << " " << name << " hand, " << o.view << " view) to " << o.dir << "\n";
  for (const std::string& path : written) std::cout << "  " << path << "\n";
}

}  // namespace

void AddHandsCommand(CLI::App& app) {
  auto* hands = app.add_subcommand("hands", "List the built-in hands with DOF counts and sizes");
  static bool json_hands = false, json_grips = false;
  hands->add_flag("--json", json_hands, "JSON output");
  hands->callback([] { PrintHands(json_hands); });

  auto* grips = app.add_subcommand("grips", "List a hand's grip types: closing order and ranges");
  static std::string hand_name = "human";
  grips->add_option("--hand", hand_name, "built-in hand")->capture_default_str();
  grips->add_flag("--json", json_grips, "JSON output");
  static GripRenderOptions render;
  CLI::Option* render_opt = grips->add_option("--render", render.dir,
                    "draw every grip to DIR: <grip>_open.png, <grip>_closed.png and the contact "
                    "sheets grips_open.png, grips_closed.png");
  grips->add_option("--side", render.side, "hand side of the pictures")
      ->check(CLI::IsMember({"right", "left"}))
      ->needs(render_opt)
      ->capture_default_str();
  grips->add_option("--size", render.size, "picture size WIDTHxHEIGHT")->needs(render_opt)
      ->capture_default_str();
  grips->add_option("--state", render.state, "configurations to draw: open, closed or both")
      ->check(CLI::IsMember({"open", "closed", "both"}))
      ->needs(render_opt)
      ->capture_default_str();
  grips->add_option("--view", render.view,
                    "look from the radial (thumb) side, palmar, ulnar, dorsal or distal")
      ->check(CLI::IsMember({"radial", "palmar", "ulnar", "dorsal", "distal"}))
      ->needs(render_opt)
      ->capture_default_str();
  grips->add_option("--supersample", render.supersample, "samples per pixel along each axis")
      ->check(CLI::Range(1, 4))
      ->needs(render_opt)
      ->capture_default_str();
  grips->callback([] {
    if (render.dir.empty())
      PrintGrips(hand_name, json_grips);
    else
      RenderGrips(hand_name, render);
  });
}

}  // namespace graspsim::cli
