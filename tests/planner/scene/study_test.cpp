// Study files: the product of scenes-or-parts x grips x approaches, and for bad input the exact
// line and key in the message. Inline studies use the shipped scenes/ folder as their base.

#include "planner/scene/study.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <set>
#include <string>

#include "sim/error.h"

namespace graspsim::planner {
namespace {

using ::testing::HasSubstr;

const std::string kScenes = std::string(GRASPSIM_SOURCE_DIR) + "/scenes";

std::string MessageOf(const std::string& yaml) {
  try {
    ParseStudy(yaml, "study.yaml", kScenes);
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(ParseStudy, MakesOneJobPerSceneAndGripWithUniqueIds) {
  const StudySpec s = ParseStudy(
      "name: three\n"
      "scenes: [cylinder.yaml, cem_box.yaml, tunnel_console.yaml]\n"
      "grips: [Spherical Grip, Cylindrical Power Grip, Tip Pinch]\n"
      "planner: {grasps: 7, seed: 3}\n",
      "study.yaml", kScenes);
  EXPECT_EQ(s.name, "three");
  ASSERT_EQ(s.jobs.size(), 9u);
  std::set<std::string> ids;
  for (const StudyJob& j : s.jobs) {
    ids.insert(j.id);
    EXPECT_EQ(j.scene.grip, j.grip);
    EXPECT_EQ(j.scene.planner.grasps, 7);
    EXPECT_EQ(j.scene.planner.seed, 3u);
    EXPECT_EQ(j.scene.planner.threads, 1);
  }
  EXPECT_EQ(ids.size(), 9u);
  EXPECT_EQ(s.jobs[0].grip, "Spherical Grip");
  EXPECT_EQ(s.jobs[1].grip, "Cylindrical Power Grip");
  EXPECT_EQ(s.jobs[3].scene.name, "cem_box");
}

TEST(ParseStudy, ReplacesTheTemplatePartByEachGlobbedMeshInItsUnits) {
  const StudySpec s = ParseStudy(
      "template: cylinder.yaml\n"
      "parts: {glob: \"meshes/c*.stl\", units: mm}\n"
      "approaches: {suggested: 2}\n",
      "study.yaml", kScenes);
  // cem_box, cracked_bracket, cross_member, cylinder: sorted, times two suggestions
  ASSERT_EQ(s.jobs.size(), 8u);
  EXPECT_THAT(s.jobs[0].part, HasSubstr("cem_box.stl"));
  EXPECT_THAT(s.jobs[7].part, HasSubstr("cylinder.stl"));
  EXPECT_DOUBLE_EQ(s.jobs[0].scene.part.mesh_scale, 1e-3);
  ASSERT_TRUE(s.jobs[1].scene.approach);
  EXPECT_EQ(s.jobs[1].scene.approach->kind, ApproachSpec::Kind::kSuggested);
  EXPECT_EQ(s.jobs[1].scene.approach->suggested, 2);
  EXPECT_EQ(s.jobs[1].approach, "suggested 2");
  EXPECT_EQ(s.jobs[0].grip, "Spherical Grip");  // the template's
}

TEST(ParseStudy, TakesApproachPointsInTheSceneUnits) {
  const StudySpec s = ParseStudy(
      "template: cylinder.yaml\nparts: [meshes/cylinder.stl]\napproaches: [[0.01, 0, 0.15]]\n",
      "study.yaml", kScenes);
  ASSERT_EQ(s.jobs.size(), 1u);
  ASSERT_TRUE(s.jobs[0].scene.approach);
  EXPECT_EQ(s.jobs[0].scene.approach->p_PA, Eigen::Vector3d(0.01, 0, 0.15));
}

TEST(ParseStudy, NamesTheLineAndKeyOfBadInput) {
  EXPECT_THAT(MessageOf("scenes: [cylinder.yaml]\ngrip: [Power Grip]\n"),
              HasSubstr("study.yaml:2: unknown key \"grip\"; did you mean \"grips\"?"));
  EXPECT_THAT(MessageOf("scenes: [cylinder.yaml]\ngrips: [Power Grap]\n"),
              HasSubstr("study.yaml:2: grips[0]: unknown grip type \"Power Grap\""));
  EXPECT_THAT(MessageOf("template: cylinder.yaml\nparts: {glob: \"meshes/*.nothing\"}\n"),
              HasSubstr("study.yaml:2: parts.glob: no mesh file matches (was \"meshes/*.nothing\""));
  EXPECT_THAT(MessageOf("template: cylinder.yaml\n"),
              HasSubstr("study.yaml:1: study: missing required key \"parts\""));
  EXPECT_THAT(MessageOf("name: x\n"), HasSubstr("missing required key \"scenes\" or \"template\""));
  EXPECT_THAT(MessageOf("scenes: [missing.yaml]\n"), HasSubstr("study.yaml:1: scenes[0]: scene file not found"));
  EXPECT_THAT(MessageOf("scenes: [cylinder.yaml]\nplanner: {grasps: 0}\n"),
              HasSubstr("study.yaml:2: planner.grasps: expected a positive integer (was \"0\")"));
}

}  // namespace
}  // namespace graspsim::planner
