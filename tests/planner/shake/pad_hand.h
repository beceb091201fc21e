#pragma once
// A two-pad hand holding a 40 mm box, for tests where the answers follow from statics (the shake
// test) and for pictures of shaken grasps: cheap to simulate and to draw.

#include <Eigen/Core>

#include "hand/hand_model.h"
#include "planner/results.h"
#include "sim/triangle_mesh.h"

namespace graspsim::planner {

// Palm below the box (15 mm gap); two fingers hinged on the palm 40 mm below the box centre,
// each an arm ending in a capsule pad (radius 8 mm, along y) that touches the faces x = -20 mm
// and x = +20 mm of a 40 mm box centred on the origin. Turning a finger about y swings its pad
// along x: the joint presses the pad with its torque / 40 mm.
inline constexpr const char* kPadHand = R"(name: pads
units: mm
links:
  - name: palm
    finger: palm
    shapes:
      - rss: {radius: 5, half_x: 30, half_y: 10}
        position: [0, 0, -40]
  - name: left
    finger: left
    parent: palm
    joint:
      name: left_joint
      position: [-28, 0, -40]
      dofs:
        - {name: left_q, axis: [0, 1, 0], limits_deg: [-30, 30]}
    shapes:
      - capsule: {radius: 8, from: [0, -10, 40], to: [0, 10, 40]}
  - name: right
    finger: right
    parent: palm
    joint:
      name: right_joint
      position: [28, 0, -40]
      dofs:
        - {name: right_q, axis: [0, 1, 0], limits_deg: [-30, 30]}
    shapes:
      - capsule: {radius: 8, from: [0, -10, 40], to: [0, 10, 40]}
)";

inline sim::TriangleMesh Box(double h) {
  sim::TriangleMesh m;
  for (int i = 0; i < 8; ++i)
    m.vertices.emplace_back(i & 1 ? h : -h, i & 2 ? h : -h, i & 4 ? h : -h);
  m.triangles = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                 {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  return m;
}

inline GraspResult PadGrasp() {
  GraspResult g;
  g.id = 7;
  g.joints = Eigen::VectorXd::Zero(2);
  Contact a, b;
  a.p_W = {-0.02, 0, 0};
  a.n_W = {1, 0, 0};
  a.link = "left";
  b.p_W = {0.02, 0, 0};
  b.n_W = {-1, 0, 0};
  b.link = "right";
  g.contacts = {a, b};
  return g;
}

inline const hand::HandModel& PadHand() {
  static const hand::HandModel hand = hand::ParseHand(kPadHand, "pads.yaml");
  return hand;
}

}  // namespace graspsim::planner
