#pragma once
// Loading triangle meshes from files through assimp (STL, OBJ, PLY, OFF, COLLADA, glTF, 3MF and
// every other format assimp reads). No assimp type appears here.

#include <cstddef>
#include <string>
#include <string_view>

#include "sim/triangle_mesh.h"

namespace graspsim::sim {

/// Metres per unit for a unit name: "m" 1, "cm" 0.01, "mm" 0.001, "inch"/"in" 0.0254 (also the
/// spelled-out names metre/meter/centimetre/.../inches, case-insensitive). Throws InputError
/// naming the unit and the accepted names otherwise.
double UnitScale(const std::string& unit_name);

/// What LoadMesh may do besides reading the file.
struct LoadOptions {
  double unit_scale = 1.0;  ///< metres per file unit (see UnitScale); must be finite and > 0
  /// Refuse files whose estimated peak memory exceeds this many bytes; 0 =
  /// DefaultMemoryLimitBytes().
  std::size_t memory_limit_bytes = 0;
  /// CPU seconds the importer may take; 0 = 2 s + 1 s per MB of file (whole seconds).
  double time_limit_s = 0;
  /// Run the importer in a child process (sim/mesh_sandbox.h) under the memory and time limits,
  /// so a hang, a crash or a runaway allocation in assimp becomes an InputError.
  bool isolate = true;
};

/// Bytes of a size such as "512M", "2G", "1.5GiB" or "100000" (K, M, G, T are powers of 1024).
/// Throws InputError quoting the text when it is not such a size or is below one byte.
std::size_t ParseByteSize(const std::string& text);

/// The loading memory limit when LoadOptions::memory_limit_bytes is 0: the environment variable
/// GRASPSIM_MEMORY_LIMIT when set (see ParseByteSize; InputError naming the variable when bad),
/// else half of the memory available to this process (MemAvailable, lowered to what is left under
/// its cgroup's limit); 0 when neither is known (no limit).
std::size_t DefaultMemoryLimitBytes();

/// Reads every mesh of the file at `path` and merges them into one triangle soup in the file's
/// frame: node transforms applied (mirroring transforms keep the winding outward), polygons
/// triangulated, points and lines dropped, coordinates multiplied by unit_scale (metres). The
/// result is not welded or repaired (see RepairMesh). Throws InputError whose message starts with
/// the path and says why when the file is missing, empty, unreadable, of an unknown format,
/// invalid, has non-finite coordinates, has no triangles, or would not fit in memory. OBJ, OFF,
/// PLY and STL files are checked before assimp reads them (PrecheckMeshBytes): declared counts
/// against the file size, truncation, NaN, broken faces, with the line or byte offset.
TriangleMesh LoadMesh(const std::string& path, const LoadOptions& options);
TriangleMesh LoadMesh(const std::string& path, double unit_scale = 1.0);

/// LoadMesh for a file's contents already in memory; `name` stands for the path in messages and
/// its extension tells the format (e.g. "part.stl"). Files the format refers to (an OBJ's
/// materials, a glTF's buffers) are not read.
TriangleMesh LoadMeshFromMemory(std::string_view bytes, const std::string& name,
                                const LoadOptions& options = {});

/// True when assimp has an importer for the file name's extension (e.g. "part.stl").
bool IsMeshFileExtension(const std::string& path);

}  // namespace graspsim::sim
