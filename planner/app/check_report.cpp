// The report of `graspsim check` for each mesh: as text lines and as a JSON object.
#include <nlohmann/json.hpp>

#include <iomanip>
#include <sstream>

#include "planner/app/app.h"

namespace graspsim::app {
namespace {

using nlohmann::json;

json Vec(const Eigen::Vector3d& v) { return json::array({v.x(), v.y(), v.z()}); }

json TopologyJson(const sim::MeshTopology& t) {
  return {{"edges", t.edges},
          {"boundary_edges", t.boundary_edges},
          {"non_manifold_edges", t.non_manifold_edges},
          {"orientation_conflicts", t.orientation_conflicts},
          {"components", t.components},
          {"closed", t.closed()}};
}

json MeshJsonObject(const MeshCheck& c) {
  json j = {{"role", c.role},
            {"file", c.path},
            {"units", c.unit},
            {"metres_per_unit", c.scale},
            {"usable", c.usable()}};
  if (!c.name.empty()) j["name"] = c.name;
  if (!c.prepared) {
    j["error"] = c.error;
    return j;
  }
  const sim::MeshReport& r = c.prepared->report;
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
  // appended piece by piece: GCC 12 warns falsely (-Wrestrict) on "literal" + std::string&&
  std::string s("(");
  s.append(Fmt(v.x())).append(", ").append(Fmt(v.y())).append(", ").append(Fmt(v.z())).append(")");
  return s;
}

void PrintMesh(std::ostream& out, const MeshCheck& c) {
  out << c.role;
  if (!c.name.empty()) out << " '" << c.name << "'";
  out << ": " << c.path << " (units " << c.unit << ")\n";
  if (!c.prepared) {
    out << "  not read (the error is on standard error)\n";
    return;
  }
  const sim::MeshReport& r = c.prepared->report;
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
    const Eigen::Vector3d size = m.bounds.extent() / c.scale;
    out << "  bounds        " << FmtVec(m.bounds.min) << " .. " << FmtVec(m.bounds.max)
        << " m; size " << Fmt(size.x()) << " x " << Fmt(size.y()) << " x " << Fmt(size.z()) << " "
        << c.unit << "\n";
  } else {
    out << "  bounds        none (no vertices left)\n";
  }
  for (const std::string& w : r.warnings()) out << "  warning: " << w << "\n";
  out << (c.usable() ? "  usable\n" : "  not usable\n");
}

}  // namespace

std::string MeshCheckJson(const MeshCheck& check) { return MeshJsonObject(check).dump(2); }

std::string MeshCheckText(const MeshCheck& check) {
  std::ostringstream out;
  PrintMesh(out, check);
  return out.str();
}

}  // namespace graspsim::app
