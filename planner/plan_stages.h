#pragma once
// The stages of one planner sample (paper, "Grasp Planning"), each a function of the prepared
// plan and one thread's collision world. Internal to the pipeline: front ends call planner::Plan
// (plan.h). Frames as in the table of plan_request.h: W world, P part, B obstacle, H palm (the
// hand's root link), L a hand link, S a link shape, G the Grasp Center Point.
//
//   X_WH  = StartPalmPose(...)                     the open hand clear of the part
//   t     = ApproachHand(...)                      advance along d_W until a link touches
//   q     = CloseFingers(...)                      one finger at a time, GraspIt!'s autoGrasp
//   c     = PartContacts(...)                      one contact per touching link
//   why   = ObstacleRejection(...)                 obstacles at the grasp and along the path

#include <Eigen/Geometry>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "hand/hand_model.h"
#include "planner/approach.h"
#include "planner/plan_request.h"
#include "planner/quality/contact.h"
#include "sim/collision_world.h"

namespace graspsim::planner {

/// One collision shape of the hand and the link L that carries it at X_LS.
struct HandShape {
  int link;
  const sim::ConvexShape* shape;
  Eigen::Isometry3d X_LS;
};

/// Everything the samples share, prepared once (read-only across threads): the request, the
/// hand and grip, collision meshes, the approach line and the hand's motion bounds.
struct PlanModel {
  PlanModel(const PlanRequest& r, const hand::HandModel& h);

  PlanRequest request;
  const hand::HandModel& hand;
  const hand::Grip& grip;
  std::shared_ptr<const sim::CollisionMesh> part;
  std::vector<Eigen::Vector3d> part_normals;          ///< per triangle, part frame P
  std::vector<std::vector<int>> part_around;          ///< triangles around each vertex
  std::vector<std::shared_ptr<const sim::CollisionMesh>> obstacles;
  ApproachLine line;
  double start = 0;       ///< GCP start: p_W - start * d_W
  double goal = 0;        ///< approach length at which the GCP reaches the surface (m)
  double tol = 1e-4;      ///< contact tolerance (m)
  double near = 0.02;     ///< far-phase margin (m): farther than this, big steps
  std::vector<HandShape> shapes;
  std::vector<std::vector<int>> shapes_of_link;
  std::vector<int> all_shapes;                ///< 0 .. shapes.size() - 1
  std::vector<double> lever;                  ///< per DOF: bound on |p - joint origin| distal to it
  std::vector<std::vector<int>> descendants;  ///< per link: itself and every link below it
  std::vector<std::vector<int>> finger_dofs;  ///< per grip finger, in closing order
  Eigen::Isometry3d X_HG;                     ///< the grip's GCP in the palm frame
};

/// Collision queries of a set of hand shapes at link poses X_WL against one thread's world
/// (mesh 0: the part; 1..n: the obstacles).
class HandQuery {
 public:
  HandQuery(const sim::CollisionWorld& world, const std::vector<HandShape>& shapes)
      : world_(world), shapes_(shapes) {}

  /// The first mesh (part 0, obstacles 1..) that one of the shapes `which` comes within
  /// `margin` (m) of, or -1.
  int FirstHit(const std::vector<int>& which, const std::vector<Eigen::Isometry3d>& X_WL,
               double margin) const;
  /// The links among shapes `which` that touch a mesh (margin 0), with the first mesh each touches.
  std::vector<std::pair<int, int>> Touching(const std::vector<int>& which,
                                            const std::vector<Eigen::Isometry3d>& X_WL) const;
  int num_meshes() const { return world_.num_meshes(); }
  /// Whether any hand shape comes within `margin` of mesh `mesh`.
  bool Hits(const std::vector<Eigen::Isometry3d>& X_WL, int mesh, double margin) const;

 private:
  const sim::CollisionWorld& world_;
  const std::vector<HandShape>& shapes_;
};

/// Pose X_WH of the open hand at the start of the approach for a roll (rad) about d_W.
Eigen::Isometry3d StartPalmPose(const PlanModel& m, double roll);

/// How far (m) the hand at link poses X_WL0 moves along the approach before a link touches the
/// part or an obstacle (the first contact located to m.tol, never penetrating), or m.goal when
/// the GCP reaches the surface first: big steps while nothing is within m.near, then steps of
/// `step`, bisection on a hit.
double ApproachHand(const PlanModel& m, const HandQuery& query,
                    const std::vector<Eigen::Isometry3d>& X_WL0, double step);

/// Closes the fingers one by one in the grip's order from q (the open configuration) with the
/// palm at X_WH: a finger's DOFs share one interpolation parameter open -> closed; a link that
/// touches stops itself and the DOFs proximal to it on its finger, distal DOFs go on until they
/// touch or reach the closed configuration (GraspIt!'s autoGrasp). Returns the final q.
Eigen::VectorXd CloseFingers(const PlanModel& m, const HandQuery& query,
                             const Eigen::Isometry3d& X_WH, Eigen::VectorXd q, double step);

/// One contact per link within `distance` (m) of the part at link poses X_WL: the nearest point
/// pair of its shapes, the part's inward surface normal there (the same whichever triangle of an
/// edge or vertex the query returned).
std::vector<Contact> PartContacts(const PlanModel& m, const sim::CollisionWorld& world,
                                  const std::vector<Eigen::Isometry3d>& X_WL, double distance);

/// Why the hand at link poses X_WL is rejected for the obstacles: it touches one at the grasp
/// (within `distance`), or at a pose of the assembly path (the hand carried rigidly with the
/// part); nullopt when it clears them all.
std::optional<std::string> ObstacleRejection(const PlanModel& m, const HandQuery& query,
                                             const std::vector<Eigen::Isometry3d>& X_WL,
                                             double distance);

}  // namespace graspsim::planner
