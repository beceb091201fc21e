// libFuzzer target: the mesh pre-check alone (sim/mesh_precheck.h), in process and fast, so the
// fuzzer explores our OBJ/OFF/PLY/STL parsing far deeper than mesh_fuzz (which forks the
// importer for every input). The first byte picks the format. Only InputError may come out.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "sim/error.h"
#include "sim/mesh_precheck.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const char* const kNames[] = {"fuzz.stl", "fuzz.obj", "fuzz.ply", "fuzz.off"};
  if (size < 1) return 0;
  try {
    graspsim::sim::PrecheckMeshBytes(
        kNames[data[0] % 4], std::string_view(reinterpret_cast<const char*>(data) + 1, size - 1));
  } catch (const graspsim::InputError&) {
  }
  return 0;
}
