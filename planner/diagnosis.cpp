#include "planner/diagnosis.h"

#include <cmath>
#include <iomanip>
#include <sstream>

#include "sim/mesh_geometry.h"
#include "sim/primitive_distance.h"

namespace graspsim::planner {
namespace {

std::string Mm(double metres) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(0) << 1000 * metres << " mm";
  return s.str();
}

bool StartsWith(const std::string& s, const std::string& prefix) {
  return s.rfind(prefix, 0) == 0;
}

// "collides with obstacle <name>..." -> name
std::string ObstacleName(const std::string& kind) {
  std::string rest = kind.substr(std::string("collides with obstacle ").size());
  for (const char* tail : {" at the start of the approach", " along the assembly path"})
    if (const std::size_t at = rest.find(tail); at != std::string::npos) rest = rest.substr(0, at);
  return rest;
}

}  // namespace

std::optional<std::string> DiagnoseRequest(const PlanRequest& request, const hand::HandModel& hand,
                                           const ApproachLine& line) {
  const double length = hand.size().length_m, breadth = hand.size().breadth_m;
  const double off = (request.approach.point_W - line.p_W).norm();
  if (off > 0.5 * length) {
    return "the approach point is " + Mm(off) +
           " from the part's surface (more than half a hand length): it is off the part; pick a "
           "point on the part, e.g. with `graspsim color` suggestions";
  }
  const sim::Aabb box = sim::Bounds(request.part_mesh_P);
  const double largest = box.extent().maxCoeff();
  if (largest < breadth / 20) {
    return "the part is " + Mm(largest) + " across at most, far too small for a hand " +
           Mm(breadth) + " wide: use a smaller hand size or a tool, not a hand grasp";
  }
  // flat for a hand length all round the approach point: nothing for the fingers to close on
  const Eigen::Vector3d p_P = request.X_WP.inverse() * line.p_W;
  const Eigen::Vector3d n_P = request.X_WP.linear().transpose() * line.n_W;
  const auto& v = request.part_mesh_P.vertices;
  bool flat = true;
  double reach = 0;  // farthest extent of the near surface from the point, in its plane
  for (const auto& t : request.part_mesh_P.triangles) {
    const Eigen::Vector3d &a = v[t[0]], &b = v[t[1]], &c = v[t[2]];
    if (sim::PointTriangleClosest(p_P, a, b, c).distance > length) continue;
    const Eigen::Vector3d cross = (b - a).cross(c - a);
    if (!(cross.norm() > 0)) continue;
    if (cross.normalized().dot(n_P) < std::cos(10 * M_PI / 180)) {
      flat = false;
      break;
    }
    for (const Eigen::Vector3d* x : {&a, &b, &c}) {
      const Eigen::Vector3d r = *x - p_P;
      reach = std::max(reach, (r - r.dot(n_P) * n_P).norm());
    }
  }
  if (flat && reach >= length) {
    return "the part is flat for more than a hand length (" + Mm(length) +
           ") all round the approach point: far too large to grasp there; pick a point near an "
           "edge, a rim or a handle";
  }
  return std::nullopt;
}

std::string RejectionKind(const std::string& rejection) {
  if (StartsWith(rejection, "not force closure")) return "not force closure";
  if (const std::size_t at = rejection.find(" at path pose "); at != std::string::npos)
    return rejection.substr(0, at) + " along the assembly path";
  return rejection;
}

std::optional<std::string> DiagnoseRejections(const std::vector<GraspResult>& first,
                                              const std::string& grip) {
  if (first.empty()) return std::nullopt;
  const std::string kind = RejectionKind(first.front().rejection);
  for (const GraspResult& g : first)
    if (g.usable() || RejectionKind(g.rejection) != kind) return std::nullopt;
  return DiagnoseRejectionKind(kind, static_cast<int>(first.size()), grip);
}

std::string DiagnoseRejectionKind(const std::string& kind, int count, const std::string& grip) {
  const std::string samples = "(first " + std::to_string(count) + " samples)";
  if (kind == "hand starts in collision with the part") {
    return "the open " + grip + " overlaps the part at the start pose for every roll tried " +
           samples + ": raise planner.standoff_mm or move the approach point";
  }
  if (StartsWith(kind, "collides with obstacle ")) {
    // (quoted by append: GCC 12's -Wrestrict misfires on "'" + std::string + "'")
    std::string name = "'";
    name.append(ObstacleName(kind)).append("'");
    if (kind.find(" at the start of the approach") != std::string::npos)
      return "the open " + grip + " collides with " + name +
             " at the start pose for every roll tried " + samples + ": approach from farther from " +
             name + ", tilt the approach, or pick a smaller grip";
    if (kind.find(" along the assembly path") != std::string::npos)
      return "every " + grip + " grasp hits " + name + " along the assembly path " + samples +
             ": grasp the part where the path leaves room for the hand, or pick a more compact grip";
    return "every " + grip + " grasp touches " + name + " " + samples +
           ": move the approach point away from " + name + ", tilt the approach away from it, or "
           "pick a grip that needs less room";
  }
  if (kind == "no contact") {
    return "the " + grip + " closes without touching the part for every roll tried " + samples +
           ": the approach misses the part or the part is too small for this grip here; move the "
           "approach point or pick a precision grip (Tip Pinch, Chuck Grip)";
  }
  if (kind == "not force closure") {
    return "no " + grip + " grasp is force closure " + samples +
           ": tilt the approach, pick another point or another grip, or check the friction (mu)";
  }
  return "every grasp was rejected with \"" + kind + "\" " + samples;
}

}  // namespace graspsim::planner
