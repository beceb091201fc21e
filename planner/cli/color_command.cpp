// graspsim color SCENE [--method psd|clearance] [-o DIR]: feasibility colouring of the part
// (app::ColorScene) written as PLY, CSV, PNG and suggestions.json (app::WriteColorFiles), which
// `approach: suggested: N` refers to.

#include <CLI/CLI.hpp>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <sstream>

#include "planner/app/app.h"
#include "planner/cli/commands.h"

namespace graspsim::cli {
namespace {

struct ColorOptions {
  std::string scene;
  std::string method;  // empty = the scene's color.method
  std::string out_dir;
  int threads = -1;    // -1 = the scene's planner.threads
  double max_edge_mm = -1;  // -1 = the scene's color.max_edge_mm
  bool png = true;
};

std::string Fixed(double v, int digits) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(digits) << v;
  return s.str();
}

void Print(const planner::SceneSpec& scene, const app::SceneMeshes& meshes,
           const app::ColorResult& color, const std::vector<std::string>& written) {
  const planner::ColorSpec& spec = scene.color;
  const std::string name = sim::FeasibilityMethodName(color.method);
  int red = 0, blue = 0, nan = 0;
  for (double v : color.values) {
    nan += std::isnan(v);
    red += !std::isnan(v) && v <= spec.red;
    blue += !std::isnan(v) && v >= spec.blue;
  }
  const bool cone = color.method == sim::FeasibilityMethod::kEnvironmentClearance &&
                    spec.params.cone_half_angle > 0;
  std::cout << "color " << scene.name << ": " << name << " of " << color.part_P.num_vertices()
            << " part vertices against " << color.obstacle_triangles << " obstacle triangles over "
            << color.path_poses << (color.path_poses == 1 ? " pose" : " poses") << " (range "
            << Fixed(1000 * spec.params.range, 0) << " mm"
            << (cone ? ", cone " + Fixed(spec.params.cone_half_angle * 180 / M_PI, 1) + " deg x " +
                           std::to_string(spec.rays) + " rays"
                     : "")
            << ")\n";
  const sim::MeshReport& r = meshes.part_report;
  std::cout << "  part: " << r.repair.vertices_welded << " vertices welded, "
            << r.orientation.triangles_flipped << " triangles flipped outward, "
            << color.mesh_vertices << " vertices refined to " << color.part_P.num_vertices()
            << " (edges <= " << Fixed(1000 * spec.max_edge, 1) << " mm)\n";
  std::cout << "  red (<= " << Fixed(1000 * spec.red, 0) << " mm): " << red
            << " vertices, blue (>= " << Fixed(1000 * spec.blue, 0) << " mm): " << blue
            << " vertices";
  if (nan > 0) std::cout << ", no normal: " << nan;
  std::cout << "\n";
  if (color.suggestions.empty()) {
    std::cout << "  no patch reaches " << Fixed(1000 * spec.blue, 0) << " mm: no approach suggested\n";
  }
  for (std::size_t i = 0; i < color.suggestions.size(); ++i) {
    const sim::ApproachSuggestion& s = color.suggestions[i];
    std::cout << "  suggestion " << i + 1 << ": point_P [" << Fixed(s.p_P.x(), 4) << ", "
              << Fixed(s.p_P.y(), 4) << ", " << Fixed(s.p_P.z(), 4) << "] normal_P ["
              << Fixed(s.n_P.x(), 3) << ", " << Fixed(s.n_P.y(), 3) << ", " << Fixed(s.n_P.z(), 3)
              << "] patch " << Fixed(s.area * 1e4, 1) << " cm^2\n";
  }
  std::cout << "  wrote";
  for (std::size_t i = 0; i < written.size(); ++i) std::cout << (i ? ", " : " ") << written[i];
  std::cout << "\n";
}

void RunColor(const ColorOptions& o) {
  planner::SceneSpec scene = planner::LoadScene(o.scene);
  if (o.threads >= 0) scene.planner.threads = o.threads;
  if (o.max_edge_mm >= 0) scene.color.max_edge = o.max_edge_mm / 1000;
  if (!o.method.empty()) scene.color.params.method = sim::ParseFeasibilityMethod(o.method);
  app::WithThreads(scene.planner.threads, [&] {
    const app::SceneMeshes meshes = app::PrepareSceneMeshes(scene);
    const app::ColorResult color = app::ColorScene(scene, meshes);
    Print(scene, meshes, color,
          app::WriteColorFiles(scene, meshes, color, app::OutputDir(scene, o.out_dir), o.png));
  });
}

}  // namespace

void AddColorCommand(CLI::App& app) {
  auto opts = std::make_shared<ColorOptions>();
  CLI::App* cmd = app.add_subcommand(
      "color", "Feasibility colouring of the part (PSD / environment clearance) -> PLY, CSV, PNG, "
               "suggested approach points");
  cmd->add_option("scene", opts->scene, "scene file (YAML)")->required();
  cmd->add_option("--method", opts->method,
                  "psd (pointwise shortest distance) or clearance (environment clearance); "
                  "default: the scene's color.method")
      ->check(CLI::IsMember({"psd", "clearance"}));
  cmd->add_option("-o,--out", opts->out_dir, "output folder (default: the scene's output.dir, "
                                             "else out/<scene name>)");
  cmd->add_option("--threads", opts->threads, "worker threads (0 = all; default: the scene's)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--max-edge-mm", opts->max_edge_mm,
                  "split part edges longer than this before colouring (0 = the mesh as is; "
                  "default: the scene's color.max_edge_mm, 10)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_flag("!--no-png", opts->png, "skip the picture");
  cmd->callback([opts] { RunColor(*opts); });
}

}  // namespace graspsim::cli
