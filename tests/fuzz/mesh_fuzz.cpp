// libFuzzer target: the mesh loader from memory (pre-check, then assimp). The first byte picks
// the format; the rest is the file. Bad input must end in InputError, nothing else.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "sim/error.h"
#include "sim/mesh_io.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const char* const kNames[] = {"fuzz.stl", "fuzz.obj", "fuzz.ply", "fuzz.off",
                                       "fuzz.gltf", "fuzz.dae", "fuzz.3mf", "fuzz.x"};
  if (size < 1) return 0;
  const std::string name = kNames[data[0] % (sizeof kNames / sizeof kNames[0])];
  graspsim::sim::LoadOptions options;
  options.memory_limit_bytes = 256u << 20;  // as a small machine would set it
  options.time_limit_s = 1;                 // a hang shows as "ran out of time", not a timeout
  try {
    graspsim::sim::LoadMeshFromMemory(
        std::string_view(reinterpret_cast<const char*>(data) + 1, size - 1), name, options);
  } catch (const graspsim::InputError&) {
  }
  return 0;
}
