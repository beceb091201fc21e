#pragma once
// Writing a scene back: the choices a session made (hand, grip, approach, the planner's seed and
// sample count) put into the text of the scene file it started from, so `graspsim plan` on the
// written file plans what the session planned. No YAML type appears here.

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <string>

#include "hand/hand_model.h"
#include "planner/scene/scene.h"

namespace graspsim::planner {

/// What a session chose, in SI units (m, rad).
/// One hand's choices: side, size, grip and approach.
struct HandChoices {
  hand::Side side = hand::Side::kRight;
  std::string percentile;            ///< hand size by percentile name; empty: the lengths below
  std::optional<double> length_m;    ///< hand length when no percentile (unset: model size)
  std::optional<double> breadth_m;
  std::string grip;                  ///< canonical grip name
  Eigen::Vector3d p_PA = Eigen::Vector3d::Zero();  ///< approach point, part frame (m)
  Eigen::Vector2d tilt = Eigen::Vector2d::Zero();  ///< approach tilt (rad, see TiltApproach)
  /// an explicit approach direction (part frame), written instead of the tilt
  std::optional<Eigen::Vector3d> direction_P;
};

/// The first hand's choices (the scene's hand, grip and approach), the scene name and the
/// planner's seed and sample limit, and those of a second hand (its second_hand section).
struct SceneChoices : HandChoices {
  std::string name;                  ///< scene name, written as `name:` (kept through the rename)
  std::uint64_t seed = 1;
  std::optional<int> grasps;         ///< planner.grasps (time_s is dropped when set)
  std::optional<double> time_s;      ///< planner.time_s when grasps is unset
  /// second_hand's side, size, grip and approach (its other keys are kept); unset: the section
  /// is left as it is
  std::optional<HandChoices> second_hand;
};

/// The scene text `yaml_text` (a file of folder from_dir, lengths in `units`) with the choices in
/// place of its name, hand side and size, grip, approach (point and tilt_deg, or point and the
/// chosen direction; the file's suggestion or direction is replaced), the same of second_hand
/// when chosen, and planner seed and
/// sample limit; every other key is kept
/// (comments are not), and relative paths (meshes, hand file, output folder) are rewritten to be
/// relative to to_dir. Throws InputError "name: ..." unless the text is a YAML mapping.
std::string RewriteScene(const std::string& yaml_text, const std::string& name_for_messages,
                         LengthUnit units, const SceneChoices& choices,
                         const std::string& from_dir, const std::string& to_dir);

}  // namespace graspsim::planner
