// Grasp quality: friction pyramids, the grasp wrench hull, epsilon and volume.

#include "planner/quality/quality.h"

#include <Eigen/Geometry>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

#include "sim/error.h"

namespace graspsim::planner {
namespace {

// Singular values below this fraction of the largest count as zero in the rank checks.
constexpr double kRankTolerance = 1e-9;

std::string Num(double x) {
  std::ostringstream out;
  out.precision(17);
  out << x;
  return out.str();
}

GraspQuality Degenerate(std::string reason) {
  GraspQuality q;
  q.reason = std::move(reason);
  return q;
}

// Numerical rank of the columns of m (relative tolerance kRankTolerance).
int Rank(const Eigen::Matrix<double, 6, Eigen::Dynamic>& m) {
  Eigen::JacobiSVD<Eigen::Matrix<double, 6, Eigen::Dynamic>> svd(m);
  const auto& s = svd.singularValues();
  if (s.size() == 0 || !(s[0] > 0.0)) return 0;
  int rank = 0;
  for (int i = 0; i < s.size(); ++i) {
    if (s[i] > kRankTolerance * s[0]) ++rank;
  }
  return rank;
}

// Checks shared by the fast and the reference evaluation: finite contacts, enough wrenches,
// full linear and affine rank. Returns the reason the grasp is degenerate, or "" and the
// wrenches in *wrenches.
std::string CheckAndBuildWrenches(const std::vector<Contact>& contacts,
                                  const QualityParams& params, std::vector<Wrench>* wrenches) {
  ValidateQualityParams(params);
  for (std::size_t i = 0; i < contacts.size(); ++i) {
    const Contact& c = contacts[i];
    if (!c.p_W.allFinite() || !c.n_W.allFinite()) {
      return "contact " + std::to_string(i) + " has a non-finite position or normal";
    }
    if (!(c.n_W.norm() > 1e-12)) return "contact " + std::to_string(i) + " has a zero normal";
  }
  *wrenches = GraspWrenches(contacts, params);
  const int n = static_cast<int>(wrenches->size());
  if (n < 7) {
    return "not force closure: " + std::to_string(n) +
           " wrenches, a 6D wrench hull needs at least 7";
  }
  Eigen::Matrix<double, 6, Eigen::Dynamic> w(6, n);
  for (int i = 0; i < n; ++i) w.col(i) = (*wrenches)[i];
  const int rank = Rank(w);
  if (rank < 6) {
    return "not force closure: the wrenches span only " + std::to_string(rank) +
           " of 6 dimensions (e.g. two antipodal contacts, or all contacts on one line)";
  }
  const Eigen::Matrix<double, 6, 1> mean = w.rowwise().mean();
  const int affine_rank = Rank(w.colwise() - mean);
  if (affine_rank < 6) {
    return "not force closure: the wrenches lie on one hyperplane of wrench space (e.g. all "
           "contacts on one planar face)";
  }
  return "";
}

GraspQuality FromHull(const WrenchHull& hull, bool need_volume) {
  GraspQuality q;
  if (!hull.ok) return Degenerate("not force closure: qhull failed: " + hull.error);
  q.epsilon = hull.epsilon;
  q.volume = need_volume ? hull.volume : 0.0;
  q.force_closure = q.epsilon > kForceClosureTolerance;
  if (!q.force_closure) {
    q.reason = q.epsilon > -kForceClosureTolerance
                   ? "not force closure: the origin is on the boundary of the grasp wrench hull"
                   : "not force closure: the origin is outside the grasp wrench hull";
  }
  return q;
}

}  // namespace

QualityParams::TorqueScaleKind ParseTorqueScaleKind(const std::string& name) {
  using Kind = QualityParams::TorqueScaleKind;
  if (name == "r_max") return Kind::kRmax;
  if (name == "one") return Kind::kOne;
  if (name == "half_bbox") return Kind::kHalfBbox;
  throw InputError("unknown torque scale '" + name + "' (expected r_max, one or half_bbox)");
}

std::string ToString(QualityParams::TorqueScaleKind kind) {
  switch (kind) {
    case QualityParams::TorqueScaleKind::kRmax:
      return "r_max";
    case QualityParams::TorqueScaleKind::kOne:
      return "one";
    case QualityParams::TorqueScaleKind::kHalfBbox:
      return "half_bbox";
  }
  return "r_max";
}

double TorqueScale(const std::vector<Eigen::Vector3d>& p_FV, const Eigen::Vector3d& p_FO,
                   QualityParams::TorqueScaleKind kind) {
  if (kind == QualityParams::TorqueScaleKind::kOne) return 1.0;
  if (p_FV.empty()) {
    throw InputError("torque scale of an empty part mesh (was 0 vertices, expected at least 1)");
  }
  double r = 0.0;
  if (kind == QualityParams::TorqueScaleKind::kRmax) {
    for (const Eigen::Vector3d& v : p_FV) r = std::max(r, (v - p_FO).norm());
  } else {
    Eigen::Vector3d lo = p_FV.front(), hi = p_FV.front();
    for (const Eigen::Vector3d& v : p_FV) {
      lo = lo.cwiseMin(v);
      hi = hi.cwiseMax(v);
    }
    r = 0.5 * (hi - lo).maxCoeff();
  }
  if (!(r > 0.0) || !std::isfinite(r)) {
    throw InputError("torque scale " + ToString(kind) + " of the part is " + Num(r) +
                     " (expected a finite value > 0: is the part of zero size?)");
  }
  return r;
}

void ValidateQualityParams(const QualityParams& params) {
  if (!(params.mu >= 0.0) || !std::isfinite(params.mu)) {
    throw InputError("quality mu must be a finite number >= 0 (was " + Num(params.mu) + ")");
  }
  if (params.edges < 3) {
    throw InputError("quality edges must be >= 3 (was " + std::to_string(params.edges) + ")");
  }
  if (!params.torque_origin.allFinite()) {
    throw InputError("quality torque_origin must be finite");
  }
  if (!(params.torque_scale > 0.0) || !std::isfinite(params.torque_scale)) {
    throw InputError("quality torque_scale must be a finite number > 0 (was " +
                     Num(params.torque_scale) + ")");
  }
}

std::vector<Wrench> FrictionConeWrenches(const Contact& c, const Eigen::Vector3d& p_WT, double mu,
                                         int num_edges, double r) {
  const Eigen::Vector3d n = c.n_W.normalized();
  // tangent basis: t1 = the coordinate axis least aligned with n, made orthogonal to n
  int axis = 0;
  for (int k = 1; k < 3; ++k) {
    if (std::abs(n[k]) < std::abs(n[axis])) axis = k;
  }
  const Eigen::Vector3d t1 = (Eigen::Vector3d::Unit(axis) - n[axis] * n).normalized();
  const Eigen::Vector3d t2 = n.cross(t1);
  const Eigen::Vector3d d = c.p_W - p_WT;
  const int m = mu == 0.0 ? 1 : num_edges;
  std::vector<Wrench> wrenches(m);
  for (int k = 0; k < m; ++k) {
    const double angle = 2.0 * std::numbers::pi * k / m;
    const Eigen::Vector3d f = n + mu * (std::cos(angle) * t1 + std::sin(angle) * t2);
    wrenches[k].head<3>() = f;
    wrenches[k].tail<3>() = d.cross(f) / r;
  }
  return wrenches;
}

std::vector<Wrench> GraspWrenches(const std::vector<Contact>& contacts,
                                  const QualityParams& params) {
  std::vector<Wrench> all;
  all.reserve(contacts.size() * static_cast<std::size_t>(std::max(params.edges, 1)));
  for (const Contact& c : contacts) {
    std::vector<Wrench> w = FrictionConeWrenches(c, params.torque_origin, params.mu,
                                                 params.edges, params.torque_scale);
    all.insert(all.end(), w.begin(), w.end());
  }
  return all;
}

GraspQuality EvaluateGrasp(const std::vector<Contact>& contacts, const QualityParams& params) {
  std::vector<Wrench> wrenches;
  if (std::string reason = CheckAndBuildWrenches(contacts, params, &wrenches); !reason.empty()) {
    return Degenerate(std::move(reason));
  }
  WrenchHull hull;
  if (params.need_volume) {
    // the volume needs every facet: one full hull, no merging unless Qhull needs it
    hull = FullWrenchHull(wrenches, "Q0", true);
    if (!hull.ok) hull = FullWrenchHull(wrenches, "Qt", true);
    return FromHull(hull, true);
  }
  const Completion completion =
      params.exact_nonclosure_epsilon ? Completion::kIfNotPositive : Completion::kNever;
  // no merging first (cheaper); Qhull's default merging if that meets a precision problem;
  // the reference's full hull as the last resort
  hull = ClosestFacetWrenchHull(wrenches, false, completion, kForceClosureTolerance, false);
  if (!hull.ok) {
    hull = ClosestFacetWrenchHull(wrenches, true, completion, kForceClosureTolerance, false);
  }
  if (!hull.ok) hull = FullWrenchHull(wrenches, "Qt", false);
  return FromHull(hull, false);
}

GraspQuality EvaluateGraspReference(const std::vector<Contact>& contacts,
                                    const QualityParams& params) {
  std::vector<Wrench> wrenches;
  if (std::string reason = CheckAndBuildWrenches(contacts, params, &wrenches); !reason.empty()) {
    return Degenerate(std::move(reason));
  }
  return FromHull(FullWrenchHull(wrenches, "Qt", true), true);
}

double MaxGravityLoad(const std::vector<Contact>& contacts, const QualityParams& params,
                      const Eigen::Vector3d& p_WC) {
  std::vector<Wrench> wrenches;
  if (!CheckAndBuildWrenches(contacts, params, &wrenches).empty()) return 0.0;
  if (!p_WC.allFinite()) throw InputError("gravity load: centre of mass must be finite");
  QualityParams exact = params;
  exact.need_volume = false;
  exact.exact_nonclosure_epsilon = false;
  if (!EvaluateGrasp(contacts, exact).force_closure) return 0.0;
  // B maps a unit weight direction e to the wrench (e, (c - origin) x e / r)
  Eigen::Matrix<double, 6, Eigen::Dynamic> basis(6, 3);
  const Eigen::Vector3d d = (p_WC - params.torque_origin) / params.torque_scale;
  for (int k = 0; k < 3; ++k) {
    const Eigen::Vector3d e = Eigen::Vector3d::Unit(k);
    basis.col(k) << e, d.cross(e);
  }
  std::string error;
  const double load = SubspaceInradius(wrenches, basis, &error);
  return error.empty() ? std::max(load, 0.0) : 0.0;
}

bool ResistsGravity(const std::vector<Contact>& contacts, const QualityParams& params,
                    const Eigen::Vector3d& p_WC, double mass_kg, double max_total_force_N,
                    double g) {
  if (!(mass_kg >= 0.0) || !(max_total_force_N >= 0.0) || !(g >= 0.0)) {
    throw InputError("gravity check: mass, force and g must be >= 0 (were " + Num(mass_kg) + ", " +
                     Num(max_total_force_N) + ", " + Num(g) + ")");
  }
  return mass_kg * g <= max_total_force_N * MaxGravityLoad(contacts, params, p_WC);
}

}  // namespace graspsim::planner
