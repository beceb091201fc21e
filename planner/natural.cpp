#include "planner/natural.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "hand/kinematics.h"

namespace graspsim::planner {
namespace {

using Eigen::Vector3d;

// palm component: 1 within kPalmTouch of the part, 0 from kPalmFar on
constexpr double kPalmTouch = 2e-3;
constexpr double kPalmFar = 15e-3;
// wrap component: 1 with the flexion axis along the part's axis, 0 from 45 degrees off it
const double kWrapZero = std::cos(M_PI / 4);
// a component never counts below this in the geometric mean (so one zero does not hide the rest)
constexpr double kFloor = 0.01;

bool IsThumb(const hand::HandModel& hand, int link) {
  return link >= 0 && hand.links()[link].finger == "thumb";
}

// unit mean of the normals, or zero when they cancel or there are none
Vector3d MeanDirection(const std::vector<Vector3d>& normals) {
  Vector3d sum = Vector3d::Zero();
  for (const Vector3d& n : normals) sum += n.normalized();
  return sum.norm() > 1e-9 ? Vector3d(sum.normalized()) : Vector3d::Zero();
}

}  // namespace

bool IsPowerGrip(const std::string& grip_name) {
  return grip_name == "Cylindrical Power Grip" || grip_name == "Diagonal Power Grip" ||
         grip_name == "Spherical Grip" || grip_name == "Closed Hand";
}

bool IsPalmLink(const hand::HandModel& hand, int link) {
  if (link == 0) return true;
  return link > 0 && link < hand.num_links() &&
         hand.links()[link].name.find("metacarpal") != std::string::npos;
}

PartSurface::PartSurface(const sim::TriangleMesh& mesh_P) {
  for (const auto& t : mesh_P.triangles) {
    const Vector3d& a = mesh_P.vertices[t[0]];
    const Vector3d& b = mesh_P.vertices[t[1]];
    const Vector3d& c = mesh_P.vertices[t[2]];
    const Vector3d cross = (b - a).cross(c - a);
    const double twice_area = cross.norm();
    if (!(twice_area > 0)) continue;
    centroid_P_.push_back((a + b + c) / 3);
    normal_P_.push_back(cross / twice_area);
    area_.push_back(0.5 * twice_area);
  }
}

std::pair<Vector3d, double> PartSurface::LocalAxis(const Vector3d& p_P, double radius) const {
  Eigen::Matrix3d m = Eigen::Matrix3d::Zero();
  for (std::size_t i = 0; i < area_.size(); ++i)
    if ((centroid_P_[i] - p_P).norm() <= radius) m += area_[i] * normal_P_[i] * normal_P_[i].transpose();
  if (!(m.trace() > 0)) return {Vector3d::UnitZ(), 0.0};
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(m);  // ascending eigenvalues
  const Eigen::Vector3d lambda = eig.eigenvalues();
  const double elongation = lambda(1) > 0 ? std::clamp(1 - lambda(0) / lambda(1), 0.0, 1.0) : 0.0;
  return {eig.eigenvectors().col(0).normalized(), elongation};
}

Eigen::Vector3d FlexionAxis(const hand::HandModel& hand,
                            const std::vector<Eigen::Isometry3d>& X_WL) {
  Vector3d sum = Vector3d::Zero();
  for (const char* finger : {"index", "middle", "ring", "little"}) {
    const int l = hand.FindLink(std::string(finger) + "_proximal");
    if (l < 0) continue;
    Vector3d x = X_WL[l].linear().col(0);
    // flexion axes of a hand all point the same way; keep the sum from cancelling regardless
    if (sum.dot(x) < 0) x = -x;
    sum += x;
  }
  if (sum.norm() < 1e-9) return X_WL[0].linear().col(0);
  return sum.normalized();
}

Naturalness ScoreNaturalness(const NaturalInput& in) {
  if (!in.hand || !in.grip || !in.contacts || !in.part)
    throw std::invalid_argument("ScoreNaturalness: hand, grip, contacts and part must be set");
  const hand::HandModel& hand = *in.hand;
  if (in.q.size() != hand.num_dofs())
    throw std::invalid_argument("ScoreNaturalness: q has " + std::to_string(in.q.size()) +
                                " values, the hand " + std::to_string(hand.num_dofs()) + " DOFs");
  const bool power = IsPowerGrip(in.grip->name);
  Naturalness out;

  // palm seated on the part
  if (power)
    out.palm = std::clamp((kPalmFar - in.palm_gap) / (kPalmFar - kPalmTouch), 0.0, 1.0);

  // contacts by role
  std::vector<Vector3d> finger_n, opposing_n;
  Vector3d centre = Vector3d::Zero();
  for (const Contact& c : *in.contacts) {
    const int l = hand.FindLink(c.link);
    centre += c.p_W;
    if (IsThumb(hand, l) || (power && IsPalmLink(hand, l))) opposing_n.push_back(c.n_W);
    else if (!IsPalmLink(hand, l)) finger_n.push_back(c.n_W);
  }
  const Vector3d n_f = MeanDirection(finger_n), n_o = MeanDirection(opposing_n);
  if (n_f.norm() > 0 && n_o.norm() > 0) out.opposition = std::clamp((1 - n_o.dot(n_f)) / 2, 0.0, 1.0);

  // wrap: fingers curl round the part's local axis, i.e. flex about an axis along it
  const std::vector<Eigen::Isometry3d> X_WL = hand::LinkPoses(hand, in.X_WH, in.q);
  if (power) {
    if (in.contacts->empty()) {
      out.wrap = 0.0;
    } else {
      centre /= static_cast<double>(in.contacts->size());
      const double radius = 0.25 * hand.size().length_m;
      const auto [axis_P, elongation] = in.part->LocalAxis(in.X_WP.inverse() * centre, radius);
      const Vector3d axis_W = in.X_WP.linear() * axis_P;
      const double along = std::abs(axis_W.dot(FlexionAxis(hand, X_WL)));
      const double across = std::clamp((along - kWrapZero) / (1 - kWrapZero), 0.0, 1.0);
      out.wrap = 1 - elongation * (1 - across);
    }
  }

  // comfort and closure over the DOFs that are not coupled to another
  const auto& dofs = hand.dofs();
  double comfort_sum = 0, closure_sum = 0;
  int comfort_n = 0, closure_n = 0;
  for (int j = 0; j < hand.num_dofs(); ++j) {
    if (dofs[j].coupled_to >= 0) continue;
    const double half = 0.5 * (dofs[j].upper - dofs[j].lower);
    if (half > 0) {
      const double u = (in.q[j] - 0.5 * (dofs[j].upper + dofs[j].lower)) / half;
      comfort_sum += std::min(u * u, 1.0);
      ++comfort_n;
    }
    const double span = std::abs(in.grip->q_closed[j] - in.grip->q_open[j]);
    if (span > 1e-9) {
      closure_sum += std::min(std::abs(in.q[j] - in.grip->q_closed[j]) / span, 1.0);
      ++closure_n;
    }
  }
  out.comfort = comfort_n ? 1 - comfort_sum / comfort_n : 1.0;
  out.closure = closure_n ? 1 - closure_sum / closure_n : 1.0;

  // weighted geometric mean of what applies
  double log_sum = 0, weights = 0;
  const auto add = [&](std::optional<double> c, double w) {
    if (!c) return;
    log_sum += w * std::log(std::max(*c, kFloor));
    weights += w;
  };
  add(out.palm, 0.25);
  add(out.wrap, 0.3);
  add(out.opposition, 0.15);
  add(out.comfort, 0.1);
  add(out.closure, 0.2);
  out.score = std::exp(log_sum / weights);
  return out;
}

}  // namespace graspsim::planner
