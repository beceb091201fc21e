#pragma once
// Scene files: a YAML description of a part among obstacles, the hand, the grip, the user's
// approach and the settings of every stage (planner, quality, shake, colouring, render, output),
// parsed and validated into plain values. Lengths are stored in metres and angles in radians,
// whatever the file says; mesh paths are absolute. No YAML type appears here.
//
//   planner::SceneSpec scene = planner::LoadScene("scenes/cem_box.yaml");
//   scene.part.mesh;            // "/abs/path/scenes/meshes/cem_box.stl"
//   scene.part.mesh_scale;      // 0.001 (the file says units: mm)

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "hand/hand_tables.h"
#include "planner/plan_request.h"
#include "planner/quality/quality.h"
#include "planner/shake/shake.h"
#include "planner/two_hands.h"
#include "sim/feasibility.h"
#include "sim/renderer.h"

namespace graspsim::planner {

/// Length unit of a scene file or a mesh: the number of metres in one unit.
enum class LengthUnit { kMetre, kCentimetre, kMillimetre, kInch };

/// Metres per unit: 1, 0.01, 0.001, 0.0254.
double MetresPerUnit(LengthUnit unit);

/// The unit's name as written in files: "m", "cm", "mm", "inch".
const char* UnitName(LengthUnit unit);

/// A rigid pose read from a file: X_WB (frame B in the world W), translation in metres.
using Pose = Eigen::Isometry3d;

/// The part to grasp: a mesh placed in the world, with optional mass properties.
struct PartSpec {
  std::string mesh;           ///< absolute path of the mesh file
  double mesh_scale = 1.0;    ///< metres per mesh unit (apply to the mesh's vertices on load)
  Pose X_WP = Pose::Identity();            ///< pose of the part frame P in the world
  std::optional<double> mass;              ///< kg
  std::optional<Eigen::Vector3d> p_PCm;    ///< centre of mass in the part frame (m)
  std::optional<double> friction;          ///< Coulomb coefficient of the part's surface
  int line = 0;                            ///< line of the `part:` key (for later messages)
};

/// One fixed obstacle: a mesh placed in the world.
struct ObstacleSpec {
  std::string name;           ///< unique within the scene (default: the mesh file's stem)
  std::string mesh;           ///< absolute path of the mesh file
  double mesh_scale = 1.0;    ///< metres per mesh unit
  Pose X_WB = Pose::Identity();
  int line = 0;               ///< line of the list item
};

/// The hand section: which hand, side and size (hand/hand_tables.h builds it).
struct HandSpec {
  hand::HandChoice choice;
  std::string percentile;          ///< the percentile name when the size was given as one
  int line = 0;
};

/// The user's approach: a point on the part and an optional change of the arrow's direction.
struct ApproachSpec {
  /// kPoint: `point` is set. kSuggested: use suggestion `suggested` (1-based) of the
  /// feasibility colouring (`graspsim color`), resolved by the planner.
  enum class Kind { kPoint, kSuggested };
  Kind kind = Kind::kPoint;
  Eigen::Vector3d p_PA = Eigen::Vector3d::Zero();  ///< point in the part frame (m), kPoint only
  int suggested = 0;                               ///< 1-based suggestion index, kSuggested only
  /// Tilt of the default arrow (opposite of the surface normal) in radians: first about the part
  /// frame's x axis, then about its y axis (see TiltApproach). Zero when unset.
  Eigen::Vector2d tilt = Eigen::Vector2d::Zero();
  /// Explicit approach direction in the part frame (unit); replaces normal and tilt when set.
  std::optional<Eigen::Vector3d> direction_P;
  int line = 0;
};

/// Rotates the approach direction d_P (part frame) by tilt(0) about the part's x axis, then by
/// tilt(1) about its y axis (radians): d' = Ry(tilt1) Rx(tilt0) d.
Eigen::Vector3d TiltApproach(const Eigen::Vector3d& d_P, const Eigen::Vector2d& tilt);

/// The second_hand section: a second hand with its own side, size, grip and approach, and how
/// its grasps are paired with the first hand's (planner/two_hands.h).
struct SecondHandSpec {
  HandSpec hand;                   ///< side defaults to the first hand's other side
  std::string grip;                ///< canonical grip name; defaults to the scene's grip
  int grip_line = 0;
  ApproachSpec approach;           ///< required
  TwoHandSettings pairs;
  int line = 0;                    ///< line of the `second_hand:` key
};

/// The quality section: the friction pyramid and how torques are scaled. The torque origin and
/// scale themselves depend on the part's mesh and pose and are resolved with it
/// (app::ScenePlanRequest).
struct QualitySpec {
  double mu = 0.5;                 ///< friction coefficient of the pyramids
  int edges = 8;                   ///< pyramid edges per contact
  QualityParams::TorqueScaleKind torque_scale = QualityParams::TorqueScaleKind::kRmax;
  /// Torque origin in the part frame (m); unset = the centre of mass.
  std::optional<Eigen::Vector3d> p_PT;
  /// Task wrench set in the part frame (force N, torque N m about the torque origin), for the
  /// task quality; empty = none. (TaskWrench's f_W/tau_W hold part-frame values here.)
  std::vector<TaskWrench> task_wrenches_P;
};

/// The shake section: whether `plan` shakes its best grasps, how many, and the test's own
/// parameters (their mu is the grasp's, set when a grasp is shaken).
struct ShakeSpec {
  /// A scene shakes in the links mode (`collision: exact_links`, its time step and solver
  /// iterations) unless it names another: the part's exact mesh, every planned contact on its
  /// surface (README "Shake test", session 15).
  ShakeSpec() {
    params.mode = ShakeMode::kExactLinks;
    params.timestep_s = DefaultTimestep(params.mode);
    params.solver_iterations = DefaultSolverIterations(params.mode);
  }
  bool enabled = false;            ///< `plan` shakes the best `top` usable grasps after planning
  int top = 10;                    ///< how many of the best grasps to shake
  ShakeParams params;
};

/// The color section: the feasibility method and its parameters, the colour scale and the
/// approach points to suggest.
struct ColorSpec {
  ColorSpec() {
    params.method = sim::FeasibilityMethod::kEnvironmentClearance;
    params.range = 0.3;
    params.cone_rays = 0;
  }
  /// method (default clearance), range (default 300 mm), cone; threads come from the planner's
  sim::FeasibilityParams params;
  double red = 0.02;               ///< m: at or below this distance a vertex is red (no room)
  double blue = 0.06;              ///< m: at or above this distance a vertex is blue (free)
  int rays = 1;                    ///< rays per vertex as the file gives it (1 when cone = 0)
  int suggestions = 5;             ///< approach points to suggest
  double max_edge = 0.01;          ///< m: part edges longer than this are split first (0: none)
};

struct RenderSpec {
  int width = 1024, height = 768;  ///< pixels
  sim::View view = sim::View::kIso;
  int supersample = 2;             ///< render this many times larger and downsample
  /// Explicit camera (world frame, m); overrides `view` when set.
  std::optional<sim::Camera> camera;
  bool hand_skin = true;         ///< render.hand: skin (smooth, the default) or links (capsules)
  /// render.grasp_view: best (a view per grasp that shows its contacts, framed on the hand)
  /// or fixed (`view`, framing the whole part)
  bool best_grasp_view = true;
};

struct OutputSpec {
  std::string dir;                 ///< absolute; empty = the CLI's default (out/<scene name>)
  int top = 10;                    ///< grasps to render and list first
  bool png = true;
  bool csv = true;
  /// output.rejected: without usable grasps, draw the rejected ones labelled with their reasons
  /// (false: only a picture of the part saying what was rejected and why)
  bool rejected = false;
};

/// A whole scene file as values. Only `part` is required; stages that need more (the planner
/// needs `grip` and `approach`) check with RequireForPlanning.
struct SceneSpec {
  std::string file;                ///< the name used in messages (path as given)
  std::string name;                ///< scene name: the file's stem unless `name:` says otherwise
  LengthUnit units = LengthUnit::kMetre;
  PartSpec part;
  std::vector<ObstacleSpec> obstacles;
  std::vector<Pose> assembly_path; ///< X_WP along the path, start to goal; empty = none
  HandSpec hand;
  std::string grip;                ///< canonical grip name (e.g. "Spherical Grip"); empty = unset
  int grip_line = 0;
  std::optional<ApproachSpec> approach;
  /// A second hand: set, `plan` plans two-hand grasps.
  std::optional<SecondHandSpec> second_hand;
  /// Planner settings (threads 0 = all cores; 200 samples when neither grasps nor time_s).
  PlanSettings planner;
  QualitySpec quality;
  ShakeSpec shake;
  ColorSpec color;
  RenderSpec render;
  OutputSpec output;
};

/// Reads and validates a scene file; relative paths resolve against its folder.
/// Throws InputError "file:line: key: expected ... (was ...)" for any problem, including a
/// missing file, an empty file, invalid YAML, unknown keys and missing mesh files.
SceneSpec LoadScene(const std::string& path);

/// Parses scene text; `name_for_messages` prefixes every message, `base_dir` resolves relative
/// paths (mesh and hand files must exist). Throws InputError as LoadScene.
SceneSpec ParseScene(const std::string& yaml_text, const std::string& name_for_messages,
                     const std::string& base_dir);

/// Throws InputError naming the file when the scene lacks what `graspsim plan` needs
/// (a grip and an approach).
void RequireForPlanning(const SceneSpec& scene);

}  // namespace graspsim::planner
