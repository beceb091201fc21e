#pragma once
// A linear pass over a mesh file's bytes before assimp reads them, for the formats simple enough
// to check cheaply (OBJ, OFF, PLY, STL): it bounds what the importer may allocate and words the
// common breakages (cut short, NaN, broken faces) in our terms, with the line or byte offset.

#include <string>
#include <string_view>

namespace graspsim::sim {

/// Mesh formats the pre-check knows; kOther passes unchecked.
enum class MeshFormat { kObj, kOff, kPly, kStl, kOther };

/// The format of a file name's extension (".obj", ".OFF", ...; kOther when not one of the four).
MeshFormat MeshFormatOfExtension(const std::string& path_or_extension);

/// The format's name as messages print it ("OBJ", "OFF", "PLY", "STL", or the extension).
std::string MeshFormatName(const std::string& path_or_extension);

/// Checks the bytes of the mesh file `path` (its format from the extension of `path`). Refuses:
/// element counts declared in a header (OFF, PLY, binary STL) that the bytes cannot hold, so no
/// header makes the importer allocate more than the file's size justifies; files cut short;
/// non-finite or unreadable coordinates; faces with fewer than three corners or corners that
/// name a missing vertex. Throws InputError "path:line: FORMAT file: what is wrong (was X,
/// expected Y)", with a byte offset instead of a line for binary files. Formats other than OBJ,
/// OFF, PLY and STL pass unchecked.
void PrecheckMeshBytes(const std::string& path, std::string_view bytes);

}  // namespace graspsim::sim
