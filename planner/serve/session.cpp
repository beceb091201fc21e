// The session behind the API: one scene with its meshes prepared once, the user's choices, at
// most one plan running on its own thread, the last plan's ranked grasps. Every answer is built
// from the app:: calls the CLI makes; this file only translates between them and JSON.

#include <nlohmann/json.hpp>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <map>
#include <mutex>
#include <thread>

#include "hand/hand_tables.h"
#include "planner/app/app.h"
#include "planner/grouping.h"
#include "planner/render/hand_render.h"
#include "planner/scene/scene_writer.h"
#include "planner/serve/hand_surface.h"
#include "planner/serve/serve.h"
#include "sim/atomic_file.h"
#include "sim/colormap.h"
#include "sim/error.h"
#include "sim/mesh_geometry.h"

namespace graspsim::serve {
namespace {

namespace fs = std::filesystem;
using Eigen::Isometry3d;
using Eigen::Vector3d;
using nlohmann::json;

constexpr double kRadToDeg = 180.0 / 3.14159265358979323846;
constexpr double kShakeRecordPeriodS = 1.0 / 30;  // replay frames: 30 per second of the test
constexpr double kHandRoundM = 1e-5;               // hand meshes sent to 10 um

std::string Dump(const json& j) { return j.dump(-1, ' ', false, json::error_handler_t::replace); }

json Vec(const Vector3d& v) { return {v.x(), v.y(), v.z()}; }

json PoseJson(const Isometry3d& X) {
  const Eigen::Quaterniond q(X.linear());
  return {{"position", Vec(X.translation())}, {"quaternion", {q.w(), q.x(), q.y(), q.z()}}};
}

// a mesh as flat arrays (three.js BufferGeometry takes them as they are); coordinates rounded to
// multiples of `round_m` when > 0 (a hand's skin: 10 um keeps it exact on screen and the JSON
// a third of the size)
json MeshJson(const sim::TriangleMesh& mesh, double round_m = 0) {
  std::vector<double> v;
  v.reserve(mesh.vertices.size() * 3);
  for (const Vector3d& p : mesh.vertices) v.insert(v.end(), {p.x(), p.y(), p.z()});
  if (round_m > 0)
    for (double& x : v) x = std::round(x / round_m) * round_m;
  std::vector<int> t;
  t.reserve(mesh.triangles.size() * 3);
  for (const Eigen::Vector3i& f : mesh.triangles) t.insert(t.end(), {f.x(), f.y(), f.z()});
  return {{"vertices", v}, {"triangles", t}};
}

std::optional<double> Finite(double v) {
  return std::isfinite(v) ? std::optional<double>(v) : std::nullopt;
}

json Optional(const std::optional<double>& v) { return v ? json(*v) : json(nullptr); }

// a PNG's bytes: sim writes PNG files only, so through a temporary file of the session's
std::string PngBytes(const sim::Image& image) {
  static std::atomic<int> counter{0};
  const fs::path path = fs::temp_directory_path() /
                        ("graspsim_serve_" + std::to_string(::getpid()) + "_" +
                         std::to_string(counter.fetch_add(1)) + ".png");
  sim::WritePng(image, path.string());
  std::string bytes = sim::ReadWholeFile(path.string());
  std::error_code ec;
  fs::remove(path, ec);
  return bytes;
}

Response Json(const json& body, int status = 200) { return {status, "application/json", Dump(body)}; }
Response Png(std::string bytes) { return {200, "image/png", std::move(bytes)}; }

json ShakeJson(const planner::ShakeOutcome& o) {
  return {{"passed", o.passed},
          {"verdict", o.verdict},
          {"slip_mm", o.slip_m * 1e3},
          {"slip_deg", o.slip_angle_rad * kRadToDeg},
          {"time_to_fall_s", Optional(o.time_to_fall_s)},
          {"failed_phase", o.failed_phase},
          {"collision_shape", o.collision_shape}};
}

// one row of the ranked list
json GraspRow(const planner::GraspResult& g) {
  json row = {{"id", g.id},
              {"group", g.group},
              {"group_size", g.group_size},
              {"epsilon", g.epsilon},
              {"volume", g.volume_computed ? json(g.volume) : json(nullptr)},
              {"force_closure", g.force_closure},
              {"usable", g.usable()},
              {"rejection", g.rejection},
              {"contacts", g.contacts.size()},
              {"natural", g.natural ? json(g.natural->score) : json(nullptr)},
              {"task", nullptr},
              {"shake", g.shake ? ShakeJson(*g.shake) : json(nullptr)}};
  if (g.task) {
    const std::optional<double> t = g.task->wrench_scale ? g.task->wrench_scale : g.task->gravity_load;
    row["task"] = Optional(t);
  }
  return row;
}

}  // namespace

struct Session::Impl {
  ServeOptions options;
  std::string scene_dir, out_dir;
  std::string scene_text;
  app::SceneMeshes meshes;
  int threads = 1;

  std::mutex mutex;  // guards everything below
  planner::SceneSpec scene;  // as loaded, with the user's choices
  std::map<std::string, std::string> color_bodies;  // per method
  std::map<std::string, std::string> thumbnails;    // "side/index" -> PNG
  std::string meshes_body;
  std::map<int, std::string> skin_bodies;  // grasp id -> its hands' skins (of the last plan)

  std::thread plan_thread;
  std::atomic<bool> cancel{false};
  std::unique_ptr<planner::PlanLiveCounts> live = std::make_unique<planner::PlanLiveCounts>();
  std::atomic<int> samples{0};
  std::atomic<double> seconds{0};
  std::string state = "idle";  // idle, running, done, cancelled, failed
  std::string error;
  std::optional<double> plan_time_s;
  std::optional<int> plan_grasps;
  std::shared_ptr<app::PlannedScene> planned;  // the last finished plan

  std::mutex colour_mutex;  // one colouring at a time (each takes every thread)
  std::mutex shake_mutex;   // one shake at a time
  std::mutex save_mutex;

  // ---- helpers ---------------------------------------------------------------------------------

  // the part pose the page draws (the scene's; the goal of an assembly path)
  Isometry3d X_WP() const { return scene.part.X_WP; }

  // the scene as one of its hands sees it: the first, or the second (app::SecondHandScene: hand,
  // grip and approach replaced by second_hand's); 409 when the scene has no second hand
  planner::SceneSpec HandScene(bool second) const {
    if (!second) return scene;
    if (!scene.second_hand)
      throw ApiError(409, "the scene has no second_hand (a one-hand scene: leave \"hand\" out)");
    return app::SecondHandScene(scene);
  }

  // takes the hand, grip and approach of a HandScene(second) back into the scene
  void SetHandScene(bool second, const planner::SceneSpec& s) {
    if (!second) {
      scene.hand = s.hand;
      scene.grip = s.grip;
      scene.approach = s.approach;
      return;
    }
    scene.second_hand->hand = s.hand;
    scene.second_hand->grip = s.grip;
    scene.second_hand->approach = *s.approach;
  }

  // the scene's approach resolved in the part frame: snapped point, normal, direction
  json ApproachJson(const planner::SceneSpec& s) const {
    if (!s.approach) return nullptr;
    planner::SceneSpec at_part = s;
    at_part.assembly_path.clear();
    at_part.part.X_WP = Isometry3d::Identity();
    const planner::ApproachLine line = planner::ResolveApproach(
        app::SceneApproach(at_part, meshes), meshes.part_P, Isometry3d::Identity());
    const planner::ApproachSpec& a = *s.approach;
    return {{"point", Vec(a.p_PA)},
            {"suggested", a.kind == planner::ApproachSpec::Kind::kSuggested ? json(a.suggested)
                                                                            : json(nullptr)},
            {"tilt_deg", {a.tilt.x() * kRadToDeg, a.tilt.y() * kRadToDeg}},
            {"direction", a.direction_P ? Vec(*a.direction_P) : json(nullptr)},
            {"snapped", Vec(line.p_W)},
            {"normal", Vec(line.n_W)},
            {"arrow", Vec(line.d_W)}};
  }

  json HandJson(const planner::SceneSpec& s) const {
    const hand::HandModel hand = app::SceneHand(s);
    json sizes = json::array();
    for (const hand::HandSizePercentile& p : hand::HandSizePercentiles())
      sizes.push_back({{"name", p.name}, {"length_m", p.hand_length}, {"breadth_m", p.hand_breadth}});
    return {{"name", hand.name()},
            {"side", s.hand.choice.side == hand::Side::kLeft ? "left" : "right"},
            {"size", s.hand.percentile},
            {"length_m", hand.size().length_m},
            {"breadth_m", hand.size().breadth_m},
            {"percentiles", sizes}};
  }

  json PlanStatus() const {
    json out = {{"state", state},
                {"samples", samples.load()},
                {"force_closure", live->force_closure.load()},
                {"usable", live->usable.load()},
                {"best_epsilon", Optional(Finite(live->best_epsilon.load()))},
                {"seconds", seconds.load()},
                {"time_s", Optional(plan_time_s)},
                {"grasps", plan_grasps ? json(*plan_grasps) : json(nullptr)},
                {"error", error},
                {"summary", nullptr}};
    if (planned) {
      const planner::PlanSummary& m = planned->result.summary;
      out["summary"] = {{"samples", m.samples},
                        {"force_closure", m.force_closure},
                        {"usable", m.usable},
                        {"groups", m.groups},
                        {"best_epsilon", Optional(m.best_epsilon)},
                        {"seconds", m.seconds},
                        {"interrupted", m.interrupted},
                        {"diagnosis", m.diagnosis},
                        {"rejections", m.rejections},
                        {"grip", planned->scene.grip}};
    }
    return out;
  }

  // the last plan and its grasp with sample id `id` (404 when there is none)
  std::pair<std::shared_ptr<app::PlannedScene>, planner::GraspResult> FindGrasp(int id) {
    const std::lock_guard<std::mutex> lock(mutex);
    if (!planned) throw ApiError(409, "no plan yet: POST /api/plan first");
    for (const planner::GraspResult& g : planned->result.grasps)
      if (g.id == id) return {planned, g};
    throw ApiError(404, "no grasp with id " + std::to_string(id) + " in the last plan");
  }

  // ---- endpoints -------------------------------------------------------------------------------

  Response SceneInfo() {
    const std::lock_guard<std::mutex> lock(mutex);
    json obstacles = json::array();
    for (const app::PreparedObstacle& o : meshes.obstacles)
      obstacles.push_back({{"name", o.name}, {"pose", PoseJson(o.X_WB)}});
    json path = json::array();
    for (const Isometry3d& X : scene.assembly_path) path.push_back(PoseJson(X));
    json grips = json::array();
    const hand::HandModel hand = app::SceneHand(scene);
    for (const hand::Grip& g : hand.grips()) grips.push_back(g.name);
    const sim::Aabb box = sim::Bounds(meshes.part_P);
    const planner::PlanSettings& p = scene.planner;
    return Json({{"name", scene.name},
                 {"file", scene.file},
                 {"units", planner::UnitName(scene.units)},
                 {"out_dir", out_dir},
                 {"part",
                  {{"pose", PoseJson(X_WP())},
                   {"bounds_min", Vec(box.min)},
                   {"bounds_max", Vec(box.max)},
                   {"center_of_mass", Vec(scene.part.p_PCm ? *scene.part.p_PCm
                                                          : meshes.part_report.mass.center_of_mass)},
                   {"mass_kg", Optional(scene.part.mass)}}},
                 {"obstacles", obstacles},
                 {"assembly_path", path},
                 {"hand", HandJson(scene)},
                 {"grip", scene.grip},
                 {"grips", grips},
                 {"approach", ApproachJson(scene)},
                 {"second_hand", SecondHandJson()},
                 {"planner",
                  {{"seed", p.seed},
                   {"time_s", Optional(p.time_s)},
                   {"grasps", p.grasps ? json(*p.grasps) : json(nullptr)},
                   {"threads", threads}}},
                 {"color",
                  {{"method", scene.color.params.method ==
                                      sim::FeasibilityMethod::kPointwiseShortestDistance
                                  ? "psd"
                                  : "clearance"},
                   {"red_m", scene.color.red},
                   {"blue_m", scene.color.blue}}},
                 {"plan", PlanStatus()}});
  }

  // the second hand's side, size, grip and approach; null for a one-hand scene
  json SecondHandJson() const {
    if (!scene.second_hand) return nullptr;
    const planner::SceneSpec s = HandScene(true);
    json grips = json::array();
    const hand::HandModel hand = app::SceneHand(s);  // (kept: grips() refers into it)
    for (const hand::Grip& g : hand.grips()) grips.push_back(g.name);
    return {{"hand", HandJson(s)}, {"grip", s.grip}, {"grips", grips},
            {"approach", ApproachJson(s)}};
  }

  Response Meshes() {
    const std::lock_guard<std::mutex> lock(mutex);
    if (meshes_body.empty()) {
      json obstacles = json::array();
      for (const app::PreparedObstacle& o : meshes.obstacles) {
        json m = MeshJson(o.mesh_B);
        m["name"] = o.name;
        obstacles.push_back(m);
      }
      meshes_body = Dump({{"part", MeshJson(meshes.part_P)}, {"obstacles", obstacles}});
    }
    return {200, "application/json", meshes_body};
  }

  Response Color(const std::string& method) {
    {
      const std::lock_guard<std::mutex> lock(mutex);
      if (auto it = color_bodies.find(method); it != color_bodies.end())
        return {200, "application/json", it->second};
    }
    const std::lock_guard<std::mutex> colouring(colour_mutex);
    planner::SceneSpec s;
    {
      const std::lock_guard<std::mutex> lock(mutex);
      s = scene;
    }
    app::ColorResult c;
    app::WithThreads(threads, [&] {
      c = app::ColorScene(s, meshes,
                          method == "psd" ? sim::FeasibilityMethod::kPointwiseShortestDistance
                                          : sim::FeasibilityMethod::kEnvironmentClearance);
    });
    // the colours of graspsim color's PNG and PLY: red at red_mm, blue at blue_mm
    const sim::ColorMap map = sim::ColorMap::RedToBlue();
    const std::vector<Eigen::Vector3f> colours =
        sim::MapScalars(c.values, map, s.color.red, s.color.blue);
    std::vector<double> rgb;
    for (const Eigen::Vector3f& col : colours) rgb.insert(rgb.end(), {col.x(), col.y(), col.z()});
    json values = json::array();
    for (double v : c.values) values.push_back(Optional(Finite(v)));
    json suggestions = json::array();
    for (const sim::ApproachSuggestion& g : c.suggestions)
      suggestions.push_back({{"point", Vec(g.p_P)},
                             {"normal", Vec(g.n_P)},
                             {"area_m2", g.area},
                             {"min_value_m", g.min_value}});
    json legend = json::array();
    for (int k = 0; k <= 8; ++k) {
      const double t = k / 8.0;
      const Eigen::Vector3f col = map(t);
      legend.push_back({{"value_m", s.color.red + t * (s.color.blue - s.color.red)},
                        {"colour", {col.x(), col.y(), col.z()}}});
    }
    json out = MeshJson(c.part_P);
    out["method"] = method;
    out["red_m"] = s.color.red;
    out["blue_m"] = s.color.blue;
    out["values"] = values;
    out["colours"] = rgb;
    out["suggestions"] = suggestions;
    out["legend"] = legend;
    out["path_poses"] = c.path_poses;
    std::string body = Dump(out);
    const std::lock_guard<std::mutex> lock(mutex);
    color_bodies[method] = body;
    return {200, "application/json", body};
  }

  Response Grips() {
    const std::lock_guard<std::mutex> lock(mutex);
    json out = json::array();
    const hand::HandModel hand = app::SceneHand(scene);
    for (std::size_t i = 0; i < hand.grips().size(); ++i)
      out.push_back({{"index", i},
                     {"name", hand.grips()[i].name},
                     {"description", hand.grips()[i].description},
                     {"thumbnail", "/api/grips/" + std::to_string(i) + "/thumbnail.png"}});
    return Json({{"grips", out}, {"selected", scene.grip}});
  }

  Response GripThumbnail(int index) {
    planner::SceneSpec s;
    {
      const std::lock_guard<std::mutex> lock(mutex);
      s = scene;
    }
    const hand::HandModel hand = app::SceneHand(s);
    if (index >= static_cast<int>(hand.grips().size()))
      throw ApiError(404, "no grip " + std::to_string(index) + " (the hand has " +
                              std::to_string(hand.grips().size()) + ")");
    const std::string key =
        std::string(s.hand.choice.side == hand::Side::kLeft ? "left/" : "right/") +
        std::to_string(index);
    {
      const std::lock_guard<std::mutex> lock(mutex);
      if (auto it = thumbnails.find(key); it != thumbnails.end()) return Png(it->second);
    }
    sim::Renderer renderer(160, 160, 2);
    std::string png = PngBytes(planner::RenderGrip(renderer, hand, hand.grips()[index],
                                                   planner::GripState::kClosed));
    const std::lock_guard<std::mutex> lock(mutex);
    thumbnails[key] = png;
    return Png(std::move(png));
  }

  Response SetApproach(const ApiCall& c) {
    const std::lock_guard<std::mutex> lock(mutex);
    planner::SceneSpec s = HandScene(c.second_hand);
    planner::ApproachSpec a;
    a.kind = planner::ApproachSpec::Kind::kPoint;
    a.p_PA = c.point_P;
    a.tilt = c.tilt_deg / kRadToDeg;
    a.line = s.approach ? s.approach->line : 0;
    s.approach = a;
    json approach;
    try {
      approach = ApproachJson(s);
    } catch (const InputError& e) {
      throw ApiError(422, e.what());
    }
    // the snapped point is what the planner starts from: keep it (so saving records it)
    s.approach->p_PA = Vector3d(approach["snapped"][0], approach["snapped"][1], approach["snapped"][2]);
    SetHandScene(c.second_hand, s);
    return Json({{"approach", approach}, {"hand", c.second_hand ? "second" : "first"}});
  }

  Response SetGrip(const ApiCall& c) {
    const std::lock_guard<std::mutex> lock(mutex);
    planner::SceneSpec s = HandScene(c.second_hand);
    const hand::HandModel hand = app::SceneHand(s);
    std::string name;
    for (const hand::Grip& g : hand.grips())
      if (hand::NormalisedName(g.name) == hand::NormalisedName(c.name)) name = g.name;
    if (name.empty()) {
      std::string names;
      for (const hand::Grip& g : hand.grips()) names += (names.empty() ? "" : ", ") + g.name;
      throw ApiError(400, "name: unknown grip \"" + c.name + "\" (expected one of " + names + ")");
    }
    s.grip = name;
    SetHandScene(c.second_hand, s);
    return Json({{"grip", name}, {"hand", c.second_hand ? "second" : "first"}});
  }

  Response SetHand(const ApiCall& c) {
    const std::lock_guard<std::mutex> lock(mutex);
    planner::SceneSpec s = HandScene(c.second_hand);
    if (c.name == "left") s.hand.choice.side = hand::Side::kLeft;
    if (c.name == "right") s.hand.choice.side = hand::Side::kRight;
    if (!c.size.empty()) {
      const hand::HandSizePercentile* found = nullptr;
      std::string names;
      for (const hand::HandSizePercentile& p : hand::HandSizePercentiles()) {
        if (c.size == p.name) found = &p;
        names += (names.empty() ? "" : ", ") + std::string(p.name);
      }
      if (!found) throw ApiError(400, "size: unknown percentile \"" + c.size + "\" (expected " + names + ")");
      s.hand.percentile = found->name;
      s.hand.choice.length_m = found->hand_length;
      s.hand.choice.breadth_m = found->hand_breadth;
    } else if (c.hand_length_m) {
      s.hand.percentile.clear();
      s.hand.choice.length_m = c.hand_length_m;
      s.hand.choice.breadth_m = c.hand_breadth_m;
    }
    try {
      (void)app::SceneHand(s);
    } catch (const InputError& e) {
      throw ApiError(422, e.what());
    }
    SetHandScene(c.second_hand, s);
    return Json({{"hand", HandJson(s)}, {"which", c.second_hand ? "second" : "first"}});
  }

  Response StartHand() {
    planner::SceneSpec s;
    std::optional<planner::SceneSpec> second;
    {
      const std::lock_guard<std::mutex> lock(mutex);
      s = scene;
      if (scene.second_hand) second = HandScene(true);
    }
    json out = StartHandJson(s);
    if (second) {
      const json two = StartHandJson(*second);
      out["second_hand"] = two["hand"];
      out["second_palm_pose"] = two["palm_pose"];
    }
    return Json(out);
  }

  // the open hand where the planner starts (roll 0), as graspsim render draws it, part frame
  json StartHandJson(planner::SceneSpec s) const {
    s.assembly_path.clear();
    s.part.X_WP = Isometry3d::Identity();
    planner::RequireForPlanning(s);
    const hand::HandModel hand = app::SceneHand(s);
    planner::PlanRequest request = app::ScenePlanRequest(s, meshes, hand);
    request.settings.grasps = 1;
    const planner::Planner planner(request, hand);
    const Isometry3d X_PH = planner.StartPalmPose(0.0);
    return {{"hand", MeshJson(HandSurface(hand, hand.GetGrip(s.grip).q_open, X_PH), kHandRoundM)},
            {"palm_pose", PoseJson(X_PH)}};
  }

  Response StartPlan(const ApiCall& c) {
    const std::lock_guard<std::mutex> lock(mutex);
    if (state == "running")
      throw ApiError(409, "a plan is running (one at a time): wait for it or POST /api/plan/cancel");
    planner::SceneSpec s = scene;
    s.planner.time_s = c.time_s;
    s.planner.grasps = c.grasps;
    if (c.seed) s.planner.seed = *c.seed;
    s.planner.threads = threads;
    s.shake.enabled = false;  // the page shakes the grasp the user picks
    if (s.second_hand && !s.planner.grasps)
      throw ApiError(422, "grasps: required for a two-hand scene (pairs plan a sample count per "
                          "hand; a time budget alone is not enough)");
    try {
      planner::RequireForPlanning(s);
      (void)app::ScenePlanRequest(s, meshes, app::SceneHand(s));
    } catch (const InputError& e) {
      throw ApiError(422, e.what());
    }
    if (plan_thread.joinable()) plan_thread.join();  // the last one has finished
    cancel.store(false);
    live = std::make_unique<planner::PlanLiveCounts>();
    samples.store(0);
    seconds.store(0);
    state = "running";
    error.clear();
    plan_time_s = c.time_s;
    plan_grasps = c.grasps;
    s.planner.cancel = &cancel;
    planner::PlanLiveCounts* counts = live.get();
    plan_thread = std::thread([this, s, counts] { RunPlan(s, counts); });
    return Json(PlanStatus(), 202);
  }

  void RunPlan(const planner::SceneSpec& s, planner::PlanLiveCounts* counts) {
    const auto start = std::chrono::steady_clock::now();
    try {
      std::shared_ptr<app::PlannedScene> result;
      planner::PlanControl control;
      control.live = counts;
      app::WithThreads(threads, [&] {
        result = std::make_shared<app::PlannedScene>(app::PlanScene(
            s, meshes,
            [this](int done, double t) {
              samples.store(done);
              seconds.store(t);
            },
            control));
      });
      result->scene.planner.cancel = nullptr;
      result->request.settings.cancel = nullptr;
      const std::lock_guard<std::mutex> lock(mutex);
      samples.store(result->result.summary.samples);
      seconds.store(result->result.summary.seconds);
      // the final counts (a two-hand plan counts pairs, which the live counts do not see)
      counts->force_closure.store(result->result.summary.force_closure);
      counts->usable.store(result->result.summary.usable);
      if (result->result.summary.best_epsilon) counts->best_epsilon.store(*result->result.summary.best_epsilon);
      state = result->result.summary.interrupted ? "cancelled" : "done";
      planned = std::move(result);
      skin_bodies.clear();
    } catch (const std::exception& e) {
      const std::lock_guard<std::mutex> lock(mutex);
      seconds.store(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
      state = "failed";
      error = e.what();
    }
  }

  Response Grasps() {
    const std::lock_guard<std::mutex> lock(mutex);
    if (!planned) throw ApiError(409, "no plan yet: POST /api/plan first");
    const std::vector<planner::GraspResult>& ranked = planned->result.grasps;
    json rows = json::array();
    int rank = 0;
    for (int i : planner::GroupLeaders(ranked, static_cast<int>(ranked.size()))) {
      json row = GraspRow(ranked[i]);
      row["rank"] = ++rank;
      rows.push_back(row);
    }
    return Json({{"grasps", rows},
                 {"usable", planned->result.summary.usable},
                 {"groups", planned->result.summary.groups},
                 {"rank_by", planner::ToString(planned->request.settings.rank_by)}});
  }

  Response Grasp(int id) {
    const auto found = FindGrasp(id);  // (no structured binding: clang 14 cannot capture one)
    const std::shared_ptr<app::PlannedScene>& plan = found.first;
    const planner::GraspResult& g = found.second;
    const Isometry3d X_PW = plan->request.X_WP.inverse(Eigen::Isometry);
    json contacts = json::array();
    for (const planner::Contact& k : g.contacts)
      contacts.push_back({{"link", k.link}, {"point", Vec(X_PW * k.p_W)},
                          {"normal", Vec(X_PW.linear() * k.n_W)}});
    json out = GraspRow(g);
    out["grip"] = g.grip;
    out["roll_deg"] = g.roll * kRadToDeg;
    out["palm_pose"] = PoseJson(X_PW * g.X_WH());
    out["joints"] = std::vector<double>(g.joints.data(), g.joints.data() + g.joints.size());
    out["contact_points"] = contacts;
    out["mu"] = g.quality.mu;
    out["cone_half_angle_deg"] = std::atan(g.quality.mu) * kRadToDeg;
    out["palm_gap_mm"] = g.palm_gap * 1e3;
    out["pair"] = nullptr;
    if (g.pair) {
      const auto hand_json = [&](const planner::HandGrasp& h) {
        return json{{"id", h.id},
                    {"grip", h.grip},
                    {"roll_deg", h.roll * kRadToDeg},
                    {"palm_pose", PoseJson(X_PW * h.X_WH())},
                    {"joints", std::vector<double>(h.joints.data(), h.joints.data() + h.joints.size())},
                    {"contacts", h.contacts.size()},
                    {"epsilon", h.epsilon},
                    {"palm_gap_mm", h.palm_gap * 1e3}};
      };
      out["pair"] = {{"first", hand_json(g.pair->first)},
                     {"second", hand_json(g.pair->second)},
                     {"hand_gap_mm", g.pair->hand_gap * 1e3}};
    }
    return Json(out);
  }

  // the grasp's hand (and the second hand of a pair) as link shapes or skin, part frame; the
  // skins are kept per grasp (a grasp's skin costs tens of ms, its JSON is hundreds of kB)
  Response GraspHand(int id, HandLook look) {
    const auto found = FindGrasp(id);  // (no structured binding: clang 14 cannot capture one)
    const std::shared_ptr<app::PlannedScene>& plan = found.first;
    const planner::GraspResult& g = found.second;
    if (look == HandLook::kSkin) {
      const std::lock_guard<std::mutex> lock(mutex);
      if (planned == plan)
        if (auto it = skin_bodies.find(id); it != skin_bodies.end())
          return {200, "application/json", it->second};
    }
    const Isometry3d X_PW = plan->request.X_WP.inverse(Eigen::Isometry);
    json out = {{"hand", MeshJson(HandSurface(plan->hand, g.joints, X_PW * g.X_WH(), look), kHandRoundM)},
                {"look", look == HandLook::kSkin ? "skin" : "links"}};
    if (g.pair && plan->second)
      out["second_hand"] = MeshJson(
          HandSurface(plan->second->hand, g.pair->second.joints, X_PW * g.pair->second.X_WH(), look),
          kHandRoundM);
    std::string body = Dump(out);
    if (look == HandLook::kSkin) {
      const std::lock_guard<std::mutex> lock(mutex);
      if (planned == plan) skin_bodies[id] = body;
    }
    return {200, "application/json", std::move(body)};
  }

  Response GraspImage(int id) {
    const auto found = FindGrasp(id);  // (no structured binding: clang 14 cannot capture one)
    const std::shared_ptr<app::PlannedScene>& plan = found.first;
    const planner::GraspResult& g = found.second;
    return Png(PngBytes(app::RenderSceneGrasp(plan->scene, meshes, g, "", 800, 600, 2)));
  }

  Response Shake(int id) {
    std::unique_lock<std::mutex> one(shake_mutex, std::try_to_lock);
    if (!one.owns_lock()) throw ApiError(409, "a shake is running (one at a time)");
    const auto found = FindGrasp(id);  // (no structured binding: clang 14 cannot capture one)
    const std::shared_ptr<app::PlannedScene>& plan = found.first;
    const planner::GraspResult& g = found.second;
    if (!g.usable()) throw ApiError(422, "grasp " + std::to_string(id) + " is not usable (" + g.rejection + ")");
    planner::ShakeReport report;
    app::WithThreads(threads, [&] {
      report = app::ShakeGraspReport(plan->scene, meshes, plan->hand, plan->request.X_WP, g,
                                     kShakeRecordPeriodS);
    });
    {
      const std::lock_guard<std::mutex> lock(mutex);
      for (planner::GraspResult& r : plan->result.grasps)
        if (r.id == id) r.shake = report.outcome;
    }
    // the replay in the part frame: the part at X_PW D_W X_WP relative to the still hand
    const Isometry3d X_WP = plan->request.X_WP;
    const Isometry3d X_PW = X_WP.inverse(Eigen::Isometry);
    json frames = json::array();
    for (const planner::ShakeFrame& f : report.trajectory)
      frames.push_back({{"t_s", f.t_s},
                        {"phase", f.phase},
                        {"motion", PoseJson(X_PW * f.D_W * X_WP)},
                        {"gravity", Vec(X_PW.linear() * f.gravity_W)}});
    json phases = json::array();
    for (const planner::ShakePhase& p : report.phases)
      phases.push_back({{"name", p.name},
                        {"start_s", p.start_s},
                        {"slip_mm", p.slip_m * 1e3},
                        {"slip_deg", p.slip_angle_rad * kRadToDeg},
                        {"fell_at_s", Optional(p.fell_at_s)}});
    return Json({{"id", id},
                 {"outcome", ShakeJson(report.outcome)},
                 {"phases", phases},
                 {"frames", frames},
                 {"record_period_s", kShakeRecordPeriodS}});
  }

  Response Save(const ApiCall& c) {
    const std::lock_guard<std::mutex> one(save_mutex);
    std::shared_ptr<app::PlannedScene> plan;
    planner::SceneSpec s;
    {
      const std::lock_guard<std::mutex> lock(mutex);
      plan = planned;
      s = plan ? plan->scene : scene;
    }
    if (!s.approach || s.grip.empty())
      throw ApiError(409, "nothing to save yet: pick a point on the part and a grip first");
    std::error_code ec;
    fs::create_directories(out_dir, ec);
    if (ec) throw ApiError(500, out_dir + ": cannot create the output folder (" + ec.message() + ")");
    std::vector<std::string> written;

    // the scene with the session's choices, its paths relative to the output folder
    planner::SceneChoices choices;
    choices.name = s.name;
    // one hand's side, size, grip and approach; a suggestion is saved as the point it resolves
    // to, an explicit direction as it is
    const auto hand_choices = [this](const planner::SceneSpec& h, planner::HandChoices& out) {
      out.side = h.hand.choice.side;
      out.percentile = h.hand.percentile;
      if (h.hand.percentile.empty()) {
        out.length_m = h.hand.choice.length_m;
        out.breadth_m = h.hand.choice.breadth_m;
      }
      out.grip = h.grip;
      const json approach = ApproachJson(h);
      out.p_PA = Vector3d(approach["snapped"][0], approach["snapped"][1], approach["snapped"][2]);
      out.tilt = h.approach->tilt;
      out.direction_P = h.approach->direction_P;
    };
    hand_choices(s, choices);
    if (s.second_hand) hand_choices(app::SecondHandScene(s), choices.second_hand.emplace());
    choices.seed = s.planner.seed;
    if (plan) {
      // the samples done: plan reproduces them (a two-hand plan: its samples per hand; its
      // summary counts pairs)
      choices.grasps = plan->second ? plan->scene.planner.grasps : plan->result.summary.samples;
    } else {
      choices.grasps = s.planner.grasps;
      choices.time_s = s.planner.time_s;
    }
    const std::string scene_path = (fs::path(out_dir) / "scene.yaml").string();
    const std::string text = planner::RewriteScene(scene_text, s.file, s.units, choices,
                                                   scene_dir, out_dir);
    planner::ParseScene(text, scene_path, out_dir);  // what is written reads back
    sim::WriteFileAtomically(scene_path, text);
    written.push_back(scene_path);

    if (plan) {
      app::PlannedScene copy = [&] {
        const std::lock_guard<std::mutex> lock(mutex);
        return *plan;
      }();
      copy.scene.file = scene_path;  // grasps.json names the saved scene (graspsim shake finds it)
      copy.scene.output.png = false;
      for (const std::string& f : app::WritePlanFiles(copy, out_dir)) written.push_back(f);
      const std::vector<planner::GraspResult>& ranked = copy.result.grasps;
      const planner::GraspResult* drawn = nullptr;
      for (const planner::GraspResult& g : ranked)
        if (c.grasp ? g.id == *c.grasp : g.usable()) {
          drawn = &g;
          break;
        }
      if (c.grasp && !drawn) throw ApiError(404, "no grasp with id " + std::to_string(*c.grasp));
      if (!drawn && !ranked.empty()) drawn = &ranked.front();
      if (drawn) {
        const std::string png = (fs::path(out_dir) / "grasp.png").string();
        sim::WritePng(app::RenderSceneGrasp(copy.scene, meshes, *drawn), png);
        written.push_back(png);
      }
    }
    return Json({{"dir", out_dir}, {"files", written}});
  }

  Response Dispatch(const ApiCall& c) {
    switch (c.endpoint) {
      case Endpoint::kScene: return SceneInfo();
      case Endpoint::kMeshes: return Meshes();
      case Endpoint::kColor: return Color(c.name);
      case Endpoint::kGrips: return Grips();
      case Endpoint::kGripThumbnail: return GripThumbnail(c.index);
      case Endpoint::kSetApproach: return SetApproach(c);
      case Endpoint::kSetGrip: return SetGrip(c);
      case Endpoint::kSetHand: return SetHand(c);
      case Endpoint::kStartHand: return StartHand();
      case Endpoint::kStartPlan: return StartPlan(c);
      case Endpoint::kPlanStatus: {
        const std::lock_guard<std::mutex> lock(mutex);
        return Json(PlanStatus());
      }
      case Endpoint::kCancelPlan: {
        cancel.store(true);
        const std::lock_guard<std::mutex> lock(mutex);
        return Json(PlanStatus());
      }
      case Endpoint::kGrasps: return Grasps();
      case Endpoint::kGrasp: return Grasp(c.index);
      case Endpoint::kGraspHand: return GraspHand(c.index, HandLook::kLinks);
      case Endpoint::kGraspSkin: return GraspHand(c.index, HandLook::kSkin);
      case Endpoint::kGraspImage: return GraspImage(c.index);
      case Endpoint::kShake: return Shake(c.index);
      case Endpoint::kSave: return Save(c);
    }
    throw ApiError(404, "unknown endpoint");
  }
};

Session::Session(const ServeOptions& options) : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.options = options;
  m.scene_text = sim::ReadWholeFile(options.scene);
  m.scene = planner::LoadScene(options.scene);
  m.scene_dir = fs::absolute(options.scene).parent_path().lexically_normal().string();
  m.out_dir = fs::absolute(app::OutputDir(m.scene, options.out_dir)).lexically_normal().string();
  m.threads = app::ThreadCount(options.threads > 0 ? options.threads : m.scene.planner.threads);
  m.scene.planner.threads = m.threads;
  app::WithThreads(m.threads, [&] { m.meshes = app::PrepareSceneMeshes(m.scene); });
}

Session::~Session() { Stop(); }

void Session::Stop() {
  impl_->cancel.store(true);
  if (impl_->plan_thread.joinable()) impl_->plan_thread.join();
}

const std::string& Session::scene_dir() const { return impl_->scene_dir; }
const std::string& Session::out_dir() const { return impl_->out_dir; }

Response Session::Handle(const std::string& method, const std::string& path,
                         const std::string& body) {
  try {
    return impl_->Dispatch(ParseApiRequest(method, path, body));
  } catch (const ApiError& e) {
    return Json({{"error", e.what()}}, e.status());
  } catch (const InputError& e) {
    return Json({{"error", e.what()}}, 422);
  } catch (const std::exception& e) {
    return Json({{"error", std::string("internal error: ") + e.what()}}, 500);
  }
}

}  // namespace graspsim::serve
