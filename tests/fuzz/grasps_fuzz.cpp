// libFuzzer target: the grasps.json reader (planner::ParseGraspsJson, the shake's input), then
// the quality of every grasp read, recomputed from its contacts and quality parameters as
// `graspsim quality` does (Qhull on whatever contacts the file holds). Bad input must end in
// InputError; a grasp read without error must score without crashing.
#include <cstddef>
#include <cstdint>
#include <string>

#include "planner/quality/quality.h"
#include "planner/results.h"
#include "sim/error.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    for (const graspsim::planner::GraspResult& g :
         graspsim::planner::ParseGraspsJson(text, "fuzz_grasps.json")) {
      if (g.contacts.size() > 64) continue;  // the planner never makes more; keeps runs fast
      try {
        graspsim::planner::ValidateQualityParams(g.quality);
      } catch (const graspsim::InputError&) {
        continue;
      }
      graspsim::planner::EvaluateGrasp(g.contacts, g.quality);
    }
  } catch (const graspsim::InputError&) {
  }
  return 0;
}
