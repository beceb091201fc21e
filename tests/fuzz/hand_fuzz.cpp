// libFuzzer target: the hand file parser (hand::ParseHand). Bad input must end in InputError.
#include <cstddef>
#include <cstdint>
#include <string>

#include "hand/hand_model.h"
#include "sim/error.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    graspsim::hand::ParseHand(text, "fuzz_hand.yaml");
  } catch (const graspsim::InputError&) {
  }
  return 0;
}
