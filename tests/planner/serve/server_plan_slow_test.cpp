// A whole session through HTTP on the shipped cylinder scene: plan with live progress, one plan
// at a time, the ranked distinct grasps, a grasp with its hand and contacts, a shake with its
// replay, cancel, and saving a scene that `graspsim plan` (app::PlanScene) reproduces.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <set>
#include <thread>

#include "planner/app/app.h"
#include "sim/atomic_file.h"
#include "tests/planner/serve/serve_test_client.h"
#include "tests/sim/mesh_test_shapes.h"

namespace graspsim::serve {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using testing::JsonOf;
using testing::Served;

// polls GET /api/plan until it is no longer running (at most `limit_s`)
json WaitForPlan(httplib::Client& c, double limit_s, std::vector<json>* seen = nullptr) {
  const auto start = std::chrono::steady_clock::now();
  json status;
  do {
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    status = JsonOf(c.Get("/api/plan"));
    if (seen) seen->push_back(status);
  } while (status["state"] == "running" &&
           std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() < limit_s);
  return status;
}

TEST(ServedSession, PlansShakesAndSavesAScenePlanReproduces) {
  sim::testing::TempDir out;
  Served served(testing::kScenes + "cylinder.yaml", out.path());
  httplib::Client c = served.Client();
  ASSERT_EQ(c.Post("/api/approach", R"({"point": [0.005, 0, 0.15], "tilt_deg": [5, 0]})",
                   "application/json")->status, 200);
  ASSERT_EQ(c.Post("/api/grip", R"({"name": "Spherical Grip"})", "application/json")->status, 200);

  // a plan runs on its own; a second one is refused while it does
  const httplib::Result start = c.Post("/api/plan", R"({"time_s": 4, "seed": 3})", "application/json");
  ASSERT_TRUE(start);
  ASSERT_EQ(start->status, 202) << start->body;
  EXPECT_EQ(JsonOf(start)["state"], "running");
  const httplib::Result second = c.Post("/api/plan", R"({"grasps": 10})", "application/json");
  ASSERT_TRUE(second);
  EXPECT_EQ(second->status, 409);
  std::vector<json> seen;
  const json done = WaitForPlan(c, 60, &seen);
  ASSERT_EQ(done["state"], "done") << done.dump();
  // live progress: the counts grew while it ran and end at the summary's
  ASSERT_GE(seen.size(), 3u);
  EXPECT_EQ(seen.front()["state"], "running");
  EXPECT_GT(seen.front()["samples"].get<int>() + seen[1]["samples"].get<int>(), 0);
  EXPECT_LE(seen.front()["samples"].get<int>(), done["samples"].get<int>());
  EXPECT_EQ(done["samples"], done["summary"]["samples"]);
  EXPECT_EQ(done["usable"], done["summary"]["usable"]);
  EXPECT_GT(done["force_closure"].get<int>(), 0);
  EXPECT_NEAR(done["best_epsilon"].get<double>(), done["summary"]["best_epsilon"].get<double>(), 0);
  std::cout << "plan: " << done["samples"] << " samples in " << done["seconds"] << " s, "
            << done["usable"] << " usable, " << done["summary"]["groups"] << " groups\n";

  // the distinct grasps, best first
  const json list = JsonOf(c.Get("/api/grasps"));
  ASSERT_GT(list["grasps"].size(), 0u);
  EXPECT_EQ(list["grasps"].size(), list["groups"].get<std::size_t>());
  std::set<int> groups;
  for (std::size_t k = 0; k < list["grasps"].size(); ++k) {
    const json& row = list["grasps"][k];
    EXPECT_EQ(row["rank"], k + 1);
    EXPECT_TRUE(groups.insert(row["group"].get<int>()).second) << "two rows of one group";
    if (k > 0) {
      EXPECT_LE(row["epsilon"].get<double>(), list["grasps"][k - 1]["epsilon"].get<double>());
    }
  }
  const int best = list["grasps"][0]["id"];
  EXPECT_NEAR(list["grasps"][0]["epsilon"].get<double>(), done["best_epsilon"].get<double>(), 0);

  // the best grasp: contacts on the part with unit inward normals, the hand's surface, a picture
  const json g = JsonOf(c.Get("/api/grasps/" + std::to_string(best)));
  ASSERT_GE(g["contact_points"].size(), 2u);
  for (const json& k : g["contact_points"]) {
    const Eigen::Vector3d n(k["normal"][0], k["normal"][1], k["normal"][2]);
    EXPECT_NEAR(n.norm(), 1.0, 1e-6);  // unit up to the record's 1e-7 per component
  }
  EXPECT_NEAR(g["cone_half_angle_deg"].get<double>(), std::atan(g["mu"].get<double>()) * 180 / M_PI, 1e-9);
  EXPECT_GT(JsonOf(c.Get("/api/grasps/" + std::to_string(best) + "/hand"))["hand"]["triangles"].size(), 1000u);
  const httplib::Result png = c.Get("/api/grasps/" + std::to_string(best) + "/image.png");
  ASSERT_TRUE(png);
  EXPECT_EQ(png->body.substr(1, 3), "PNG");
  EXPECT_EQ(c.Get("/api/grasps/999999")->status, 404);

  // the shake and its replay: frames from the grasp (no motion) onwards, in time order
  const httplib::Result shake = c.Post("/api/grasps/" + std::to_string(best) + "/shake", "", "application/json");
  ASSERT_TRUE(shake);
  ASSERT_EQ(shake->status, 200) << shake->body;
  const json s = JsonOf(shake);
  ASSERT_GT(s["frames"].size(), 30u);
  const json& first = s["frames"][0]["motion"];
  EXPECT_NEAR(Eigen::Vector3d(first["position"][0], first["position"][1], first["position"][2]).norm(), 0, 1e-12);
  EXPECT_NEAR(first["quaternion"][0].get<double>(), 1, 1e-12);
  for (std::size_t k = 1; k < s["frames"].size(); ++k)
    EXPECT_GE(s["frames"][k]["t_s"].get<double>(), s["frames"][k - 1]["t_s"].get<double>());
  EXPECT_EQ(s["phases"].size(), 7u);
  std::cout << "shake of grasp " << best << ": " << s["outcome"]["verdict"] << ", "
            << s["frames"].size() << " frames\n";
  // the ranked list now shows it
  EXPECT_EQ(JsonOf(c.Get("/api/grasps"))["grasps"][0]["shake"]["verdict"], s["outcome"]["verdict"]);

  // save: the scene with the choices, grasps.json, grasps.csv and a picture
  const json saved = JsonOf(c.Post("/api/save", "{\"grasp\": " + std::to_string(best) + "}", "application/json"));
  ASSERT_TRUE(saved.contains("files")) << saved.dump();
  for (const char* name : {"scene.yaml", "grasps.json", "grasps.csv", "grasp.png"})
    EXPECT_TRUE(fs::exists(fs::path(out.path()) / name)) << name;
  const planner::SceneSpec scene = planner::LoadScene(out.File("scene.yaml"));
  EXPECT_EQ(scene.grip, "Spherical Grip");
  ASSERT_TRUE(scene.approach);
  EXPECT_NEAR(scene.approach->tilt.x(), 5 * M_PI / 180, 1e-9);
  EXPECT_EQ(scene.planner.seed, 3u);
  ASSERT_TRUE(scene.planner.grasps);
  EXPECT_EQ(*scene.planner.grasps, done["samples"].get<int>());
  EXPECT_FALSE(scene.planner.time_s);

  // `graspsim plan` on the saved scene gives the session's grasps
  const app::PlanFile session = app::ReadPlanFile(out.File("grasps.json"));
  EXPECT_EQ(session.scene_path, out.File("scene.yaml"));
  ASSERT_TRUE(session.grasps.front().shake) << "the shake outcome is saved with the grasp";
  app::PlannedScene again = [&] {
    std::optional<app::PlannedScene> p;
    app::WithThreads(2, [&] { p = app::PlanScene(scene, app::PrepareSceneMeshes(scene)); });
    return *p;
  }();
  ASSERT_EQ(again.result.summary.samples, done["samples"].get<int>());
  ASSERT_EQ(again.result.grasps.size(), session.grasps.size());
  for (std::size_t i = 0; i < session.grasps.size(); ++i) {
    EXPECT_EQ(again.result.grasps[i].id, session.grasps[i].id);
    EXPECT_EQ(again.result.grasps[i].epsilon, session.grasps[i].epsilon);
  }
}

TEST(ServedSession, CancelsAPlanAndKeepsTheSamplesDone) {
  Served served(testing::kScenes + "cylinder.yaml");
  httplib::Client c = served.Client();
  ASSERT_EQ(c.Post("/api/plan", R"({"time_s": 600})", "application/json")->status, 202);
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  const auto asked = std::chrono::steady_clock::now();
  ASSERT_EQ(c.Post("/api/plan/cancel", "", "application/json")->status, 200);
  const json done = WaitForPlan(c, 30);
  const double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - asked).count();
  EXPECT_EQ(done["state"], "cancelled");
  EXPECT_TRUE(done["summary"]["interrupted"].get<bool>());
  EXPECT_GT(done["samples"].get<int>(), 0);
  EXPECT_LT(took, 5.0);
  // a cancelled plan's grasps can be browsed, and a new plan may start
  EXPECT_EQ(c.Get("/api/grasps")->status, 200);
  EXPECT_EQ(c.Post("/api/plan", R"({"grasps": 20})", "application/json")->status, 202);
  EXPECT_EQ(WaitForPlan(c, 60)["state"], "done");
}

TEST(ServedSession, RefusesAPlanWithoutAnApproachWith422) {
  sim::testing::TempDir dir;
  const std::string scene = dir.Write(
      "no_approach.yaml", "part: {mesh: " + testing::kScenes + "meshes/cylinder.stl}\ngrip: Tip Pinch\n");
  Served served(scene);
  httplib::Client c = served.Client();
  const httplib::Result r = c.Post("/api/plan", R"({"grasps": 5})", "application/json");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 422);
  EXPECT_NE(JsonOf(r)["error"].get<std::string>().find("approach"), std::string::npos) << r->body;
  EXPECT_EQ(JsonOf(c.Get("/api/plan"))["state"], "idle");
}

}  // namespace
}  // namespace graspsim::serve

namespace graspsim::serve {
namespace {

// pairs through the API: the second hand's point and tilt as the page sets them, a sample count,
// both hands of a pair, their skins; the same pairs as app::PlanScene on the scene so changed
TEST(ServedSession, PlansPairsWithTheSecondHandsPointAndTilt) {
  sim::testing::TempDir out;
  Served served(testing::kScenes + "beam_two_hands.yaml", out.path());
  httplib::Client c = served.Client();
  const httplib::Result set = c.Post(
      "/api/approach", R"({"point": [-0.22, 0.0, 0.02], "tilt_deg": [0, 10], "hand": "second"})",
      "application/json");
  ASSERT_EQ(set->status, 200) << set->body;
  const httplib::Result start = c.Post("/api/plan", R"({"grasps": 24, "seed": 5})", "application/json");
  ASSERT_EQ(start->status, 202) << start->body;
  const json done = WaitForPlan(c, 120);
  ASSERT_EQ(done["state"], "done") << done.dump();

  planner::SceneSpec scene = planner::LoadScene(testing::kScenes + "beam_two_hands.yaml");
  scene.second_hand->approach.p_PA = Eigen::Vector3d(-0.22, 0, 0.02);
  scene.second_hand->approach.tilt = Eigen::Vector2d(0, 10 * M_PI / 180);
  scene.planner.grasps = 24;
  scene.planner.seed = 5;
  const app::PlannedScene direct = [&] {
    std::optional<app::PlannedScene> p;
    app::WithThreads(2, [&] { p = app::PlanScene(scene, app::PrepareSceneMeshes(scene)); });
    return *p;
  }();
  ASSERT_FALSE(direct.result.grasps.empty());
  EXPECT_EQ(done["summary"]["samples"], direct.result.summary.samples);
  EXPECT_EQ(done["summary"]["usable"], direct.result.summary.usable);

  // the best pair: both hands, the second on the -x half where its point is
  const planner::GraspResult& best = direct.result.grasps.front();
  ASSERT_TRUE(best.pair);
  const json g = JsonOf(c.Get("/api/grasps/" + std::to_string(best.id)));
  ASSERT_TRUE(g["pair"].is_object()) << g.dump().substr(0, 300);
  EXPECT_EQ(g["epsilon"].get<double>(), best.epsilon);
  EXPECT_EQ(g["pair"]["first"]["id"], best.pair->first.id);
  EXPECT_EQ(g["pair"]["second"]["id"], best.pair->second.id);
  EXPECT_GT(g["pair"]["first"]["palm_pose"]["position"][0].get<double>(), 0.05);
  EXPECT_LT(g["pair"]["second"]["palm_pose"]["position"][0].get<double>(), -0.05);
  EXPECT_EQ(g["contact_points"].size(), best.contacts.size());
  EXPECT_NEAR(g["pair"]["hand_gap_mm"].get<double>(), best.pair->hand_gap * 1e3, 1e-9);

  // its hands: link shapes, then skins (cached: the same answer twice)
  const json links = JsonOf(c.Get("/api/grasps/" + std::to_string(best.id) + "/hand"));
  ASSERT_TRUE(links.contains("second_hand"));
  EXPECT_EQ(links["look"], "links");
  EXPECT_EQ(links["second_hand"]["triangles"].size(), links["hand"]["triangles"].size());
  const httplib::Result skin = c.Get("/api/grasps/" + std::to_string(best.id) + "/skin");
  ASSERT_EQ(skin->status, 200);
  const json skins = JsonOf(skin);
  EXPECT_EQ(skins["look"], "skin");
  ASSERT_TRUE(skins.contains("second_hand"));
  EXPECT_GT(skins["hand"]["triangles"].size(), 3000u);
  EXPECT_GT(skins["second_hand"]["triangles"].size(), 3000u);
  double min_x = 1;
  for (std::size_t k = 0; k < skins["second_hand"]["vertices"].size(); k += 3)
    min_x = std::min(min_x, skins["second_hand"]["vertices"][k].get<double>());
  EXPECT_LT(min_x, -0.1);
  EXPECT_EQ(c.Get("/api/grasps/" + std::to_string(best.id) + "/skin")->body, skin->body);
  std::cout << "pair " << best.id << ": skin " << skins["hand"]["triangles"].size() / 3 << " + "
            << skins["second_hand"]["triangles"].size() / 3 << " triangles, " << skin->body.size()
            << " bytes of JSON\n";

  // a pair is shaken with both hands holding the part (as graspsim shake)
  const httplib::Result shake = c.Post("/api/grasps/" + std::to_string(best.id) + "/shake", "",
                                       "application/json");
  ASSERT_TRUE(shake);
  ASSERT_EQ(shake->status, 200) << shake->body;
  const json shaken = json::parse(shake->body);
  EXPECT_TRUE(shaken["outcome"]["verdict"].is_string()) << shake->body;
  EXPECT_FALSE(shaken["frames"].empty());

  // saved: the scene has the second hand's point and tilt and the samples per hand, so `graspsim
  // plan` on it plans the scene `direct` planned
  const json saved = JsonOf(c.Post("/api/save", "{\"grasp\": " + std::to_string(best.id) + "}",
                                   "application/json"));
  ASSERT_TRUE(saved.contains("files")) << saved.dump();
  const planner::SceneSpec again = planner::LoadScene(out.File("scene.yaml"));
  ASSERT_TRUE(again.second_hand);
  EXPECT_TRUE(again.second_hand->approach.p_PA.isApprox(scene.second_hand->approach.p_PA, 1e-9));
  EXPECT_NEAR(again.second_hand->approach.tilt.y(), 10 * M_PI / 180, 1e-12);
  EXPECT_EQ(again.second_hand->hand.choice.side, hand::Side::kLeft);
  EXPECT_EQ(again.second_hand->grip, scene.second_hand->grip);
  ASSERT_TRUE(again.planner.grasps);
  EXPECT_EQ(*again.planner.grasps, 24);
  EXPECT_EQ(again.planner.seed, 5u);
  EXPECT_EQ(app::ReadPlanFile(out.File("grasps.json")).grasps.front().id, best.id);
}

}  // namespace
}  // namespace graspsim::serve
