#include "planner/serve/hand_surface.h"

#include <variant>

#include "hand/hand_skin.h"
#include "hand/kinematics.h"
#include "sim/shape_tessellation.h"

namespace graspsim::serve {

sim::TriangleMesh HandSurface(const hand::HandModel& hand, const Eigen::VectorXd& q,
                              const Eigen::Isometry3d& X_FH, HandLook look) {
  if (look == HandLook::kSkin) {
    hand::SkinParams params;
    params.cell_m = kPageSkinCellM;
    // above the coarser grid's meshing error (about cell^2 / link radius), so the skin still
    // encloses every link shape
    params.offset_m = 0.0012;
    return hand::HandSkin(hand, X_FH, q, params);
  }
  sim::TriangleMesh out;
  const std::vector<Eigen::Isometry3d> X_FL = hand::LinkPoses(hand, X_FH, q);
  for (const hand::PlacedShape& placed : hand::ShapePoses(hand, X_FL)) {
    const sim::ConvexShape& shape = hand.links()[placed.link].shapes[placed.shape].shape;
    const sim::TriangleMesh piece = std::holds_alternative<sim::Capsule>(shape)
                                        ? sim::TessellateCapsule(std::get<sim::Capsule>(shape), 20)
                                        : sim::TessellateRss(std::get<sim::Rss>(shape), 20);
    const int base = out.num_vertices();
    for (const Eigen::Vector3d& v : piece.vertices) out.vertices.push_back(placed.X_WS * v);
    for (const Eigen::Vector3i& t : piece.triangles)
      out.triangles.push_back(t + Eigen::Vector3i::Constant(base));
  }
  return out;
}

}  // namespace graspsim::serve
