// graspsim check SCENE|MESH: loads, repairs and orients every mesh (the part and obstacles of a
// scene, or one mesh file) and reports what was found and done, as text or one JSON object.
// Exit 0 when every mesh is usable, 1 when one is not, 2 when a file cannot be read.

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cctype>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "planner/cli/commands.h"
#include "planner/scene/scene.h"
#include "sim/error.h"
#include "sim/mesh_io.h"
#include "sim/mesh_report.h"

namespace graspsim::cli {
namespace {

using nlohmann::json;

/// One mesh to check: where it comes from and how its units scale to metres.
struct MeshSource {
  std::string role;  ///< "mesh", "part" or "obstacle"
  std::string name;  ///< obstacle name; empty otherwise
  std::string path;
  std::string unit;  ///< unit name of the mesh's coordinates (m, cm, mm, inch)
  double scale = 1;  ///< metres per mesh unit
};

/// The outcome of checking one mesh: a report, or the load error.
struct MeshCheck {
  MeshSource source;
  std::optional<sim::MeshReport> report;
  std::string error;
  bool usable() const { return report.has_value() && report->usable(); }
};

// Loads, repairs and orients one mesh; a load error is kept as the check's error.
MeshCheck CheckMesh(const MeshSource& source) {
  MeshCheck check{source, std::nullopt, ""};
  try {
    sim::TriangleMesh mesh = sim::LoadMesh(source.path, source.scale);
    check.report = sim::PrepareMesh(mesh);
  } catch (const InputError& e) {
    check.error = e.what();
  }
  return check;
}

std::string UnitNameForScale(double scale) {
  for (const char* unit : {"m", "cm", "mm", "inch"}) {
    if (sim::UnitScale(unit) == scale) return unit;
  }
  std::ostringstream s;
  s << scale << " m";
  return s.str();
}

json Vec(const Eigen::Vector3d& v) { return json::array({v.x(), v.y(), v.z()}); }

json TopologyJson(const sim::MeshTopology& t) {
  return {{"edges", t.edges},
          {"boundary_edges", t.boundary_edges},
          {"non_manifold_edges", t.non_manifold_edges},
          {"orientation_conflicts", t.orientation_conflicts},
          {"components", t.components},
          {"closed", t.closed()}};
}

json MeshJson(const MeshCheck& c) {
  json j = {{"role", c.source.role},
            {"file", c.source.path},
            {"units", c.source.unit},
            {"metres_per_unit", c.source.scale},
            {"usable", c.usable()}};
  if (!c.source.name.empty()) j["name"] = c.source.name;
  if (!c.report) {
    j["error"] = c.error;
    return j;
  }
  const sim::MeshReport& r = *c.report;
  const sim::MassProperties& m = r.mass;
  j["vertices"] = r.repair.vertices;
  j["triangles"] = r.repair.triangles;
  j["signed_volume_m3"] = m.signed_volume;
  j["triangles_flipped"] = r.orientation.triangles_flipped;
  j["boundary_edges"] = r.topology.boundary_edges;
  j["non_manifold_edges"] = r.topology.non_manifold_edges;
  j["orientation_conflicts"] = r.topology.orientation_conflicts;
  j["components"] = r.topology.components;
  j["closed"] = r.topology.closed();
  j["input"] = {{"vertices", r.repair.input_vertices}, {"triangles", r.repair.input_triangles}};
  j["repair"] = {{"weld_tolerance_m", r.repair.weld_tolerance},
                 {"vertices_welded", r.repair.vertices_welded},
                 {"unused_vertices_removed", r.repair.unused_vertices_removed},
                 {"degenerate_triangles_removed", r.repair.degenerate_triangles_removed},
                 {"duplicate_triangles_removed", r.repair.duplicate_triangles_removed}};
  j["input_topology"] = TopologyJson(r.input_topology);
  j["topology"] = TopologyJson(r.topology);
  j["orientation"] = {{"triangles_flipped", r.orientation.triangles_flipped},
                      {"triangles_seen", r.orientation.triangles_seen},
                      {"patches", r.orientation.patches},
                      {"patches_unseen", r.orientation.patches_unseen},
                      {"patches_two_sided", r.orientation.patches_two_sided},
                      {"non_orientable_patches", r.orientation.non_orientable_patches},
                      {"rays", r.orientation.rays}};
  j["mass"] = {{"area_m2", m.area},
               {"signed_volume_m3", m.signed_volume},
               {"center_of_mass_m", Vec(m.center_of_mass)},
               {"center_of_mass_of", m.solid ? "solid" : "surface"},
               {"r_max_m", m.r_max},
               {"inertia_unit_density_kg_m2",
                json::array({Vec(m.inertia_unit_density.row(0).transpose()),
                             Vec(m.inertia_unit_density.row(1).transpose()),
                             Vec(m.inertia_unit_density.row(2).transpose())})}};
  j["bounds_m"] = m.bounds.valid() ? json{{"min", Vec(m.bounds.min)}, {"max", Vec(m.bounds.max)}}
                                   : json(nullptr);
  j["warnings"] = r.warnings();
  return j;
}

std::string Fmt(double v) {
  std::ostringstream s;
  s << std::setprecision(6) << v;
  return s.str();
}

std::string FmtVec(const Eigen::Vector3d& v) {
  return "(" + Fmt(v.x()) + ", " + Fmt(v.y()) + ", " + Fmt(v.z()) + ")";
}

void PrintMesh(std::ostream& out, const MeshCheck& c) {
  out << c.source.role;
  if (!c.source.name.empty()) out << " '" << c.source.name << "'";
  out << ": " << c.source.path << " (units " << c.source.unit << ")\n";
  if (!c.report) {
    out << "  error: " << c.error << "\n  not usable\n";
    return;
  }
  const sim::MeshReport& r = *c.report;
  const sim::RepairReport& rep = r.repair;
  const sim::MeshTopology& t = r.topology;
  const sim::MassProperties& m = r.mass;
  out << "  read          " << rep.input_vertices << " vertices, " << rep.input_triangles
      << " triangles\n";
  out << "  repaired      " << rep.vertices_welded << " vertices welded (tolerance "
      << Fmt(rep.weld_tolerance) << " m), " << rep.degenerate_triangles_removed
      << " degenerate and " << rep.duplicate_triangles_removed << " duplicate triangles removed, "
      << rep.unused_vertices_removed << " unused vertices removed\n";
  out << "  mesh          " << rep.vertices << " vertices, " << rep.triangles << " triangles, "
      << t.components << (t.components == 1 ? " component" : " components") << "\n";
  out << "  edges         " << t.edges << ": " << t.boundary_edges << " boundary, "
      << t.non_manifold_edges << " non-manifold; " << (t.closed() ? "closed" : "open") << "\n";
  out << "  orientation   " << r.orientation.triangles_flipped
      << " triangles flipped outward; winding conflicts " << r.input_topology.orientation_conflicts
      << " -> " << t.orientation_conflicts << "; " << r.orientation.triangles_seen << " of "
      << rep.triangles << " triangles seen from outside\n";
  out << "  area          " << Fmt(m.area) << " m^2\n";
  out << "  volume        " << Fmt(m.signed_volume) << " m^3"
      << (m.solid ? "" : " (signed; not a closed solid)") << "\n";
  out << "  centre of mass " << FmtVec(m.center_of_mass) << " m, of the "
      << (m.solid ? "solid" : "surface (area-weighted)") << "\n";
  out << "  r_max         " << Fmt(m.r_max) << " m\n";
  if (m.bounds.valid()) {
    const Eigen::Vector3d size = m.bounds.extent() / c.source.scale;
    out << "  bounds        " << FmtVec(m.bounds.min) << " .. " << FmtVec(m.bounds.max)
        << " m; size " << Fmt(size.x()) << " x " << Fmt(size.y()) << " x " << Fmt(size.z()) << " "
        << c.source.unit << "\n";
  } else {
    out << "  bounds        none (no vertices left)\n";
  }
  for (const std::string& w : r.warnings()) out << "  warning: " << w << "\n";
  out << (c.usable() ? "  usable\n" : "  not usable\n");
}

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
  std::vector<MeshSource> sources;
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
    sources.push_back({"part", "", scene.part.mesh, UnitNameForScale(scene.part.mesh_scale),
                       scene.part.mesh_scale});
    for (const planner::ObstacleSpec& ob : scene.obstacles) {
      sources.push_back(
          {"obstacle", ob.name, ob.mesh, UnitNameForScale(ob.mesh_scale), ob.mesh_scale});
    }
  } else {
    double scale = 1;
    std::string unit = o.units.empty() ? "m" : o.units;
    try {
      scale = sim::UnitScale(unit);
    } catch (const InputError& e) {
      FailBadInput(o, "mesh", std::string("--units: ") + e.what());
    }
    sources.push_back({"mesh", "", o.input, unit, scale});
  }

  std::vector<MeshCheck> checks;
  for (const MeshSource& s : sources) checks.push_back(CheckMesh(s));
  const bool read_all = std::all_of(checks.begin(), checks.end(),
                                    [](const MeshCheck& c) { return c.report.has_value(); });
  const bool usable =
      std::all_of(checks.begin(), checks.end(), [](const MeshCheck& c) { return c.usable(); });

  if (o.json) {
    json j;
    if (head.is_null()) {
      j = MeshJson(checks.front());
      j["kind"] = "mesh";
    } else {
      j = head;
      j["usable"] = usable;
      j["meshes"] = json::array();
      for (const MeshCheck& c : checks) j["meshes"].push_back(MeshJson(c));
    }
    std::cout << j.dump(2) << "\n";
  } else {
    if (!title.empty()) std::cout << title << "\n";
    for (const MeshCheck& c : checks) PrintMesh(std::cout, c);
  }
  for (const MeshCheck& c : checks) {
    if (!c.report) {
      std::cerr << "graspsim: error: " << c.error << "\n";
    } else if (!c.usable()) {
      std::cerr << "graspsim: error: " << c.source.path
                << ": not usable: no triangle with area is left after repair\n";
    }
  }
  if (!read_all) throw Exit{kExitBadInput};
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
  cmd->callback([options] { RunCheck(*options); });
}

}  // namespace graspsim::cli
