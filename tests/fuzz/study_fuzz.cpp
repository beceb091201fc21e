// libFuzzer target: the study file parser (planner::ParseStudy), relative paths resolved against
// scenes/ so the shipped scenes and meshes exist. Bad input must end in InputError, nothing else.
#include <cstddef>
#include <cstdint>
#include <string>

#include "planner/scene/study.h"
#include "sim/error.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    graspsim::planner::ParseStudy(text, "fuzz_study.yaml", GRASPSIM_SOURCE_DIR "/scenes");
  } catch (const graspsim::InputError&) {
  }
  return 0;
}
