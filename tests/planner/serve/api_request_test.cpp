// The API's request parser alone (no session): every malformed request is a 4xx naming what is
// wrong, and good ones give the values sent.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "planner/serve/serve.h"

namespace graspsim::serve {
namespace {

// the status and error message of a request the parser refuses
std::pair<int, std::string> Refusal(const std::string& method, const std::string& path,
                                    const std::string& body) {
  try {
    ParseApiRequest(method, path, body);
  } catch (const ApiError& e) {
    return {e.status(), e.what()};
  }
  return {200, ""};
}

TEST(ParseApiRequest, ReadsAnApproachPointAndTilt) {
  const ApiCall c =
      ParseApiRequest("POST", "/api/approach", R"({"point": [0.01, -0.02, 0.15], "tilt_deg": [10, -5]})");
  EXPECT_EQ(c.endpoint, Endpoint::kSetApproach);
  EXPECT_EQ(c.point_P, Eigen::Vector3d(0.01, -0.02, 0.15));
  EXPECT_EQ(c.tilt_deg, Eigen::Vector2d(10, -5));
}

TEST(ParseApiRequest, ReadsWhichHandAnApproachGripOrSizeIsFor) {
  EXPECT_FALSE(ParseApiRequest("POST", "/api/approach", R"({"point": [0, 0, 0]})").second_hand);
  EXPECT_FALSE(
      ParseApiRequest("POST", "/api/approach", R"({"point": [0, 0, 0], "hand": "first"})").second_hand);
  const ApiCall a = ParseApiRequest("POST", "/api/approach",
                                    R"({"point": [0.25, 0, 0.02], "tilt_deg": [0, 30], "hand": "second"})");
  EXPECT_TRUE(a.second_hand);
  EXPECT_EQ(a.tilt_deg, Eigen::Vector2d(0, 30));
  const ApiCall g = ParseApiRequest("POST", "/api/grip", R"({"name": "Tip Pinch", "hand": "second"})");
  EXPECT_TRUE(g.second_hand);
  EXPECT_EQ(g.name, "Tip Pinch");
  EXPECT_TRUE(ParseApiRequest("POST", "/api/hand", R"({"side": "left", "hand": "second"})").second_hand);
  // anything else is a 400 naming the key
  for (const char* body : {R"({"point": [0, 0, 0], "hand": "third"})", R"({"point": [0, 0, 0], "hand": 2})",
                           R"({"point": [0, 0, 0], "hand": ""})"}) {
    const auto [status, message] = Refusal("POST", "/api/approach", body);
    EXPECT_EQ(status, 400) << body;
    EXPECT_EQ(message.rfind("hand: expected", 0), 0u) << message;
  }
  // the plan takes no hand (it plans both hands of a pair together)
  EXPECT_EQ(Refusal("POST", "/api/plan", R"({"grasps": 5, "hand": "second"})").first, 400);
}

TEST(ParseApiRequest, ReadsGraspIdsAndGripIndicesFromThePath) {
  EXPECT_EQ(ParseApiRequest("GET", "/api/grasps/42", "").index, 42);
  EXPECT_EQ(ParseApiRequest("GET", "/api/grasps/42/hand", "").endpoint, Endpoint::kGraspHand);
  EXPECT_EQ(ParseApiRequest("GET", "/api/grasps/42/skin", "").endpoint, Endpoint::kGraspSkin);
  EXPECT_EQ(Refusal("POST", "/api/grasps/42/skin", "").first, 405);
  EXPECT_EQ(ParseApiRequest("POST", "/api/grasps/7/shake", "").endpoint, Endpoint::kShake);
  EXPECT_EQ(ParseApiRequest("GET", "/api/grips/3/thumbnail.png", "").index, 3);
  EXPECT_EQ(ParseApiRequest("GET", "/api/color/psd", "").name, "psd");
}

TEST(ParseApiRequest, ReadsAPlanWithATimeBudgetOrACount) {
  const ApiCall t = ParseApiRequest("POST", "/api/plan", R"({"time_s": 2.5, "seed": 9})");
  ASSERT_TRUE(t.time_s && t.seed);
  EXPECT_EQ(*t.time_s, 2.5);
  EXPECT_EQ(*t.seed, 9u);
  EXPECT_FALSE(t.grasps);
  EXPECT_EQ(*ParseApiRequest("POST", "/api/plan", R"({"grasps": 300})").grasps, 300);
  EXPECT_EQ(ParseApiRequest("GET", "/api/plan", "").endpoint, Endpoint::kPlanStatus);
}

TEST(ParseApiRequest, RefusesUnknownPathsWith404) {
  EXPECT_EQ(Refusal("GET", "/api/nothing", "").first, 404);
  EXPECT_EQ(Refusal("GET", "/api/grasps/abc", "").first, 404);
  EXPECT_EQ(Refusal("GET", "/api/grasps/-1", "").first, 404);
  EXPECT_EQ(Refusal("GET", "/api/grasps/1234567890123", "").first, 404);
  EXPECT_EQ(Refusal("GET", "/api/color/rainbow", "").first, 404);
  EXPECT_EQ(Refusal("GET", "/api//scene", "").first, 404);
  EXPECT_EQ(Refusal("GET", "/index.html", "").first, 404);
  EXPECT_EQ(Refusal("GET", "", "").first, 404);
}

TEST(ParseApiRequest, RefusesTheWrongMethodWith405) {
  const auto [status, message] = Refusal("DELETE", "/api/scene", "");
  EXPECT_EQ(status, 405);
  EXPECT_EQ(message, "/api/scene: method DELETE not allowed (expected GET)");
  EXPECT_EQ(Refusal("GET", "/api/approach", "").first, 405);
  EXPECT_EQ(Refusal("GET", "/api/save", "").first, 405);
}

TEST(ParseApiRequest, RefusesMalformedBodiesWith400NamingTheKey) {
  EXPECT_EQ(Refusal("POST", "/api/approach", "{\"point\": [1, 2").second, "the body is not valid JSON");
  EXPECT_EQ(Refusal("POST", "/api/approach", "[1, 2, 3]").second, "the body should be a JSON object");
  EXPECT_EQ(Refusal("POST", "/api/approach", R"({"point": [1, 2]})").second,
            "point: expected a list of 3 numbers (was [1,2])");
  EXPECT_EQ(Refusal("POST", "/api/approach", R"({"point": [1, "2", 3]})").second,
            "point[1]: expected a number in [-10000, 10000] (was \"2\")");
  EXPECT_EQ(Refusal("POST", "/api/approach", R"({"point": [0, 0, 0], "tilt_deg": [95, 0]})").second,
            "tilt_deg[0]: expected a number in [-90, 90] (was 95)");
  EXPECT_EQ(Refusal("POST", "/api/approach", R"({"pint": [0, 0, 0]})").second,
            "unknown key \"pint\" (expected hand, point, tilt_deg)");
  EXPECT_EQ(Refusal("POST", "/api/plan", R"({"time_s": 0})").second,
            "time_s: expected a number in (0, 3600] (was 0)");
  EXPECT_EQ(Refusal("POST", "/api/plan", R"({"grasps": 2.5})").second,
            "grasps: expected an integer in [1, 100000] (was 2.5)");
  EXPECT_EQ(Refusal("POST", "/api/plan", "{}").second, "give time_s or grasps (or both)");
  EXPECT_EQ(Refusal("POST", "/api/hand", R"({"side": "middle"})").second,
            "side: expected \"right\" or \"left\" (was \"middle\")");
  EXPECT_EQ(Refusal("POST", "/api/hand", R"({"size": {"hand_length_mm": 20}})").second,
            "size.hand_length_mm: expected a number in [100, 300] (was 20)");
  EXPECT_EQ(Refusal("POST", "/api/grip", R"({"name": true})").second,
            "name: expected a non-empty string (was true)");
  EXPECT_EQ(Refusal("GET", "/api/scene", "{\"x\": 1}").first, 400);
}

TEST(CheckApiRequest, AnswersEveryRequestWithAStatusAndJsonNeverThrowing) {
  const std::string bodies[] = {"", "{", "null", "\xff\xfe", R"({"point": [1e400, 0, 0]})",
                                std::string("{\"name\": \"\0\"}", 13), "{\"point\": [NaN, 0, 0]}"};
  for (const char* path : {"/api/approach", "/api/grip", "/api/plan", "/api/\xc3", "/api/grasps/1"}) {
    for (const std::string& body : bodies) {
      const Response r = CheckApiRequest("POST", path, body);
      EXPECT_TRUE(r.status == 200 || (r.status >= 400 && r.status < 500)) << path << " " << body;
      EXPECT_FALSE(nlohmann::json::parse(r.body, nullptr, false).is_discarded()) << r.body;
    }
  }
}

}  // namespace
}  // namespace graspsim::serve
