#pragma once
// One library call per command, shared by every front end (the CLI, `serve`, `batch`, Python):
// each takes a scene (planner/scene/scene.h) and plain options and returns plain values; the
// ones named ...Files also write the command's files (atomically). A front end parses its input,
// calls one of these and prints or serves the result; it never repeats a pipeline.
//
//   app::SceneMeshes meshes = app::PrepareSceneMeshes(scene);     // the one mesh recipe
//   app::PlannedScene plan = app::PlanScene(scene, meshes, {});   // sample, approach, close, score
//   app::WritePlanFiles(plan, "out/cylinder");                    // grasps.json, csv, PNGs
//
// Threads: every call runs at most `threads` worker threads (0 = all cores), mesh preparation
// included; results never depend on the count.

#include <Eigen/Geometry>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "hand/hand_model.h"
#include "planner/plan.h"
#include "planner/results.h"
#include "planner/scene/scene.h"
#include "planner/shake/shake.h"
#include "sim/feasibility.h"
#include "sim/image.h"
#include "sim/mesh_report.h"

namespace graspsim::app {

/// Runs f with at most `threads` worker threads for every parallel loop inside it (0 = all
/// cores): a oneTBB arena, so library loops (mesh orientation, colouring, planning) obey it.
void WithThreads(int threads, const std::function<void()>& f);

/// The number of threads `threads` means: itself when > 0, else the hardware's.
int ThreadCount(int threads);

// ---- meshes -----------------------------------------------------------------------------------

/// One mesh file of a scene and the outcome of the one preparation recipe (load scaled to
/// metres, weld and repair, orient outward by visibility, analyse): a report, or the load error.
struct MeshCheck {
  std::string role;    ///< "part", "obstacle" or "mesh"
  std::string name;    ///< obstacle name; empty otherwise
  std::string path;
  std::string unit;    ///< unit name of the file's coordinates ("m", "mm", ...)
  double scale = 1;    ///< metres per file unit
  std::optional<sim::PreparedMesh> prepared;
  std::string error;   ///< the load error when prepared is empty
  bool usable() const { return prepared && prepared->report.usable(); }
};

/// Prepares one mesh file; a load error is kept as the check's error (never thrown).
MeshCheck CheckMeshFile(const std::string& role, const std::string& name, const std::string& path,
                        double scale);

/// The report of one check as `graspsim check` prints it: text lines (each ending in '\n'), or
/// one JSON object (text, 2-space indentation).
std::string MeshCheckText(const MeshCheck& check);
std::string MeshCheckJson(const MeshCheck& check);

/// Every mesh of a scene: the part first, then the obstacles in file order.
std::vector<MeshCheck> CheckSceneMeshes(const planner::SceneSpec& scene);

/// An obstacle, prepared, at its scene pose X_WB.
struct PreparedObstacle {
  std::string name;
  sim::TriangleMesh mesh_B;
  Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();
};

/// The scene's meshes after the one recipe: the part in its own frame P, the obstacles in theirs.
struct SceneMeshes {
  sim::TriangleMesh part_P;
  sim::MeshReport part_report;
  std::vector<PreparedObstacle> obstacles;
};

/// CheckSceneMeshes, then throws InputError naming the file (and the scene line of an
/// obstacle) when a mesh cannot be read or has no usable triangle.
SceneMeshes PrepareSceneMeshes(const planner::SceneSpec& scene);

/// The scene's hand: built in or from a file, on the scene's side, scaled to its size.
hand::HandModel SceneHand(const planner::SceneSpec& scene);

// ---- colour -----------------------------------------------------------------------------------

/// The feasibility colouring of a scene's part (paper's Pointwise Shortest Distance or
/// Environment Clearance over the assembly path) and the approach points it suggests.
struct ColorResult {
  sim::FeasibilityMethod method;
  sim::TriangleMesh part_P;                  ///< the part as coloured (edges refined)
  std::vector<Eigen::Vector3d> n_P;          ///< outward vertex normals
  std::vector<double> values;                ///< per vertex (m); NaN where no normal
  std::vector<sim::ApproachSuggestion> suggestions;  ///< best first
  int mesh_vertices = 0;                     ///< vertices before refinement
  int obstacle_triangles = 0;
  int path_poses = 1;
};

/// Colours the part with the scene's color settings (method overridden when given).
ColorResult ColorScene(const planner::SceneSpec& scene, const SceneMeshes& meshes,
                       std::optional<sim::FeasibilityMethod> method = std::nullopt);

/// ColorScene, then color_<method>.ply, .csv, .png (when png) and suggestions.json into dir.
/// Returns the paths written.
std::vector<std::string> WriteColorFiles(const planner::SceneSpec& scene,
                                         const SceneMeshes& meshes, const ColorResult& color,
                                         const std::string& dir, bool png);

/// The approach of a scene as the planner takes it: the scene's point, or suggestion N of the
/// colouring (the same suggestions `graspsim color` writes). Throws InputError naming the scene
/// line when the scene has no approach or suggestion N does not exist.
planner::ApproachRequest SceneApproach(const planner::SceneSpec& scene, const SceneMeshes& meshes);

// ---- plan -------------------------------------------------------------------------------------

/// The second hand of a two-hand plan: its model, its request and what the pairing recorded.
struct SecondHandPlan {
  hand::HandModel hand;
  planner::PlanRequest request;
  planner::TwoHandInfo info;
};

/// A planning run's request built from the scene (meshes, world poses, quality parameters), its
/// hand, and the ranked result; for a scene with a second hand, result holds the ranked pairs.
struct PlannedScene {
  planner::SceneSpec scene;
  planner::PlanRequest request;
  hand::HandModel hand;
  planner::PlanResult result;
  std::optional<SecondHandPlan> second;
};

/// The request for a scene: throws InputError "file:line: ..." when the scene lacks a grip or an
/// approach, names a grip the hand does not have, or its meshes are unusable.
planner::PlanRequest ScenePlanRequest(const planner::SceneSpec& scene, const SceneMeshes& meshes,
                                      const hand::HandModel& hand);

/// The scene as the second hand sees it: hand, grip and approach replaced by second_hand's.
/// Throws InputError naming the file when the scene has no second hand.
planner::SceneSpec SecondHandScene(const planner::SceneSpec& scene);

/// Plans the scene (ScenePlanRequest, then planner::Plan; with a second hand
/// planner::PlanTwoHands, the pairs held by both hands), then shakes the best
/// scene.shake.top usable grasps when scene.shake.enabled (not when interrupted). progress and
/// control as planner::Plan.
PlannedScene PlanScene(const planner::SceneSpec& scene, const SceneMeshes& meshes,
                       const planner::PlanProgress& progress = {},
                       const planner::PlanControl& control = {});

/// An earlier plan to continue: its scene with the recorded planner settings (threads aside),
/// and what it had done (grasps and counts of grasps.json).
struct PlanToResume {
  std::string grasps_path;
  planner::SceneSpec scene;
  planner::PlanResult earlier;
};

/// Throws InputError "file:line: plan --resume: ..." saying why when the scene's plan cannot be
/// resumed: a two-hand scene (second_hand), whose pair planner keeps no per-hand samples.
void RequireResumable(const planner::SceneSpec& scene);

/// Reads dir/grasps.json and its scene (`scene_path` when given, else the one it records) for
/// `plan --resume`. Throws InputError naming the file when it is missing or malformed, or as
/// RequireResumable.
PlanToResume ReadPlanToResume(const std::string& dir, const std::string& scene_path = "");

/// Writes grasps.json, grasps.csv (output.csv), the pictures of the best output.top grasps and
/// the shake strip of every shaken grasp (output.png; shake_<rank>_id<id>.png, named in the
/// grasp's shake object) into dir, creating it. Returns the paths written: grasps.json, then
/// grasps.csv, the pictures (contact_sheet.png last of them), then the strips.
std::vector<std::string> WritePlanFiles(const PlannedScene& plan, const std::string& dir);

/// The output folder of a scene: `given` if not empty, else output.dir, else out/<scene name>.
std::string OutputDir(const planner::SceneSpec& scene, const std::string& given = "");

// ---- render -----------------------------------------------------------------------------------

/// What `graspsim render` drew.
struct SceneImage {
  sim::Image image;
  std::string view;        ///< e.g. "approach view" or "scene camera"
  bool arrow = false;      ///< the approach arrow is drawn
  bool hand = false;       ///< the open hand at the start of its approach is drawn
  std::vector<std::string> notes;  ///< why something was left out
};

/// Draws the scene: the part, see-through obstacles, the approach arrow at the snapped point and
/// the open hand where the planner starts its approach. view: empty = the scene's render.camera
/// or render.view; size (w, h) and supersample 0 = the scene's.
SceneImage RenderScene(const planner::SceneSpec& scene, const SceneMeshes& meshes,
                       const std::string& view = "", int width = 0, int height = 0,
                       int supersample = 0);

// ---- warnings (planner/app/warnings.cpp) -------------------------------------------------------

/// The size of a checked part or mesh against the hand (planner::CheckPartScale): a warning
/// naming the likely unit when it is under 1/20 or over 20 hand lengths; nothing when plausible,
/// not read, or an obstacle. `unit_setting` names what set its unit ("mesh_units", "--units").
std::optional<std::string> MeshScaleWarning(const MeshCheck& check, double hand_length_m,
                                            const std::string& unit_setting);

/// What looks wrong in a scene but does not stop planning, one line each: a part implausibly
/// small or large for the scene's hand (naming the likely unit) and an approach point more than
/// half a hand length off the part (planner::ApproachPointWarning). Call before PlanScene; the
/// CLI's --strict makes each an error.
std::vector<std::string> PlanWarnings(const planner::SceneSpec& scene, const SceneMeshes& meshes);

/// Draws one planned grasp of the scene as the plan's pictures do (planner::RenderGrasp: part,
/// see-through obstacles, the hand at the grasp, contacts and friction cones, a rejected grasp
/// labelled with its reason). view: empty = the scene's grasp pictures (render.grasp_view best:
/// a view chosen for the grasp), a view name = that fixed view; size and supersample as
/// RenderScene. Throws InputError as ScenePlanRequest or for an unknown view.
sim::Image RenderSceneGrasp(const planner::SceneSpec& scene, const SceneMeshes& meshes,
                            const planner::GraspResult& grasp, const std::string& view = "",
                            int width = 0, int height = 0, int supersample = 0);

// ---- shake ------------------------------------------------------------------------------------

/// A grasps.json with its scene, read back for the shake test.
struct PlanFile {
  std::string path;
  std::string scene_path;
  planner::SceneSpec scene;
  std::vector<planner::GraspResult> grasps;  ///< as ranked in the file
  Eigen::Isometry3d X_WP = Eigen::Isometry3d::Identity();  ///< part pose of the grasps
};

/// Reads a grasps.json and its scene (`scene_path` when given, else the one the file records,
/// as given or beside the file). Throws InputError naming the file and element.
PlanFile ReadPlanFile(const std::string& path, const std::string& scene_path = "");

/// The scene's part for the shake test at pose X_WP: its mass (1 kg when the scene gives none)
/// and centre of mass.
planner::ShakePart SceneShakePart(const planner::SceneSpec& scene, const SceneMeshes& meshes,
                                  const Eigen::Isometry3d& X_WP);

/// The shake test of the best `top` usable grasps (in rank order), filling grasp.shake (with
/// the strip's moments, ShakeParams::record_strip), over
/// `threads` worker threads (0 = all cores; the outcomes do not depend on it, bit for bit).
/// A two-hand grasp is held by `hand` and the scene's second_hand (InputError naming the scene
/// when it has none). Returns the indices (into grasps) of the grasps shaken.
std::vector<int> ShakeGrasps(const planner::SceneSpec& scene, const SceneMeshes& meshes,
                             const hand::HandModel& hand, const Eigen::Isometry3d& X_WP,
                             std::vector<planner::GraspResult>& grasps, int top, int threads);

/// The shake test of one grasp as ShakeGrasps runs it (the scene's part mass and shake settings,
/// the grasp's friction), with its phases and, when record_period_s > 0, the part's motion
/// relative to the palm about every record_period_s (for a replay). Throws InputError as
/// planner::ShakeTestReport.
planner::ShakeReport ShakeGraspReport(const planner::SceneSpec& scene, const SceneMeshes& meshes,
                                      const hand::HandModel& hand, const Eigen::Isometry3d& X_WP,
                                      const planner::GraspResult& grasp, double record_period_s);

/// Writes the shake strips of `shaken` beside the grasps.json at plan.path when the scene writes
/// pictures (output.png; shake_<rank>_id<id>.png, the part at plan.X_WP, the hand and the second
/// hand the scene's), then their shake outcomes with the strips' names back into that file
/// (atomically, everything else in the file unchanged). Returns the strips written. Throws
/// InputError naming a strip that cannot be written (grasps.json is then left as it was).
std::vector<std::string> WriteShakeOutcomes(PlanFile& plan, const SceneMeshes& meshes,
                                            const hand::HandModel& hand,
                                            const std::vector<int>& shaken);

}  // namespace graspsim::app
