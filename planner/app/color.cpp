// The colouring's files: a PLY with vertex colours and the scalar, a CSV, suggestions.json and a
// PNG of the coloured part among see-through obstacles with a legend.
#include <nlohmann/json.hpp>

#include <filesystem>
#include <iomanip>
#include <sstream>

#include "planner/app/app.h"
#include "sim/atomic_file.h"
#include "sim/colormap.h"
#include "sim/error.h"
#include "sim/mesh_geometry.h"
#include "sim/ply_writer.h"
#include "sim/renderer.h"

namespace graspsim::app {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

json Vec(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

std::string Csv(const ColorResult& color, const std::string& name) {
  std::ostringstream csv;
  csv << "vertex,x,y,z," << name << "\n" << std::setprecision(9);
  for (int v = 0; v < color.part_P.num_vertices(); ++v) {
    const Eigen::Vector3d& p = color.part_P.vertices[v];
    csv << v << ',' << p.x() << ',' << p.y() << ',' << p.z() << ',';
    if (std::isnan(color.values[v])) {
      csv << "nan";
    } else {
      csv << color.values[v];
    }
    csv << "\n";
  }
  return csv.str();
}

std::string SuggestionsJson(const planner::SceneSpec& scene, const ColorResult& color,
                            const std::string& name) {
  const Eigen::Isometry3d& X_WP = scene.part.X_WP;
  json js;
  js["scene"] = scene.file;
  js["method"] = name;
  js["threshold_m"] = scene.color.blue;
  js["range_m"] = scene.color.params.range;
  js["path_poses"] = color.path_poses;
  js["suggestions"] = json::array();
  for (std::size_t i = 0; i < color.suggestions.size(); ++i) {
    const sim::ApproachSuggestion& s = color.suggestions[i];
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
  return js.dump(2) + "\n";
}

// the coloured part at its scene pose among grey see-through obstacles, suggestions as arrows
sim::Image ColorPicture(const planner::SceneSpec& scene, const SceneMeshes& meshes,
                        const ColorResult& color, const std::vector<Eigen::Vector3f>& colours) {
  const Eigen::Isometry3d& X_WP = scene.part.X_WP;
  sim::RenderScene rs;
  sim::RenderMesh pm;
  pm.mesh = color.part_P;
  pm.X_WM = X_WP;
  pm.vertex_colours = colours;
  rs.meshes.push_back(pm);
  for (const PreparedObstacle& ob : meshes.obstacles) {
    sim::RenderMesh om;
    om.mesh = ob.mesh_B;
    om.X_WM = ob.X_WB;
    om.colour = {0.62f, 0.63f, 0.66f};
    om.opacity = 0.35f;
    rs.meshes.push_back(std::move(om));
  }
  const double size = std::max(0.02, 0.15 * sim::Bounds(color.part_P).extent().norm());
  for (const sim::ApproachSuggestion& s : color.suggestions) {
    rs.arrows.push_back({X_WP * s.p_P, -(X_WP.linear() * s.n_P), size});
  }
  sim::Renderer renderer(scene.render.width, scene.render.height, scene.render.supersample);
  sim::Camera camera;
  if (scene.render.camera) {
    camera = *scene.render.camera;
  } else {
    // frame the part (not the whole car); the approach view has no arrow yet: iso instead
    std::vector<Eigen::Vector3d> pts;
    for (const Eigen::Vector3d& p : color.part_P.vertices) pts.push_back(X_WP * p);
    const sim::View view =
        scene.render.view == sim::View::kApproach ? sim::View::kIso : scene.render.view;
    camera = sim::FramePoints(pts, sim::ViewDirection(view, Eigen::Vector3d::UnitZ()),
                              renderer.aspect(), 30.0, 0.12);
  }
  return renderer.Render(rs, camera);
}

}  // namespace

std::vector<std::string> WriteColorFiles(const planner::SceneSpec& scene,
                                         const SceneMeshes& meshes, const ColorResult& color,
                                         const std::string& dir, bool png) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw InputError(dir + ": cannot create the output folder (" + ec.message() + ")");
  const std::string name = sim::FeasibilityMethodName(color.method);
  // colours: red at or below color.red_mm, blue at or above color.blue_mm
  const sim::ColorMap map = sim::ColorMap::RedToBlue();
  const std::vector<Eigen::Vector3f> colours =
      sim::MapScalars(color.values, map, scene.color.red, scene.color.blue);

  std::vector<std::string> written;
  sim::PlyVertexData ply;
  ply.normals = color.n_P;
  for (const Eigen::Vector3f& c : colours) {
    ply.colors.push_back(
        (255.0f * c.cwiseMax(0.0f).cwiseMin(1.0f)).array().round().cast<unsigned char>());
  }
  ply.scalar_name = name;
  ply.scalar = color.values;
  written.push_back((fs::path(dir) / ("color_" + name + ".ply")).string());
  sim::WriteFileAtomically(
      written.back(),
      sim::EncodePly(color.part_P, ply, "graspsim color " + name + " (m), part frame, " + scene.name));
  written.push_back((fs::path(dir) / ("color_" + name + ".csv")).string());
  sim::WriteFileAtomically(written.back(), Csv(color, name));
  written.push_back((fs::path(dir) / "suggestions.json").string());
  sim::WriteFileAtomically(written.back(), SuggestionsJson(scene, color, name));
  if (png && scene.output.png) {
    sim::Image image = ColorPicture(scene, meshes, color, colours);
    sim::DrawLegend(image, map, scene.color.red, scene.color.blue,
                    color.method == sim::FeasibilityMethod::kPointwiseShortestDistance
                        ? "shortest distance (m)"
                        : "clearance (m)");
    written.push_back((fs::path(dir) / ("color_" + name + ".png")).string());
    sim::WritePng(image, written.back());
  }
  return written;
}

}  // namespace graspsim::app
