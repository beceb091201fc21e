#include "planner/scale_check.h"

#include <cmath>
#include <cstdio>

#include "sim/error.h"

namespace graspsim::planner {
namespace {

struct Unit {
  const char* name;
  double metres;
};
constexpr Unit kUnits[] = {{"m", 1.0}, {"cm", 0.01}, {"mm", 0.001}, {"inch", 0.0254}};

// The unit's name for a scale (UnitScale's inverse), or the scale itself ("0.5 m").
std::string UnitName(double metres_per_unit) {
  for (const Unit& u : kUnits) {
    if (std::abs(metres_per_unit - u.metres) <= 1e-12 * u.metres) return u.name;
  }
  char buffer[48];
  std::snprintf(buffer, sizeof buffer, "%g m", metres_per_unit);
  return buffer;
}

// A length as people read it: 3 significant digits in mm below 1 m, m below 1 km, else km.
std::string Length(double metres) {
  char buffer[48];
  if (metres < 1.0) {
    std::snprintf(buffer, sizeof buffer, "%.3g mm", metres * 1000);
  } else if (metres < 1000.0) {
    std::snprintf(buffer, sizeof buffer, "%.3g m", metres);
  } else {
    std::snprintf(buffer, sizeof buffer, "%.3g km", metres / 1000);
  }
  return buffer;
}

}  // namespace

std::optional<ScaleWarning> CheckPartScale(const Eigen::Vector3d& extent_m, double hand_length_m,
                                           double mesh_unit_scale,
                                           const std::string& unit_setting) {
  if (!(hand_length_m > 0 && std::isfinite(hand_length_m))) {
    throw InputError("hand length should be finite and > 0 (was " +
                     std::to_string(hand_length_m) + ")");
  }
  if (!(mesh_unit_scale > 0 && std::isfinite(mesh_unit_scale))) {
    throw InputError("mesh unit scale should be finite and > 0 (was " +
                     std::to_string(mesh_unit_scale) + ")");
  }
  const double size = extent_m.cwiseAbs().maxCoeff();
  const double ratio = size / hand_length_m;
  if (ratio >= 1.0 / kScaleRatioLimit && ratio <= kScaleRatioLimit) return std::nullopt;
  ScaleWarning w;
  w.part_size_m = size;
  w.ratio = ratio;
  // the unit that brings the part closest to one hand length, if that makes it plausible
  const double in_file_units = size / mesh_unit_scale;
  double best = std::abs(std::log(ratio));
  double likely_metres = 0;
  for (const Unit& u : kUnits) {
    const double r = in_file_units * u.metres / hand_length_m;
    if (r < 1.0 / kScaleRatioLimit || r > kScaleRatioLimit) continue;
    if (std::abs(std::log(r)) < best) {
      best = std::abs(std::log(r));
      w.likely_unit = u.name;
      likely_metres = u.metres;
    }
  }
  w.message = "part is " + Length(size) + " long (largest extent), " +
              (ratio < 1 ? "under 1/20 of" : "over 20 times") + " the hand's length (" +
              Length(hand_length_m) + ")";
  if (!w.likely_unit.empty()) {
    const double metres = in_file_units * likely_metres;
    w.message += ": is " + unit_setting + " " + UnitName(mesh_unit_scale) + " meant to be " +
                 w.likely_unit + "? (the part would be " + Length(metres) + " long)";
  } else {
    w.message += ": check " + unit_setting + " (now " + UnitName(mesh_unit_scale) +
                 ") and the mesh";
  }
  return w;
}

void RequirePlausibleScale(const std::string& file, const Eigen::Vector3d& extent_m,
                           double hand_length_m, double mesh_unit_scale,
                           const std::string& unit_setting) {
  const std::optional<ScaleWarning> w =
      CheckPartScale(extent_m, hand_length_m, mesh_unit_scale, unit_setting);
  if (w) throw InputError(file + ": " + w->message + " (--strict)");
}

std::optional<std::string> ApproachPointWarning(const Eigen::Vector3d& picked_W,
                                                const Eigen::Vector3d& snapped_W,
                                                double hand_length_m) {
  const double distance = (picked_W - snapped_W).norm();
  if (!(distance > 0.5 * hand_length_m)) return std::nullopt;
  return "approach point is " + Length(distance) +
         " from the part's surface (snapped to the closest point): is it in the part frame and "
         "in the scene's units?";
}

std::optional<std::string> PlanHint(const PlanSummary& summary) {
  if (summary.samples == 0 || summary.usable > 0 || summary.rejections.size() != 1) {
    return std::nullopt;
  }
  const auto& [reason, count] = *summary.rejections.begin();
  if (count != summary.samples) return std::nullopt;
  if (reason == "no contact") {
    return "hint: no sample touched the part: check that the approach point lies on the part's "
           "surface and that the part's units make it hand-sized (graspsim check prints its size)";
  }
  if (reason == "not force closure") {
    return "hint: no sample held the part in force closure: check the part's units (a part much "
           "larger or smaller than the hand cannot be enclosed), the grip type and the friction "
           "coefficient (quality.mu)";
  }
  if (reason == "collides with obstacle") {
    return "hint: every sample collides with an obstacle: check the obstacles' poses and units, "
           "and the approach direction (graspsim color shows where there is room)";
  }
  return std::nullopt;
}

}  // namespace graspsim::planner
