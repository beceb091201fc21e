// The API's request parser: method and path -> endpoint, JSON body -> checked values. Pure (no
// session), so it can be fuzzed alone; every failure is an ApiError with the status and a
// message naming the key and what was expected.

#include <nlohmann/json.hpp>

#include <cmath>
#include <set>
#include <sstream>
#include <vector>

#include "planner/serve/serve.h"

namespace graspsim::serve {
namespace {

using nlohmann::json;

// the path split at '/', without the leading "api"; empty segments are kept (so "//" is caught)
std::vector<std::string> Segments(const std::string& path) {
  std::vector<std::string> out;
  std::string::size_type start = 0;
  while (true) {
    const std::string::size_type slash = path.find('/', start);
    out.push_back(path.substr(start, slash == std::string::npos ? std::string::npos : slash - start));
    if (slash == std::string::npos) break;
    start = slash + 1;
  }
  return out;
}

// a path segment of 1 to 9 digits as an integer, else 404 naming what was expected
int Index(const std::string& segment, const char* what) {
  if (segment.empty() || segment.size() > 9 ||
      segment.find_first_not_of("0123456789") != std::string::npos)
    throw ApiError(404, std::string("expected ") + what + " in the path (was \"" +
                            segment.substr(0, 40) + "\")");
  return std::stoi(segment);
}

void RequireMethod(const std::string& method, const char* expected, const std::string& path) {
  if (method != expected)
    throw ApiError(405, path + ": method " + method.substr(0, 16) + " not allowed (expected " +
                            expected + ")");
}

// the body as a JSON object ({} when empty), with only the given keys
json Body(const std::string& body, const std::set<std::string>& keys) {
  if (body.find_first_not_of(" \t\r\n") == std::string::npos) return json::object();
  json doc = json::parse(body, nullptr, false);
  if (doc.is_discarded()) throw ApiError(400, "the body is not valid JSON");
  if (!doc.is_object()) throw ApiError(400, "the body should be a JSON object");
  for (auto it = doc.begin(); it != doc.end(); ++it)
    if (!keys.count(it.key())) {
      std::string names;
      for (const std::string& k : keys) names += (names.empty() ? "" : ", ") + k;
      throw ApiError(400, "unknown key \"" + it.key().substr(0, 40) + "\" (expected " +
                              (names.empty() ? "no keys" : names) + ")");
    }
  return doc;
}

std::string Shown(const json& v) {
  std::string s = v.dump();
  return s.size() > 40 ? s.substr(0, 40) + "..." : s;
}

double Number(const json& v, const std::string& key, double lo, double hi, bool open_lo = false) {
  if (!v.is_number() || !std::isfinite(v.get<double>()) || v.get<double>() < lo ||
      (open_lo && v.get<double>() == lo) || v.get<double>() > hi) {
    std::ostringstream s;
    s << key << ": expected a number in " << (open_lo ? "(" : "[") << lo << ", " << hi << "] (was "
      << Shown(v) << ")";
    throw ApiError(400, s.str());
  }
  return v.get<double>();
}

long long Integer(const json& v, const std::string& key, long long lo, long long hi) {
  if (!v.is_number_integer() || v.get<long long>() < lo || v.get<long long>() > hi) {
    std::ostringstream s;
    s << key << ": expected an integer in [" << lo << ", " << hi << "] (was " << Shown(v) << ")";
    throw ApiError(400, s.str());
  }
  return v.get<long long>();
}

std::string String(const json& v, const std::string& key) {
  if (!v.is_string() || v.get<std::string>().empty() || v.get<std::string>().size() > 100)
    throw ApiError(400, key + ": expected a non-empty string (was " + Shown(v) + ")");
  return v.get<std::string>();
}

std::vector<double> Numbers(const json& v, const std::string& key, std::size_t n, double lo,
                            double hi) {
  if (!v.is_array() || v.size() != n)
    throw ApiError(400, key + ": expected a list of " + std::to_string(n) + " numbers (was " +
                            Shown(v) + ")");
  std::vector<double> out;
  for (std::size_t i = 0; i < n; ++i)
    out.push_back(Number(v[i], key + "[" + std::to_string(i) + "]", lo, hi));
  return out;
}

// "hand": "first" (the default) or "second" (the scene's second_hand)
void ParseWhichHand(const json& b, ApiCall& c) {
  if (!b.contains("hand")) return;
  const std::string which = String(b["hand"], "hand");
  if (which != "first" && which != "second")
    throw ApiError(400, "hand: expected \"first\" or \"second\" (was " + Shown(b["hand"]) + ")");
  c.second_hand = which == "second";
}

void ParseApproach(const json& b, ApiCall& c) {
  ParseWhichHand(b, c);
  if (!b.contains("point")) throw ApiError(400, "point: required (a point on the part, part frame, m)");
  const std::vector<double> p = Numbers(b["point"], "point", 3, -1e4, 1e4);
  c.point_P = {p[0], p[1], p[2]};
  if (b.contains("tilt_deg")) {
    const std::vector<double> t = Numbers(b["tilt_deg"], "tilt_deg", 2, -90, 90);
    c.tilt_deg = {t[0], t[1]};
  }
}

void ParseHand(const json& b, ApiCall& c) {
  ParseWhichHand(b, c);
  if (b.contains("side")) {
    c.name = String(b["side"], "side");
    if (c.name != "right" && c.name != "left")
      throw ApiError(400, "side: expected \"right\" or \"left\" (was " + Shown(b["side"]) + ")");
  }
  if (!b.contains("size")) return;
  const json& size = b["size"];
  if (size.is_string()) {
    c.size = String(size, "size");
    return;
  }
  if (!size.is_object())
    throw ApiError(400, "size: expected a percentile name or {hand_length_mm, hand_breadth_mm} (was " +
                            Shown(size) + ")");
  for (auto it = size.begin(); it != size.end(); ++it)
    if (it.key() != "hand_length_mm" && it.key() != "hand_breadth_mm")
      throw ApiError(400, "size: unknown key \"" + it.key().substr(0, 40) +
                              "\" (expected hand_length_mm, hand_breadth_mm)");
  if (!size.contains("hand_length_mm"))
    throw ApiError(400, "size.hand_length_mm: required with a size mapping");
  c.hand_length_m = Number(size["hand_length_mm"], "size.hand_length_mm", 100, 300) * 1e-3;
  if (size.contains("hand_breadth_mm"))
    c.hand_breadth_m = Number(size["hand_breadth_mm"], "size.hand_breadth_mm", 40, 150) * 1e-3;
}

void ParsePlan(const json& b, ApiCall& c) {
  if (b.contains("time_s")) c.time_s = Number(b["time_s"], "time_s", 0, 3600, true);
  if (b.contains("grasps")) c.grasps = static_cast<int>(Integer(b["grasps"], "grasps", 1, 100000));
  if (b.contains("seed"))
    c.seed = static_cast<std::uint64_t>(Integer(b["seed"], "seed", 0, 1LL << 53));
  if (!c.time_s && !c.grasps) throw ApiError(400, "give time_s or grasps (or both)");
}

}  // namespace

ApiCall ParseApiRequest(const std::string& method, const std::string& path,
                        const std::string& body) {
  if (path.rfind("/api/", 0) != 0) throw ApiError(404, "not an API path (expected /api/...)");
  const std::vector<std::string> s = Segments(path.substr(5));
  const std::string shown = path.substr(0, 80);
  ApiCall c;
  const auto get = [&](Endpoint e) {
    RequireMethod(method, "GET", shown);
    Body(body, {});
    c.endpoint = e;
    return c;
  };
  const auto post = [&](Endpoint e) {
    RequireMethod(method, "POST", shown);
    c.endpoint = e;
  };
  const std::string& a = s[0];
  const std::size_t n = s.size();
  if (n == 1 && a == "scene") return get(Endpoint::kScene);
  if (n == 1 && a == "meshes") return get(Endpoint::kMeshes);
  if (n == 2 && a == "color") {
    if (s[1] != "psd" && s[1] != "clearance")
      throw ApiError(404, "colouring: expected /api/color/psd or /api/color/clearance");
    c.name = s[1];
    return get(Endpoint::kColor);
  }
  if (n == 1 && a == "grips") return get(Endpoint::kGrips);
  if (n == 3 && a == "grips" && s[2] == "thumbnail.png") {
    c.index = Index(s[1], "a grip index");
    return get(Endpoint::kGripThumbnail);
  }
  if (n == 1 && a == "approach") {
    post(Endpoint::kSetApproach);
    ParseApproach(Body(body, {"point", "tilt_deg", "hand"}), c);
    return c;
  }
  if (n == 1 && a == "grip") {
    post(Endpoint::kSetGrip);
    const json b = Body(body, {"name", "hand"});
    if (!b.contains("name")) throw ApiError(400, "name: required (a grip name)");
    c.name = String(b["name"], "name");
    ParseWhichHand(b, c);
    return c;
  }
  if (n == 1 && a == "hand") {
    post(Endpoint::kSetHand);
    ParseHand(Body(body, {"side", "size", "hand"}), c);
    return c;
  }
  if (n == 2 && a == "hand" && s[1] == "start") return get(Endpoint::kStartHand);
  if (n == 1 && a == "plan") {
    if (method == "GET") return get(Endpoint::kPlanStatus);
    post(Endpoint::kStartPlan);
    ParsePlan(Body(body, {"time_s", "grasps", "seed"}), c);
    return c;
  }
  if (n == 2 && a == "plan" && s[1] == "cancel") {
    post(Endpoint::kCancelPlan);
    Body(body, {});
    return c;
  }
  if (n == 1 && a == "grasps") return get(Endpoint::kGrasps);
  if (n >= 2 && n <= 3 && a == "grasps") {
    c.index = Index(s[1], "a grasp id");
    if (n == 2) return get(Endpoint::kGrasp);
    if (s[2] == "hand") return get(Endpoint::kGraspHand);
    if (s[2] == "skin") return get(Endpoint::kGraspSkin);
    if (s[2] == "image.png") return get(Endpoint::kGraspImage);
    if (s[2] == "shake") {
      post(Endpoint::kShake);
      Body(body, {});
      return c;
    }
  }
  if (n == 1 && a == "save") {
    post(Endpoint::kSave);
    const json b = Body(body, {"grasp"});
    if (b.contains("grasp")) c.grasp = static_cast<int>(Integer(b["grasp"], "grasp", 0, 1 << 30));
    return c;
  }
  throw ApiError(404, "unknown API path " + shown);
}

Response CheckApiRequest(const std::string& method, const std::string& path,
                         const std::string& body) {
  Response r;
  try {
    const ApiCall c = ParseApiRequest(method, path, body);
    json out = {{"endpoint", static_cast<int>(c.endpoint)},
                {"index", c.index},
                {"hand", c.second_hand ? "second" : "first"},
                {"name", c.name},
                {"size", c.size},
                {"point", {c.point_P.x(), c.point_P.y(), c.point_P.z()}},
                {"tilt_deg", {c.tilt_deg.x(), c.tilt_deg.y()}}};
    if (c.time_s) out["time_s"] = *c.time_s;
    if (c.grasps) out["grasps"] = *c.grasps;
    if (c.seed) out["seed"] = *c.seed;
    if (c.grasp) out["grasp"] = *c.grasp;
    if (c.hand_length_m) out["hand_length_m"] = *c.hand_length_m;
    if (c.hand_breadth_m) out["hand_breadth_m"] = *c.hand_breadth_m;
    r.body = out.dump(-1, ' ', false, json::error_handler_t::replace);
  } catch (const ApiError& e) {
    r.status = e.status();
    r.body = json{{"error", e.what()}}.dump(-1, ' ', false, json::error_handler_t::replace);
  }
  return r;
}

}  // namespace graspsim::serve
