// graspsim shake: runs on a real plan's grasps.json, prints the table, writes the outcomes back
// (the rest of the file unchanged) and a strip picture of each shaken grasp beside it, and
// rejects bad input with exit code 2.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <string>

namespace {

namespace fs = std::filesystem;

struct Outcome {
  int code;
  std::string out;
};

Outcome Shell(const std::string& command) {
  Outcome r{0, ""};
  FILE* pipe = popen((command + " 2>&1").c_str(), "r");
  char buf[4096];
  while (std::fgets(buf, sizeof buf, pipe)) r.out += buf;
  const int status = pclose(pipe);
  r.code = WEXITSTATUS(status);
  return r;
}

std::string Read(const fs::path& p) {
  std::ifstream in(p);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

// Plans 40 samples of the shipped cylinder into a fresh folder `name` under the temp folder (no
// pictures); returns the path of its grasps.json.
fs::path PlanCylinder(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / name;
  fs::remove_all(dir);
  const std::string scene = std::string(GRASPSIM_SOURCE_DIR) + "/scenes/cylinder.yaml";
  const Outcome plan = Shell(std::string(GRASPSIM_BINARY) + " plan " + scene + " -o " +
                             dir.string() + " --grasps 40 --point 0.035,0,0.09 -q --no-png");
  EXPECT_EQ(plan.code, 0) << plan.out;
  return dir / "grasps.json";
}

TEST(ShakeCli, ShakesTheTopGraspsAndWritesTheOutcomesBack) {
  const fs::path grasps = PlanCylinder("graspsim_shake_cli_test");
  ASSERT_TRUE(fs::exists(grasps));
  const fs::path dir = grasps.parent_path();
  const std::string bin = GRASPSIM_BINARY;
  const nlohmann::json before = nlohmann::json::parse(Read(grasps));

  const Outcome shake = Shell(bin + " shake " + grasps.string() + " --top 2");
  ASSERT_EQ(shake.code, 0) << shake.out;
  EXPECT_NE(shake.out.find("slip_mm"), std::string::npos) << shake.out;
  EXPECT_NE(shake.out.find("of 2"), std::string::npos) << shake.out;

  const nlohmann::json after = nlohmann::json::parse(Read(grasps));
  ASSERT_EQ(after["grasps"].size(), before["grasps"].size());
  int shaken = 0;
  for (std::size_t i = 0; i < after["grasps"].size(); ++i) {
    nlohmann::json a = after["grasps"][i], b = before["grasps"][i];
    if (!a["shake"].is_null()) {
      ++shaken;
      EXPECT_TRUE(a["shake"]["passed"].is_boolean());
      EXPECT_GE(a["shake"]["slip_m"].get<double>(), 0);
      // a failed grasp says when it fell, a passed one does not
      EXPECT_EQ(a["shake"]["passed"].get<bool>(), a["shake"]["time_to_fall_s"].is_null());
      // its strip beside grasps.json, named in the outcome, printed
      const std::string strip = a["shake"]["strip"].get<std::string>();
      EXPECT_EQ(strip.rfind("shake_", 0), 0u) << strip;
      EXPECT_TRUE(fs::exists(dir / strip)) << strip;
      EXPECT_NE(shake.out.find((dir / strip).string()), std::string::npos) << shake.out;
      EXPECT_EQ(a["shake"]["strip_frames"].size(), 3u);
    }
    a.erase("shake");
    b.erase("shake");
    EXPECT_EQ(a, b) << "grasp " << i << " changed beyond its shake outcome";
  }
  EXPECT_EQ(shaken, 2);
  // the cylinder is convex: its contacts lie on the hull the default mode shakes against
  EXPECT_EQ(shake.out.find("note:"), std::string::npos) << shake.out;
  fs::remove_all(dir);
}

TEST(ShakeCli, SaysWhenAContactLiesInsideTheHullTheShakeCollidesWith) {
  // the shipped tunnel console is a hollow shell: its grasps of the grab handle have contacts
  // tens of mm inside its convex hull, which the hull mode shakes against (here a copy of the
  // scene that picks it; a scene's default, the links mode, keeps them on the mesh)
  const fs::path dir = fs::temp_directory_path() / "graspsim_shake_cli_hull_note_test";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string bin = GRASPSIM_BINARY;
  const std::string scenes = std::string(GRASPSIM_SOURCE_DIR) + "/scenes/";
  std::string text = Read(scenes + "tunnel_console.yaml");
  ASSERT_EQ(text.find("\nshake:"), std::string::npos) << "the console scene gained a shake section";
  for (std::size_t at = text.find("mesh: meshes/"); at != std::string::npos;
       at = text.find("mesh: meshes/", at + 1))
    text.replace(at, 6, "mesh: " + scenes);
  const fs::path hull_scene = dir / "tunnel_console_hull.yaml";
  std::ofstream(hull_scene) << text << "\nshake: {collision: hull}\n";
  const Outcome plan = Shell(bin + " plan " + hull_scene.string() + " -o " + (dir / "out").string() +
                             " --grasps 300 -q --no-png");
  ASSERT_EQ(plan.code, 0) << plan.out;
  const fs::path grasps = dir / "out" / "grasps.json";
  const Outcome shake = Shell(bin + " shake " + grasps.string() + " --top 1 --no-png");
  ASSERT_EQ(shake.code, 0) << shake.out;
  EXPECT_NE(shake.out.find("note:    1 of 1 shaken grasp has a contact up to "), std::string::npos)
      << shake.out;
  EXPECT_NE(shake.out.find("inside the convex hull the shake collides with: its verdict is the "
                           "convex hull's; shake: {collision: exact}"),
            std::string::npos)
      << shake.out;
  const nlohmann::json after = nlohmann::json::parse(Read(grasps));
  EXPECT_GT(after["grasps"][0]["shake"]["max_contact_offset_m"].get<double>(), 0.0005);
  // the shipped scene itself shakes the same grasp on its exact mesh: no note
  const Outcome exact = Shell(bin + " shake " + grasps.string() + " --top 1 --no-png --scene " +
                              scenes + "tunnel_console.yaml");
  ASSERT_EQ(exact.code, 0) << exact.out;
  EXPECT_EQ(exact.out.find("note:"), std::string::npos) << exact.out;
  const nlohmann::json on_mesh = nlohmann::json::parse(Read(grasps));
  EXPECT_LT(on_mesh["grasps"][0]["shake"]["max_contact_offset_m"].get<double>(), 0.0005);
  EXPECT_EQ(on_mesh["grasps"][0]["shake"]["collision_shape"], "exact mesh");
  fs::remove_all(dir);
}

TEST(ShakeCli, WithNoPngWritesTheOutcomesButNoStrip) {
  const fs::path grasps = PlanCylinder("graspsim_shake_cli_nopng_test");
  ASSERT_TRUE(fs::exists(grasps));
  const fs::path dir = grasps.parent_path();
  const std::string bin = GRASPSIM_BINARY;
  const Outcome shake = Shell(bin + " shake " + grasps.string() + " --top 2 --no-png");
  ASSERT_EQ(shake.code, 0) << shake.out;
  EXPECT_EQ(shake.out.find("strip:"), std::string::npos) << shake.out;
  const nlohmann::json after = nlohmann::json::parse(Read(grasps));
  int shaken = 0;
  for (const nlohmann::json& g : after["grasps"]) {
    if (!g.contains("shake") || g["shake"].is_null()) continue;  // version 2 leaves out nulls
    ++shaken;
    EXPECT_TRUE(g["shake"]["passed"].is_boolean());
    EXPECT_FALSE(g["shake"].contains("strip")) << g["shake"];
  }
  EXPECT_EQ(shaken, 2);
  for (const fs::directory_entry& e : fs::directory_iterator(dir))
    EXPECT_NE(e.path().extension(), ".png") << e.path();
  fs::remove_all(dir);
}

TEST(ShakeCli, RejectsAFileThatIsNotJsonWithExitCode2) {
  const fs::path file = fs::temp_directory_path() / "graspsim_shake_bad.json";
  std::ofstream(file) << "{ not json";
  const Outcome r = Shell(std::string(GRASPSIM_BINARY) + " shake " + file.string());
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("graspsim_shake_bad.json"), std::string::npos) << r.out;
  fs::remove(file);
}

}  // namespace
