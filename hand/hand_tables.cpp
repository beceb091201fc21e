#include "hand/hand_tables.h"

#include <cctype>

namespace graspsim::hand {
std::string NormalisedName(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == ' ' || c == '_' || c == '-') continue;
    out += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  }
  return out;
}

const std::vector<HandSizePercentile>& HandSizePercentiles() {
  // ANSUR II (Gordon et al. 2014, the 2012 survey of US Army personnel, NATICK/TR-15/007):
  // hand length (wrist crease to middle fingertip) and hand breadth (across the metacarpal
  // heads), 5th/50th/95th percentiles rounded to the millimetre; the same source and figures as
  // the built-in hand (hand/data/human_hand.yaml), whose own size is p50_male.
  static const std::vector<HandSizePercentile> k = {
      {"p5_female", 0.166, 0.072}, {"p50_female", 0.180, 0.078}, {"p95_female", 0.194, 0.085},
      {"p5_male", 0.180, 0.082},   {"p50_male", 0.194, 0.089},   {"p95_male", 0.208, 0.096}};
  return k;
}

const std::vector<std::string>& GripNames() {
  static const std::vector<std::string> k = {
      "Chuck Grip",        "Closed Hand",        "Cylindrical Power Grip",
      "Diagonal Power Grip", "Lateral Pinch",    "Parallel Extension",
      "Prismatic 4F Pinch", "Spherical Grip",    "Tip Pinch"};
  return k;
}

std::string CanonicalGripName(const std::string& name) {
  const std::string n = NormalisedName(name);
  for (const std::string& g : GripNames()) {
    if (NormalisedName(g) == n) return g;
  }
  return "";
}

HandModel MakeHand(const HandChoice& choice) {
  HandModel model = LoadHand(choice.file.empty() ? BuiltInHandPath(choice.name) : choice.file);
  if (choice.length_m || choice.breadth_m) {
    const double lf = choice.length_m ? *choice.length_m / model.size().length_m : 1.0;
    const double bf = choice.breadth_m ? *choice.breadth_m / model.size().breadth_m : lf;
    model = ScaleHand(model, lf, bf);
  }
  if (model.side() != choice.side) model = MirrorHand(model);
  return model;
}

}  // namespace graspsim::hand
