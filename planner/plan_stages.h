#pragma once
// The stages of one planner sample (paper, "Grasp Planning"), each a function of the prepared
// plan and one thread's collision world. Internal to the pipeline: front ends call planner::Plan
// (plan.h). Frames as in the table of plan_request.h: W world, P part, B obstacle, H palm (the
// hand's root link), L a hand link, S a link shape, G the Grasp Center Point.
//
//   X_WH  = StartPalmPose(...)                     the open hand clear of the part
//   t     = ApproachHand(...)                      advance along d_W until a link touches
//   t, q  = SeatPalm(...)                          power grips: on until the palm touches
//   q     = CloseFingers(...)                      one finger at a time, GraspIt!'s autoGrasp
//   c     = PartContacts(...)                      one contact per touching link
//   why   = ObstacleRejection(...)                 obstacles at the grasp and along the path
//           ScoreUsableGrasp(...)                  palm gap, human-likeness (task quality)

#include <Eigen/Geometry>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "hand/hand_model.h"
#include "planner/approach.h"
#include "planner/natural.h"
#include "planner/plan_request.h"
#include "planner/quality/task_quality.h"
#include "planner/results.h"
#include "planner/quality/contact.h"
#include "sim/collision_world.h"

namespace graspsim::planner {

/// One collision shape of the hand and the link L that carries it at X_LS.
struct HandShape {
  int link;
  const sim::ConvexShape* shape;
  Eigen::Isometry3d X_LS;
};

/// What palm seating needs (PrepareSeat): the shapes no closing DOF moves (the rigid palm),
/// each grip finger's moving shapes, the palm links' shapes (natural.h's IsPalmLink) and the
/// flat hand the fingers yield towards.
struct SeatModel {
  bool enabled = false;            ///< kSeatPalm, a power grip and a rigid palm
  std::vector<int> rigid_shapes;
  std::vector<int> palm_shapes;
  std::vector<std::vector<int>> finger_shapes;  ///< per grip finger, in closing order
  Eigen::VectorXd q_flat;          ///< q = 0 within the limits: fingers straight, thumb flat
  std::vector<double> yield_speed; ///< per finger: bound on point motion (m) per unit of yield
};

/// Everything the samples share, prepared once (read-only across threads): the request, the
/// hand and grip, collision meshes, the approach line and the hand's motion bounds.
struct PlanModel {
  PlanModel(const PlanRequest& r, const hand::HandModel& h);

  PlanRequest request;
  const hand::HandModel& hand;
  const hand::Grip& grip;
  std::shared_ptr<const sim::CollisionMesh> part;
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
  SeatModel seat;
  PartSurface surface;                        ///< the part's normals, for the local axis
  TaskLoads task_loads;                       ///< gravity along the path, task wrenches
  Eigen::Vector3d p_WCm = Eigen::Vector3d::Zero();  ///< centre of mass at the grasp (m)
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

/// Whether hand shapes at link poses X_WL are blocked, with a margin (m).
using Blocked = std::function<bool(const std::vector<Eigen::Isometry3d>& X_WL, double margin)>;

/// Where AdvanceUntil stopped: the approach distance (m) and whether a block stopped it.
struct Advance {
  double t = 0;
  bool blocked = false;
};

/// Moves the hand at link poses X_WL0 along d_W from approach distance t towards t_end until
/// `blocked`: big steps while nothing is blocked within m.near, then steps of `step`, the block
/// bisected to m.tol; ends on the free side.
Advance AdvanceUntil(const PlanModel& m, const std::vector<Eigen::Isometry3d>& X_WL0,
                     const Blocked& blocked, double t, double t_end, double step);

/// The palm-seating shapes and flat hand of the plan's grip.
SeatModel PrepareSeat(const PlanModel& m);

/// Palm seating (power grips, m.seat.enabled): from approach distance t (nothing overlapping,
/// the hand open at X_WH0 + t d_W), on along the approach until the rigid palm touches the part
/// or the hand an obstacle (at most 0.6 hand lengths); fingers then overlapping the part yield
/// towards the flat hand, each as little as frees it; if one cannot, the hand stops short where
/// all can. Returns the approach distance and sets q to the fingers' start configuration.
double SeatPalm(const PlanModel& m, const HandQuery& query, const Eigen::Isometry3d& X_WH0,
                double t, double step, Eigen::VectorXd& q);

/// For a usable grasp with final link poses X_WL: the palm gap (palm shapes to the part, capped
/// at 5 cm), the human-likeness, and with rank_by task the task quality.
void ScoreUsableGrasp(const PlanModel& m, const sim::CollisionWorld& world,
                      const std::vector<Eigen::Isometry3d>& X_WL, GraspResult& g);

/// Closes the fingers one by one in the grip's order from q (the open configuration, or where
/// palm seating left the fingers) with the palm at X_WH: a finger's DOFs share one
/// interpolation parameter from q to closed; a link that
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

/// The task quality of the leaders of the first settings.task_quality_groups groups of a ranked,
/// grouped list (their contacts, the request's quality parameters and loads), on the plan's
/// threads.
void ScoreTaskOfLeaders(const PlanRequest& request, std::vector<GraspResult>& ranked);

}  // namespace graspsim::planner
