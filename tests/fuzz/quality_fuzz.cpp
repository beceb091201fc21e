// libFuzzer target: the quality command's JSON (planner::ParseQualityInput), then the quality of
// what was read, as `graspsim quality` computes it (Qhull on whatever contacts the file holds).
// Bad input must end in InputError; contacts read without error must score without crashing.
#include <cstddef>
#include <cstdint>
#include <string>

#include "planner/quality/quality.h"
#include "planner/results.h"
#include "sim/error.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const graspsim::planner::QualityInput input =
        graspsim::planner::ParseQualityInput(text, "fuzz_quality.json");
    if (input.contacts.size() <= 64) {  // the planner never makes more; keeps runs fast
      graspsim::planner::ValidateQualityParams(input.params);
      graspsim::planner::EvaluateGrasp(input.contacts, input.params);
    }
  } catch (const graspsim::InputError&) {
  }
  return 0;
}
