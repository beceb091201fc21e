// End-to-end tests of `graspsim check`: the real program on files written here and on the
// shipped scenes; exit codes, text and JSON.

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "tests/cli/cli_run.h"
#include "tests/sim/mesh_test_shapes.h"

namespace graspsim {
namespace {

using nlohmann::json;
using sim::testing::TempDir;
using ::testing::HasSubstr;

using testing::CliRun;
using testing::Graspsim;
using testing::Slurp;

// A 20 x 30 x 50 mm box with every other triangle flipped, as a binary STL in millimetres.
std::string FlawedBoxStl(const TempDir& dir, bool open = false) {
  sim::TriangleMesh box = sim::testing::Box({0, 0, 0}, {20, 30, 50});
  for (int t = 0; t < 12; t += 2) sim::testing::Flip(box, t);
  if (open) box.triangles.pop_back();
  return dir.Write(open ? "open_box.stl" : "box.stl", sim::testing::StlBinary(box));
}

TEST(CheckCommand, LeavesTheThreadLibrarysWarningsOffStandardError) {
  // without a program-wide TBB limit, Embree's device (mesh orientation) set its own and TBB
  // printed "TBB Warning: The number of workers is currently limited to 1" on every check
  TempDir dir;
  const CliRun r = Graspsim(dir, "check '" + FlawedBoxStl(dir) + "' --units mm");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("usable"));
  EXPECT_THAT(r.err, ::testing::Not(HasSubstr("TBB"))) << r.err;
}

TEST(CheckCommand, ReportsARepairedBoxAsJsonAndExitsZero) {
  TempDir dir;
  const std::string file = FlawedBoxStl(dir);
  const CliRun r = Graspsim(dir, "check '" + file + "' --json --units mm");
  ASSERT_EQ(r.code, 0) << r.err;
  const json j = json::parse(r.out);
  EXPECT_EQ(j["kind"], "mesh");
  EXPECT_EQ(j["file"], file);
  EXPECT_EQ(j["units"], "mm");
  EXPECT_TRUE(j["usable"]);
  EXPECT_EQ(j["vertices"], 8);
  EXPECT_EQ(j["triangles"], 12);
  EXPECT_EQ(j["triangles_flipped"], 6);
  EXPECT_GT(j["input_topology"]["orientation_conflicts"], 0);
  EXPECT_EQ(j["orientation_conflicts"], 0);
  EXPECT_EQ(j["boundary_edges"], 0);
  EXPECT_EQ(j["non_manifold_edges"], 0);
  EXPECT_EQ(j["components"], 1);
  EXPECT_TRUE(j["closed"]);
  EXPECT_EQ(j["repair"]["vertices_welded"], 28);
  EXPECT_NEAR(j["signed_volume_m3"].get<double>(), 0.02 * 0.03 * 0.05, 1e-12);
  EXPECT_EQ(j["mass"]["center_of_mass_of"], "solid");
  const std::vector<double> com = j["mass"]["center_of_mass_m"];
  EXPECT_NEAR(com[0], 0.010, 1e-9);
  EXPECT_NEAR(com[1], 0.015, 1e-9);
  EXPECT_NEAR(com[2], 0.025, 1e-9);
  EXPECT_NEAR(j["mass"]["r_max_m"].get<double>(),
              0.5 * std::sqrt(0.02 * 0.02 + 0.03 * 0.03 + 0.05 * 0.05), 1e-9);
  EXPECT_TRUE(j["warnings"].empty());
}

TEST(CheckCommand, PrintsAReadableReportWithUnits) {
  TempDir dir;
  const CliRun r = Graspsim(dir, "check '" + FlawedBoxStl(dir) + "' --units mm");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("(units mm)"));
  EXPECT_THAT(r.out, HasSubstr("8 vertices, 12 triangles, 1 component"));
  EXPECT_THAT(r.out, HasSubstr("6 triangles flipped outward"));
  EXPECT_THAT(r.out, HasSubstr("volume        3e-05 m^3"));
  EXPECT_THAT(r.out, HasSubstr("size 20 x 30 x 50 mm"));
  EXPECT_THAT(r.out, HasSubstr("  usable"));
}

TEST(CheckCommand, WarnsAboutAnOpenMeshButAcceptsIt) {
  TempDir dir;
  const CliRun r = Graspsim(dir, "check '" + FlawedBoxStl(dir, true) + "' --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const json j = json::parse(r.out);
  EXPECT_EQ(j["boundary_edges"], 3);
  EXPECT_FALSE(j["closed"]);
  EXPECT_EQ(j["mass"]["center_of_mass_of"], "surface");
  ASSERT_FALSE(j["warnings"].empty());
  EXPECT_THAT(j["warnings"][0].get<std::string>(), HasSubstr("3 boundary edges"));
}

TEST(CheckCommand, RefusesAnUnreadableFileWithItsNameAndExitCodeTwo) {
  TempDir dir;
  const std::string file = dir.Write("broken.stl", "solid nothing here\nthis is not STL\n");
  const CliRun text = Graspsim(dir, "check '" + file + "'");
  EXPECT_EQ(text.code, 2);
  EXPECT_THAT(text.err, HasSubstr(file + ":2: ASCII STL file: "));
  const CliRun js = Graspsim(dir, "check '" + file + "' --json");
  EXPECT_EQ(js.code, 2);
  const json j = json::parse(js.out);
  EXPECT_FALSE(j["usable"]);
  EXPECT_THAT(j["error"].get<std::string>(), HasSubstr(file));
  const CliRun missing = Graspsim(dir, "check '" + dir.File("nowhere.obj") + "'");
  EXPECT_EQ(missing.code, 2);
  EXPECT_THAT(missing.err, HasSubstr("nowhere.obj: no such file"));
}

TEST(CheckCommand, ExitsOneWhenNoTriangleSurvivesRepair) {
  TempDir dir;
  // two collinear triangles: they read fine but have no area
  const std::string file =
      dir.Write("flat.obj", "v 0 0 0\nv 1 0 0\nv 2 0 0\nv 3 0 0\nf 1 2 3\nf 2 3 4\n");
  const CliRun r = Graspsim(dir, "check '" + file + "' --json");
  EXPECT_EQ(r.code, 1);
  const json j = json::parse(r.out);
  EXPECT_FALSE(j["usable"]);
  EXPECT_EQ(j["repair"]["degenerate_triangles_removed"], 2);
  EXPECT_EQ(r.err, "") << "the JSON report says it once";
  const CliRun text = Graspsim(dir, "check '" + file + "'");
  EXPECT_EQ(text.code, 1);
  EXPECT_THAT(text.out, HasSubstr("not usable"));
  EXPECT_THAT(text.err, HasSubstr(file + ": not usable"));
}

TEST(CheckCommand, RejectsAnUnknownUnit) {
  TempDir dir;
  const CliRun r = Graspsim(dir, "check '" + FlawedBoxStl(dir) + "' --units furlong");
  EXPECT_EQ(r.code, 2);
  EXPECT_THAT(r.err, HasSubstr("was 'furlong', expected m, cm, mm or inch"));
}

TEST(CheckCommand, ChecksEveryMeshOfAShippedScene) {
  TempDir dir;
  const std::string scene = std::string(GRASPSIM_SOURCE_DIR) + "/scenes/cem_box.yaml";
  const CliRun r = Graspsim(dir, "check '" + scene + "' --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const json j = json::parse(r.out);
  EXPECT_EQ(j["kind"], "scene");
  EXPECT_EQ(j["units"], "mm");
  EXPECT_TRUE(j["usable"]);
  ASSERT_GE(j["meshes"].size(), 2u);
  EXPECT_EQ(j["meshes"][0]["role"], "part");
  for (const json& m : j["meshes"]) {
    EXPECT_TRUE(m["usable"]) << m["file"];
    EXPECT_EQ(m["orientation_conflicts"], 0) << m["file"];
    if (m["closed"]) {
      EXPECT_GT(m["signed_volume_m3"].get<double>(), 0) << m["file"];
    }
  }
  const CliRun text = Graspsim(dir, "check '" + scene + "'");
  EXPECT_EQ(text.code, 0);
  EXPECT_THAT(text.out, HasSubstr("scene 'cem_box'"));
  EXPECT_THAT(text.out, HasSubstr("obstacle 'bracket'"));
}

TEST(CheckCommand, ReportsABadSceneWithFileAndLine) {
  TempDir dir;
  const std::string scene = dir.Write("bad.yaml", "part:\n  mesh: box.stl\n  colour: red\n");
  FlawedBoxStl(dir);
  const CliRun r = Graspsim(dir, "check '" + scene + "'");
  EXPECT_EQ(r.code, 2);
  EXPECT_THAT(r.err, HasSubstr(scene + ":3"));
  const CliRun units = Graspsim(dir, "check '" + scene + "' --units mm");
  EXPECT_EQ(units.code, 2);
  EXPECT_THAT(units.err, HasSubstr("--units applies to mesh files"));
}

}  // namespace
}  // namespace graspsim
