#include "hand/kinematics.h"

#include <algorithm>
#include <cmath>

#include "sim/error.h"

namespace graspsim::hand {
namespace {

void CheckSize(const HandModel& model, const Eigen::VectorXd& q, const char* what) {
  if (q.size() != model.num_dofs())
    throw InputError(std::string(what) + ": joint vector has " + std::to_string(q.size()) +
                     " values (expected " + std::to_string(model.num_dofs()) + " for hand '" +
                     model.name() + "')");
}

}  // namespace

std::vector<Eigen::Isometry3d> LinkPoses(const HandModel& model, const Eigen::Isometry3d& X_WP,
                                         const Eigen::VectorXd& q) {
  CheckSize(model, q, "LinkPoses");
  std::vector<Eigen::Isometry3d> X_WL(model.num_links(), X_WP);
  // parents come first, so one forward pass suffices
  for (int i = 1; i < model.num_links(); ++i) {
    const int j = model.links()[i].parent_dof;
    const Dof& d = model.dofs()[j];
    X_WL[i] = X_WL[d.parent_link] * d.X_LJ * Eigen::AngleAxisd(q[j], d.axis_J);
  }
  return X_WL;
}

Eigen::Isometry3d GcpPose(const Grip& grip, const Eigen::Isometry3d& X_WP) {
  return X_WP * grip.X_HG;
}

std::vector<PlacedShape> ShapePoses(const HandModel& model,
                                    const std::vector<Eigen::Isometry3d>& X_WL) {
  std::vector<PlacedShape> out;
  for (int i = 0; i < model.num_links(); ++i) {
    const auto& shapes = model.links()[i].shapes;
    for (int s = 0; s < static_cast<int>(shapes.size()); ++s)
      out.push_back({i, s, X_WL.at(i) * shapes[s].X_LS});
  }
  return out;
}

Eigen::VectorXd ClampToLimits(const HandModel& model, const Eigen::VectorXd& q) {
  CheckSize(model, q, "ClampToLimits");
  Eigen::VectorXd out = q;
  for (int j = 0; j < model.num_dofs(); ++j)
    out[j] = std::clamp(q[j], model.dofs()[j].lower, model.dofs()[j].upper);
  return out;
}

Eigen::VectorXd ApplyCouplings(const HandModel& model, const Eigen::VectorXd& q) {
  CheckSize(model, q, "ApplyCouplings");
  Eigen::VectorXd out = q;
  for (int j = 0; j < model.num_dofs(); ++j) {
    const Dof& d = model.dofs()[j];
    if (d.coupled_to < 0) continue;
    out[j] = std::clamp(d.coupling_ratio * q[d.coupled_to] + d.coupling_offset, d.lower, d.upper);
  }
  return out;
}

bool WithinLimits(const HandModel& model, const Eigen::VectorXd& q, double tol) {
  if (q.size() != model.num_dofs()) return false;
  for (int j = 0; j < model.num_dofs(); ++j)
    if (!(q[j] >= model.dofs()[j].lower - tol && q[j] <= model.dofs()[j].upper + tol)) return false;
  return true;
}

double CouplingError(const HandModel& model, const Eigen::VectorXd& q) {
  CheckSize(model, q, "CouplingError");
  return (ApplyCouplings(model, q) - q).cwiseAbs().maxCoeff();
}

std::vector<int> FingerDofs(const HandModel& model, const std::string& finger) {
  std::vector<int> out;
  for (int j = 0; j < model.num_dofs(); ++j)
    if (model.dofs()[j].finger == finger) out.push_back(j);
  return out;
}

Eigen::VectorXd GripConfiguration(const HandModel& model, const Grip& grip,
                                  const std::map<std::string, double>& t_per_finger) {
  const auto& fingers = model.fingers();
  for (const auto& [finger, t] : t_per_finger) {
    if (std::find(fingers.begin(), fingers.end(), finger) == fingers.end())
      throw InputError("GripConfiguration: unknown finger '" + finger + "' for hand '" +
                       model.name() + "'");
    if (!(t >= 0.0 && t <= 1.0))
      throw InputError("GripConfiguration: closing parameter of " + finger + " outside [0, 1] (was " +
                       std::to_string(t) + ")");
  }
  CheckSize(model, grip.q_open, "GripConfiguration");
  CheckSize(model, grip.q_closed, "GripConfiguration");
  Eigen::VectorXd q = grip.q_open;
  for (int j = 0; j < model.num_dofs(); ++j) {
    auto it = t_per_finger.find(model.dofs()[j].finger);
    if (it != t_per_finger.end()) q[j] += it->second * (grip.q_closed[j] - grip.q_open[j]);
  }
  return ApplyCouplings(model, q);
}

Eigen::VectorXd GripConfiguration(const HandModel& model, const Grip& grip, double t) {
  std::map<std::string, double> all;
  for (const auto& f : model.fingers()) all[f] = t;
  return GripConfiguration(model, grip, all);
}

}  // namespace graspsim::hand
