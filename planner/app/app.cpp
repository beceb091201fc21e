#include "planner/app/app.h"
#include "planner/app/pictures.h"

#include <tbb/global_control.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <filesystem>
#include <sstream>
#include <thread>

#include "planner/render/grasp_render.h"
#include "sim/atomic_file.h"
#include "sim/error.h"
#include "sim/mesh_io.h"

namespace graspsim::app {
namespace {

namespace fs = std::filesystem;
using Eigen::Isometry3d;
using Eigen::Vector3d;

std::string UnitNameForScale(double scale) {
  for (const char* unit : {"m", "cm", "mm", "inch"}) {
    if (sim::UnitScale(unit) == scale) return unit;
  }
  std::ostringstream s;
  s << scale << " m";
  return s.str();
}

// Throws the check's error (or its unusability) as an InputError naming the file and, for an
// obstacle, the scene line that names it.
void RequireUsable(const MeshCheck& check, const planner::SceneSpec& scene, int line) {
  if (!check.prepared) {
    if (line > 0) throw InputError(scene.file, line, check.role + " '" + check.name + "': " + check.error);
    throw InputError(check.error);
  }
  if (!check.prepared->report.usable()) {
    const std::string what = check.path + ": the " + check.role +
                             " mesh is not usable (no triangle with area is left after repair, "
                             "or its mass properties are not finite)";
    throw line > 0 ? InputError(scene.file, line, what) : InputError(what);
  }
}

}  // namespace

int ThreadCount(int threads) {
  return threads > 0 ? threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
}

void WithThreads(int threads, const std::function<void()>& f) {
  // an arena of n slots bounds every TBB loop that f starts; the global limit bounds loops that
  // start their own arenas (the planner's): n workers and the caller, which only reports progress
  // while they sample
  const int n = ThreadCount(threads);
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, n + 1);
  tbb::task_arena arena(n);
  arena.execute(f);
}

// ---- meshes -----------------------------------------------------------------------------------

MeshCheck CheckMeshFile(const std::string& role, const std::string& name, const std::string& path,
                        double scale) {
  MeshCheck check;
  check.role = role;
  check.name = name;
  check.path = path;
  check.unit = UnitNameForScale(scale);
  check.scale = scale;
  try {
    sim::LoadOptions load;
    load.unit_scale = scale;
    sim::TriangleMesh mesh = sim::LoadMesh(path, load);
    sim::MeshReport report = sim::PrepareMesh(mesh);
    check.prepared = sim::PreparedMesh{std::move(mesh), std::move(report)};
  } catch (const InputError& e) {
    check.error = e.what();
  }
  return check;
}

std::vector<MeshCheck> CheckSceneMeshes(const planner::SceneSpec& scene) {
  std::vector<MeshCheck> checks;
  checks.push_back(CheckMeshFile("part", "", scene.part.mesh, scene.part.mesh_scale));
  for (const planner::ObstacleSpec& o : scene.obstacles) {
    checks.push_back(CheckMeshFile("obstacle", o.name, o.mesh, o.mesh_scale));
  }
  return checks;
}

SceneMeshes PrepareSceneMeshes(const planner::SceneSpec& scene) {
  std::vector<MeshCheck> checks = CheckSceneMeshes(scene);
  RequireUsable(checks[0], scene, 0);
  SceneMeshes meshes;
  meshes.part_P = std::move(checks[0].prepared->mesh);
  meshes.part_report = std::move(checks[0].prepared->report);
  for (std::size_t i = 0; i < scene.obstacles.size(); ++i) {
    MeshCheck& c = checks[i + 1];
    RequireUsable(c, scene, scene.obstacles[i].line);
    meshes.obstacles.push_back(
        {scene.obstacles[i].name, std::move(c.prepared->mesh), scene.obstacles[i].X_WB});
  }
  return meshes;
}

hand::HandModel SceneHand(const planner::SceneSpec& scene) {
  try {
    return hand::MakeHand(scene.hand.choice);
  } catch (const InputError& e) {
    if (scene.hand.line > 0) throw InputError(scene.file, scene.hand.line, e.what());
    throw;
  }
}

// ---- colour -----------------------------------------------------------------------------------

ColorResult ColorScene(const planner::SceneSpec& scene, const SceneMeshes& meshes,
                       std::optional<sim::FeasibilityMethod> method) {
  sim::FeasibilityParams params = scene.color.params;
  if (method) params.method = *method;
  params.threads = scene.planner.threads;
  ColorResult r;
  r.method = params.method;
  r.mesh_vertices = meshes.part_P.num_vertices();
  r.part_P = scene.color.max_edge > 0 ? sim::SubdivideLongEdges(meshes.part_P, scene.color.max_edge)
                                      : meshes.part_P;
  r.n_P = sim::VertexNormals(r.part_P);
  std::vector<sim::Obstacle> obstacles;
  for (const PreparedObstacle& o : meshes.obstacles) obstacles.push_back({o.mesh_B, o.X_WB});
  const std::vector<Isometry3d> path = scene.assembly_path.empty()
                                           ? std::vector<Isometry3d>{scene.part.X_WP}
                                           : scene.assembly_path;
  r.path_poses = static_cast<int>(path.size());
  const sim::FeasibilityScene feasibility(obstacles, params.threads);
  r.obstacle_triangles = feasibility.num_triangles();
  if (params.method == sim::FeasibilityMethod::kPointwiseShortestDistance) {
    r.values = feasibility.PointwiseShortestDistance(r.part_P, path, params);
  } else {
    // the part hides parts of itself too: the clearance is the nearer of both
    r.values = feasibility.EnvironmentClearance(r.part_P, r.n_P, path, params);
    const std::vector<double> self = sim::SelfClearance(r.part_P, r.n_P, params);
    for (std::size_t i = 0; i < r.values.size(); ++i) {
      if (!std::isnan(r.values[i])) r.values[i] = std::min(r.values[i], self[i]);
    }
  }
  r.suggestions = sim::SuggestApproachPoints(r.part_P, r.n_P, r.values, scene.color.blue,
                                             scene.color.suggestions);
  return r;
}

planner::ApproachRequest SceneApproach(const planner::SceneSpec& scene, const SceneMeshes& meshes) {
  if (!scene.approach) {
    throw InputError(scene.file, 0,
                     "the planner needs an `approach:` with a point on the part (e.g. "
                     "approach: {point: [0, 0, 0.1]}) or a colouring suggestion (suggested: 1)");
  }
  const planner::ApproachSpec& a = *scene.approach;
  // with an assembly path the hand picks the part up at the path's start
  const Isometry3d X_WP = scene.assembly_path.empty() ? scene.part.X_WP : scene.assembly_path.front();
  Vector3d p_PA = a.p_PA;
  if (a.kind == planner::ApproachSpec::Kind::kSuggested) {
    const ColorResult color = ColorScene(scene, meshes);
    if (a.suggested > static_cast<int>(color.suggestions.size())) {
      throw InputError(scene.file, a.line,
                       "approach.suggested: the colouring suggests " +
                           std::to_string(color.suggestions.size()) +
                           " approach points (was " + std::to_string(a.suggested) +
                           "; `graspsim color` lists them)");
    }
    p_PA = color.suggestions[a.suggested - 1].p_P;
  }
  planner::ApproachRequest request;
  request.point_W = X_WP * p_PA;
  request.tilt = a.tilt;
  if (a.direction_P) request.direction_W = X_WP.linear() * *a.direction_P;
  return request;
}

// ---- plan -------------------------------------------------------------------------------------

planner::PlanRequest ScenePlanRequest(const planner::SceneSpec& scene, const SceneMeshes& meshes,
                                      const hand::HandModel& hand) {
  if (scene.grip.empty()) {
    throw InputError(scene.file, 0, "the planner needs a `grip:` (e.g. grip: Spherical Grip)");
  }
  try {
    (void)hand.GetGrip(scene.grip);
  } catch (const InputError& e) {
    throw InputError(scene.file, scene.grip_line, e.what());
  }
  planner::PlanRequest r;
  r.grip = scene.grip;
  r.part_mesh_P = meshes.part_P;
  r.X_WP = scene.assembly_path.empty() ? scene.part.X_WP : scene.assembly_path.front();
  if (scene.part.mass) r.mass = *scene.part.mass;
  r.p_PCm = scene.part.p_PCm ? *scene.part.p_PCm : meshes.part_report.mass.center_of_mass;
  for (const PreparedObstacle& o : meshes.obstacles) r.obstacles.push_back({o.name, o.mesh_B, o.X_WB});
  r.assembly_path = scene.assembly_path;
  r.approach = SceneApproach(scene, meshes);
  r.settings = scene.planner;
  r.settings.threads = ThreadCount(scene.planner.threads);

  const planner::QualitySpec& q = scene.quality;
  r.quality.mu = q.mu;
  r.quality.edges = q.edges;
  r.quality.torque_origin = r.X_WP * (q.p_PT ? *q.p_PT : r.p_PCm);
  std::vector<Vector3d> p_WV;
  p_WV.reserve(r.part_mesh_P.vertices.size());
  for (const Vector3d& v : r.part_mesh_P.vertices) p_WV.push_back(r.X_WP * v);
  r.quality.torque_scale = planner::TorqueScale(p_WV, r.quality.torque_origin, q.torque_scale);
  for (const planner::TaskWrench& w : q.task_wrenches_P)
    r.task_wrenches.push_back({r.X_WP.linear() * w.f_W, r.X_WP.linear() * w.tau_W});
  return r;
}

planner::SceneSpec SecondHandScene(const planner::SceneSpec& scene) {
  if (!scene.second_hand) throw InputError(scene.file, 0, "the scene has no second_hand");
  planner::SceneSpec second = scene;
  second.hand = scene.second_hand->hand;
  second.grip = scene.second_hand->grip;
  second.grip_line = scene.second_hand->grip_line;
  second.approach = scene.second_hand->approach;
  second.second_hand.reset();
  return second;
}

namespace {

// "16 x 16 most promising, coordinate ascent from the best 4" or "exhaustive"
std::string PairingText(const planner::TwoHandSettings& p) {
  if (p.exhaustive) return "exhaustive";
  return std::to_string(p.candidates) + " x " + std::to_string(p.candidates) +
         " most promising, coordinate ascent from the best " + std::to_string(p.refine);
}

PlannedScene PlanSceneTwoHands(const planner::SceneSpec& scene, const SceneMeshes& meshes,
                               const planner::PlanProgress& progress,
                               const planner::PlanControl& control) {
  if (control.resume) RequireResumable(scene);
  if (!scene.planner.grasps)
    throw InputError(scene.file, scene.second_hand->line,
                     "planner.grasps: a two-hand plan needs a number of samples per hand (a "
                     "time budget alone is not enough; give planner.grasps or --grasps)");
  const planner::SceneSpec second_scene = SecondHandScene(scene);
  PlannedScene plan{scene, {}, SceneHand(scene), {}, std::nullopt};
  plan.request = ScenePlanRequest(scene, meshes, plan.hand);
  SecondHandPlan second{SceneHand(second_scene), {}, {}};
  second.request = ScenePlanRequest(second_scene, meshes, second.hand);
  const planner::TwoHandResult r =
      planner::PlanTwoHands(plan.request, plan.hand, second.request, second.hand,
                            scene.second_hand->pairs, progress);
  plan.result = r.pairs;
  second.info.second_hand = second.hand.name();
  for (const hand::Dof& d : second.hand.dofs()) second.info.second_dof_names.push_back(d.name);
  second.info.second_approach = r.second_approach;
  second.info.pairing = PairingText(scene.second_hand->pairs);
  second.info.first = r.first;
  second.info.second = r.second;
  second.info.first_candidates = r.first_candidates;
  second.info.second_candidates = r.second_candidates;
  plan.second = std::move(second);
  if (scene.shake.enabled) {
    ShakeGrasps(scene, meshes, plan.hand, plan.request.X_WP, plan.result.grasps, scene.shake.top,
                scene.planner.threads);
  }
  return plan;
}

}  // namespace

PlannedScene PlanScene(const planner::SceneSpec& scene, const SceneMeshes& meshes,
                       const planner::PlanProgress& progress,
                       const planner::PlanControl& control) {
  if (scene.second_hand) return PlanSceneTwoHands(scene, meshes, progress, control);
  PlannedScene plan{scene, {}, SceneHand(scene), {}, std::nullopt};
  plan.request = ScenePlanRequest(scene, meshes, plan.hand);
  plan.result = planner::Plan(plan.request, plan.hand, progress, control);
  if (scene.shake.enabled && !plan.result.summary.interrupted) {
    ShakeGrasps(scene, meshes, plan.hand, plan.request.X_WP, plan.result.grasps, scene.shake.top,
                scene.planner.threads);
  }
  return plan;
}

std::string OutputDir(const planner::SceneSpec& scene, const std::string& given) {
  if (!given.empty()) return given;
  if (!scene.output.dir.empty()) return scene.output.dir;
  return (fs::path("out") / scene.name).string();
}

namespace {

void CreateFolder(const std::string& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw InputError(dir + ": cannot create the output folder (" + ec.message() + ")");
}

}  // namespace

std::vector<std::string> WritePlanFiles(const PlannedScene& plan, const std::string& dir) {
  CreateFolder(dir);
  std::vector<std::string> written;
  planner::RunInfo info;
  info.scene = plan.scene.file;
  info.hand = plan.hand.name();
  for (const hand::Dof& d : plan.hand.dofs()) info.dof_names.push_back(d.name);
  for (const hand::Link& l : plan.hand.links()) info.link_names.push_back(l.name);
  info.settings = plan.request.settings;
  info.approach = plan.result.approach;
  info.X_WP = plan.request.X_WP;
  if (plan.second) info.two_hands = plan.second->info;
  // the shake strips first, so that grasps.json names only strips that were written
  std::vector<planner::GraspResult> grasps = plan.result.grasps;
  std::vector<int> shaken;
  for (std::size_t i = 0; i < grasps.size(); ++i)
    if (grasps[i].shake) shaken.push_back(static_cast<int>(i));
  const std::vector<std::string> strips =
      WriteSceneShakeStrips(plan.scene, dir, plan.request, plan.hand, grasps, shaken,
                            plan.second ? &plan.second->hand : nullptr);
  const std::string json = (fs::path(dir) / "grasps.json").string();
  sim::WriteFileAtomically(json, planner::GraspsJson(info, plan.result.summary, grasps));
  written.push_back(json);
  if (plan.scene.output.csv) {
    const std::string csv = (fs::path(dir) / "grasps.csv").string();
    sim::WriteFileAtomically(csv, planner::GraspsCsv(plan.result.grasps));
    written.push_back(csv);
  }
  if (plan.scene.output.png && plan.scene.output.top > 0 && !plan.result.grasps.empty()) {
    planner::SnapshotSettings shots;
    shots.top = plan.scene.output.top;
    shots.width = plan.scene.render.width;
    shots.height = plan.scene.render.height;
    shots.supersample = plan.scene.render.supersample;
    shots.picture = GraspPictureOptionsOf(plan.scene);
    shots.rejected = plan.scene.output.rejected;
    shots.rejections = plan.result.summary.rejections;
    for (const std::string& p :
         planner::WriteGraspSnapshots(dir, plan.request, plan.hand, plan.result.grasps,
                                      plan.result.approach.d_W, shots,
                                      plan.second ? &plan.second->hand : nullptr))
      written.push_back(p);
  }
  written.insert(written.end(), strips.begin(), strips.end());
  return written;
}

}  // namespace graspsim::app
