#include "sim/mesh_io.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "sim/error.h"
#include "sim/mass_properties.h"
#include "sim/mesh_repair.h"
#include "sim/mesh_topology.h"
#include "tests/sim/mesh_test_shapes.h"
#include "tests/sim/test_support.h"

namespace graspsim::sim {
namespace {

using testing::Box;
using ::testing::HasSubstr;
using ::testing::StartsWith;
using testing::TempDir;

using testing::ErrorOf;

std::string Base64(const std::string& bytes) {
  static const char* kAlphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  for (std::size_t i = 0; i < bytes.size(); i += 3) {
    std::uint32_t v = static_cast<unsigned char>(bytes[i]) << 16;
    if (i + 1 < bytes.size()) v |= static_cast<unsigned char>(bytes[i + 1]) << 8;
    if (i + 2 < bytes.size()) v |= static_cast<unsigned char>(bytes[i + 2]);
    out += kAlphabet[(v >> 18) & 63];
    out += kAlphabet[(v >> 12) & 63];
    out += i + 1 < bytes.size() ? kAlphabet[(v >> 6) & 63] : '=';
    out += i + 2 < bytes.size() ? kAlphabet[v & 63] : '=';
  }
  return out;
}

TEST(LoadMesh, EveryFormatGivesTheSameOutwardBox) {
  // 20 x 30 x 50 mm box written in millimetres, loaded with the mm scale
  const TriangleMesh box = Box({0, 0, 0}, {20, 30, 50});
  TempDir dir;
  const std::vector<std::string> files = {
      dir.Write("box_ascii.stl", testing::StlAscii(box)),
      dir.Write("box_binary.stl", testing::StlBinary(box)), dir.Write("box.obj", testing::Obj(box)),
      dir.Write("box.ply", testing::Ply(box)), dir.Write("box.off", testing::Off(box))};
  for (const std::string& file : files) {
    SCOPED_TRACE(file);
    TriangleMesh m = LoadMesh(file, UnitScale("mm"));
    RepairMesh(m);
    EXPECT_EQ(m.num_vertices(), 8);
    EXPECT_EQ(m.num_triangles(), 12);
    EXPECT_TRUE(AnalyzeTopology(m).closed());
    const MassProperties mp = ComputeMassProperties(m, true);
    EXPECT_NEAR(mp.signed_volume, 0.02 * 0.03 * 0.05, 1e-12);  // winding kept: positive
    EXPECT_NEAR((mp.bounds.max - Eigen::Vector3d(0.02, 0.03, 0.05)).norm(), 0, 1e-9);
    EXPECT_NEAR(mp.bounds.min.norm(), 0, 1e-12);
  }
}

TEST(LoadMesh, TriangulatesPolygonsAndMergesAllObjectsOfAFile) {
  // two unit cubes made of quads, as two objects of one OBJ file
  const std::string quads =
      "o first\n"
      "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\n"
      "f 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 4 8 7 3\nf 1 5 8 4\nf 2 3 7 6\n"
      "o second\n"
      "v 5 0 0\nv 6 0 0\nv 6 1 0\nv 5 1 0\nv 5 0 1\nv 6 0 1\nv 6 1 1\nv 5 1 1\n"
      "f 9 12 11 10\nf 13 14 15 16\nf 9 10 14 13\nf 12 16 15 11\nf 9 13 16 12\nf 10 11 15 14\n";
  TempDir dir;
  TriangleMesh m = LoadMesh(dir.Write("two_cubes.obj", quads));
  RepairMesh(m);
  EXPECT_EQ(m.num_triangles(), 24);
  EXPECT_EQ(AnalyzeTopology(m).components, 2);
  EXPECT_NEAR(ComputeMassProperties(m, true).signed_volume, 2.0, 1e-12);
}

TEST(LoadMesh, AppliesNodeTransformsAndKeepsMirroredInstancesOutward) {
  // one outward unit cube (12 triangles) instanced by three glTF nodes: translated by (10,0,0),
  // scaled by 2, and mirrored in x about the origin
  const TriangleMesh cube = testing::UnitCube();
  std::string bytes;
  for (const Eigen::Vector3d& p : cube.vertices) {
    for (int k = 0; k < 3; ++k) {
      const float f = static_cast<float>(p[k]);
      bytes.append(reinterpret_cast<const char*>(&f), 4);
    }
  }
  for (const Eigen::Vector3i& t : cube.triangles) {
    for (int k = 0; k < 3; ++k) {
      const std::uint16_t i = static_cast<std::uint16_t>(t[k]);
      bytes.append(reinterpret_cast<const char*>(&i), 2);
    }
  }
  const std::string gltf = R"({
  "asset": {"version": "2.0"},
  "scene": 0,
  "scenes": [{"nodes": [0, 1, 2]}],
  "nodes": [{"mesh": 0, "translation": [10, 0, 0]},
            {"mesh": 0, "scale": [2, 2, 2]},
            {"mesh": 0, "scale": [-1, 1, 1]}],
  "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "indices": 1}]}],
  "buffers": [{"byteLength": 168, "uri": "data:application/octet-stream;base64,)" +
                           Base64(bytes) + R"("}],
  "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 96},
                  {"buffer": 0, "byteOffset": 96, "byteLength": 72}],
  "accessors": [{"bufferView": 0, "componentType": 5126, "count": 8, "type": "VEC3",
                 "min": [0, 0, 0], "max": [1, 1, 1]},
                {"bufferView": 1, "componentType": 5123, "count": 36, "type": "SCALAR"}]
})";
  ASSERT_EQ(bytes.size(), 168u);
  TempDir dir;
  TriangleMesh m = LoadMesh(dir.Write("cubes.gltf", gltf));
  ASSERT_EQ(m.num_triangles(), 36);
  const MassProperties mp = ComputeMassProperties(m, true);
  EXPECT_NEAR(mp.signed_volume, 1.0 + 8.0 + 1.0, 1e-6);  // every instance outward
  EXPECT_NEAR(mp.bounds.min.x(), -1.0, 1e-6);
  EXPECT_NEAR(mp.bounds.max.x(), 11.0, 1e-6);
  EXPECT_NEAR(mp.bounds.max.z(), 2.0, 1e-6);
}

TEST(UnitScale, KnowsMetricAndInchNames) {
  EXPECT_EQ(UnitScale("m"), 1.0);
  EXPECT_EQ(UnitScale("cm"), 0.01);
  EXPECT_EQ(UnitScale("MM"), 0.001);
  EXPECT_EQ(UnitScale("millimetres"), 0.001);
  EXPECT_EQ(UnitScale("inch"), 0.0254);
  EXPECT_EQ(UnitScale("in"), 0.0254);
  EXPECT_THAT(ErrorOf([] { UnitScale("furlong"); }),
              HasSubstr("was 'furlong', expected m, cm, mm or inch"));
}

TEST(LoadMesh, NamesTheFileAndTheReasonForEveryBadInput) {
  TempDir dir;
  const TriangleMesh box = testing::UnitCube();
  std::string nan_stl = testing::StlBinary(box);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  std::memcpy(&nan_stl[84 + 12], &nan, 4);  // x of the first vertex of the first facet
  std::string inf_stl = testing::StlBinary(box);
  const float inf = std::numeric_limits<float>::infinity();
  std::memcpy(&inf_stl[84 + 12 + 4], &inf, 4);
  struct Case {
    std::string path;
    std::string reason;
  };
  // where: "path: " or "path:line: " as the message starts
  struct Located {
    std::string path;
    std::string where;
    std::string reason;
  };
  const std::string d = dir.path();
  const std::vector<Located> cases = {
      {dir.File("missing.stl"), "", "no such file"},
      {dir.Write("empty.stl", ""), "", "file is empty"},
      {dir.Write("garbage.stl", "this is not a mesh at all, just some words\n"), "",
       "binary STL file: shorter than its 84-byte header (was 43 bytes"},
      {dir.Write("garbage.obj", std::string("\x01\x02\x03\xff\xfe", 5)), "",
       "cannot read the OBJ file (assimp: "},
      {dir.Write("mesh.xyzzy", "v 0 0 0\n"), "",
       "not a mesh format graspsim reads (was '.xyzzy', expected STL, OBJ"},
      {dir.Write("nan.stl", nan_stl), "",
       "binary STL file: triangle 0 has a non-finite coordinate (was nan at byte 96"},
      {dir.Write("inf.stl", inf_stl), "",
       "binary STL file: triangle 0 has a non-finite coordinate (was inf at byte 100"},
      {dir.Write("points.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\np 1 2 3\n"), "",
       "OBJ file has no triangles"},
      {dir.Write("lines.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nl 1 2 3\n"), "",
       "OBJ file has no triangles"},
      {dir.Write("truncated.off", "OFF\n8 2 0\n0 0 0\n1 0 0\n0 1 0\n"), ":2",
       "OFF file: header declares more than the file can hold (was 8 vertices and 2 faces"},
      {dir.Write("cut.off", "OFF\n4 2 0\n0.0 0.0 0.0\n1.0 0.0 0.0\n0.0 1.0 0.0\n0.0 0.0 1.0\n3 0 1 2\n3 0 1"),
       ":8", "OFF file: face 1 lists 2 of its 3 corners (was '3 0 1', expected 3; the file "
             "ends in this line: it looks cut short)"},
      {dir.Write("bad_index.obj", "v 0 0 0\nv 1 0 0\nf 1 2 9\n"), ":3",
       "OBJ file: face refers to a missing vertex (was 9, expected 1 to 2"},
      {dir.Write("nan.obj", "v nan 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n"), ":1",
       "OBJ file: vertex has a non-finite coordinate (was 'nan', expected a finite number)"},
      {dir.Write("cut.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2"), ":4",
       "OBJ file: face has 2 corners (was 'f 1 2', expected at least 3; the file ends in this "
       "line: it looks cut short)"},
      {dir.Write("truncated.stl", testing::StlBinary(box).substr(0, 200)), "",
       "binary STL file: cut short after triangle 2 of 12 (was 200 bytes, expected 84 + 50 x 12 "
       "= 684)"},
      {d, "", "is a directory"},
  };
  for (const Located& c : cases) {
    SCOPED_TRACE(c.path);
    const std::string message = ErrorOf([&] { LoadMesh(c.path); });
    ASSERT_FALSE(message.empty()) << "loaded without error";
    EXPECT_THAT(message, StartsWith(c.path + c.where + ": "));
    EXPECT_THAT(message, HasSubstr(c.reason));
  }
}

TEST(LoadMesh, RefusesAFileThatWouldNotFitTheMemoryLimit) {
  TempDir dir;
  const std::string path = dir.Write("box.stl", testing::StlBinary(testing::UnitCube()));
  LoadOptions options;
  options.memory_limit_bytes = 1000;  // the 684-byte file needs about 5.5 kB
  EXPECT_THAT(ErrorOf([&] { LoadMesh(path, options); }),
              HasSubstr(path + ": mesh too large to load"));
  options.memory_limit_bytes = 1 << 20;
  EXPECT_EQ(LoadMesh(path, options).num_triangles(), 12);
}

TEST(LoadMesh, RejectsANonPositiveUnitScale) {
  TempDir dir;
  const std::string path = dir.Write("box.stl", testing::StlBinary(testing::UnitCube()));
  EXPECT_THAT(ErrorOf([&] { LoadMesh(path, 0.0); }),
              HasSubstr("unit scale should be finite and > 0"));
  EXPECT_THAT(ErrorOf([&] { LoadMesh(path, std::nan("")); }), HasSubstr(path));
}

TEST(IsMeshFileExtension, KnowsCommonMeshFormatsButNotYaml) {
  for (const char* name :
       {"a.stl", "a.STL", "a.obj", "a.ply", "a.off", "a.dae", "a.gltf", "a.glb", "a.3mf"}) {
    EXPECT_TRUE(IsMeshFileExtension(name)) << name;
  }
  EXPECT_FALSE(IsMeshFileExtension("scene.yaml"));
  EXPECT_FALSE(IsMeshFileExtension("noextension"));
}

}  // namespace
}  // namespace graspsim::sim
