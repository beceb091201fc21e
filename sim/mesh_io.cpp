#include "sim/mesh_io.h"

#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <fcntl.h>
#include <sys/mman.h>
#include <unistd.h>

#include <algorithm>
#include <assimp/Importer.hpp>
#include <cctype>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <cmath>
#include <filesystem>
#include <functional>
#include <fstream>
#include <limits>
#include <new>
#include <optional>
#include <sstream>
#include <string_view>
#include <system_error>
#include <utility>

#include "sim/error.h"
#include "sim/mesh_precheck.h"
#include "sim/mesh_sandbox.h"

namespace graspsim::sim {
namespace {

constexpr const char* kMemoryLimitVariable = "GRASPSIM_MEMORY_LIMIT";

std::string Lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

// Throws "path: message" (no line: assimp does not tell it). Kept out of line: GCC 12 warns
// falsely (-Wrestrict) when InputError's file:line constructor is inlined here.
[[noreturn]] void ThrowAt(const std::string& path, const std::string& message) {
  throw InputError(path + ": " + message);
}

// The first number in a file, or nothing ("max" and missing files give nothing).
std::optional<std::size_t> ReadNumber(const char* path) {
  std::ifstream in(path);
  std::size_t value = 0;
  if (in >> value) return value;
  return std::nullopt;
}

// Bytes available for new allocations: the kernel's MemAvailable, lowered to what is left under
// the memory limit of our cgroup (v2 or v1) when there is one (0 when nothing is known).
std::size_t AvailableMemoryBytes() {
  std::size_t available = 0;
  {
    std::ifstream meminfo("/proc/meminfo");
    std::string key, unit;
    std::size_t kib = 0;
    while (meminfo >> key >> kib >> unit) {
      if (key == "MemAvailable:") {
        available = kib * 1024;
        break;
      }
    }
  }
  const std::pair<const char*, const char*> cgroups[] = {
      {"/sys/fs/cgroup/memory.max", "/sys/fs/cgroup/memory.current"},
      {"/sys/fs/cgroup/memory/memory.limit_in_bytes",
       "/sys/fs/cgroup/memory/memory.usage_in_bytes"}};
  for (const auto& [limit_file, usage_file] : cgroups) {
    const std::optional<std::size_t> limit = ReadNumber(limit_file);
    const std::optional<std::size_t> usage = ReadNumber(usage_file);
    if (!limit || !usage) continue;
    const std::size_t left = *limit > *usage ? *limit - *usage : 0;
    available = available == 0 ? left : std::min(available, left);
    break;
  }
  return available;
}

// Peak bytes needed to import a file of this size: assimp's scene (unshared vertices with
// normals, one heap block per face) plus our soup and the welding tables, about 250 bytes per
// triangle, i.e. 5x a binary STL (50 bytes per triangle); text formats take more bytes per
// triangle in the file, so 8x the file size bounds both. Zip containers get a larger factor.
std::size_t EstimatedPeakBytes(const std::filesystem::path& path, std::uintmax_t file_size) {
  const std::string ext = Lower(path.extension().string());
  const std::uintmax_t factor = (ext == ".3mf" || ext == ".zae" || ext == ".amf") ? 40 : 8;
  const std::uintmax_t max = std::numeric_limits<std::size_t>::max() / factor;
  return file_size > max ? std::numeric_limits<std::size_t>::max()
                         : static_cast<std::size_t>(file_size * factor);
}

std::string Megabytes(std::size_t bytes) {
  std::ostringstream s;
  s.precision(1);
  s << std::fixed << static_cast<double>(bytes) / (1024.0 * 1024.0) << " MiB";
  return s.str();
}

// Appends the triangles of every mesh under `node` to `out`, transformed by the accumulated
// node transform and scaled to metres.
void AppendNode(const std::string& path, const aiScene& scene, const aiNode& node,
                const aiMatrix4x4& parent, double scale, TriangleMesh& out, int depth) {
  if (depth > 1000) ThrowAt(path, "node hierarchy deeper than 1000 levels");
  const aiMatrix4x4 X = parent * node.mTransformation;
  // a mirroring transform reverses the winding; swap two corners to keep it
  const bool mirrored = X.Determinant() < 0;
  for (unsigned k = 0; k < node.mNumMeshes; ++k) {
    const unsigned mesh_index = node.mMeshes[k];
    if (mesh_index >= scene.mNumMeshes) {
      ThrowAt(path, "node '" + std::string(node.mName.C_Str()) +
                        "' refers to a missing mesh (was index " + std::to_string(mesh_index) +
                        ", expected < " + std::to_string(scene.mNumMeshes) + ")");
    }
    const aiMesh& mesh = *scene.mMeshes[mesh_index];
    const std::size_t base = out.vertices.size();
    if (base + mesh.mNumVertices > static_cast<std::size_t>(std::numeric_limits<int>::max())) {
      ThrowAt(path, "more than 2^31 vertices (expected fewer)");
    }
    out.vertices.reserve(base + mesh.mNumVertices);
    for (unsigned v = 0; v < mesh.mNumVertices; ++v) {
      const aiVector3D p = X * mesh.mVertices[v];
      const Eigen::Vector3d p_MV(scale * p.x, scale * p.y, scale * p.z);
      if (!p_MV.allFinite()) {
        std::ostringstream s;
        s << "vertex " << v << " of mesh " << mesh_index;
        if (mesh.mName.length > 0) s << " '" << mesh.mName.C_Str() << "'";
        s << " has a non-finite coordinate (was " << mesh.mVertices[v].x << " "
          << mesh.mVertices[v].y << " " << mesh.mVertices[v].z << ", expected finite numbers)";
        ThrowAt(path, s.str());
      }
      out.vertices.push_back(p_MV);
    }
    out.triangles.reserve(out.triangles.size() + mesh.mNumFaces);
    for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
      const aiFace& face = mesh.mFaces[f];
      if (face.mNumIndices != 3) continue;  // points and lines (polygons were triangulated)
      Eigen::Vector3i t;
      for (int c = 0; c < 3; ++c) {
        const unsigned i = face.mIndices[c];
        if (i >= mesh.mNumVertices) {
          ThrowAt(path, "face " + std::to_string(f) + " of mesh " + std::to_string(mesh_index) +
                            " refers to a missing vertex (was " + std::to_string(i) +
                            ", expected < " + std::to_string(mesh.mNumVertices) + ")");
        }
        t[c] = static_cast<int>(base + i);
      }
      if (mirrored) std::swap(t[1], t[2]);
      out.triangles.push_back(t);
    }
  }
  for (unsigned c = 0; c < node.mNumChildren; ++c) {
    if (node.mChildren[c] != nullptr) {
      AppendNode(path, scene, *node.mChildren[c], X, scale, out, depth + 1);
    }
  }
}

// A read-only view of a whole file (mmap), unmapped on destruction.
class MappedFile {
 public:
  MappedFile(const std::string& path, std::size_t size) : size_(size) {
    const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) ThrowAt(path, "cannot open the file (" + std::string(std::strerror(errno)) + ")");
    void* data = ::mmap(nullptr, size, PROT_READ, MAP_PRIVATE, fd, 0);
    const int map_errno = errno;
    ::close(fd);
    if (data == MAP_FAILED) {
      ThrowAt(path, "cannot read the file (" + std::string(std::strerror(map_errno)) + ")");
    }
    data_ = data;
  }
  ~MappedFile() { ::munmap(data_, size_); }
  MappedFile(const MappedFile&) = delete;
  MappedFile& operator=(const MappedFile&) = delete;
  std::string_view bytes() const { return {static_cast<const char*>(data_), size_}; }

 private:
  void* data_ = nullptr;
  std::size_t size_ = 0;
};

std::size_t MemoryLimit(const LoadOptions& options) {
  return options.memory_limit_bytes > 0 ? options.memory_limit_bytes : DefaultMemoryLimitBytes();
}

// Refuses a file of `size` bytes whose estimated peak memory exceeds the limit.
void CheckMemory(const std::string& path, std::uintmax_t size, const LoadOptions& options) {
  const std::size_t limit = MemoryLimit(options);
  const std::size_t needed = EstimatedPeakBytes(path, size);
  if (limit > 0 && needed > limit) {
    ThrowAt(path, "mesh too large to load (a " + Megabytes(static_cast<std::size_t>(size)) +
                      " file needs about " + Megabytes(needed) + " of memory, the limit is " +
                      Megabytes(limit) + "; see " + kMemoryLimitVariable + ")");
  }
}

// The importer as LoadMesh uses it: only linear-time steps, no vertex joining (RepairMesh welds
// with a hash grid), no normals; a skeleton without geometry must not become a mesh of bones.
constexpr unsigned kImportSteps = aiProcess_Triangulate | aiProcess_ValidateDataStructure;

void ConfigureImporter(Assimp::Importer& importer) {
  importer.SetPropertyBool(AI_CONFIG_IMPORT_NO_SKELETON_MESHES, true);
}

// The merged triangle soup of an imported scene (nullptr: the importer's error).
TriangleMesh ToTriangleMesh(const std::string& path, const Assimp::Importer& importer,
                            const aiScene* scene, const LoadOptions& options) {
  const std::string format = MeshFormatName(path);
  if (scene == nullptr) {
    std::string why = importer.GetErrorString();
    if (why.empty()) why = "unknown reason";
    // assimp's validation of a file without surfaces, in our words with assimp's as the detail
    if (why.find("contains no faces") != std::string::npos ||
        why.find("contains no vertices") != std::string::npos ||
        why.find("mNumMeshes is 0") != std::string::npos) {
      ThrowAt(path, format + " file has no triangles (expected a surface; assimp: " + why + ")");
    }
    const std::string ext = std::filesystem::path(path).extension().string();
    if (!importer.IsExtensionSupported(ext)) {
      ThrowAt(path, "not a mesh format graspsim reads (was '" + ext +
                        "', expected STL, OBJ, PLY, OFF, glTF, COLLADA, 3MF or another format "
                        "assimp reads; assimp: " + why + ")");
    }
    // under the sandbox's memory limit assimp catches std::bad_alloc itself
    if (why.find("bad_alloc") != std::string::npos) throw std::bad_alloc();
    ThrowAt(path, "cannot read the " + format + " file (assimp: " + why + ")");
  }
  if ((scene->mFlags & AI_SCENE_FLAGS_INCOMPLETE) != 0 || scene->mNumMeshes == 0) {
    ThrowAt(path, format + " file has no meshes (expected at least one triangle)");
  }
  TriangleMesh mesh;
  if (scene->mRootNode != nullptr) {
    AppendNode(path, *scene, *scene->mRootNode, aiMatrix4x4(), options.unit_scale, mesh, 0);
  }
  if (mesh.triangles.empty()) {
    ThrowAt(path, format + " file has no triangles (only points or lines; expected a surface)");
  }
  return mesh;
}

// Runs `import` in a child process under the memory and time limits (or here, unless isolated).
TriangleMesh Sandboxed(const std::string& path, std::uintmax_t size, const LoadOptions& options,
                       const std::function<TriangleMesh()>& import) {
  if (!options.isolate) return import();
  SandboxLimits limits;
  limits.memory_bytes = MemoryLimit(options);
  limits.cpu_seconds = options.time_limit_s > 0
                           ? options.time_limit_s
                           : 2.0 + static_cast<double>(size) / 1e6;
  return RunInSandbox(path, MeshFormatName(path), limits, import);
}

TriangleMesh Import(const std::string& path, const LoadOptions& options) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path file(path);
  if (!fs::exists(file, ec)) ThrowAt(path, "no such file");
  if (fs::is_directory(file, ec)) ThrowAt(path, "is a directory, expected a mesh file");
  const std::uintmax_t size = fs::file_size(file, ec);
  if (ec) ThrowAt(path, "cannot read the file (" + ec.message() + ")");
  if (size == 0) ThrowAt(path, "file is empty (expected a mesh)");
  CheckMemory(path, size, options);
  {
    const MappedFile mapped(path, static_cast<std::size_t>(size));
    PrecheckMeshBytes(path, mapped.bytes());
  }
  return Sandboxed(path, size, options, [&] {
    Assimp::Importer importer;
    ConfigureImporter(importer);
    const aiScene* scene = importer.ReadFile(path, kImportSteps);
    return ToTriangleMesh(path, importer, scene, options);
  });
}

TriangleMesh ImportFromMemory(std::string_view bytes, const std::string& name,
                              const LoadOptions& options) {
  if (bytes.empty()) ThrowAt(name, "file is empty (expected a mesh)");
  CheckMemory(name, bytes.size(), options);
  PrecheckMeshBytes(name, bytes);
  std::string hint = std::filesystem::path(name).extension().string();
  if (!hint.empty()) hint.erase(0, 1);
  return Sandboxed(name, bytes.size(), options, [&] {
    Assimp::Importer importer;
    ConfigureImporter(importer);
    const aiScene* scene =
        importer.ReadFileFromMemory(bytes.data(), bytes.size(), kImportSteps, hint.c_str());
    return ToTriangleMesh(name, importer, scene, options);
  });
}

// Runs an import with our exceptions only: out of memory and assimp's own exceptions become
// InputError naming the file.
template <typename ImportFunction>
TriangleMesh Guarded(const std::string& path, const LoadOptions& options, ImportFunction import) {
  if (!(std::isfinite(options.unit_scale) && options.unit_scale > 0)) {
    std::ostringstream s;
    s << "unit scale should be finite and > 0 (was " << options.unit_scale << ")";
    ThrowAt(path, s.str());
  }
  try {
    return import();
  } catch (const std::bad_alloc&) {
    ThrowAt(path, "out of memory while loading the mesh (file too large)");
  } catch (const InputError&) {
    throw;
  } catch (const std::exception& e) {
    // assimp throws DeadlyImportError and friends through ReadFile only in odd builds
    ThrowAt(path, "cannot read the " + MeshFormatName(path) + " file (" + e.what() + ")");
  }
}

}  // namespace

std::size_t ParseByteSize(const std::string& text) {
  const auto bad = [&] {
    throw InputError("memory size '" + text +
                     "' not understood (expected a number of bytes with an optional K, M, G or T "
                     "suffix, e.g. 512M or 2G)");
  };
  std::size_t used = 0;
  double value = 0;
  try {
    value = std::stod(text, &used);
  } catch (const std::exception&) {
    bad();
  }
  std::string suffix = Lower(text.substr(used));
  if (suffix.size() > 1 && suffix.back() == 'b') suffix.pop_back();  // "MB", "GiB"
  if (suffix.size() > 1 && suffix.back() == 'i') suffix.pop_back();
  double unit = 1;
  if (suffix == "k") unit = 1024.0;
  else if (suffix == "m") unit = 1024.0 * 1024;
  else if (suffix == "g") unit = 1024.0 * 1024 * 1024;
  else if (suffix == "t") unit = 1024.0 * 1024 * 1024 * 1024;
  else if (!suffix.empty() && suffix != "b") bad();
  const double bytes = value * unit;
  if (!(std::isfinite(bytes) && bytes >= 1 &&
        bytes < static_cast<double>(std::numeric_limits<std::size_t>::max()))) {
    bad();
  }
  return static_cast<std::size_t>(bytes);
}

std::size_t DefaultMemoryLimitBytes() {
  if (const char* value = std::getenv(kMemoryLimitVariable); value != nullptr && *value != 0) {
    try {
      return ParseByteSize(value);
    } catch (const InputError& e) {
      throw InputError(std::string(kMemoryLimitVariable) + ": " + e.what());
    }
  }
  return AvailableMemoryBytes() / 2;
}

double UnitScale(const std::string& unit_name) {
  const std::string u = Lower(unit_name);
  if (u == "m" || u == "metre" || u == "meter" || u == "metres" || u == "meters") return 1.0;
  if (u == "cm" || u == "centimetre" || u == "centimeter" || u == "centimetres" ||
      u == "centimeters") {
    return 0.01;
  }
  if (u == "mm" || u == "millimetre" || u == "millimeter" || u == "millimetres" ||
      u == "millimeters") {
    return 0.001;
  }
  if (u == "in" || u == "inch" || u == "inches") return 0.0254;
  throw InputError("unknown length unit (was '" + unit_name + "', expected m, cm, mm or inch)");
}

TriangleMesh LoadMesh(const std::string& path, const LoadOptions& options) {
  return Guarded(path, options, [&] { return Import(path, options); });
}

TriangleMesh LoadMeshFromMemory(std::string_view bytes, const std::string& name,
                                const LoadOptions& options) {
  return Guarded(name, options, [&] { return ImportFromMemory(bytes, name, options); });
}

TriangleMesh LoadMesh(const std::string& path, double unit_scale) {
  LoadOptions options;
  options.unit_scale = unit_scale;
  return LoadMesh(path, options);
}

bool IsMeshFileExtension(const std::string& path) {
  const std::string ext = std::filesystem::path(path).extension().string();
  if (ext.empty()) return false;
  Assimp::Importer importer;
  return importer.IsExtensionSupported(ext);
}

}  // namespace graspsim::sim
