#pragma once
// Grasp quality from point contacts with friction: linearised friction cones -> 6D wrenches ->
// grasp wrench hull -> epsilon (radius of the largest origin-centred ball inside the hull,
// > 0 iff force closure) and hull volume. Pure functions on plain values; thread-safe.
//
//   planner::QualityParams params;                     // mu 0.5, 8 edges
//   params.torque_origin = planner::MeshCentreOfMass(part_W);
//   params.torque_scale = planner::TorqueScale(part_W, params.torque_origin, kind);
//   planner::GraspQuality q = planner::EvaluateGrasp(contacts, params);

#include <Eigen/Core>
#include <string>
#include <vector>

#include "planner/quality/contact.h"
#include "planner/quality/wrench_hull.h"

namespace graspsim::planner {

/// A grasp is force closure iff epsilon > kForceClosureTolerance (wrench units: unit normal force).
inline constexpr double kForceClosureTolerance = 1e-10;

/// Wrench model and what to compute. Torque of force f at p: (p - torque_origin) x f / torque_scale.
struct QualityParams {
  /// How torque_scale is chosen from the part (see TorqueScale).
  enum class TorqueScaleKind {
    kRmax,      ///< largest distance from the torque origin to a part vertex (paper, Pollard)
    kOne,       ///< 1 m: dimensional torques
    kHalfBbox,  ///< half the largest extent of the part's bounding box (Dex-Net, Simox)
  };
  double mu = 0.5;  ///< Coulomb friction coefficient, >= 0
  int edges = 8;    ///< edges of the friction pyramid, >= 3
  Eigen::Vector3d torque_origin{Eigen::Vector3d::Zero()};  ///< p_WT (m), usually the centre of mass
  double torque_scale = 1.0;                               ///< r (m), > 0
  /// Compute the hull volume (needs the full hull); false (default) reports volume = 0. Ranking by
  /// epsilon does not need it: compute it for the grasps you keep, or rank by volume with it.
  bool need_volume = false;
  /// For grasps that are not force closure, report the same (negative) epsilon as the full
  /// hull (default; needs the full hull for those grasps). false: report the distance of one
  /// hull facet that separates the origin, which is <= tolerance and >= the full hull's epsilon:
  /// enough to reject them, about 3x cheaper overall. Force-closure grasps always get the exact
  /// epsilon.
  bool exact_nonclosure_epsilon = true;
};

/// "r_max", "one", "half_bbox" <-> TorqueScaleKind; throws InputError naming the bad value.
QualityParams::TorqueScaleKind ParseTorqueScaleKind(const std::string& name);
std::string ToString(QualityParams::TorqueScaleKind kind);

/// Torque scale r (m) of a part given by its vertices p_FV (any frame F, with p_FO the torque
/// origin in that frame) for the chosen kind; throws InputError for no vertices or a part of
/// zero size.
double TorqueScale(const std::vector<Eigen::Vector3d>& p_FV, const Eigen::Vector3d& p_FO,
                   QualityParams::TorqueScaleKind kind);

/// Throws InputError naming the field when mu < 0, edges < 3, torque_scale <= 0 or any value is
/// not finite.
void ValidateQualityParams(const QualityParams& params);

/// Edge wrenches of the linearised friction cone at contact c (normal points into the part),
/// torques about p_WT divided by r. Edge k of m: f_k = n + mu (cos(2 pi k/m) t1 + sin(2 pi k/m) t2),
/// normal component 1; t1 is the unit tangent nearest the coordinate axis least aligned with n.
/// mu = 0 gives the single wrench of the normal force. n is normalised first.
std::vector<Wrench> FrictionConeWrenches(const Contact& c, const Eigen::Vector3d& p_WT, double mu,
                                         int num_edges, double r);

/// All edge wrenches of all contacts, in contact order.
std::vector<Wrench> GraspWrenches(const std::vector<Contact>& contacts,
                                  const QualityParams& params);

/// Quality of one grasp. Physical outcomes (not force closure, degenerate) are values.
struct GraspQuality {
  /// min over hull facets of the origin's distance inside the facet hyperplane: > 0 is the radius
  /// of the largest wrench ball about the origin inside the hull; < 0 when the origin is outside;
  /// 0 for degenerate grasps (no 6D hull).
  double epsilon = 0.0;
  double volume = 0.0;         ///< 6D volume of the grasp wrench hull (0 if degenerate/not asked)
  bool force_closure = false;  ///< epsilon > kForceClosureTolerance
  std::string reason;          ///< why not force closure (empty when force closure)
};

/// Quality of a grasp, fast: rank checks first, then only the part of the hull near the origin
/// unless the volume or an exact negative epsilon is asked for. Epsilon matches
/// EvaluateGraspReference to ~1e-12 (see QualityParams::exact_nonclosure_epsilon). Degenerate
/// input (fewer than 7 wrenches, wrench rank < 6, all wrenches on one hyperplane, non-finite
/// contacts, a Qhull failure) gives force_closure = false, epsilon = volume = 0 and a reason.
/// Throws InputError only for invalid params (see ValidateQualityParams).
GraspQuality EvaluateGrasp(const std::vector<Contact>& contacts, const QualityParams& params);

/// The straightforward evaluation the fast one is checked against: the same degenerate-input
/// checks, then the full Qhull hull with "Qt" and a scan of every facet; always exact epsilon
/// and the volume (params.need_volume and exact_nonclosure_epsilon are ignored).
GraspQuality EvaluateGraspReference(const std::vector<Contact>& contacts,
                                    const QualityParams& params);

/// Gravity as a task wrench: the largest weight (N) the grasp can hold against gravity from every
/// direction, per newton of total normal force over all contacts (the hull's L1 force model), with
/// the part's centre of mass p_WC (torque (p_WC - torque_origin) x weight / torque_scale). It is
/// min over hull facets of -offset / |B^T n|, B = [I; [p_WC - origin]x / r] mapping a force
/// direction to its wrench. 0 when the grasp is not force closure or degenerate. Needs the full
/// hull. Since no finger then pushes harder than the total, a grasp whose fingers can each push
/// f_max holds any weight below f_max * MaxGravityLoad (a sufficient condition).
double MaxGravityLoad(const std::vector<Contact>& contacts, const QualityParams& params,
                      const Eigen::Vector3d& p_WC);

/// Whether the grasp holds a part of mass_kg in every orientation with at most max_total_force_N
/// of total normal force (g = 9.81 m/s^2 unless given).
bool ResistsGravity(const std::vector<Contact>& contacts, const QualityParams& params,
                    const Eigen::Vector3d& p_WC, double mass_kg, double max_total_force_N,
                    double g = 9.81);

}  // namespace graspsim::planner
