#include "planner/serve/hand_surface.h"

#include "hand/hand_skin.h"

namespace graspsim::serve {

sim::TriangleMesh HandSurface(const hand::HandModel& hand, const Eigen::VectorXd& q,
                              const Eigen::Isometry3d& X_FH) {
  // the skin the pictures draw (hand::HandSkin), on a 2.5 mm grid instead of their 1.5 mm: about
  // a fifth of the triangles, so the page gets a hand in a few hundred kB of JSON
  hand::SkinParams params;
  params.cell_m = 0.0025;
  params.offset_m = 0.0008;  // above the coarser grid's meshing error (cell^2 / link radius)
  return hand::HandSkin(hand, X_FH, q, params);
}

}  // namespace graspsim::serve
