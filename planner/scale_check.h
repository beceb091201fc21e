#pragma once
// Units that cannot silently be wrong: a part implausibly small or large for the hand is named
// with the unit it was probably meant in, and a plan whose samples all failed the same way says
// what to check.

#include <Eigen/Core>
#include <optional>
#include <string>

#include "planner/results.h"

namespace graspsim::planner {

/// A part is plausible for a hand when its largest extent lies within [1/20, 20] hand lengths.
inline constexpr double kScaleRatioLimit = 20.0;

/// A part whose size is implausible for the hand.
struct ScaleWarning {
  /// e.g. "part is 0.19 mm long (largest extent), under 1/20 of the hand's length (194 mm): is
  /// mesh_units mm meant to be m? (the part would be 190 mm long)"
  std::string message;
  double part_size_m = 0;   ///< largest extent of the part's bounding box (m)
  double ratio = 0;         ///< part_size_m / hand length
  std::string likely_unit;  ///< the unit that makes the size plausible ("" when none does)
};

/// Checks the part's largest extent `extent_m` (bounding-box sides, m) against `hand_length_m`.
/// `mesh_unit_scale` is the metres per unit the mesh was read with (sim::UnitScale) and
/// `unit_setting` the option that set it as the user knows it ("mesh_units", "--units"). Returns
/// the warning when the part is under 1/20 or over 20 hand lengths, naming the unit among m, cm,
/// mm and inch closest to making it one hand length; nothing when plausible. Throws InputError
/// for a non-positive hand length or unit scale.
std::optional<ScaleWarning> CheckPartScale(const Eigen::Vector3d& extent_m, double hand_length_m,
                                           double mesh_unit_scale,
                                           const std::string& unit_setting);

/// CheckPartScale for `--strict`: throws InputError "file: <warning message> (--strict)" when
/// the part is implausible; `file` is the scene or mesh file the part came from.
void RequirePlausibleScale(const std::string& file, const Eigen::Vector3d& extent_m,
                           double hand_length_m, double mesh_unit_scale,
                           const std::string& unit_setting);

/// A picked approach point `picked_W` farther than half a hand length from the surface point
/// `snapped_W` it was snapped to (m, world frame), as a warning: "approach point is 560 mm from
/// the part's surface (snapped to the closest point): is it in the part frame and in the scene's
/// units?"; nothing when closer.
std::optional<std::string> ApproachPointWarning(const Eigen::Vector3d& picked_W,
                                                const Eigen::Vector3d& snapped_W,
                                                double hand_length_m);

/// What to check when every sample of a plan failed the same way (all "no contact", all "not
/// force closure", all colliding with obstacles), as one line without '\n'; nothing when some
/// sample is usable or the failures are mixed.
std::optional<std::string> PlanHint(const PlanSummary& summary);

}  // namespace graspsim::planner
