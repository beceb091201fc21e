// graspsim color SCENE [--method psd|clearance] [-o DIR]: feasibility colouring of the part
// (Pointwise Shortest Distance or Environment Clearance along the assembly path) written as a
// PLY with vertex colours and the scalar, a CSV, a PNG with a legend, and suggested approach
// points (suggestions.json) that `plan` reads for `approach: suggested: N`.

#include <CLI/CLI.hpp>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <sstream>

#include "planner/cli/commands.h"

#if __has_include("planner/scene/scene.h") && __has_include("sim/mesh_io.h") && \
    __has_include("sim/mesh_orientation.h") && __has_include("sim/mesh_repair.h") && \
    __has_include("sim/renderer.h") && __has_include("sim/colormap.h")
#define GRASPSIM_COLOR_COMMAND 1
#include <nlohmann/json.hpp>

#include "planner/scene/scene.h"
#include "sim/colormap.h"
#include "sim/error.h"
#include "sim/feasibility.h"
#include "sim/image.h"
#include "sim/mesh_geometry.h"
#include "sim/mesh_io.h"
#include "sim/mesh_orientation.h"
#include "sim/mesh_repair.h"
#include "sim/ply_writer.h"
#include "sim/renderer.h"
#endif

namespace graspsim::cli {

#ifdef GRASPSIM_COLOR_COMMAND
namespace {

struct ColorOptions {
  std::string scene;
  std::string method;  // empty = the scene's color.method
  std::string out_dir;
  int threads = -1;    // -1 = the scene's planner.threads
  double max_edge_mm = 10;  // 0 = colour the mesh's own vertices
  bool png = true;
};

// Element-wise minimum of two per-vertex fields of equal size (NaN stays NaN).
std::vector<double> MinPerVertex(std::vector<double> a, const std::vector<double>& b) {
  for (size_t i = 0; i < a.size(); ++i) {
    if (!std::isnan(a[i])) a[i] = std::min(a[i], b[i]);
  }
  return a;
}

std::string Fixed(double v, int digits) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(digits) << v;
  return s.str();
}

nlohmann::json Vec(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

void RunColor(const ColorOptions& o) {
  namespace fs = std::filesystem;
  const planner::SceneSpec scene = planner::LoadScene(o.scene);
  const planner::ColorSpec& spec = scene.color;

  sim::FeasibilityParams params;
  params.method = o.method.empty()
                      ? (spec.method == planner::ColorSpec::Method::kPsd
                             ? sim::FeasibilityMethod::kPointwiseShortestDistance
                             : sim::FeasibilityMethod::kEnvironmentClearance)
                      : sim::ParseFeasibilityMethod(o.method);
  params.range = spec.max_range;
  params.cone_half_angle = spec.cone;
  params.cone_rays = spec.cone > 0 ? spec.rays - 1 : 0;  // rays counts the central one too
  if (spec.cone > 0 && spec.rays < 4) {
    throw InputError(scene.file, 0,
                     "color.rays: too few rays for a cone (was " + std::to_string(spec.rays) +
                         ", expected >= 4: the normal and at least 3 on the rim)");
  }
  params.threads = o.threads >= 0 ? o.threads : scene.planner.threads;
  const std::string name = sim::FeasibilityMethodName(params.method);

  // the part: welded, repaired and oriented outward by visibility (cracks and flips allowed)
  sim::TriangleMesh part = sim::LoadMesh(scene.part.mesh, scene.part.mesh_scale);
  const sim::RepairReport repair = sim::RepairMesh(part);
  const sim::OrientationReport orientation = sim::OrientOutward(part);
  const int mesh_vertices = part.num_vertices();
  if (o.max_edge_mm > 0) part = sim::SubdivideLongEdges(part, o.max_edge_mm / 1000);
  const std::vector<Eigen::Vector3d> n_P = sim::VertexNormals(part);

  std::vector<sim::Obstacle> obstacles;
  for (const planner::ObstacleSpec& spec_o : scene.obstacles) {
    obstacles.push_back({sim::LoadMesh(spec_o.mesh, spec_o.mesh_scale), spec_o.X_WO});
  }
  const std::vector<Eigen::Isometry3d> path =
      scene.assembly_path.empty() ? std::vector<Eigen::Isometry3d>{scene.part.X_WP}
                                  : scene.assembly_path;

  const sim::FeasibilityScene feasibility(obstacles, params.threads);
  const std::vector<double> values =
      params.method == sim::FeasibilityMethod::kPointwiseShortestDistance
          ? feasibility.PointwiseShortestDistance(part, path, params)
          : MinPerVertex(feasibility.EnvironmentClearance(part, n_P, path, params),
                         sim::SelfClearance(part, n_P, params));
  const std::vector<sim::ApproachSuggestion> suggestions =
      sim::SuggestApproachPoints(part, n_P, values, spec.blue, spec.suggestions);

  const fs::path dir = !o.out_dir.empty()          ? fs::path(o.out_dir)
                       : !scene.output.dir.empty() ? fs::path(scene.output.dir)
                                                   : fs::path("out") / scene.name;
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) {
    throw InputError(dir.string() + ": cannot create the output folder (" + ec.message() + ")");
  }

  // colours: red at or below color.red_mm, blue at or above color.blue_mm
  const sim::ColorMap map = sim::ColorMap::RedToBlue();
  const std::vector<Eigen::Vector3f> colours = sim::MapScalars(values, map, spec.red, spec.blue);

  sim::PlyVertexData ply;
  ply.normals = n_P;
  for (const Eigen::Vector3f& c : colours) {
    ply.colors.push_back((255.0f * c.cwiseMax(0.0f).cwiseMin(1.0f)).array().round().cast<unsigned char>());
  }
  ply.scalar_name = name;
  ply.scalar = values;
  const fs::path ply_path = dir / ("color_" + name + ".ply");
  sim::WriteFileAtomically(ply_path.string(),
                           sim::EncodePly(part, ply, "graspsim color " + name + " (m), part frame, " +
                                                         scene.name));

  std::ostringstream csv;
  csv << "vertex,x,y,z," << name << "\n" << std::setprecision(9);
  for (int v = 0; v < part.num_vertices(); ++v) {
    const Eigen::Vector3d& p = part.vertices[v];
    csv << v << ',' << p.x() << ',' << p.y() << ',' << p.z() << ',';
    if (std::isnan(values[v])) {
      csv << "nan";
    } else {
      csv << values[v];
    }
    csv << "\n";
  }
  const fs::path csv_path = dir / ("color_" + name + ".csv");
  sim::WriteFileAtomically(csv_path.string(), csv.str());

  const Eigen::Isometry3d& X_WP = scene.part.X_WP;
  nlohmann::json js;
  js["scene"] = scene.file;
  js["method"] = name;
  js["threshold_m"] = spec.blue;
  js["range_m"] = params.range;
  js["path_poses"] = path.size();
  js["suggestions"] = nlohmann::json::array();
  for (size_t i = 0; i < suggestions.size(); ++i) {
    const sim::ApproachSuggestion& s = suggestions[i];
    js["suggestions"].push_back({{"id", i + 1},
                                 {"vertex", s.vertex},
                                 {"point_P", Vec(s.p_P)},
                                 {"normal_P", Vec(s.n_P)},
                                 {"point_W", Vec(X_WP * s.p_P)},
                                 {"normal_W", Vec(X_WP.linear() * s.n_P)},
                                 {"patch_area_m2", s.area},
                                 {"patch_vertices", s.num_vertices},
                                 {"patch_min_value_m", s.min_value}});
  }
  const fs::path json_path = dir / "suggestions.json";
  sim::WriteFileAtomically(json_path.string(), js.dump(2) + "\n");

  fs::path png_path;
  if (o.png && scene.output.png) {
    // the coloured part at its scene pose among grey see-through obstacles
    sim::RenderScene rs;
    sim::RenderMesh pm;
    pm.mesh = part;
    pm.X_WM = X_WP;
    pm.vertex_colours = colours;
    rs.meshes.push_back(pm);
    for (const sim::Obstacle& ob : obstacles) {
      sim::RenderMesh om;
      om.mesh = ob.mesh;
      om.X_WM = ob.X_WO;
      om.colour = {0.62f, 0.63f, 0.66f};
      om.opacity = 0.35f;
      rs.meshes.push_back(std::move(om));
    }
    for (size_t i = 0; i < suggestions.size(); ++i) {
      const double size = std::max(0.02, 0.15 * sim::Bounds(part).extent().norm());
      rs.arrows.push_back({X_WP * suggestions[i].p_P, -(X_WP.linear() * suggestions[i].n_P), size});
    }
    sim::Renderer renderer(scene.render.width, scene.render.height, scene.render.supersample);
    sim::Camera camera;
    if (scene.render.camera) {
      camera.eye = scene.render.camera->eye;
      camera.target = scene.render.camera->target;
      camera.up = scene.render.camera->up;
      camera.fov_y_deg = scene.render.camera->fov * 180.0 / M_PI;
    } else {
      // frame the part (not the whole car): its vertices and the arrows
      std::vector<Eigen::Vector3d> pts;
      for (const Eigen::Vector3d& p : part.vertices) pts.push_back(X_WP * p);
      using V = planner::RenderSpec::View;
      const sim::View view = scene.render.view == V::kFront  ? sim::View::kFront
                             : scene.render.view == V::kSide ? sim::View::kSide
                             : scene.render.view == V::kTop  ? sim::View::kTop
                                                             : sim::View::kIso;  // no arrow yet
      const Eigen::Vector3d dir_W = sim::ViewDirection(view, Eigen::Vector3d::UnitZ());
      camera = sim::FramePoints(pts, dir_W, renderer.aspect(), 30.0, 0.12);
    }
    sim::Image image = renderer.Render(rs, camera);
    sim::DrawLegend(image, map, spec.red, spec.blue,
                    (params.method == sim::FeasibilityMethod::kPointwiseShortestDistance
                         ? "shortest distance (m)"
                         : "clearance (m)"));
    png_path = dir / ("color_" + name + ".png");
    sim::WritePng(image, png_path.string());
  }

  // report
  int red = 0, blue = 0, nan = 0;
  for (double v : values) {
    if (std::isnan(v)) {
      ++nan;
    } else if (v <= spec.red) {
      ++red;
    } else if (v >= spec.blue) {
      ++blue;
    }
  }
  const int n = part.num_vertices();
  std::cout << "color " << scene.name << ": " << name << " of " << n << " part vertices against "
            << feasibility.num_triangles() << " obstacle triangles over " << path.size()
            << (path.size() == 1 ? " pose" : " poses") << " (range " << Fixed(1000 * params.range, 0)
            << " mm" << (params.method == sim::FeasibilityMethod::kEnvironmentClearance && params.cone_half_angle > 0 ? ", cone " + Fixed(params.cone_half_angle * 180 / M_PI, 1) +
                                                          " deg x " + std::to_string(spec.rays) + " rays"
                                                    : "")
            << ")\n";
  std::cout << "  part: " << repair.vertices_welded << " vertices welded, "
            << orientation.triangles_flipped << " triangles flipped outward, " << mesh_vertices
            << " vertices refined to " << n << " (edges <= " << Fixed(o.max_edge_mm, 1)
            << " mm)\n";
  std::cout << "  red (<= " << Fixed(1000 * spec.red, 0) << " mm): " << red << " vertices, blue (>= "
            << Fixed(1000 * spec.blue, 0) << " mm): " << blue << " vertices";
  if (nan > 0) std::cout << ", no normal: " << nan;
  std::cout << "\n";
  if (suggestions.empty()) {
    std::cout << "  no patch reaches " << Fixed(1000 * spec.blue, 0) << " mm: no approach suggested\n";
  }
  for (size_t i = 0; i < suggestions.size(); ++i) {
    const sim::ApproachSuggestion& s = suggestions[i];
    std::cout << "  suggestion " << i + 1 << ": point_P [" << Fixed(s.p_P.x(), 4) << ", "
              << Fixed(s.p_P.y(), 4) << ", " << Fixed(s.p_P.z(), 4) << "] normal_P ["
              << Fixed(s.n_P.x(), 3) << ", " << Fixed(s.n_P.y(), 3) << ", " << Fixed(s.n_P.z(), 3)
              << "] patch " << Fixed(s.area * 1e4, 1) << " cm^2\n";
  }
  std::cout << "  wrote " << ply_path.string() << ", " << csv_path.string() << ", "
            << json_path.string() << (png_path.empty() ? "" : ", " + png_path.string()) << "\n";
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
                  "split part edges longer than this before colouring (0 = the mesh as is)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd->add_flag("!--no-png", opts->png, "skip the picture");
  cmd->callback([opts] { RunColor(*opts); });
}

#else

void AddColorCommand(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand("color", "Feasibility colouring (not in this build)");
  cmd->allow_extras();
  cmd->callback([] {
    std::cerr << "graspsim: error: color needs scene files, mesh loading and rendering, which "
                 "this build lacks\n";
    throw Exit{kExitBadInput};
  });
}

#endif

}  // namespace graspsim::cli
