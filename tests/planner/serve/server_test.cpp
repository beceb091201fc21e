// The API through HTTP (httplib::Client and raw requests) on the shipped cylinder scene, without
// planning: the scene, the choices, the page's files, and every kind of bad request.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "tests/planner/serve/serve_test_client.h"
#include "sim/atomic_file.h"
#include "sim/error.h"

namespace graspsim::serve {
namespace {

namespace fs = std::filesystem;
using testing::JsonOf;
using testing::RawRequest;
using testing::Served;
using testing::StatusOf;

class ServerOnCylinder : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { served_ = new Served(testing::kScenes + "cylinder.yaml"); }
  static void TearDownTestSuite() {
    delete served_;
    served_ = nullptr;
  }
  static Served* served_;
};
Served* ServerOnCylinder::served_ = nullptr;

TEST_F(ServerOnCylinder, AnswersTheSceneWithItsPartGripsAndApproach) {
  httplib::Client c = served_->Client();
  const httplib::Result r = c.Get("/api/scene");
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 200) << r->body;
  const nlohmann::json s = JsonOf(r);
  EXPECT_EQ(s["name"], "cylinder");
  EXPECT_EQ(s["grips"].size(), 9u);
  EXPECT_EQ(s["grip"], "Spherical Grip");
  EXPECT_EQ(s["obstacles"].size(), 1u);
  // the scene's point 5 mm off the centre of the top face, snapped; the arrow points down
  ASSERT_TRUE(s["approach"].is_object());
  EXPECT_NEAR(s["approach"]["snapped"][2].get<double>(), 0.150, 1e-4);
  EXPECT_NEAR(s["approach"]["arrow"][2].get<double>(), -1.0, 1e-9);
  EXPECT_EQ(s["plan"]["state"], "idle");
}

TEST_F(ServerOnCylinder, GivesThePartAndObstacleMeshes) {
  httplib::Client c = served_->Client();
  const nlohmann::json m = JsonOf(c.Get("/api/meshes"));
  ASSERT_TRUE(m.is_object());
  EXPECT_EQ(m["part"]["triangles"].size(), 3u * 4480);
  EXPECT_EQ(m["obstacles"][0]["name"], "table");
  EXPECT_EQ(m["part"]["vertices"].size() % 3, 0u);
}

TEST_F(ServerOnCylinder, SnapsAClickedPointAndTiltsTheArrow) {
  httplib::Client c = served_->Client();
  // 3 mm above the top face: snapped onto it, the arrow along the inward normal
  const nlohmann::json a = JsonOf(c.Post("/api/approach", R"({"point": [0.01, 0.005, 0.153]})",
                                         "application/json"));
  ASSERT_TRUE(a.contains("approach")) << a.dump();
  EXPECT_NEAR(a["approach"]["snapped"][2].get<double>(), 0.150, 1e-4);
  EXPECT_NEAR(a["approach"]["arrow"][2].get<double>(), -1.0, 1e-9);
  // tilted 20 degrees about x: the arrow turns by 20 degrees
  const nlohmann::json t = JsonOf(c.Post(
      "/api/approach", R"({"point": [0.01, 0.005, 0.15], "tilt_deg": [20, 0]})", "application/json"));
  EXPECT_NEAR(-t["approach"]["arrow"][2].get<double>(), std::cos(20 * M_PI / 180), 1e-9);
  EXPECT_NEAR(t["approach"]["tilt_deg"][0].get<double>(), 20, 1e-9);
  // the scene now holds that approach
  EXPECT_NEAR(JsonOf(c.Get("/api/scene"))["approach"]["tilt_deg"][0].get<double>(), 20, 1e-9);
  // back to the scene's approach for the other tests
  c.Post("/api/approach", R"({"point": [0.005, 0, 0.15]})", "application/json");
}

TEST_F(ServerOnCylinder, RefusesAnArrowTiltedOutOfThePartWith422) {
  httplib::Client c = served_->Client();
  const httplib::Result r = c.Post(
      "/api/approach", R"({"point": [0.005, 0, 0.15], "tilt_deg": [90, 90]})", "application/json");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 422) << r->body;
  EXPECT_NE(JsonOf(r)["error"].get<std::string>().find("direction . normal < 0"), std::string::npos)
      << r->body;
}

TEST_F(ServerOnCylinder, ChoosesGripsAndHandsAndRefusesUnknownOnes) {
  httplib::Client c = served_->Client();
  EXPECT_EQ(JsonOf(c.Post("/api/grip", R"({"name": "tip_pinch"})", "application/json"))["grip"],
            "Tip Pinch");
  const httplib::Result bad = c.Post("/api/grip", R"({"name": "claw"})", "application/json");
  ASSERT_TRUE(bad);
  EXPECT_EQ(bad->status, 400);
  EXPECT_EQ(JsonOf(bad)["error"].get<std::string>().rfind("name: unknown grip \"claw\" (expected one of ", 0), 0u);
  EXPECT_EQ(JsonOf(c.Post("/api/grip", R"({"name": "Spherical Grip"})", "application/json"))["grip"],
            "Spherical Grip");

  const nlohmann::json h =
      JsonOf(c.Post("/api/hand", R"({"side": "left", "size": "p5_female"})", "application/json"));
  ASSERT_TRUE(h.contains("hand")) << h.dump();
  EXPECT_EQ(h["hand"]["side"], "left");
  EXPECT_EQ(h["hand"]["size"], "p5_female");
  EXPECT_LT(h["hand"]["length_m"].get<double>(), 0.19);  // smaller than the 194 mm model
  const httplib::Result size = c.Post("/api/hand", R"({"size": "p99_giant"})", "application/json");
  ASSERT_TRUE(size);
  EXPECT_EQ(size->status, 400);
  EXPECT_EQ(JsonOf(c.Post("/api/hand", R"({"side": "right", "size": "p50_male"})",
                          "application/json"))["hand"]["side"],
            "right");
}

TEST_F(ServerOnCylinder, DrawsGripThumbnailsAsPngAndRefusesAGripItDoesNotHave) {
  httplib::Client c = served_->Client();
  const httplib::Result png = c.Get("/api/grips/4/thumbnail.png");
  ASSERT_TRUE(png);
  ASSERT_EQ(png->status, 200);
  EXPECT_EQ(png->get_header_value("Content-Type"), "image/png");
  EXPECT_EQ(png->body.substr(1, 3), "PNG");
  EXPECT_GT(png->body.size(), 2000u);
  const httplib::Result missing = c.Get("/api/grips/9/thumbnail.png");
  ASSERT_TRUE(missing);
  EXPECT_EQ(missing->status, 404);
}

TEST_F(ServerOnCylinder, GivesTheOpenHandWhereTheApproachStarts) {
  httplib::Client c = served_->Client();
  const nlohmann::json h = JsonOf(c.Get("/api/hand/start"));
  ASSERT_TRUE(h.contains("hand")) << h.dump();
  EXPECT_GT(h["hand"]["triangles"].size(), 1000u);
  // above the top face: the hand comes down onto it
  EXPECT_GT(h["palm_pose"]["position"][2].get<double>(), 0.15);
}

TEST_F(ServerOnCylinder, AnswersRequestsThatNeedAPlanWith409BeforeThereIsOne) {
  httplib::Client c = served_->Client();
  for (const char* path : {"/api/grasps", "/api/grasps/0", "/api/grasps/0/hand"}) {
    const httplib::Result r = c.Get(path);
    ASSERT_TRUE(r);
    EXPECT_EQ(r->status, 409) << path;
    EXPECT_EQ(JsonOf(r)["error"], "no plan yet: POST /api/plan first");
  }
  const httplib::Result shake = c.Post("/api/grasps/0/shake", "", "application/json");
  ASSERT_TRUE(shake);
  EXPECT_EQ(shake->status, 409);
}

TEST_F(ServerOnCylinder, AnswersMalformedRequestsWith4xxAndAMessage) {
  httplib::Client c = served_->Client();
  const httplib::Result json = c.Post("/api/approach", "{\"point\": [", "application/json");
  ASSERT_TRUE(json);
  EXPECT_EQ(json->status, 400);
  EXPECT_EQ(JsonOf(json)["error"], "the body is not valid JSON");
  const httplib::Result method = c.Delete("/api/scene");
  ASSERT_TRUE(method);
  EXPECT_EQ(method->status, 405);
  const httplib::Result unknown = c.Get("/api/launch_missiles");
  ASSERT_TRUE(unknown);
  EXPECT_EQ(unknown->status, 404);
  // requests httplib itself refuses: not HTTP, an unknown version, a header over its limit, a
  // NUL in the path, a broken chunked body; each a 400, and the server goes on
  const std::string close = "Host: x\r\nConnection: close\r\n";
  for (const std::string& request :
       {std::string("BLAH\r\nConnection: close\r\n\r\n"), "GET /api/scene HTTP/9.9\r\n" + close + "\r\n",
        "GET /api/scene HTTP/1.1\r\nX: " + std::string(20000, 'a') + "\r\n" + close + "\r\n",
        std::string("GET /api/sc\0ene HTTP/1.1\r\n", 26) + close + "\r\n",
        "POST /api/approach HTTP/1.1\r\nTransfer-Encoding: chunked\r\n" + close + "\r\nzz\r\n"}) {
    const std::string answer = RawRequest(served_->port(), request);
    EXPECT_EQ(StatusOf(answer), 400) << request.substr(0, 60);
  }
  const httplib::Result after = c.Get("/api/plan");
  ASSERT_TRUE(after);
  EXPECT_EQ(after->status, 200);
}

TEST_F(ServerOnCylinder, ServesThePageThreeJsAndTheSceneFolder) {
  httplib::Client c = served_->Client();
  const httplib::Result page = c.Get("/");
  ASSERT_TRUE(page);
  ASSERT_EQ(page->status, 200);
  EXPECT_NE(page->body.find("<script type=\"module\" src=\"/app.js\">"), std::string::npos);
  const httplib::Result js = c.Get("/app.js");
  ASSERT_TRUE(js);
  EXPECT_EQ(js->status, 200);
  EXPECT_EQ(js->get_header_value("Content-Type"), "text/javascript; charset=utf-8");
  // three.js from node_modules (scripts/setup installs it from the lock file)
  const httplib::Result three = c.Get("/vendor/three/build/three.module.js");
  ASSERT_TRUE(three);
  EXPECT_EQ(three->status, 200) << "run scripts/setup: three.js is installed from the npm registry";
  const httplib::Result scene = c.Get("/files/cylinder.yaml");
  ASSERT_TRUE(scene);
  EXPECT_EQ(scene->status, 200);
  EXPECT_EQ(scene->body, sim::ReadWholeFile(testing::kScenes + "cylinder.yaml"));
}

TEST_F(ServerOnCylinder, RefusesPathTraversalOutOfItsFolders) {
  const std::string readme = sim::ReadWholeFile(std::string(GRASPSIM_SOURCE_DIR) + "/README.md");
  ASSERT_FALSE(readme.empty());
  for (const char* path :
       {"/files/../README.md", "/files/%2e%2e/README.md", "/files/meshes/../../README.md",
        "/files/..%2fREADME.md", "/files/%2e%2e%2f%2e%2e%2fREADME.md", "/files//etc/passwd",
        "/files/%2fetc%2fpasswd", "/vendor/three/../../../../../README.md",
        "/vendor/three/..%2f..%2fpackage.json", "/../../README.md", "/%2e%2e/package.json",
        "/node_modules/three/package.json", "/..%5c..%5cREADME.md", "/files/cylinder.yaml%00.png"}) {
    const std::string answer =
        RawRequest(served_->port(), std::string("GET ") + path + " HTTP/1.1\r\nHost: x\r\nConnection: close\r\n\r\n");
    const int status = StatusOf(answer);
    EXPECT_TRUE(status == 404 || status == 400) << path << " -> " << status;
    EXPECT_EQ(answer.find("root:"), std::string::npos) << path;
    EXPECT_EQ(answer.find("## Where things are"), std::string::npos) << path;
    EXPECT_EQ(answer.find("\"name\": \"graspsim-serve-page\""), std::string::npos) << path;
  }
}

TEST(Server, RefusesBodiesOverItsLimitWith413) {
  Served served(testing::kScenes + "cylinder.yaml", "", 1024);
  httplib::Client c = served.Client();
  // built with append: GCC 12 warns falsely (-Warray-bounds) on the operator+ chain
  std::string big = "{\"point\": [0, 0, 0.15], \"pad\": \"";
  big.append(4096, 'x').append("\"}");
  const httplib::Result r = c.Post("/api/approach", big, "application/json");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 413);
  const httplib::Result ok = c.Get("/api/plan");
  ASSERT_TRUE(ok);
  EXPECT_EQ(ok->status, 200);
}

TEST(Server, BindsToLoopbackByDefaultAndNamesAnAddressItCannotBind) {
  EXPECT_EQ(ServeOptions{}.host, "127.0.0.1");
  Served served(testing::kScenes + "cylinder.yaml");
  ServeOptions again;
  again.scene = testing::kScenes + "cylinder.yaml";
  again.port = served.port();
  Server second(served.session(), again);
  try {
    second.Bind();
    FAIL() << "bound a port already in use";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "serve: cannot listen on 127.0.0.1:" + std::to_string(served.port()) +
                                         " (in use, or not an address of this machine)");
  }
}

}  // namespace
}  // namespace graspsim::serve

namespace graspsim::serve {
namespace {

// a two-hand scene: the second hand's point, tilt and grip are set apart from the first's
TEST(ServerOnTwoHands, SetsTheSecondHandsApproachAndGripApartFromTheFirst) {
  testing::Served served(testing::kScenes + "beam_two_hands.yaml");
  httplib::Client c = served.Client();
  const nlohmann::json s = JsonOf(c.Get("/api/scene"));
  ASSERT_TRUE(s["second_hand"].is_object()) << s.dump().substr(0, 400);
  EXPECT_EQ(s["second_hand"]["hand"]["side"], "left");
  EXPECT_EQ(s["hand"]["side"], "right");
  EXPECT_EQ(s["second_hand"]["grip"], "Cylindrical Power Grip");
  EXPECT_EQ(s["second_hand"]["grips"].size(), 9u);
  // the scene's points: the first at x = +250 mm, the second its mirror image
  EXPECT_NEAR(s["approach"]["snapped"][0].get<double>(), 0.25, 1e-6);
  EXPECT_NEAR(s["second_hand"]["approach"]["snapped"][0].get<double>(), -0.25, 1e-6);

  // the second hand's point, tilted about y: only the second hand's approach changes
  const nlohmann::json a = JsonOf(c.Post(
      "/api/approach", R"({"point": [-0.2, 0.0, 0.03], "tilt_deg": [0, 15], "hand": "second"})",
      "application/json"));
  ASSERT_TRUE(a.contains("approach")) << a.dump();
  EXPECT_EQ(a["hand"], "second");
  EXPECT_NEAR(a["approach"]["snapped"][0].get<double>(), -0.2, 1e-6);
  EXPECT_NEAR(a["approach"]["snapped"][2].get<double>(), 0.02, 1e-6);  // snapped onto the top face
  EXPECT_NEAR(a["approach"]["tilt_deg"][1].get<double>(), 15, 1e-9);
  EXPECT_NEAR(-a["approach"]["arrow"][2].get<double>(), std::cos(15 * M_PI / 180), 1e-9);
  const nlohmann::json after = JsonOf(c.Get("/api/scene"));
  EXPECT_NEAR(after["second_hand"]["approach"]["snapped"][0].get<double>(), -0.2, 1e-6);
  EXPECT_NEAR(after["second_hand"]["approach"]["tilt_deg"][1].get<double>(), 15, 1e-9);
  EXPECT_NEAR(after["approach"]["snapped"][0].get<double>(), 0.25, 1e-6);
  EXPECT_NEAR(after["approach"]["tilt_deg"][1].get<double>(), 0, 1e-12);

  // the second hand's grip
  EXPECT_EQ(JsonOf(c.Post("/api/grip", R"({"name": "tip pinch", "hand": "second"})",
                          "application/json"))["grip"],
            "Tip Pinch");
  const nlohmann::json grips = JsonOf(c.Get("/api/scene"));
  EXPECT_EQ(grips["second_hand"]["grip"], "Tip Pinch");
  EXPECT_EQ(grips["grip"], "Cylindrical Power Grip");
  // and its size
  EXPECT_EQ(JsonOf(c.Post("/api/hand", R"({"size": "p5_female", "hand": "second"})",
                          "application/json"))["hand"]["size"],
            "p5_female");
  EXPECT_EQ(JsonOf(c.Get("/api/scene"))["hand"]["size"], "p50_male");

  // both open hands where their approaches start, each above its point
  const nlohmann::json h = JsonOf(c.Get("/api/hand/start"));
  ASSERT_TRUE(h.contains("second_hand")) << h.dump().substr(0, 300);
  EXPECT_GT(h["second_hand"]["triangles"].size(), 1000u);
  EXPECT_GT(h["palm_pose"]["position"][0].get<double>(), 0.1);
  EXPECT_LT(h["second_palm_pose"]["position"][0].get<double>(), -0.1);
  EXPECT_GT(h["second_palm_pose"]["position"][2].get<double>(), 0.02);

  // pairs take a sample count: a time budget alone is refused with the library's message
  const httplib::Result timed = c.Post("/api/plan", R"({"time_s": 2})", "application/json");
  ASSERT_TRUE(timed);
  EXPECT_EQ(timed->status, 422) << timed->body;
}

TEST(ServerOnTwoHands, RefusesTheSecondHandOfAOneHandSceneWith409) {
  testing::Served served(testing::kScenes + "cylinder.yaml");
  httplib::Client c = served.Client();
  EXPECT_TRUE(JsonOf(c.Get("/api/scene"))["second_hand"].is_null());
  EXPECT_FALSE(JsonOf(c.Get("/api/hand/start")).contains("second_hand"));
  for (const auto& [path, body] : std::vector<std::pair<std::string, std::string>>{
           {"/api/approach", R"({"point": [0.005, 0, 0.15], "hand": "second"})"},
           {"/api/grip", R"({"name": "Tip Pinch", "hand": "second"})"},
           {"/api/hand", R"({"side": "left", "hand": "second"})"}}) {
    const httplib::Result r = c.Post(path, body, "application/json");
    ASSERT_TRUE(r);
    EXPECT_EQ(r->status, 409) << path;
    EXPECT_NE(JsonOf(r)["error"].get<std::string>().find("no second_hand"), std::string::npos) << r->body;
  }
  // the one hand is as it was
  EXPECT_EQ(JsonOf(c.Get("/api/scene"))["grip"], "Spherical Grip");
}

}  // namespace
}  // namespace graspsim::serve
