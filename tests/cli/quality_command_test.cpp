// End-to-end tests of `graspsim quality`: JSON in (file or stdin), JSON out, errors that name the
// file and the element, exit code 2 for bad input.

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

namespace {

using ::testing::HasSubstr;
using nlohmann::json;

struct Ran {
  int exit_code = -1;
  std::string out;  // stdout and stderr together
};

// s in single quotes for the shell (built with append: GCC 12 warns falsely on "'" + string).
std::string Quoted(const std::string& s) {
  std::string q(1, '\'');
  q.append(s);
  q.push_back('\'');
  return q;
}

Ran RunShell(const std::string& command) {
  Ran run;
  if (FILE* pipe = popen((command + " 2>&1").c_str(), "r")) {
    char buffer[4096];
    std::size_t n;
    while ((n = std::fread(buffer, 1, sizeof buffer, pipe)) > 0) run.out.append(buffer, n);
    const int status = pclose(pipe);
    run.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }
  return run;
}

class QualityCommand : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("graspsim_quality_cli_" + std::to_string(getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  std::string Write(const std::string& name, const std::string& text) {
    const std::filesystem::path path = dir_ / name;
    std::ofstream(path) << text;
    return path.string();
  }
  Ran Quality(const std::string& args) {
    return RunShell(Quoted(GRASPSIM_BINARY) + " quality " + args);
  }

  std::filesystem::path dir_;
};

// Six contacts at the face centres of the cube [-1,1]^3, 4 edges, r = r_max = sqrt3: epsilon =
// mu / 3 (derived in tests/planner/quality_test.cpp).
json CubeGrasp(double mu) {
  json contacts = json::array();
  for (int axis = 0; axis < 3; ++axis) {
    for (double s : {1.0, -1.0}) {
      json p = {0.0, 0.0, 0.0};
      json n = {0.0, 0.0, 0.0};
      p[axis] = s;
      n[axis] = -s;
      contacts.push_back({{"position", p}, {"normal", n}});
    }
  }
  return {{"contacts", contacts},
          {"mu", mu},
          {"edges", 4},
          {"torque_origin", {0, 0, 0}},
          {"torque_scale", std::sqrt(3.0)}};
}

TEST_F(QualityCommand, PrintsEpsilonVolumeAndForceClosureOfAFile) {
  const Ran run = Quality(Quoted(Write("cube.json", CubeGrasp(0.5).dump())));
  ASSERT_EQ(run.exit_code, 0) << run.out;
  const json out = json::parse(run.out);
  EXPECT_NEAR(out.at("epsilon").get<double>(), 0.5 / 3.0, 1e-12);
  EXPECT_GT(out.at("volume").get<double>(), 0.0);
  EXPECT_TRUE(out.at("force_closure").get<bool>());
  EXPECT_EQ(out.at("reason").get<std::string>(), "");
}

TEST_F(QualityCommand, ReadsStandardInputAndAgreesWithTheReference) {
  const std::string file = Write("cube.json", CubeGrasp(0.8).dump());
  const Ran fast = RunShell(Quoted(GRASPSIM_BINARY) + " quality - < " + Quoted(file));
  const Ran reference = Quality("--reference " + Quoted(file));
  ASSERT_EQ(fast.exit_code, 0) << fast.out;
  ASSERT_EQ(reference.exit_code, 0) << reference.out;
  const json a = json::parse(fast.out);
  const json b = json::parse(reference.out);
  EXPECT_NEAR(a["epsilon"].get<double>(), 0.8 / 3.0, 1e-12);
  EXPECT_NEAR(a["epsilon"].get<double>(), b["epsilon"].get<double>(), 1e-12);
  EXPECT_NEAR(a["volume"].get<double>(), b["volume"].get<double>(),
              1e-9 * b["volume"].get<double>());
}

TEST_F(QualityCommand, AcceptsAWholeGraspRecordWithExtraKeys) {
  json grasp = CubeGrasp(0.5);
  grasp["id"] = 17;
  grasp["epsilon"] = 0.1;
  grasp["contacts"][0]["link"] = "index_distal";
  const Ran run = Quality(Quoted(Write("grasp.json", grasp.dump(2))));
  ASSERT_EQ(run.exit_code, 0) << run.out;
  EXPECT_NEAR(json::parse(run.out)["epsilon"].get<double>(), 0.5 / 3.0, 1e-12);
}

// The cube grasp as the one grasp of a version-2 grasps.json (written by hand: contacts as rows
// of integers in units of 1e-7, the quality parameters in the head's grasp_defaults).
json CubeGraspsJson(double mu) {
  const json grasp = CubeGrasp(mu);
  json rows = json::array();
  for (const json& c : grasp["contacts"]) {
    json row = {0};
    for (const char* key : {"position", "normal"})
      for (const json& v : c[key]) row.push_back(std::llround(v.get<double>() * 1e7));
    rows.push_back(row);
  }
  json defaults = grasp;
  defaults.erase("contacts");
  defaults["grip"] = "Spherical Grip";
  return {{"format", "graspsim grasps 2"},
          {"record_unit", 1e-7},
          {"links", {"palm"}},
          {"contact_columns", {"link", "px", "py", "pz", "nx", "ny", "nz"}},
          {"hand_pose_columns", {"px", "py", "pz", "qw", "qx", "qy", "qz"}},
          {"natural_columns", {"score", "palm", "wrap", "opposition", "comfort", "closure"}},
          {"grasp_defaults", defaults},
          {"grasps",
           {{{"id", 0},
             {"sample_seed", 1},
             {"roll_rad", 0.0},
             {"hand_pose", {0, 0, 0, 10000000, 0, 0, 0}},
             {"joint_angles_rad", json::array()},
             {"contacts", rows},
             {"epsilon", 0.1},
             {"force_closure", true}}}}};
}

TEST_F(QualityCommand, ScoresTheKthGraspOfAGraspsJsonOfEitherVersion) {
  const std::string file = Write("grasps.json", CubeGraspsJson(0.5).dump());
  const Ran run = Quality(Quoted(file) + " --grasp 1");
  ASSERT_EQ(run.exit_code, 0) << run.out;
  EXPECT_NEAR(json::parse(run.out)["epsilon"].get<double>(), 0.5 / 3.0, 1e-12);
  // the same grasp in a version-1 file: contacts as objects, every field in the grasp
  const json v1 = CubeGraspsJson(0.5);
  json grasp = v1["grasp_defaults"];
  for (const auto& [key, value] : v1["grasps"][0].items()) grasp[key] = value;
  grasp["contacts"] = CubeGrasp(0.5)["contacts"];
  for (json& c : grasp["contacts"]) c["link"] = "palm";
  grasp["hand_pose"] = {{"position", {0, 0, 0}}, {"quaternion_wxyz", {1, 0, 0, 0}}};
  grasp["volume"] = nullptr;
  grasp["rejection"] = nullptr;
  const json old_file = {{"format", "graspsim grasps 1"}, {"grasps", json::array({grasp})}};
  const std::string old = Write("old.json", old_file.dump());
  const Ran from_v1 = Quality(Quoted(old) + " --grasp 1");
  ASSERT_EQ(from_v1.exit_code, 0) << from_v1.out;
  EXPECT_EQ(json::parse(from_v1.out), json::parse(run.out));
  const Ran beyond = Quality(Quoted(file) + " --grasp 2");
  EXPECT_EQ(beyond.exit_code, 2) << beyond.out;
  EXPECT_THAT(beyond.out,
              HasSubstr(file + ": --grasp 2: expected 1 to 1 (the grasps in the file)"));
}

TEST_F(QualityCommand, ReportsAGraspThatIsNotForceClosureWithItsReason) {
  json grasp = CubeGrasp(0.5);
  grasp["contacts"] = json::array({grasp["contacts"][0], grasp["contacts"][1]});  // antipodal
  const Ran run = Quality(Quoted(Write("pinch.json", grasp.dump())));
  ASSERT_EQ(run.exit_code, 0) << run.out;
  const json out = json::parse(run.out);
  EXPECT_FALSE(out["force_closure"].get<bool>());
  EXPECT_EQ(out["epsilon"].get<double>(), 0.0);
  EXPECT_EQ(out["volume"].get<double>(), 0.0);
  EXPECT_THAT(out["reason"].get<std::string>(), HasSubstr("span only 5 of 6"));
}

TEST_F(QualityCommand, BadInputNamesTheFileAndTheElementAndExitsWithTwo) {
  struct Case {
    std::string text;
    std::string message;
  };
  json short_normal = CubeGrasp(0.5);
  short_normal["contacts"][3]["normal"] = {0, 1};
  json missing_mu = CubeGrasp(0.5);
  missing_mu.erase("mu");
  json bad_edges = CubeGrasp(0.5);
  bad_edges["edges"] = 2;
  json zero_scale = CubeGrasp(0.5);
  zero_scale["torque_scale"] = 0;
  json text_position = CubeGrasp(0.5);
  text_position["contacts"][1]["position"] = "here";
  json zero_normal = CubeGrasp(0.5);
  zero_normal["contacts"][2]["normal"] = {0, 0, 0};
  const Case cases[] = {
      {"{\"contacts\": [", "bad.json: not valid JSON"},
      {"{\"contacts\": [{\"position\": [NaN, 0, 0]}]}", "bad.json: not valid JSON"},
      {"[1, 2]", "bad.json: document: expected a JSON object"},
      {short_normal.dump(), "bad.json: contacts[3].normal: expected an array of 3 numbers (was [0,1])"},
      {missing_mu.dump(), "bad.json: grasp: missing key \"mu\""},
      {bad_edges.dump(), "bad.json: edges: expected an integer from 3 to 4096 (was 2)"},
      {zero_scale.dump(), "bad.json: torque_scale: expected a number > 0 (was 0)"},
      {text_position.dump(), "bad.json: contacts[1].position: expected an array of 3 numbers (was \"here\")"},
      {zero_normal.dump(), "bad.json: contacts[2].normal: expected a non-zero vector"},
  };
  for (const Case& c : cases) {
    const Ran run = Quality(Quoted(Write("bad.json", c.text)));
    EXPECT_EQ(run.exit_code, 2) << c.text;
    EXPECT_THAT(run.out, HasSubstr(c.message)) << c.text;
  }
}

TEST_F(QualityCommand, AMissingFileIsAnErrorNamingIt) {
  const Ran run = Quality(Quoted((dir_ / "nowhere.json").string()));
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_THAT(run.out, HasSubstr("nowhere.json: cannot open the file for reading"));
}

TEST_F(QualityCommand, BadStandardInputIsNamedStdin) {
  const Ran run = RunShell("echo '{}' | " + Quoted(GRASPSIM_BINARY) + " quality -");
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_THAT(run.out, HasSubstr("<stdin>: grasp: missing key \"contacts\""));
}

}  // namespace
