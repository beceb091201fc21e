#pragma once
// The tables every front end shows about hands: built-in hand sizes by percentile, the nine
// grip names of the paper and their aliases, and how a hand is chosen (built in or from a file,
// side, size) and built.

#include <optional>
#include <string>
#include <vector>

#include "hand/hand_model.h"

namespace graspsim::hand {

/// A built-in hand size by percentile: name (e.g. "p50_male") and the two measures (m).
struct HandSizePercentile {
  const char* name;
  double hand_length;   ///< wrist crease to tip of the middle finger (m)
  double hand_breadth;  ///< across the metacarpal heads (m)
};

/// 5th/50th/95th percentiles of women and men from ANSUR II (Gordon et al. 2014), the built-in
/// hand's reference source.
const std::vector<HandSizePercentile>& HandSizePercentiles();

/// The nine grip names of the paper, in its order.
const std::vector<std::string>& GripNames();

/// A name for comparison: lower case, spaces, '_' and '-' dropped ("Spherical_Grip" ->
/// "sphericalgrip").
std::string NormalisedName(const std::string& name);

/// Canonical grip name for a name or alias ("Spherical Grip", "spherical_grip",
/// "spherical-grip", "SPHERICAL GRIP"); empty when it names none of the nine.
std::string CanonicalGripName(const std::string& name);

/// Which hand: a built-in one by name, or a hand file; its side and optional size.
struct HandChoice {
  std::string name = "human";           ///< built-in hand name; ignored when `file` is set
  std::string file;                     ///< absolute path of a hand file; empty = built in
  Side side = Side::kRight;
  std::optional<double> length_m;       ///< unset = the model's own size
  std::optional<double> breadth_m;      ///< unset = scaled with the length (or the model's)
};

/// The hand of a choice: loaded, mirrored to the side, scaled to the size (a breadth that is not
/// given scales with the length). Throws InputError for an unknown name or a bad hand file.
HandModel MakeHand(const HandChoice& choice);

}  // namespace graspsim::hand
