// Scene files: values, defaults, units, pose forms, assembly paths, and for every kind of bad
// input the exact line and key in the message. Inline scenes use the shipped meshes under
// scenes/ as their base folder.

#include "planner/scene/scene.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <array>
#include <cstdlib>
#include <cstring>
#include <iterator>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <string>
#include <vector>

#include "sim/error.h"

namespace graspsim::planner {
namespace {

namespace fs = std::filesystem;
using ::testing::AllOf;
using ::testing::HasSubstr;
using ::testing::StartsWith;

constexpr double kPi = 3.14159265358979323846;
const std::string kScenes = std::string(GRASPSIM_SOURCE_DIR) + "/scenes";
const std::string kPart = "part: {mesh: meshes/cylinder.stl}";

/// Joins lines with newlines: line i of the list is line i + 1 of the file.
std::string Lines(std::initializer_list<std::string> lines) {
  std::string out;
  for (const std::string& l : lines) out += l + "\n";
  return out;
}

SceneSpec Parse(const std::string& text) { return ParseScene(text, "t.yaml", kScenes); }

/// The message ParseScene throws for `text`, or "no error".
std::string ErrorOf(const std::string& text) {
  try {
    Parse(text);
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

// ---- values and defaults ----------------------------------------------------------------------

TEST(SceneDefaults, AMinimalSceneHasTheDocumentedDefaults) {
  const SceneSpec s = Parse(Lines({kPart}));
  EXPECT_EQ(s.name, "t");
  EXPECT_EQ(s.units, LengthUnit::kMetre);
  EXPECT_EQ(s.part.mesh, fs::weakly_canonical(kScenes + "/meshes/cylinder.stl").string());
  EXPECT_DOUBLE_EQ(s.part.mesh_scale, 1.0);
  EXPECT_TRUE(s.part.X_WP.isApprox(Pose::Identity()));
  EXPECT_FALSE(s.part.mass.has_value());
  EXPECT_FALSE(s.part.p_PCm.has_value());
  EXPECT_TRUE(s.obstacles.empty());
  EXPECT_TRUE(s.assembly_path.empty());
  EXPECT_EQ(s.hand.choice.name, "human");
  EXPECT_TRUE(s.hand.choice.file.empty());
  EXPECT_EQ(s.hand.choice.side, hand::Side::kRight);
  EXPECT_FALSE(s.hand.choice.length_m.has_value());
  EXPECT_TRUE(s.grip.empty());
  EXPECT_FALSE(s.approach.has_value());
  EXPECT_EQ(s.planner.seed, 1u);
  EXPECT_EQ(s.planner.grasps, 200);
  EXPECT_FALSE(s.planner.time_s.has_value());
  EXPECT_EQ(s.planner.threads, 0);
  EXPECT_EQ(s.planner.rank_by, RankBy::kEpsilon);
  EXPECT_DOUBLE_EQ(s.quality.mu, 0.5);
  EXPECT_EQ(s.quality.edges, 8);
  EXPECT_EQ(s.quality.torque_scale, QualityParams::TorqueScaleKind::kRmax);
  EXPECT_FALSE(s.quality.p_PT.has_value());
  EXPECT_FALSE(s.shake.enabled);  // plan shakes only when asked
  EXPECT_DOUBLE_EQ(s.shake.params.slip_m, 0.01);
  EXPECT_EQ(s.color.params.method, sim::FeasibilityMethod::kEnvironmentClearance);
  EXPECT_EQ(s.color.rays, 1);
  EXPECT_EQ(s.render.width, 1024);
  EXPECT_EQ(s.render.height, 768);
  EXPECT_EQ(s.render.view, sim::View::kIso);
  EXPECT_FALSE(s.render.camera.has_value());
  EXPECT_TRUE(s.output.dir.empty());
  EXPECT_EQ(s.output.top, 10);
  EXPECT_TRUE(s.output.png);
}

TEST(SceneValues, ChoosingAGraspKeysAreReadIntoThePlannerAndQualitySettings) {
  const SceneSpec s = Parse(Lines({
      kPart, "units: mm",
      "planner: {rank_by: natural, approach: first_contact, roll_sampling: uniform,",
      "          group_distance_mm: 25, diagnose_after: 0}",
      "quality: {task_wrenches: [{force_n: [0, 0, -20]}, {torque_nm: [0.5, 0, 0]}]}"}));
  EXPECT_EQ(s.planner.rank_by, RankBy::kNatural);
  EXPECT_EQ(s.planner.approach_mode, ApproachMode::kFirstContact);
  EXPECT_FALSE(s.planner.sample_near_good_rolls);
  EXPECT_DOUBLE_EQ(s.planner.group_distance, 0.025);
  EXPECT_EQ(s.planner.diagnose_after, 0);
  ASSERT_EQ(s.quality.task_wrenches_P.size(), 2u);
  EXPECT_EQ(s.quality.task_wrenches_P[0].f_W, Eigen::Vector3d(0, 0, -20)) << "newtons, not scene units";
  EXPECT_EQ(s.quality.task_wrenches_P[1].tau_W, Eigen::Vector3d(0.5, 0, 0));
  EXPECT_EQ(Parse(Lines({kPart, "planner: {rank_by: task}"})).planner.rank_by, RankBy::kTask);
  const SceneSpec d = Parse(kPart);
  EXPECT_EQ(d.planner.approach_mode, ApproachMode::kSeatPalm);
  EXPECT_TRUE(d.planner.sample_near_good_rolls);
  EXPECT_DOUBLE_EQ(d.planner.group_distance, 0.04);
  EXPECT_EQ(d.planner.diagnose_after, 500);
}

TEST(SceneErrors, AZeroTaskWrenchIsAnErrorAtItsLine) {
  try {
    Parse(Lines({kPart, "quality:", "  task_wrenches:", "    - {force_n: [0, 0, 0]}"}));
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), StartsWith("t.yaml:4:"));
    EXPECT_THAT(e.what(), HasSubstr("a non-zero force_n or torque_nm"));
  }
}

TEST(SceneSecondHand, IsAbsentByDefaultSoOneHandPlansAsBefore) {
  EXPECT_FALSE(Parse(Lines({kPart, "grip: Spherical Grip", "approach: {point: [0, 0, 0.15]}"}))
                   .second_hand.has_value());
}

TEST(SceneSecondHand, TakesItsOwnSideSizeGripAndApproachWithTheFirstHandsAsDefaults) {
  const SceneSpec s = Parse(Lines({
      kPart, "units: mm", "hand: {side: right, size: p5_female}", "grip: Spherical Grip",
      "approach: {point: [10, 0, 150]}",
      "second_hand:",
      "  approach: {point: [-10, 0, 150], tilt_deg: [0, 20]}",
      "  clearance_mm: 5",
      "  candidates: 8",
      "  pairing: exhaustive"}));
  ASSERT_TRUE(s.second_hand.has_value());
  const SecondHandSpec& h = *s.second_hand;
  EXPECT_EQ(h.line, 7) << "the section's first line, as every section reports";
  EXPECT_EQ(h.hand.choice.side, hand::Side::kLeft) << "the first hand's other side";
  EXPECT_EQ(h.hand.choice.name, "human");
  EXPECT_EQ(h.hand.choice.length_m, s.hand.choice.length_m);
  EXPECT_EQ(h.hand.percentile, "p5_female");
  EXPECT_EQ(h.grip, "Spherical Grip");
  EXPECT_TRUE(h.approach.p_PA.isApprox(Eigen::Vector3d(-0.01, 0, 0.15)));
  EXPECT_NEAR(h.approach.tilt(1), 20 * kPi / 180, 1e-12);
  EXPECT_DOUBLE_EQ(h.pairs.clearance, 0.005);
  EXPECT_EQ(h.pairs.candidates, 8);
  EXPECT_TRUE(h.pairs.exhaustive);

  const SceneSpec t = Parse(Lines({
      kPart, "grip: Spherical Grip", "approach: {point: [0, 0, 0.15]}",
      "second_hand: {side: right, size: p95_male, grip: tip_pinch,",
      "              approach: {point: [0, 0, 0.1], direction: [1, 0, 0]}}"}));
  EXPECT_EQ(t.second_hand->hand.choice.side, hand::Side::kRight);
  EXPECT_EQ(t.second_hand->hand.percentile, "p95_male");
  EXPECT_EQ(t.second_hand->grip, "Tip Pinch");
  EXPECT_EQ(t.second_hand->grip_line, 4);
  ASSERT_TRUE(t.second_hand->approach.direction_P.has_value());
  EXPECT_FALSE(t.second_hand->pairs.exhaustive);
}

TEST(SceneSecondHand, AMissingApproachOrAWrongKeyIsAnErrorAtItsLine) {
  EXPECT_EQ(ErrorOf(Lines({kPart, "grip: Spherical Grip", "approach: {point: [0, 0, 0.15]}",
                           "second_hand:", "  side: left"})),
            "t.yaml:5: second_hand: missing required key \"approach\" (the second hand's own "
            "approach: {point: [x, y, z]} on the part, with tilt_deg or direction)");
  EXPECT_THAT(ErrorOf(Lines({kPart, "second_hand:", "  approach: {point: [0, 0, 0.1]}",
                             "  candidate: 4"})),
              AllOf(StartsWith("t.yaml:4: "), HasSubstr("candidate"), HasSubstr("candidates")));
  EXPECT_THAT(ErrorOf(Lines({kPart, "second_hand:", "  approach: {pont: [0, 0, 0.1]}"})),
              StartsWith("t.yaml:3: "));
  EXPECT_THAT(ErrorOf(Lines({kPart, "second_hand: {grip: Sferical Grip, approach: {point: [0, 0, 0]}}"})),
              AllOf(StartsWith("t.yaml:2: second_hand.grip: unknown grip type"),
                    HasSubstr("Spherical Grip")));
  EXPECT_THAT(ErrorOf(Lines({kPart, "second_hand: {pairing: all, approach: {point: [0, 0, 0]}}"})),
              StartsWith("t.yaml:2: "));
}

TEST(SceneDefaults, PartFrictionIsTheDefaultMuAndQualityMuOverridesIt) {
  EXPECT_DOUBLE_EQ(Parse(Lines({"part: {mesh: meshes/cylinder.stl, friction: 0.8}"})).quality.mu,
                   0.8);
  EXPECT_DOUBLE_EQ(
      Parse(Lines({"part: {mesh: meshes/cylinder.stl, friction: 0.8}", "quality: {edges: 6}"}))
          .quality.mu,
      0.8);
  EXPECT_DOUBLE_EQ(
      Parse(Lines({"part: {mesh: meshes/cylinder.stl, friction: 0.8}", "quality: {mu: 0.3}"}))
          .quality.mu,
      0.3);
}

TEST(SceneValues, EverySectionIsReadIntoItsFields) {
  const SceneSpec s = Parse(Lines({
      "name: demo",
      "part:",
      "  mesh: meshes/cylinder.stl",
      "  mass_kg: 0.3",
      "  center_of_mass: [0, 0, 0.075]",
      "obstacles:",
      "  - {mesh: meshes/table.stl}",
      "  - {name: wall, mesh: meshes/back_wall.stl, mesh_units: mm}",
      "hand: {name: human, side: left, size: p95_male}",
      "grip: tip_pinch",
      "approach: {point: [0, 0, 0.15], direction: [0, 0, -2]}",
      "planner: {seed: 18446744073709551615, time_s: 2.5, threads: 3, rank_by: volume,",
      "          max_samples: 50, contact_tolerance_mm: 0.2, reference: yes}",
      "quality: {mu: 0.7, edges: 12, torque_scale: half_bbox, torque_origin: [0, 0, 0.1]}",
      "shake: {enabled: true, top: 3, slip_mm: 5, slip_deg: 20, max_finger_force_n: 40,",
      "        collision: exact, solver_iterations: 60, grip_safety: 2, grip_reflex: no,",
      "        follow_load: false}",
      "color: {method: psd, red_mm: 10, blue_mm: 30, cone_deg: 20}",
      "render: {size: [640, 480], view: top, camera: {eye: [1, 0, 1], target: [0, 0, 0]}}",
      "output: {dir: out/demo, top: 4, png: false}",
  }));
  EXPECT_EQ(s.name, "demo");
  EXPECT_DOUBLE_EQ(*s.part.mass, 0.3);
  EXPECT_TRUE(s.part.p_PCm->isApprox(Eigen::Vector3d(0, 0, 0.075)));
  ASSERT_EQ(s.obstacles.size(), 2u);
  EXPECT_EQ(s.obstacles[0].name, "table");  // the mesh file's stem
  EXPECT_EQ(s.obstacles[1].name, "wall");
  EXPECT_DOUBLE_EQ(s.obstacles[1].mesh_scale, 0.001);
  EXPECT_EQ(s.obstacles[1].line, 8);
  EXPECT_EQ(s.hand.choice.side, hand::Side::kLeft);
  EXPECT_EQ(s.hand.percentile, "p95_male");
  EXPECT_DOUBLE_EQ(*s.hand.choice.length_m, 0.208);
  EXPECT_DOUBLE_EQ(*s.hand.choice.breadth_m, 0.096);
  EXPECT_EQ(s.grip, "Tip Pinch");
  EXPECT_EQ(s.grip_line, 10);
  ASSERT_TRUE(s.approach.has_value());
  EXPECT_EQ(s.approach->kind, ApproachSpec::Kind::kPoint);
  EXPECT_TRUE(s.approach->direction_P->isApprox(Eigen::Vector3d(0, 0, -1)));  // normalised
  EXPECT_EQ(s.planner.seed, UINT64_MAX);
  EXPECT_DOUBLE_EQ(*s.planner.time_s, 2.5);
  EXPECT_FALSE(s.planner.grasps.has_value());  // a time budget alone: no sample count
  EXPECT_EQ(s.planner.threads, 3);
  EXPECT_EQ(s.planner.rank_by, RankBy::kVolume);
  EXPECT_DOUBLE_EQ(s.planner.contact_tolerance, 2e-4);
  EXPECT_EQ(s.planner.query_mode, sim::QueryMode::kReference);
  EXPECT_DOUBLE_EQ(s.quality.mu, 0.7);
  EXPECT_EQ(s.quality.edges, 12);
  EXPECT_EQ(s.quality.torque_scale, QualityParams::TorqueScaleKind::kHalfBbox);
  EXPECT_TRUE(s.quality.p_PT->isApprox(Eigen::Vector3d(0, 0, 0.1)));
  EXPECT_TRUE(s.shake.enabled);
  EXPECT_DOUBLE_EQ(s.shake.params.slip_m, 0.005);
  EXPECT_NEAR(s.shake.params.slip_angle_rad, 20 * kPi / 180, 1e-12);
  EXPECT_EQ(s.shake.params.mode, ShakeMode::kExactMesh);
  EXPECT_EQ(s.shake.params.solver_iterations, 60);
  EXPECT_DOUBLE_EQ(s.shake.params.grip_safety, 2.0);
  EXPECT_FALSE(s.shake.params.grip_reflex);
  EXPECT_FALSE(s.shake.params.follow_load);
  EXPECT_EQ(s.color.params.method, sim::FeasibilityMethod::kPointwiseShortestDistance);
  EXPECT_DOUBLE_EQ(s.color.red, 0.01);
  EXPECT_NEAR(s.color.params.cone_half_angle, 20 * kPi / 180, 1e-12);
  EXPECT_EQ(s.color.rays, 16);  // a cone without a ray count gets 16 rays
  EXPECT_EQ(s.render.width, 640);
  EXPECT_EQ(s.render.view, sim::View::kTop);
  ASSERT_TRUE(s.render.camera.has_value());
  EXPECT_TRUE(s.render.camera->eye.isApprox(Eigen::Vector3d(1, 0, 1)));
  EXPECT_EQ(s.output.dir, (fs::path(kScenes) / "out/demo").lexically_normal().string());
  EXPECT_EQ(s.output.top, 4);
  EXPECT_FALSE(s.output.png);
}

TEST(SceneValues, PictureKeysChooseTheHandLookTheGraspViewAndRejectedPictures) {
  const SceneSpec defaults = Parse(kPart);
  EXPECT_TRUE(defaults.render.hand_skin);
  EXPECT_TRUE(defaults.render.best_grasp_view);
  EXPECT_FALSE(defaults.output.rejected);
  const SceneSpec s = Parse(Lines({kPart, "render: {hand: links, grasp_view: fixed}",
                                   "output: {rejected: true}"}));
  EXPECT_FALSE(s.render.hand_skin);
  EXPECT_FALSE(s.render.best_grasp_view);
  EXPECT_TRUE(s.output.rejected);
  const std::string error = ErrorOf(Lines({kPart, "render: {hand: mitten}"}));
  EXPECT_THAT(error, ::testing::HasSubstr("t.yaml:2"));
  EXPECT_THAT(error, ::testing::HasSubstr("skin"));
}

TEST(SceneUnits, UnsuffixedLengthsAreScaledToMetres) {
  for (const auto& [unit, scale] : std::vector<std::pair<std::string, double>>{
           {"m", 1.0}, {"cm", 0.01}, {"mm", 0.001}, {"inch", 0.0254}}) {
    const SceneSpec s = Parse(Lines({
        "units: " + unit,
        "part:",
        "  mesh: meshes/cylinder.stl",
        "  pose: {position: [10, 20, 30]}",
        "  center_of_mass: [1, 2, 3]",
        "approach: {point: [4, 5, 6]}",
        "quality: {torque_origin: [7, 8, 9]}",
        "render: {camera: {eye: [1, 1, 1], target: [0, 0, 0]}}",
    }));
    SCOPED_TRACE(unit);
    EXPECT_DOUBLE_EQ(s.part.mesh_scale, scale);
    EXPECT_TRUE(s.part.X_WP.translation().isApprox(scale * Eigen::Vector3d(10, 20, 30)));
    EXPECT_TRUE(s.part.p_PCm->isApprox(scale * Eigen::Vector3d(1, 2, 3)));
    EXPECT_TRUE(s.approach->p_PA.isApprox(scale * Eigen::Vector3d(4, 5, 6)));
    EXPECT_TRUE(s.quality.p_PT->isApprox(scale * Eigen::Vector3d(7, 8, 9)));
    EXPECT_TRUE(s.render.camera->eye.isApprox(scale * Eigen::Vector3d(1, 1, 1)));
  }
}

TEST(SceneShake, EachCollisionModeGetsItsOwnTimeStepUnlessTheSceneGivesOne) {
  EXPECT_DOUBLE_EQ(Parse(Lines({kPart, "shake: {collision: exact}"})).shake.params.timestep_s,
                   kExactTimestep);
  EXPECT_DOUBLE_EQ(Parse(Lines({kPart, "shake: {collision: hull}"})).shake.params.timestep_s,
                   kHullTimestep);
  EXPECT_DOUBLE_EQ(
      Parse(Lines({kPart, "shake: {collision: exact, timestep_s: 0.001}"})).shake.params.timestep_s,
      0.001);
  // the default, with or without a shake section: the links mode at its own step and iterations
  for (const std::string& text : {Lines({kPart}), Lines({kPart, "shake: {top: 3}"})}) {
    const ShakeParams p = Parse(text).shake.params;
    EXPECT_EQ(p.mode, ShakeMode::kExactLinks);
    EXPECT_DOUBLE_EQ(p.timestep_s, kLinksTimestep);
    EXPECT_EQ(p.solver_iterations, kLinksSolverIterations);
  }
  // the links mode's solver needs a finer step and more iterations
  const ShakeParams links = Parse(Lines({kPart, "shake: {collision: exact_links}"})).shake.params;
  EXPECT_EQ(links.mode, ShakeMode::kExactLinks);
  EXPECT_DOUBLE_EQ(links.timestep_s, kLinksTimestep);
  EXPECT_EQ(links.solver_iterations, kLinksSolverIterations);
  EXPECT_EQ(Parse(Lines({kPart, "shake: {collision: exact_links, solver_iterations: 50}"}))
                .shake.params.solver_iterations,
            50);
}

TEST(SceneUnits, SuffixedKeysKeepTheirOwnUnitWhateverTheSceneUnits) {
  const std::string rest = Lines({
      kPart,
      "color: {red_mm: 20, blue_mm: 50, max_range_mm: 100}",
      "shake: {slip_mm: 4}",
      "hand: {size: {hand_length_mm: 190, hand_breadth_mm: 90}}",
  });
  for (const std::string unit : {"m", "mm", "inch"}) {
    const SceneSpec s = Parse("units: " + unit + "\n" + rest);
    EXPECT_DOUBLE_EQ(s.color.red, 0.020);
    EXPECT_DOUBLE_EQ(s.color.blue, 0.050);
    EXPECT_DOUBLE_EQ(s.shake.params.slip_m, 0.004);
    EXPECT_DOUBLE_EQ(*s.hand.choice.length_m, 0.190);
    EXPECT_DOUBLE_EQ(*s.hand.choice.breadth_m, 0.090);
  }
}

TEST(SceneUnits, MeshUnitsOverrideTheSceneUnitsForThatMeshOnly) {
  const SceneSpec s = Parse(Lines({
      "units: mm",
      "part: {mesh: meshes/cylinder.stl, mesh_units: m, pose: {position: [100, 0, 0]}}",
  }));
  EXPECT_DOUBLE_EQ(s.part.mesh_scale, 1.0);
  EXPECT_DOUBLE_EQ(s.part.X_WP.translation().x(), 0.1);
}

// ---- poses ----------------------------------------------------------------------------------

Pose PoseOf(const std::string& pose_yaml) {
  return Parse(Lines({"part:", "  mesh: meshes/cylinder.stl", "  pose: " + pose_yaml})).part.X_WP;
}

TEST(ScenePose, RpyQuaternionAndAxisAngleAgree) {
  const double h = std::sqrt(0.5);
  const Pose rpy = PoseOf("{position: [1, 2, 3], rpy_deg: [0, 0, 90]}");
  const Pose quat = PoseOf("{position: [1, 2, 3], quaternion: [" + std::to_string(h) + ", 0, 0, " +
                           std::to_string(h) + "]}");
  const Pose axis = PoseOf("{position: [1, 2, 3], axis: [0, 0, 5], angle_deg: 90}");
  EXPECT_TRUE(rpy.isApprox(quat, 1e-6));
  EXPECT_TRUE(rpy.isApprox(axis, 1e-12));
  EXPECT_TRUE(rpy.translation().isApprox(Eigen::Vector3d(1, 2, 3)));
}

TEST(ScenePose, RpyRollsAboutXFirstThenPitchesAboutYThenYawsAboutZ) {
  // R = Rz(90) Ry(0) Rx(90): x stays x under the roll, then the yaw takes it to y;
  // y rolls to z, which the yaw leaves alone
  const Pose X = PoseOf("{rpy_deg: [90, 0, 90]}");
  EXPECT_TRUE((X.linear() * Eigen::Vector3d::UnitX()).isApprox(Eigen::Vector3d::UnitY()));
  EXPECT_TRUE((X.linear() * Eigen::Vector3d::UnitY()).isApprox(Eigen::Vector3d::UnitZ()));
  const Pose P = PoseOf("{rpy_deg: [0, 90, 0]}");  // pitch about y: z goes to x
  EXPECT_TRUE((P.linear() * Eigen::Vector3d::UnitZ()).isApprox(Eigen::Vector3d::UnitX()));
}

TEST(ScenePose, RotationsAreProperOrthonormal) {
  for (const std::string form : {"{rpy_deg: [13, -71, 157]}", "{axis: [1, 2, 3], angle_deg: -40}",
                                 "{quaternion: [0.5, 0.5, 0.5, 0.5]}"}) {
    const Eigen::Matrix3d R = PoseOf(form).linear();
    EXPECT_TRUE((R.transpose() * R).isApprox(Eigen::Matrix3d::Identity(), 1e-12)) << form;
    EXPECT_NEAR(R.determinant(), 1.0, 1e-12) << form;
  }
}

TEST(ScenePose, TwoRotationFormsAreAnErrorAtTheSecond) {
  EXPECT_EQ(ErrorOf(Lines({"part:", "  mesh: meshes/cylinder.stl", "  pose:",
                           "    rpy_deg: [0, 0, 1]", "    quaternion: [1, 0, 0, 0]"})),
            "t.yaml:5: part.pose: give one rotation (rpy_deg, quaternion, or axis + angle_deg), "
            "not both rpy_deg and quaternion");
}

TEST(ScenePose, ANonUnitQuaternionIsAnErrorNamingItsNorm) {
  EXPECT_THAT(ErrorOf(Lines({kPart.substr(0, kPart.size() - 1) + ", pose: {quaternion: [1, 0, 0, 1]}}"})),
              AllOf(StartsWith("t.yaml:1: part.pose.quaternion: expected a unit quaternion"),
                    HasSubstr("1.41421")));
}

TEST(ScenePose, AnAngleWithoutAnAxisIsAnError) {
  EXPECT_EQ(ErrorOf(Lines({"part:", "  mesh: meshes/cylinder.stl", "  pose:", "    angle_deg: 3"})),
            "t.yaml:4: part.pose: angle_deg needs an axis: [x, y, z]");
}

TEST(ScenePose, AZeroAxisIsAnError) {
  EXPECT_THAT(ErrorOf(Lines({"part:", "  mesh: meshes/cylinder.stl", "  pose:",
                             "    axis: [0, 0, 0]", "    angle_deg: 3"})),
              StartsWith("t.yaml:4: part.pose.axis: expected a non-zero direction"));
}

TEST(SceneApproach, TiltTurnsAboutXThenAboutY) {
  const Eigen::Vector3d down(0, 0, -1);
  EXPECT_TRUE(TiltApproach(down, Eigen::Vector2d::Zero()).isApprox(down));
  EXPECT_TRUE(TiltApproach(down, Eigen::Vector2d(kPi / 2, 0)).isApprox(Eigen::Vector3d(0, 1, 0)));
  EXPECT_TRUE(TiltApproach(down, Eigen::Vector2d(0, kPi / 2)).isApprox(Eigen::Vector3d(-1, 0, 0)));
  // about x first: -z -> +y, which the turn about y leaves alone
  EXPECT_TRUE(TiltApproach(down, Eigen::Vector2d(kPi / 2, kPi / 2)).isApprox(Eigen::Vector3d(0, 1, 0)));
  EXPECT_NEAR(TiltApproach(Eigen::Vector3d(1, 2, 3), Eigen::Vector2d(0.3, -1.1)).norm(),
              std::sqrt(14.0), 1e-12);
}

// ---- assembly paths --------------------------------------------------------------------------

TEST(SceneAssemblyPath, CompactFormInterpolatesFromStartToGoal) {
  const SceneSpec s = Parse(Lines({
      kPart,
      "assembly_path:",
      "  start: {position: [0, 0, 0]}",
      "  goal: {position: [4, 0, 8], rpy_deg: [0, 0, 90]}",
      "  steps: 5",
  }));
  ASSERT_EQ(s.assembly_path.size(), 5u);
  EXPECT_TRUE(s.assembly_path.front().isApprox(Pose::Identity()));
  EXPECT_TRUE(s.assembly_path.back().translation().isApprox(Eigen::Vector3d(4, 0, 8)));
  for (int i = 0; i < 5; ++i) {
    const Pose& X = s.assembly_path[i];
    EXPECT_TRUE(X.translation().isApprox(Eigen::Vector3d(i, 0, 2 * i), 1e-12)) << i;
    // slerp about a fixed axis: the yaw grows evenly, 22.5 degrees a step
    const Eigen::AngleAxisd aa(X.linear());
    EXPECT_NEAR(aa.angle(), i * kPi / 8, 1e-12) << i;
    if (i > 0) {
      EXPECT_TRUE(aa.axis().isApprox(Eigen::Vector3d::UnitZ(), 1e-12)) << i;
    }
  }
}

TEST(SceneAssemblyPath, ListFormKeepsEveryPoseInOrder) {
  const SceneSpec s = Parse(Lines({
      "units: mm",
      kPart,
      "assembly_path:",
      "  - {position: [0, 0, 100]}",
      "  - {position: [0, 50, 100], rpy_deg: [0, 0, 10]}",
      "  - {position: [0, 50, 0]}",
  }));
  ASSERT_EQ(s.assembly_path.size(), 3u);
  EXPECT_TRUE(s.assembly_path[1].translation().isApprox(Eigen::Vector3d(0, 0.05, 0.1)));
  EXPECT_NEAR(Eigen::AngleAxisd(s.assembly_path[1].linear()).angle(), 10 * kPi / 180, 1e-12);
}

TEST(SceneAssemblyPath, ShortOrMalformedPathsAreErrors) {
  EXPECT_EQ(ErrorOf(Lines({kPart, "assembly_path:", "  - {position: [0, 0, 0]}"})),
            "t.yaml:3: assembly_path: expected a list of at least 2 poses (start to goal) (was a "
            "list of 1 item)");
  EXPECT_THAT(ErrorOf(Lines({kPart, "assembly_path:", "  start: {position: [0, 0, 0]}",
                             "  goal: {position: [0, 0, 1]}", "  steps: 1"})),
              StartsWith("t.yaml:5: assembly_path.steps: expected an integer of at least 2"));
  EXPECT_EQ(ErrorOf(Lines({kPart, "assembly_path:", "  start: {position: [0, 0, 0]}",
                           "  steps: 4"})),
            "t.yaml:3: assembly_path: missing required key \"goal\"");
}

// ---- grips -----------------------------------------------------------------------------------

TEST(SceneGrip, AcceptsTheNineNamesAndTheirAliases) {
  ASSERT_EQ(hand::GripNames().size(), 9u);
  for (const std::string& name : hand::GripNames()) {
    EXPECT_EQ(hand::CanonicalGripName(name), name);
    std::string snake;
    for (char c : name) snake += c == ' ' ? '_' : static_cast<char>(std::tolower(c));
    EXPECT_EQ(hand::CanonicalGripName(snake), name) << snake;
    EXPECT_EQ(Parse(Lines({kPart, "grip: " + snake})).grip, name);
  }
  EXPECT_EQ(hand::CanonicalGripName("SPHERICAL-GRIP"), "Spherical Grip");
  EXPECT_EQ(hand::CanonicalGripName("prismatic_4f_pinch"), "Prismatic 4F Pinch");
  EXPECT_EQ(hand::CanonicalGripName("power grip"), "");
}

TEST(SceneGrip, AnUnknownGripIsAnErrorWithASuggestion) {
  EXPECT_THAT(ErrorOf(Lines({kPart, "", "grip: Spherical Grp"})),
              AllOf(StartsWith("t.yaml:3: grip: unknown grip type \"Spherical Grp\"; did you mean "
                               "\"Spherical Grip\"?"),
                    HasSubstr("Chuck Grip")));
  EXPECT_THAT(ErrorOf(Lines({kPart, "grip: cylindrical"})),
              HasSubstr("did you mean \"Cylindrical Power Grip\"?"));
  EXPECT_THAT(ErrorOf(Lines({kPart, "grip: banana"})), Not(HasSubstr("did you mean")));
}

TEST(SceneGrip, AHandFileMayNameItsOwnGrips) {
  // only existence is checked here; the hand loader reads the file
  const SceneSpec s = Parse(Lines({kPart, "hand: {file: meshes/table.stl}", "grip: hook"}));
  EXPECT_EQ(s.grip, "hook");
  EXPECT_EQ(s.hand.choice.file, fs::weakly_canonical(kScenes + "/meshes/table.stl").string());
  EXPECT_TRUE(s.hand.choice.name.empty());
}

TEST(ScenePlanning, RequiresAGripAndAnApproach) {
  EXPECT_THAT(
      [] { RequireForPlanning(Parse(Lines({kPart, "approach: {point: [0, 0, 0]}"}))); },
      ::testing::ThrowsMessage<InputError>(StartsWith("t.yaml: missing required key \"grip\"")));
  EXPECT_THAT([] { RequireForPlanning(Parse(Lines({kPart, "grip: Tip Pinch"}))); },
              ::testing::ThrowsMessage<InputError>(
                  StartsWith("t.yaml: missing required section \"approach\"")));
  EXPECT_NO_THROW(
      RequireForPlanning(Parse(Lines({kPart, "grip: Tip Pinch", "approach: {suggested: 2}"}))));
}

// ---- errors: each kind reports its line and key ------------------------------------------------

TEST(SceneErrors, WrongTypeNamesTheKeyTheLineAndTheValue) {
  EXPECT_EQ(ErrorOf(Lines({kPart, "planner:", "  seed: 3", "  threads: two"})),
            "t.yaml:4: planner.threads: expected a positive integer (was \"two\")");
  EXPECT_EQ(ErrorOf(Lines({kPart, "planner: {grasps: 2.5}"})),
            "t.yaml:2: planner.grasps: expected a positive integer (was \"2.5\")");
  EXPECT_EQ(ErrorOf(Lines({kPart, "quality:", "  mu: [0.5]"})),
            "t.yaml:3: quality.mu: expected a friction coefficient in [0, 5] (was a list of 1 "
            "item)");
  EXPECT_EQ(ErrorOf(Lines({kPart, "shake: {enabled: maybe}"})),
            "t.yaml:2: shake.enabled: expected true or false (was \"maybe\")");
  EXPECT_EQ(ErrorOf(Lines({kPart, "shake: {grip_safety: 0.5}"})),
            "t.yaml:2: shake.grip_safety: expected a factor in [1, 20] (was \"0.5\")");
  EXPECT_EQ(ErrorOf(Lines({kPart, "planner: 5"})),
            "t.yaml:2: planner: expected a mapping with keys seed, time_s, grasps, threads, "
            "rank_by, max_samples, contact_tolerance_mm, approach_step_mm, standoff_mm, "
            "reference, approach, group_distance_mm, diagnose_after or roll_sampling (was \"5\")");
}

TEST(SceneErrors, LongValuesAreCutShortInMessages) {
  const std::string message = ErrorOf(Lines({kPart, "planner: {seed: " + std::string(500, 'x') + "}"}));
  EXPECT_THAT(message, StartsWith("t.yaml:2: planner.seed: expected a non-negative integer (was \"xxx"));
  EXPECT_THAT(message, HasSubstr("...\")"));
  EXPECT_LT(message.size(), 140u);
}

TEST(SceneErrors, AVectorElementErrorPointsAtTheElement) {
  EXPECT_EQ(ErrorOf(Lines({"part:", "  mesh: meshes/cylinder.stl", "  pose:", "    position:",
                           "      - 0", "      - zero", "      - 0"})),
            "t.yaml:6: part.pose.position[1]: expected a finite number (was \"zero\")");
  EXPECT_EQ(ErrorOf(Lines({kPart, "approach: {point: [0, 0]}"})),
            "t.yaml:2: approach.point: expected a list of 3 numbers [x, y, z] (was a list of 2 "
            "items)");
}

TEST(SceneErrors, OutOfRangeValuesSayTheRange) {
  EXPECT_EQ(ErrorOf(Lines({kPart, "quality:", "  mu: -0.1"})),
            "t.yaml:3: quality.mu: expected a friction coefficient in [0, 5] (was \"-0.1\")");
  EXPECT_EQ(ErrorOf(Lines({kPart, "quality: {edges: 2}"})),
            "t.yaml:2: quality.edges: expected an integer number of edges in [3, 64] (was \"2\")");
  EXPECT_EQ(ErrorOf(Lines({kPart, "planner: {threads: 0}"})),
            "t.yaml:2: planner.threads: expected a positive integer no larger than 1024 (was "
            "\"0\")");
  EXPECT_EQ(ErrorOf(Lines({kPart, "approach: {point: [0, 0, 0], tilt_deg: [10, 95]}"})),
            "t.yaml:2: approach.tilt_deg[1]: expected an angle in [-90, 90] degrees (was \"95\")");
  // a hand length written in metres is caught by the range
  EXPECT_EQ(ErrorOf(Lines({kPart, "hand:", "  size: {hand_length_mm: 0.19}"})),
            "t.yaml:3: hand.size.hand_length_mm: expected a hand length in mm in [100, 300] (was "
            "\"0.19\")");
  EXPECT_THAT(ErrorOf(Lines({kPart, "color: {red_mm: 50, blue_mm: 40}"})),
              StartsWith("t.yaml:2: color: blue_mm must be larger than red_mm"));
  EXPECT_EQ(ErrorOf(Lines({kPart, "render: {size: [640, 0]}"})),
            "t.yaml:2: render.size[1]: expected a height in pixels in [16, 8192] (was \"0\")");
}

TEST(SceneErrors, NanAndInfinityAreRejected) {
  EXPECT_EQ(ErrorOf(Lines({kPart, "quality:", "  mu: .nan"})),
            "t.yaml:3: quality.mu: expected a friction coefficient in [0, 5]; NaN and infinity "
            "are not allowed (was \".nan\")");
  EXPECT_EQ(ErrorOf(Lines({"part:", "  mesh: meshes/cylinder.stl",
                           "  pose: {position: [0, -.inf, 0]}"})),
            "t.yaml:3: part.pose.position[1]: expected a finite number; NaN and infinity are not "
            "allowed (was \"-.inf\")");
  EXPECT_THAT(ErrorOf(Lines({kPart, "planner: {time_s: nan}"})),
              StartsWith("t.yaml:2: planner.time_s: expected a positive number of seconds; NaN"));
  EXPECT_THAT(ErrorOf(Lines({kPart, "shake: {slip_mm: 1e999}"})),
              StartsWith("t.yaml:2: shake.slip_mm: expected a positive number of mm"));
}

TEST(SceneErrors, UnknownKeysNameTheKeyAndSuggestTheClosest) {
  EXPECT_EQ(ErrorOf(Lines({kPart, "", "obstacels: []"})),
            "t.yaml:3: unknown key \"obstacels\"; did you mean \"obstacles\"? (expected one of "
            "name, description, units, part, obstacles, assembly_path, hand, grip, approach, "
            "second_hand, planner, quality, shake, color, render or output)");
  EXPECT_THAT(ErrorOf(Lines({kPart, "planner:", "  seed: 1", "  thraeds: 4"})),
              StartsWith("t.yaml:4: planner: unknown key \"thraeds\"; did you mean \"threads\"?"));
  EXPECT_THAT(ErrorOf(Lines({"part:", "  mseh: meshes/cylinder.stl"})),
              StartsWith("t.yaml:2: part: unknown key \"mseh\"; did you mean \"mesh\"?"));
  EXPECT_THAT(ErrorOf(Lines({kPart, "obstacles:", "  - mesh: meshes/table.stl",
                             "    pos: {position: [0, 0, 0]}"})),
              StartsWith("t.yaml:4: obstacles[0]: unknown key \"pos\"; did you mean \"pose\"?"));
  EXPECT_THAT(ErrorOf(Lines({kPart, "render: {colour: red}"})),
              AllOf(StartsWith("t.yaml:2: render: unknown key \"colour\""),
                    Not(HasSubstr("did you mean"))));
}

TEST(SceneErrors, UnknownChoicesSuggestTheClosest) {
  EXPECT_EQ(ErrorOf(Lines({"units: milimetre", kPart})),
            "t.yaml:1: units: expected one of m, cm, mm or inch (was \"milimetre\")");
  EXPECT_EQ(ErrorOf(Lines({kPart, "quality: {torque_scale: rmax}"})),
            "t.yaml:2: quality.torque_scale: expected one of r_max, one or half_bbox (was "
            "\"rmax\"); did you mean \"r_max\"?");
  EXPECT_EQ(ErrorOf(Lines({kPart, "hand: {name: humna}"})),
            "t.yaml:2: hand.name: unknown built-in hand \"humna\"; did you mean \"human\"? "
            "(expected human, or use file: for a hand file)");
  EXPECT_THAT(ErrorOf(Lines({kPart, "hand: {size: p50_mael}"})),
              AllOf(StartsWith("t.yaml:2: hand.size: expected a percentile name"),
                    HasSubstr("did you mean \"p50_male\"?")));
}

TEST(SceneErrors, DuplicateKeysAreErrorsNamingTheFirstLine) {
  EXPECT_EQ(ErrorOf(Lines({kPart, "grip: Tip Pinch", "grip: Chuck Grip"})),
            "t.yaml:3: duplicate key \"grip\" (first given on line 2)");
  EXPECT_THAT(ErrorOf(Lines({kPart, "obstacles:", "  - {name: a, mesh: meshes/table.stl}",
                             "  - {name: a, mesh: meshes/floor.stl}"})),
              StartsWith("t.yaml:4: obstacles[1]: duplicate obstacle name \"a\" (first used on "
                         "line 3"));
}

TEST(SceneErrors, MissingRequiredKeysNameTheirSection) {
  EXPECT_EQ(ErrorOf(Lines({"units: mm", "grip: Tip Pinch"})),
            "t.yaml:1: scene: missing required key \"part\"");
  EXPECT_EQ(ErrorOf(Lines({"units: mm", "part:", "  mass_kg: 1"})),
            "t.yaml:3: part: missing required key \"mesh\"");
  EXPECT_EQ(ErrorOf(Lines({kPart, "obstacles:", "  - name: wall"})),
            "t.yaml:3: obstacles[0]: missing required key \"mesh\"");
  EXPECT_THAT(ErrorOf(Lines({kPart, "approach:", "  tilt_deg: [0, 10]"})),
              StartsWith("t.yaml:3: approach: missing required key \"point\""));
  EXPECT_EQ(ErrorOf(Lines({kPart, "render:", "  camera: {eye: [1, 0, 0]}"})),
            "t.yaml:3: render.camera: missing required key \"target\"");
}

TEST(SceneErrors, AMissingMeshFileIsReportedAtTheLineOfItsKey) {
  const std::string missing = (fs::path(kScenes) / "meshes/nothing.stl").string();
  EXPECT_EQ(ErrorOf(Lines({"units: mm", "part:", "  pose: {position: [0, 0, 0]}",
                           "  mesh: meshes/nothing.stl"})),
            "t.yaml:4: part.mesh: mesh file not found: " + missing +
                " (was \"meshes/nothing.stl\")");
  EXPECT_THAT(ErrorOf(Lines({kPart, "obstacles:", "  - {mesh: meshes/table.stl}",
                             "  - name: b", "    mesh: meshes/nothing.stl"})),
              StartsWith("t.yaml:5: obstacles[1].mesh: mesh file not found: " + missing));
  EXPECT_THAT(ErrorOf(Lines({kPart, "hand: {file: hands/mine.yaml}"})),
              StartsWith("t.yaml:2: hand.file: hand file not found:"));
  EXPECT_EQ(ErrorOf(Lines({"part: {mesh: meshes}"})),
            "t.yaml:1: part.mesh: expected a mesh file (was \"meshes\", a directory)");
}

TEST(SceneErrors, ConflictingKeysAreErrors) {
  EXPECT_EQ(ErrorOf(Lines({kPart, "approach:", "  point: [0, 0, 0]", "  suggested: 1"})),
            "t.yaml:4: approach: give point or suggested, not both");
  EXPECT_EQ(ErrorOf(Lines({kPart, "approach:", "  point: [0, 0, 0]", "  tilt_deg: [0, 1]",
                           "  direction: [0, 0, 1]"})),
            "t.yaml:5: approach: give tilt_deg or direction, not both");
  EXPECT_EQ(ErrorOf(Lines({kPart, "hand:", "  name: human", "  file: meshes/table.stl"})),
            "t.yaml:4: hand: give name (a built-in hand) or file, not both");
  EXPECT_THAT(ErrorOf(Lines({kPart, "approach: {point: [0, 0, 0], direction: [0, 0, 0]}"})),
              StartsWith("t.yaml:2: approach.direction: expected a non-zero direction"));
}

TEST(SceneErrors, EmptyAndNonMappingFilesAreErrors) {
  EXPECT_EQ(ErrorOf(""),
            "t.yaml: empty scene file (expected a mapping with at least a \"part\" section)");
  EXPECT_THAT(ErrorOf("# only a comment\n\n"), StartsWith("t.yaml: empty scene file"));
  EXPECT_THAT(ErrorOf("- part\n- grip\n"),
              StartsWith("t.yaml:1: expected a mapping of sections"));
}

TEST(SceneErrors, InvalidYamlReportsTheParserLine) {
  EXPECT_EQ(ErrorOf(Lines({kPart, "\tgrip: Tip Pinch"})), "t.yaml:2: invalid YAML: end of map not found");
  EXPECT_EQ(ErrorOf(Lines({kPart, "grip: a: b"})), "t.yaml:2: invalid YAML: illegal map value");
  // an unclosed bracket is reported where the parser gives up: the end of the input
  EXPECT_EQ(ErrorOf(Lines({kPart, "obstacles: [", "  {mesh: x}"})),
            "t.yaml:4: invalid YAML: end of sequence flow not found");
}

// ---- files -------------------------------------------------------------------------------------

/// A scratch folder removed at the end of the test.
class TempDir {
 public:
  TempDir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    path_ = fs::temp_directory_path() /
            ("graspsim_scene_test_" + std::string(info->name()) + "_" +
             std::to_string(reinterpret_cast<std::uintptr_t>(this)));
    fs::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  const fs::path& path() const { return path_; }
  void Write(const std::string& name, const std::string& text) const {
    fs::create_directories((path_ / name).parent_path());
    std::ofstream(path_ / name) << text;
  }

 private:
  fs::path path_;
};

TEST(SceneFiles, RelativePathsResolveAgainstTheSceneFilesFolder) {
  TempDir dir;
  dir.Write("parts/m/part.stl", "solid x\nendsolid x\n");
  dir.Write("parts/hand.yaml", "links: []\n");
  dir.Write("parts/s.yaml", Lines({"part: {mesh: m/part.stl}", "hand: {file: hand.yaml}",
                                   "output: {dir: ../results}"}));
  const SceneSpec s = LoadScene((dir.path() / "parts/s.yaml").string());
  EXPECT_EQ(fs::path(s.part.mesh), fs::absolute(dir.path() / "parts/m/part.stl"));
  EXPECT_EQ(fs::path(s.hand.choice.file), fs::absolute(dir.path() / "parts/hand.yaml"));
  EXPECT_EQ(fs::path(s.output.dir), fs::absolute(dir.path() / "results"));
  EXPECT_EQ(s.name, "s");
  EXPECT_EQ(s.file, (dir.path() / "parts/s.yaml").string());
}

TEST(SceneFiles, AMissingSceneFileIsAnErrorNamingIt) {
  EXPECT_THAT([] { LoadScene("/nonexistent/dir/scene.yaml"); },
              ::testing::ThrowsMessage<InputError>(
                  ::testing::Eq("/nonexistent/dir/scene.yaml: scene file not found")));
  TempDir dir;
  EXPECT_THAT([&] { LoadScene(dir.path().string()); },
              ::testing::ThrowsMessage<InputError>(HasSubstr("expected a scene file (was a directory)")));
}

TEST(SceneFiles, ABinaryFileGivenAsASceneIsAnErrorNotACrash) {
  for (const std::string mesh : {"cylinder.stl", "handbrake.ply"}) {
    const std::string path = kScenes + "/meshes/" + mesh;
    EXPECT_THAT([&] { LoadScene(path); },
                ::testing::ThrowsMessage<InputError>(::testing::Eq(
                    path + ": expected a YAML scene file (found binary data: is this a mesh?)")));
  }
  // a text mesh is YAML of a sort, but not a mapping of sections
  EXPECT_THAT([] { LoadScene(kScenes + "/meshes/gear_stick.obj"); },
              ::testing::ThrowsMessage<InputError>(HasSubstr("expected a mapping of sections")));
  // bytes that are not printable never reach the message raw
  EXPECT_THAT(ErrorOf("part: \"\\\x01\"\n"),
              AllOf(StartsWith("t.yaml:1: invalid YAML: "), Not(HasSubstr("\x01"))));
}

TEST(SceneFiles, ErrorsInAFileNameThePathAsGiven) {
  TempDir dir;
  dir.Write("bad.yaml", Lines({kPart, "planner: {threads: two}"}));
  const std::string path = (dir.path() / "bad.yaml").string();
  EXPECT_THAT([&] { LoadScene(path); },
              ::testing::ThrowsMessage<InputError>(StartsWith(path + ":1: part.mesh: mesh file")));
  dir.Write("empty.yaml", "");
  EXPECT_THAT([&] { LoadScene((dir.path() / "empty.yaml").string()); },
              ::testing::ThrowsMessage<InputError>(HasSubstr("empty.yaml: empty scene file")));
}

// ---- shipped scenes ------------------------------------------------------------------------

/// Triangles of a binary STL (enough to check the shipped scenes against their meshes).
std::vector<std::array<Eigen::Vector3d, 3>> ReadBinaryStl(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  char header[80];
  std::uint32_t n = 0;
  in.read(header, 80);
  in.read(reinterpret_cast<char*>(&n), 4);
  std::vector<std::array<Eigen::Vector3d, 3>> tris(n);
  for (auto& t : tris) {
    float f[12];
    std::uint16_t attr;
    in.read(reinterpret_cast<char*>(f), sizeof f);
    in.read(reinterpret_cast<char*>(&attr), 2);
    for (int k = 0; k < 3; ++k) t[k] = Eigen::Vector3d(f[3 + 3 * k], f[4 + 3 * k], f[5 + 3 * k]);
  }
  EXPECT_TRUE(in.good()) << path;
  return tris;
}

/// Distance from p to triangle abc (Ericson, Real-Time Collision Detection, 5.1.5).
double PointTriangleDistance(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                             const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return (p - a).norm();
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return (p - b).norm();
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return (p - (a + d1 / (d1 - d3) * ab)).norm();
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return (p - c).norm();
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return (p - (a + d2 / (d2 - d6) * ac)).norm();
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
    return (p - (b + (d4 - d3) / ((d4 - d3) + (d5 - d6)) * (c - b))).norm();
  }
  const double denom = 1.0 / (va + vb + vc);
  return (p - (a + ab * (vb * denom) + ac * (vc * denom))).norm();
}

double DistanceToMesh(const Eigen::Vector3d& p_M, const std::string& stl) {
  double best = 1e300;
  for (const auto& t : ReadBinaryStl(stl)) {
    best = std::min(best, PointTriangleDistance(p_M, t[0], t[1], t[2]));
  }
  return best;
}

TEST(ShippedScenes, EveryShippedSceneLoads) {
  int count = 0;
  for (const auto& entry : fs::directory_iterator(kScenes)) {
    if (entry.path().extension() != ".yaml") continue;
    SCOPED_TRACE(entry.path().string());
    SceneSpec s;
    ASSERT_NO_THROW(s = LoadScene(entry.path().string()));
    EXPECT_NO_THROW(RequireForPlanning(s));
    EXPECT_TRUE(fs::exists(s.part.mesh));
    for (const ObstacleSpec& o : s.obstacles) EXPECT_TRUE(fs::exists(o.mesh)) << o.name;
    ++count;
  }
  EXPECT_GE(count, 3);
}

TEST(ShippedScenes, TheirApproachPointsLieOnThePartSurface) {
  for (const std::string name : {"cylinder", "cem_box", "tunnel_console",
                                  "tunnel_console_two_hands", "beam_two_hands"}) {
    SCOPED_TRACE(name);
    const SceneSpec s = LoadScene(kScenes + "/" + name + ".yaml");
    ASSERT_TRUE(s.approach.has_value());
    std::vector<ApproachSpec> approaches = {*s.approach};
    if (s.second_hand) approaches.push_back(s.second_hand->approach);
    for (const ApproachSpec& a : approaches) {
      ASSERT_EQ(a.kind, ApproachSpec::Kind::kPoint);
      // the meshes are stored in the scene's units; the point is in metres in the part frame
      const double d = DistanceToMesh(a.p_PA / s.part.mesh_scale, s.part.mesh);
      EXPECT_LT(d * s.part.mesh_scale, 1e-4);
    }
  }
}

TEST(ShippedScenes, MatchThePapersExamples) {
  const SceneSpec cylinder = LoadScene(kScenes + "/cylinder.yaml");
  EXPECT_EQ(cylinder.grip, "Spherical Grip");
  EXPECT_NEAR(cylinder.approach->p_PA.z(), 0.150, 1e-9);  // the top face, as Figure 6
  // near the centre but off the axis: on it, every roll about the approach is the same grasp
  const double off_axis = std::hypot(cylinder.approach->p_PA.x(), cylinder.approach->p_PA.y());
  EXPECT_GT(off_axis, 0.001);
  EXPECT_LT(off_axis, 0.010);

  const SceneSpec cem = LoadScene(kScenes + "/cem_box.yaml");
  EXPECT_EQ(cem.units, LengthUnit::kMillimetre);
  EXPECT_DOUBLE_EQ(cem.part.mesh_scale, 0.001);
  EXPECT_EQ(cem.grip, "Cylindrical Power Grip");
  EXPECT_GE(cem.assembly_path.size(), 10u);
  EXPECT_LE(cem.assembly_path.size(), 20u);
  EXPECT_TRUE(cem.assembly_path.back().isApprox(cem.part.X_WP, 1e-9));  // it ends at the goal
  EXPECT_GT((cem.assembly_path.front().translation() - cem.part.X_WP.translation()).norm(), 0.2);
  EXPECT_GE(cem.obstacles.size(), 3u);

  const SceneSpec console = LoadScene(kScenes + "/tunnel_console.yaml");
  // the grip round the grab handle's bar from above (the rim of Figure 8 gives this hand no
  // force closure): the point is the top of the handle, on the console's mid-plane y = 0, high
  // above the rim, and the arrow is the untilted inward normal there (straight down)
  EXPECT_EQ(console.grip, "Spherical Grip");
  ASSERT_EQ(console.assembly_path.size(), 12u);
  EXPECT_NEAR(console.approach->p_PA.y(), 0.0, 1e-9);
  EXPECT_GT(console.approach->p_PA.z(), 0.180);
  EXPECT_EQ(console.approach->tilt.x(), 0.0);
  EXPECT_EQ(console.approach->tilt.y(), 0.0);
  std::vector<std::string> names;
  for (const auto& o : console.obstacles) names.push_back(o.name);
  EXPECT_THAT(names, ::testing::IsSupersetOf({"gear_stick", "handbrake"}));
}

TEST(ShippedScenes, AreWhatTheGeneratorWrites) {
  // the scenes are generated: a hand edit of a generated file (or a generator change without
  // regenerating) shows up here
  if (std::system("python3 --version > /dev/null 2>&1") != 0) GTEST_SKIP() << "no python3";
  TempDir dir;
  const std::string command = "python3 " + std::string(GRASPSIM_SOURCE_DIR) +
                              "/scripts/make_scenes --out " + dir.path().string() + " > /dev/null";
  ASSERT_EQ(std::system(command.c_str()), 0) << command;
  auto bytes = [](const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  int compared = 0;
  for (const auto& entry : fs::recursive_directory_iterator(dir.path())) {
    if (!entry.is_regular_file()) continue;
    const fs::path rel = fs::relative(entry.path(), dir.path());
    EXPECT_TRUE(bytes(entry.path()) == bytes(fs::path(kScenes) / rel)) << rel << " differs";
    ++compared;
  }
  EXPECT_GE(compared, 12);
}

TEST(ShippedScenes, MeshesStaySmall) {
  std::uintmax_t total = 0;
  for (const auto& entry : fs::directory_iterator(kScenes + "/meshes")) total += entry.file_size();
  EXPECT_LT(total, 2u * 1024 * 1024);
}

}  // namespace
}  // namespace graspsim::planner
