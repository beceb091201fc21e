#include "hand/hand_model.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "sim/error.h"
#include "sim/mesh_geometry.h"

namespace graspsim::hand {
namespace {

constexpr double kPi = 3.14159265358979323846;

std::string Deg(double rad) {
  std::ostringstream s;
  s << rad * 180.0 / kPi << " deg";
  return s.str();
}

// x -> -x reflection
const Eigen::Matrix3d& Mirror() {
  static const Eigen::Matrix3d m = Eigen::Vector3d(-1, 1, 1).asDiagonal();
  return m;
}

Eigen::Isometry3d Reflect(const Eigen::Isometry3d& X) {
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  out.linear() = Mirror() * X.linear() * Mirror();
  out.translation() = Mirror() * X.translation();
  return out;
}

LinkShape ScaleShape(const LinkShape& s, const Eigen::Vector3d& f) {
  const Eigen::DiagonalMatrix<double, 3> S(f);
  const double radius_factor = f.x();
  LinkShape out;
  out.X_LS = Eigen::Isometry3d::Identity();
  out.X_LS.translation() = S * s.X_LS.translation();
  if (const auto* c = std::get_if<sim::Capsule>(&s.shape)) {
    const Eigen::Vector3d axis = s.X_LS.linear().col(2);
    const Eigen::Vector3d scaled = S * axis;
    const double n = scaled.norm();
    out.X_LS.linear() = sim::RotationBetween(axis, scaled / n) * s.X_LS.linear();
    out.shape = sim::Capsule(c->radius() * radius_factor, c->half_length() * n);
  } else {
    const auto& r = std::get<sim::Rss>(s.shape);
    const Eigen::Vector3d u = S * s.X_LS.linear().col(0);
    Eigen::Vector3d v = S * s.X_LS.linear().col(1);
    const double nu = u.norm(), nv = v.norm();
    const Eigen::Vector3d ux = u / nu;
    v = (v - v.dot(ux) * ux).normalized();
    out.X_LS.linear().col(0) = ux;
    out.X_LS.linear().col(1) = v;
    out.X_LS.linear().col(2) = ux.cross(v);
    out.shape = sim::Rss(r.radius() * radius_factor, r.half_x() * nu, r.half_y() * nv);
  }
  return out;
}

std::filesystem::path ExecutableDir() {
  std::error_code ec;
  auto p = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? std::filesystem::path() : p.parent_path();
}

}  // namespace

Eigen::Vector3d ApproachDirection(const Eigen::Isometry3d& X_HG) {
  return (X_HG.linear().col(1) + X_HG.linear().col(2)) / std::sqrt(2.0);
}

HandModel::HandModel(std::string name, Side side, HandSize reference_size, std::vector<Link> links,
                     std::vector<Dof> dofs, std::vector<Grip> grips,
                     std::vector<std::pair<int, int>> allowed_contacts)
    : name_(std::move(name)),
      side_(side),
      size_(reference_size),
      links_(std::move(links)),
      dofs_(std::move(dofs)),
      grips_(std::move(grips)),
      allowed_(std::move(allowed_contacts)) {
  const std::string where = "hand '" + name_ + "': ";
  if (links_.empty()) throw InputError(where + "no links (expected a root link, the palm)");
  if (!(size_.length_m > 0 && size_.breadth_m > 0))
    throw InputError(where + "hand size must be positive");
  std::set<std::string> link_names, dof_names, grip_names;
  const int nl = num_links(), nd = num_dofs();
  for (int i = 0; i < nl; ++i) {
    const Link& l = links_[i];
    if (!link_names.insert(l.name).second)
      throw InputError(where + "duplicate link name '" + l.name + "'");
    if (i == 0) {
      if (l.parent_dof != -1) throw InputError(where + "the first link must be the root");
      continue;
    }
    if (l.parent_dof < 0 || l.parent_dof >= nd)
      throw InputError(where + "link '" + l.name + "' has no parent DOF");
    const Dof& d = dofs_[l.parent_dof];
    if (d.child_link != i)
      throw InputError(where + "link '" + l.name + "' and DOF '" + d.name + "' disagree");
    if (d.parent_link < 0 || d.parent_link >= i)
      throw InputError(where + "link '" + l.name + "' is listed before its parent");
    links_[i].parent_link = d.parent_link;
  }
  for (int j = 0; j < nd; ++j) {
    const Dof& d = dofs_[j];
    if (!dof_names.insert(d.name).second)
      throw InputError(where + "duplicate DOF name '" + d.name + "'");
    if (d.child_link <= 0 || d.child_link >= nl || links_[d.child_link].parent_dof != j)
      throw InputError(where + "DOF '" + d.name + "' moves no link");
    if (!(std::isfinite(d.lower) && std::isfinite(d.upper) && d.lower <= d.upper))
      throw InputError(where + "DOF '" + d.name + "' limits reversed (were " + Deg(d.lower) +
                       " .. " + Deg(d.upper) + ", expected lower <= upper)");
    if (std::abs(d.axis_J.norm() - 1.0) > 1e-9)
      throw InputError(where + "DOF '" + d.name + "' axis is not a unit vector");
    if (d.coupled_to >= 0) {
      if (d.coupled_to >= nd || d.coupled_to == j || dofs_[d.coupled_to].coupled_to >= 0)
        throw InputError(where + "DOF '" + d.name +
                         "' is coupled to a DOF that is itself coupled (expected an independent DOF)");
    }
    if (std::find(fingers_.begin(), fingers_.end(), d.finger) == fingers_.end())
      fingers_.push_back(d.finger);
  }
  for (const Grip& g : grips_) {
    if (!grip_names.insert(g.name).second)
      throw InputError(where + "duplicate grip '" + g.name + "'");
    for (const auto* v : {&g.q_open, &g.q_closed}) {
      const char* which = v == &g.q_open ? "open" : "closed";
      if (v->size() != nd)
        throw InputError(where + "grip '" + g.name + "' " + which + " configuration has " +
                         std::to_string(v->size()) + " values (expected " + std::to_string(nd) +
                         ")");
      for (int j = 0; j < nd; ++j) {
        const Dof& d = dofs_[j];
        if ((*v)[j] < d.lower - 1e-9 || (*v)[j] > d.upper + 1e-9)
          throw InputError(where + "grip '" + g.name + "' " + which + " " + d.name +
                           " outside limits (was " + Deg((*v)[j]) + ", expected " +
                           Deg(d.lower) + " .. " + Deg(d.upper) + ")");
      }
    }
    for (const std::string& f : g.finger_order)
      if (std::find(fingers_.begin(), fingers_.end(), f) == fingers_.end())
        throw InputError(where + "grip '" + g.name + "' finger order names unknown finger '" + f +
                         "'");
  }
  for (auto& [a, b] : allowed_) {
    if (a < 0 || b < 0 || a >= nl || b >= nl || a == b)
      throw InputError(where + "allowed contact pair names an unknown link");
    if (a > b) std::swap(a, b);
  }
  std::sort(allowed_.begin(), allowed_.end());
}

int HandModel::num_bones() const {
  int n = 0;
  for (int i = 1; i < num_links(); ++i) n += links_[i].bone ? 1 : 0;
  return n;
}

int HandModel::num_joints() const {
  std::set<std::string> joints;
  for (const Dof& d : dofs_) joints.insert(d.joint);
  return static_cast<int>(joints.size());
}

int HandModel::FindLink(const std::string& name) const {
  for (int i = 0; i < num_links(); ++i)
    if (links_[i].name == name) return i;
  return -1;
}

int HandModel::FindDof(const std::string& name) const {
  for (int i = 0; i < num_dofs(); ++i)
    if (dofs_[i].name == name) return i;
  return -1;
}

const Grip& HandModel::GetGrip(const std::string& name) const {
  for (const Grip& g : grips_)
    if (g.name == name) return g;
  std::string known;
  for (const Grip& g : grips_) known += (known.empty() ? "" : ", ") + g.name;
  throw InputError("hand '" + name_ + "' has no grip '" + name + "' (expected one of: " + known +
                   ")");
}

int HandModel::ParentBone(int link) const {
  int p = links_.at(link).parent_link;
  while (p > 0 && !links_[p].bone && links_[p].shapes.empty()) p = links_[p].parent_link;
  return p;
}

bool HandModel::AllowedToTouch(int a, int b) const {
  if (a == b) return true;
  if (ParentBone(a) == b || ParentBone(b) == a) return true;
  return std::binary_search(allowed_.begin(), allowed_.end(),
                            std::pair<int, int>(std::min(a, b), std::max(a, b)));
}

HandModel ScaleHand(const HandModel& model, double length_factor, double breadth_factor) {
  if (!(length_factor > 0 && breadth_factor > 0 && std::isfinite(length_factor) &&
        std::isfinite(breadth_factor)))
    throw InputError("hand scale factors must be positive (were " + std::to_string(length_factor) +
                     " and " + std::to_string(breadth_factor) + ")");
  const Eigen::Vector3d f(breadth_factor, length_factor, breadth_factor);
  std::vector<Link> links = model.links();
  std::vector<Dof> dofs = model.dofs();
  std::vector<Grip> grips = model.grips();
  for (Link& l : links)
    for (LinkShape& s : l.shapes) s = ScaleShape(s, f);
  for (Dof& d : dofs) d.X_LJ.translation() = f.asDiagonal() * d.X_LJ.translation();
  for (Grip& g : grips) g.X_HG.translation() = f.asDiagonal() * g.X_HG.translation();
  HandSize size{model.size().length_m * length_factor, model.size().breadth_m * breadth_factor};
  return HandModel(model.name(), model.side(), size, std::move(links), std::move(dofs),
                   std::move(grips), model.allowed_contacts());
}

HandModel MirrorHand(const HandModel& model) {
  std::vector<Link> links = model.links();
  std::vector<Dof> dofs = model.dofs();
  std::vector<Grip> grips = model.grips();
  for (Link& l : links)
    for (LinkShape& s : l.shapes) s.X_LS = Reflect(s.X_LS);
  for (Dof& d : dofs) {
    d.X_LJ = Reflect(d.X_LJ);
    d.axis_J = -(Mirror() * d.axis_J);
  }
  for (Grip& g : grips) g.X_HG = Reflect(g.X_HG);
  const Side side = model.side() == Side::kRight ? Side::kLeft : Side::kRight;
  return HandModel(model.name(), side, model.size(), std::move(links), std::move(dofs),
                   std::move(grips), model.allowed_contacts());
}

HandModel LoadHand(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, 0, "cannot open hand file");
  std::stringstream text;
  text << in.rdbuf();
  return ParseHand(text.str(), path);
}

std::vector<std::string> BuiltInHandNames() { return {"human"}; }

std::string BuiltInHandPath(const std::string& name) {
  const auto names = BuiltInHandNames();
  if (std::find(names.begin(), names.end(), name) == names.end())
    throw InputError("unknown built-in hand '" + name + "' (expected one of: human)");
  const std::string file = name + "_hand.yaml";
  std::vector<std::filesystem::path> candidates;
  const auto exe = ExecutableDir();
  if (!exe.empty()) candidates.push_back(exe / ".." / "share" / "graspsim" / "hands" / file);
#ifdef GRASPSIM_DATA_DIR
  candidates.insert(candidates.begin(), std::filesystem::path(GRASPSIM_DATA_DIR) / file);
#endif
  for (const auto& c : candidates)
    if (std::filesystem::is_regular_file(c)) return c.string();
  std::string tried;
  for (const auto& c : candidates) tried.append(" ").append(c.string());
  throw InputError("built-in hand file " + file + " not found (looked in:" + tried + ")");
}

HandModel BuiltInHand(const std::string& name, Side side, const HandSize& size) {
  if (!(size.length_m > 0 && size.breadth_m > 0))
    throw InputError("hand size must be positive (was length " + std::to_string(size.length_m) +
                     " m, breadth " + std::to_string(size.breadth_m) + " m)");
  HandModel model = LoadHand(BuiltInHandPath(name));
  HandModel scaled = ScaleHand(model, size.length_m / model.size().length_m,
                               size.breadth_m / model.size().breadth_m);
  return side == scaled.side() ? scaled : MirrorHand(scaled);
}

}  // namespace graspsim::hand
