// The pre-check of mesh bytes (sim/mesh_precheck.h) as LoadMesh applies it: forged headers are
// refused before the importer allocates, cut files and NaN are named with their line or byte.

#include "sim/mesh_precheck.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include "sim/error.h"
#include "sim/mesh_io.h"
#include "tests/sim/mesh_test_shapes.h"
#include "tests/sim/test_support.h"

namespace graspsim::sim {
namespace {

using ::testing::HasSubstr;
using ::testing::StartsWith;
using testing::TempDir;

using testing::ErrorOf;

const std::filesystem::path kModels = "/usr/share/assimp/models";

std::string ReadAll(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// A binary little-endian PLY of the unit cube's triangles.
std::string BinaryPly(const TriangleMesh& m, long long declared_faces = -1) {
  std::string s = "ply\nformat binary_little_endian 1.0\nelement vertex " +
                  std::to_string(m.num_vertices()) +
                  "\nproperty float x\nproperty float y\nproperty float z\nelement face " +
                  std::to_string(declared_faces >= 0 ? declared_faces : m.num_triangles()) +
                  "\nproperty list uchar int vertex_indices\nend_header\n";
  for (const Eigen::Vector3d& p : m.vertices) {
    for (int k = 0; k < 3; ++k) {
      const float c = static_cast<float>(p[k]);
      s.append(reinterpret_cast<const char*>(&c), 4);
    }
  }
  for (const Eigen::Vector3i& t : m.triangles) {
    s += '\3';
    for (int k = 0; k < 3; ++k) {
      const std::int32_t i = t[k];
      s.append(reinterpret_cast<const char*>(&i), 4);
    }
  }
  return s;
}

TEST(MeshPrecheck, PassesTheWellFormedFilesOfEveryCheckedFormat) {
  const TriangleMesh box = testing::UnitCube();
  const std::pair<std::string, std::string> files[] = {
      {"box.obj", testing::Obj(box)},          {"box.off", testing::Off(box)},
      {"box.ply", testing::Ply(box)},          {"box_binary.ply", BinaryPly(box)},
      {"ascii.stl", testing::StlAscii(box)},   {"binary.stl", testing::StlBinary(box)},
  };
  for (const auto& [name, bytes] : files) {
    SCOPED_TRACE(name);
    EXPECT_NO_THROW(PrecheckMeshBytes(name, bytes));
    EXPECT_EQ(LoadMeshFromMemory(bytes, name).num_triangles(), 12);
  }
}

TEST(MeshPrecheck, RefusesHeadersThatDeclareMoreElementsThanTheFileCanHold) {
  const TriangleMesh box = testing::UnitCube();
  std::string stl = testing::StlBinary(box);
  const std::uint32_t huge = 4000000000u;
  std::memcpy(&stl[80], &huge, 4);
  std::string off = testing::Off(box);
  off.replace(off.find("8 12 0"), 6, "353535235358 12 0");
  std::string ply = testing::Ply(box);
  ply.replace(ply.find("element vertex 8"), 16, "element vertex 3500000000");
  struct Case {
    std::string name, bytes, message;
  };
  const Case cases[] = {
      {"huge.off", off,
       "huge.off:2: OFF file: header declares more than the file can hold (was 353535235358 "
       "vertices and 12 faces"},
      {"huge.ply", ply,
       "huge.ply:3: PLY file: header declares more 'vertex' elements than the file can hold (was "
       "3500000000"},
      {"huge_binary.ply", BinaryPly(box, 1000000000),
       "huge_binary.ply:7: PLY file: header declares more 'face' elements than the file can hold "
       "(was 1000000000"},
      {"huge.stl", stl,
       "huge.stl: binary STL file: cut short after triangle 12 of 4000000000 (was 684 bytes"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    EXPECT_THAT(ErrorOf([&] { PrecheckMeshBytes(c.name, c.bytes); }), StartsWith(c.message));
    // the loader refuses it the same way, before assimp reserves anything
    EXPECT_THAT(ErrorOf([&] { LoadMeshFromMemory(c.bytes, c.name); }), StartsWith(c.message));
  }
}

TEST(MeshPrecheck, NamesTheLineOfANonFiniteCoordinateInEveryTextFormat) {
  const TriangleMesh box = testing::UnitCube();
  std::string off = testing::Off(box);  // line 3 is the first vertex
  off.replace(off.find("\n0.000000 ") + 1, 8, "inf");
  std::string ply = testing::Ply(box);  // line 10 is the first vertex
  ply.replace(ply.find("end_header\n") + 11, 8, "nan");
  std::string stl = testing::StlAscii(box);
  const std::size_t vertex = stl.find("vertex ");
  stl.replace(vertex + 7, stl.find(' ', vertex + 7) - vertex - 7, "-nan");
  const int stl_line = 1 + static_cast<int>(std::count(stl.begin(), stl.begin() + vertex, '\n'));
  EXPECT_THAT(ErrorOf([&] { PrecheckMeshBytes("a.off", off); }),
              StartsWith("a.off:3: OFF file: vertex has a non-finite coordinate (was 'inf'"));
  EXPECT_THAT(ErrorOf([&] { PrecheckMeshBytes("a.ply", ply); }),
              StartsWith("a.ply:10: PLY file: vertex has a non-finite coordinate (was 'nan'"));
  EXPECT_THAT(ErrorOf([&] { PrecheckMeshBytes("a.stl", stl); }),
              StartsWith("a.stl:" + std::to_string(stl_line) +
                         ": ASCII STL file: vertex has a non-finite coordinate (was '-nan'"));
}

TEST(MeshPrecheck, NamesTheLineOfAFaceThatRefersToAMissingVertex) {
  const TriangleMesh box = testing::UnitCube();
  std::string off = testing::Off(box);  // 8 vertices: lines 3-10, faces from line 11
  off.replace(off.find("\n3 ") + 1, 3, "3 8");
  std::string ply = testing::Ply(box);  // vertices: lines 10-17, faces 0-11: lines 18-29
  ply.replace(ply.rfind("\n3 ") + 1, 3, "3 9");
  EXPECT_THAT(ErrorOf([&] { PrecheckMeshBytes("a.off", off); }),
              StartsWith("a.off:11: OFF file: face 0 refers to a missing vertex (was '8', "
                         "expected 0 to 7)"));
  EXPECT_THAT(ErrorOf([&] { PrecheckMeshBytes("a.ply", ply); }),
              StartsWith("a.ply:29: PLY file: face 11 refers to a missing vertex (was '9', "
                         "expected 0 to 7)"));
}

// Real files of assimp-testmodels (and a binary PLY sphere) cut at several points: every cut is
// named as one, with the file, the format and the line (text) or the size (binary).
TEST(LoadMesh, SaysWhereARealOffPlyOrStlFileWasCutShort) {
  const std::string models[] = {"OFF/Wuson.off", "PLY/Wuson.ply", "STL/Spider_ascii.stl",
                                "STL/Wuson.stl"};
  if (!std::filesystem::exists(kModels / models[0])) {
    GTEST_SKIP() << "assimp-testmodels is not installed (scripts/setup)";
  }
  std::vector<std::pair<std::string, std::string>> files;
  for (const std::string& m : models) {
    files.emplace_back(std::filesystem::path(m).filename().string(), ReadAll(kModels / m));
  }
  files.emplace_back("sphere_binary.ply", BinaryPly(testing::UvSphere(1.0, 20, 40)));
  TempDir dir;
  int cuts = 0;
  for (const auto& [name, bytes] : files) {
    ASSERT_GT(bytes.size(), 10000u) << name;
    ASSERT_NO_THROW(LoadMeshFromMemory(bytes, name)) << name;
    for (const double fraction : {0.1, 0.4, 0.7, 0.97}) {
      const std::string path = dir.Write(
          std::to_string(static_cast<int>(fraction * 100)) + "_" + name,
          bytes.substr(0, static_cast<std::size_t>(fraction * static_cast<double>(bytes.size()))));
      SCOPED_TRACE(path);
      const std::string message = ErrorOf([&] { LoadMesh(path); });
      EXPECT_THAT(message, StartsWith(path));
      EXPECT_THAT(message, HasSubstr(MeshFormatName(path) + " file: "));
      EXPECT_THAT(message, HasSubstr("cut short"));
      ++cuts;
    }
  }
  EXPECT_EQ(cuts, 20);
}

// An OBJ declares no counts: a cut inside a face or vertex line is refused with its line; a cut
// at a line end leaves a shorter but well-formed file, which loads (README: Meshes).
TEST(LoadMesh, RefusesARealObjCutInsideAFaceOrVertexLine) {
  const std::filesystem::path file = kModels / "OBJ/WusonOBJ.obj";
  if (!std::filesystem::exists(file)) {
    GTEST_SKIP() << "assimp-testmodels is not installed (scripts/setup)";
  }
  const std::string bytes = ReadAll(file);
  TempDir dir;
  // after the second corner of the first face line past 80% of the file (faces come last)
  const std::size_t face = bytes.find("\nf ", bytes.size() * 8 / 10) + 1;
  const std::size_t second = bytes.find(' ', bytes.find(' ', face + 2) + 1);
  const int face_line = 1 + static_cast<int>(std::count(bytes.begin(), bytes.begin() + face, '\n'));
  const std::string cut_face = dir.Write("face.obj", bytes.substr(0, second));
  EXPECT_THAT(ErrorOf([&] { LoadMesh(cut_face); }),
              StartsWith(cut_face + ":" + std::to_string(face_line) +
                         ": OBJ file: face has 2 corners (was 'f "));
  EXPECT_THAT(ErrorOf([&] { LoadMesh(cut_face); }), HasSubstr("it looks cut short"));
  // after the second coordinate of the first vertex line past 10%
  const std::size_t vertex = bytes.find("\nv ", bytes.size() / 10) + 1;
  const std::size_t y_end = bytes.find(' ', bytes.find(' ', vertex + 2) + 1);
  const std::string cut_vertex = dir.Write("vertex.obj", bytes.substr(0, y_end));
  EXPECT_THAT(ErrorOf([&] { LoadMesh(cut_vertex); }),
              HasSubstr(": OBJ file: vertex has 2 coordinates (was 'v "));
  // at the end of that face's line: fewer triangles, no error
  const std::string at_line_end = dir.Write("line_end.obj", bytes.substr(0, face));
  EXPECT_GT(LoadMesh(at_line_end).num_triangles(), 0);
  EXPECT_LT(LoadMesh(at_line_end).num_triangles(), LoadMesh(file.string()).num_triangles());
}

TEST(LoadMeshFromMemory, GivesTheFilesMeshAndNamesTheGivenName) {
  TempDir dir;
  const std::string bytes = testing::StlBinary(testing::UnitCube());
  const std::string path = dir.Write("box.stl", bytes);
  EXPECT_EQ(LoadMeshFromMemory(bytes, "box.stl").vertices, LoadMesh(path).vertices);
  EXPECT_THAT(ErrorOf([&] { LoadMeshFromMemory(bytes.substr(0, 300), "part.stl"); }),
              StartsWith("part.stl: binary STL file: cut short after triangle 4 of 12"));
  EXPECT_THAT(ErrorOf([&] { LoadMeshFromMemory("", "part.stl"); }),
              StartsWith("part.stl: file is empty"));
}

TEST(ParseByteSize, ReadsPlainBytesAndBinarySuffixes) {
  EXPECT_EQ(ParseByteSize("100000"), 100000u);
  EXPECT_EQ(ParseByteSize("512K"), 512u * 1024);
  EXPECT_EQ(ParseByteSize("2G"), 2ull * 1024 * 1024 * 1024);
  EXPECT_EQ(ParseByteSize("1.5GiB"), 3ull * 512 * 1024 * 1024);
  EXPECT_EQ(ParseByteSize("64mb"), 64ull * 1024 * 1024);
  for (const char* bad : {"", "lots", "-5M", "0", "3X", "nanG"}) {
    SCOPED_TRACE(bad);
    EXPECT_THAT(ErrorOf([&] { ParseByteSize(bad); }),
                HasSubstr("memory size '" + std::string(bad) + "' not understood"));
  }
}

TEST(DefaultMemoryLimitBytes, FollowsTheEnvironmentVariableAndRefusesABadOne) {
  const char* old = std::getenv("GRASPSIM_MEMORY_LIMIT");
  const std::string saved = old != nullptr ? old : "";
  ::setenv("GRASPSIM_MEMORY_LIMIT", "3M", 1);
  EXPECT_EQ(DefaultMemoryLimitBytes(), 3u * 1024 * 1024);
  // a 684-byte STL fits in 3 MiB, a 1 MB one (8 MB estimated) does not
  EXPECT_EQ(LoadMeshFromMemory(testing::StlBinary(testing::UnitCube()), "box.stl").num_triangles(),
            12);
  EXPECT_THAT(ErrorOf([] { LoadMeshFromMemory(std::string(1 << 20, ' '), "big.obj"); }),
              HasSubstr("big.obj: mesh too large to load"));
  ::setenv("GRASPSIM_MEMORY_LIMIT", "plenty", 1);
  EXPECT_THAT(ErrorOf([] { DefaultMemoryLimitBytes(); }),
              StartsWith("GRASPSIM_MEMORY_LIMIT: memory size 'plenty' not understood"));
  ::unsetenv("GRASPSIM_MEMORY_LIMIT");
  EXPECT_GT(DefaultMemoryLimitBytes(), 0u);  // half the available memory, known on Linux
  if (old != nullptr) ::setenv("GRASPSIM_MEMORY_LIMIT", saved.c_str(), 1);
}

}  // namespace
}  // namespace graspsim::sim
