#pragma once
// Running an importer in a child process, so that what one input costs is bounded for real:
// its memory (address space) and CPU time are limited by the kernel, and a hang or a crash in
// the importer (assimp has both on malformed files) becomes a message instead of the program's end.

#include <cstddef>
#include <functional>
#include <string>

#include "sim/triangle_mesh.h"

namespace graspsim::sim {

/// What the child may use.
struct SandboxLimits {
  std::size_t memory_bytes = 0;  ///< address space beyond the parent's at fork time; 0 = none
  double cpu_seconds = 20;       ///< CPU time; wall time is bounded at 4x this + 10 s
};

/// Runs `load` in a forked child process under `limits` and returns the mesh it made. An
/// InputError thrown by `load` comes back with the same message; running out of memory, of time,
/// or dying on a signal becomes InputError "path: ..." saying which, with `format` (e.g.
/// "COLLADA") in the message. Under ASan/TSan (whose shadow memory needs the address space) the
/// memory limit is not applied, and a child that aborts (a sanitizer report) aborts the caller
/// too, so that tests and fuzzers see it.
TriangleMesh RunInSandbox(const std::string& path, const std::string& format,
                          const SandboxLimits& limits, const std::function<TriangleMesh()>& load);

}  // namespace graspsim::sim
