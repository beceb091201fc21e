#pragma once
// Human-likeness of a grasp: a score in [0, 1] from five components, each in [0, 1], recorded
// per grasp so a user can see why a grasp scores as it does.
//
//   palm        power grips only (Cylindrical, Diagonal, Spherical, Closed Hand): the palm seats
//               on the part. 1 when the palm (root link and metacarpals) is within 2 mm of the
//               part, falling linearly to 0 at 15 mm. Power grips are defined by the palm's
//               opposition to the fingers (Napier 1956, "The prehensile movements of the human
//               hand", J Bone Joint Surg 38B; Cutkosky 1989; Feix et al. 2016).
//   wrap        power grips only: the fingers' flexion plane across the local axis of the part
//               (Cutkosky 1989: "object axis across the palm"). With a the angle between the
//               fingers' mean flexion axis and the part's local axis (the direction least along
//               the surface normals near the contacts): c = (cos a - cos 45deg) / (1 - cos 45deg)
//               clamped to [0, 1] (1 at 0 degrees, 0 from 45), blended to 1 where the part has no
//               axis (a ball): 1 - elongation * (1 - c).
//   opposition  thumb (or, for power grips, palm) pushing against the fingers: (1 - n_o . n_f) / 2
//               for the unit mean inward normals of the opposing and the finger contacts
//               (Iberall 1997, "Human prehension and dexterous robot hands", IJRR 16(3): pad and
//               palm opposition); 0 when either side has no contact.
//   comfort     distance from the middle of the joint ranges: 1 - mean over independent DOFs of
//               ((q - mid) / half range)^2 (the joint-range criterion of Liegeois 1977, IEEE
//               SMC 7(12); Kee & Karwowski 2001, Applied Ergonomics 32: discomfort grows with the
//               fraction of the range of motion used).
//   closure     how closely the posture matches the grip's closed configuration:
//               1 - mean over moving DOFs of |q - q_closed| / |q_closed - q_open|, clamped.
//
// score = weighted geometric mean of the applicable components (weights palm 0.25, wrap 0.3,
// opposition 0.15, comfort 0.1, closure 0.2, renormalised over those that apply), each clamped
// to at least 0.01: a grasp is only as natural as its weakest feature allows.

#include <Eigen/Geometry>
#include <optional>
#include <string>
#include <vector>

#include "hand/hand_model.h"
#include "planner/quality/contact.h"
#include "sim/triangle_mesh.h"

namespace graspsim::planner {

/// The components and the score (see the file comment); unset components do not apply.
struct Naturalness {
  double score = 0;
  std::optional<double> palm;
  std::optional<double> wrap;
  double opposition = 0;
  double comfort = 0;
  double closure = 0;
};

/// True for the grips whose palm takes part (Cylindrical Power Grip, Diagonal Power Grip,
/// Spherical Grip, Closed Hand).
bool IsPowerGrip(const std::string& grip_name);

/// True for the links that make up the palm: the root link and links named "*metacarpal*".
bool IsPalmLink(const hand::HandModel& hand, int link);

/// The part's surface as area-weighted triangle normals, for the local axis.
class PartSurface {
 public:
  /// From an outward-oriented mesh in the part frame P (m).
  explicit PartSurface(const sim::TriangleMesh& mesh_P);
  /// Local axis of the part near p_P (part frame) within `radius` (m): the unit direction least
  /// along the surface normals there (smallest eigenvector of sum area n n^T), and its
  /// elongation 1 - lambda_min / lambda_mid in [0, 1] (1 for a cylinder, 0 for a ball or when no
  /// triangle is near).
  std::pair<Eigen::Vector3d, double> LocalAxis(const Eigen::Vector3d& p_P, double radius) const;

 private:
  std::vector<Eigen::Vector3d> centroid_P_, normal_P_;
  std::vector<double> area_;
};

/// What the score needs of one grasp (world frame W, the part at X_WP).
struct NaturalInput {
  const hand::HandModel* hand = nullptr;
  const hand::Grip* grip = nullptr;
  Eigen::Isometry3d X_WH = Eigen::Isometry3d::Identity();  ///< palm pose
  Eigen::VectorXd q;                                       ///< final joint angles
  const std::vector<Contact>* contacts = nullptr;
  double palm_gap = 0;             ///< m: distance from the palm links to the part (>= 0)
  const PartSurface* part = nullptr;
  Eigen::Isometry3d X_WP = Eigen::Isometry3d::Identity();
};

/// The human-likeness of a grasp. Throws std::invalid_argument when hand, grip, contacts or
/// part is null or q has the wrong size.
Naturalness ScoreNaturalness(const NaturalInput& in);

/// Mean flexion axis (unit, world frame) of the non-thumb fingers: the x axes of their proximal
/// phalanges ("<finger>_proximal"; flexion is about a bone's x), or the palm's x axis when the
/// hand has none.
Eigen::Vector3d FlexionAxis(const hand::HandModel& hand, const std::vector<Eigen::Isometry3d>& X_WL);

}  // namespace graspsim::planner
