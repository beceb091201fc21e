#pragma once
// A study file (YAML): many planning jobs from one file, for `graspsim batch`.
//
//   name: bracket_study
//   scenes: [a.yaml, b.yaml]          # either scene files as they are ...
//   template: part_in_car.yaml        # ... or one template scene whose part is replaced by
//   parts: {glob: "meshes/*.stl", units: mm}   # each mesh (a list of files, or a glob + units)
//   grips: [Power Grip, Precision Grip]        # optional: every job once per grip
//   approaches: {suggested: 3}        # optional: the colouring's top 3 per part, or points
//                                     # [[x, y, z], ...] in the part frame (scene units)
//   planner: {grasps: 50, seed: 1, time_s: 10}  # optional overrides of every job's planner
//   shake: 5                          # optional: shake the best 5 grasps of each job (0: none)
//
// Jobs are the product scenes-or-parts x grips x approaches, in file order (parts of a glob in
// sorted order). Relative paths resolve against the study file's folder.

#include <optional>
#include <string>
#include <vector>

#include "planner/scene/scene.h"

namespace graspsim::planner {

/// One job: a scene ready to plan and what identifies it in the merged table.
struct StudyJob {
  std::string id;        ///< unique folder name: "0007-bracket-power_grip-s2"
  std::string part;      ///< the part's mesh file
  std::string grip;      ///< the grip planned
  std::string approach;  ///< "point x,y,z" (scene units), "suggested N" or "scene"
  SceneSpec scene;
};

struct StudySpec {
  std::string file;
  std::string name;
  std::vector<StudyJob> jobs;
};

/// Reads and validates a study and every scene it names. Throws InputError "file:line: key:
/// what is wrong (was X, expected Y)" for the study, or the scene's own message.
StudySpec LoadStudy(const std::string& path);
StudySpec ParseStudy(const std::string& yaml_text, const std::string& name_for_messages,
                     const std::string& base_dir);

}  // namespace graspsim::planner
