// Hand files (YAML) -> HandModel. Every error names file:line and what was expected.

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <sstream>

#include "hand/hand_model.h"
#include "sim/error.h"
#include "sim/mesh_geometry.h"

namespace graspsim::hand {
namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

class Reader {
 public:
  explicit Reader(std::string file) : file_(std::move(file)) {}

  [[noreturn]] void Fail(const YAML::Node& n, const std::string& msg) const {
    throw InputError(file_, n.Mark().line + 1, msg);
  }

  void Keys(const YAML::Node& n, const std::string& what, const std::set<std::string>& allowed,
            const std::set<std::string>& required = {}) const {
    if (!n.IsMap()) Fail(n, what + " must be a map");
    for (const auto& kv : n) {
      const std::string k = kv.first.as<std::string>();
      if (!allowed.count(k)) {
        std::string list;
        for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
        Fail(kv.first, "unknown key '" + k + "' in " + what + " (expected one of: " + list + ")");
      }
    }
    for (const auto& r : required)
      if (!n[r]) Fail(n, what + " is missing '" + r + "'");
  }

  std::string String(const YAML::Node& n, const std::string& what) const {
    if (!n.IsScalar()) Fail(n, what + " must be a string");
    return n.as<std::string>();
  }

  double Number(const YAML::Node& n, const std::string& what) const {
    if (!n.IsScalar()) Fail(n, what + " must be a number");
    double v = 0;
    try {
      v = n.as<double>();
    } catch (const YAML::Exception&) {
      Fail(n, "bad number for " + what + " (was '" + n.Scalar() + "', expected a number)");
    }
    if (!std::isfinite(v)) Fail(n, "bad number for " + what + " (was '" + n.Scalar() +
                                       "', expected a finite number)");
    return v;
  }

  double Positive(const YAML::Node& n, const std::string& what) const {
    const double v = Number(n, what);
    if (!(v > 0)) Fail(n, what + " must be positive (was " + n.Scalar() + ")");
    return v;
  }

  std::vector<double> Numbers(const YAML::Node& n, const std::string& what, int count = -1) const {
    if (!n.IsSequence()) Fail(n, what + " must be a list of numbers");
    if (count >= 0 && static_cast<int>(n.size()) != count)
      Fail(n, what + " has " + std::to_string(n.size()) + " values (expected " +
                  std::to_string(count) + ")");
    std::vector<double> out;
    for (const auto& e : n) out.push_back(Number(e, what));
    return out;
  }

  Eigen::Vector3d Vec3(const YAML::Node& n, const std::string& what, double scale = 1) const {
    const auto v = Numbers(n, what, 3);
    return Eigen::Vector3d(v[0], v[1], v[2]) * scale;
  }

  Eigen::Vector3d Unit(const YAML::Node& n, const std::string& what) const {
    const Eigen::Vector3d v = Vec3(n, what);
    if (v.norm() < 1e-12) Fail(n, what + " must be a non-zero vector");
    return v.normalized();
  }

  // rpy_deg: R = Rz(yaw) Ry(pitch) Rx(roll), as URDF
  Eigen::Matrix3d Rpy(const YAML::Node& n, const std::string& what) const {
    const Eigen::Vector3d a = Vec3(n, what, kDeg);
    return (Eigen::AngleAxisd(a.z(), Eigen::Vector3d::UnitZ()) *
            Eigen::AngleAxisd(a.y(), Eigen::Vector3d::UnitY()) *
            Eigen::AngleAxisd(a.x(), Eigen::Vector3d::UnitX()))
        .toRotationMatrix();
  }

  const std::string& file() const { return file_; }

 private:
  std::string file_;
};

struct PendingCoupling {
  int dof;
  std::string master;
  YAML::Node node;
};

}  // namespace

namespace {

HandModel ParseHandChecked(const std::string& yaml_text, const std::string& source_name) {
  const Reader r(source_name);
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::ParserException& e) {
    throw InputError(source_name, e.mark.line + 1, "YAML syntax error: " + e.msg);
  }
  if (!root.IsMap()) throw InputError(source_name, 1, "a hand file must be a YAML map");
  r.Keys(root, "the hand file",
         {"name", "side", "units", "reference_size", "links", "allowed_contacts", "grips",
          "description"},
         {"name", "links"});

  const std::string name = r.String(root["name"], "name");
  Side side = Side::kRight;
  if (root["side"]) {
    const std::string s = r.String(root["side"], "side");
    if (s == "left") side = Side::kLeft;
    else if (s != "right") r.Fail(root["side"], "bad side (was '" + s + "', expected left or right)");
  }
  double unit = 1.0;
  if (root["units"]) {
    const std::string u = r.String(root["units"], "units");
    if (u == "mm") unit = 1e-3;
    else if (u != "m") r.Fail(root["units"], "bad units (was '" + u + "', expected m or mm)");
  }
  HandSize size;
  if (const YAML::Node rs = root["reference_size"]) {
    r.Keys(rs, "reference_size", {"length", "breadth"}, {"length", "breadth"});
    size.length_m = r.Positive(rs["length"], "reference_size length") * unit;
    size.breadth_m = r.Positive(rs["breadth"], "reference_size breadth") * unit;
  }

  // links and joints
  std::vector<Link> links;
  std::vector<Dof> dofs;
  std::map<std::string, int> link_index, dof_index;
  std::vector<PendingCoupling> couplings;
  const YAML::Node ln = root["links"];
  if (!ln.IsSequence() || ln.size() == 0) r.Fail(ln, "links must be a non-empty list");
  auto add_link = [&](Link l, const YAML::Node& where) {
    if (link_index.count(l.name)) r.Fail(where, "duplicate link name '" + l.name + "'");
    link_index[l.name] = static_cast<int>(links.size());
    links.push_back(std::move(l));
    return static_cast<int>(links.size()) - 1;
  };
  for (const YAML::Node& n : ln) {
    const bool is_root = links.empty();
    r.Keys(n, "a link", {"name", "finger", "parent", "joint", "shapes"}, {"name"});
    Link link;
    link.name = r.String(n["name"], "link name");
    link.finger = n["finger"] ? r.String(n["finger"], "finger") : "palm";
    if (is_root && (n["parent"] || n["joint"]))
      r.Fail(n, "the first link is the root (expected no parent and no joint)");
    if (!is_root && !(n["parent"] && n["joint"]))
      r.Fail(n, "link '" + link.name + "' needs a parent and a joint");
    // shapes
    if (const YAML::Node sn = n["shapes"]) {
      if (!sn.IsSequence()) r.Fail(sn, "shapes must be a list");
      for (const YAML::Node& s : sn) {
        r.Keys(s, "a shape", {"capsule", "rss", "position", "rpy_deg"});
        LinkShape shape;
        if (s["position"]) shape.X_LS.translation() = r.Vec3(s["position"], "position", unit);
        if (s["rpy_deg"]) shape.X_LS.linear() = r.Rpy(s["rpy_deg"], "rpy_deg");
        if (const YAML::Node c = s["capsule"]) {
          if (s["rss"]) r.Fail(s, "a shape is either a capsule or an rss (got both)");
          r.Keys(c, "a capsule", {"radius", "half_length", "from", "to"}, {"radius"});
          const double radius = r.Positive(c["radius"], "capsule radius") * unit;
          if (c["from"] || c["to"]) {
            if (!(c["from"] && c["to"]) || c["half_length"] || s["position"] || s["rpy_deg"])
              r.Fail(c, "a capsule is given by from + to, or by half_length + position/rpy_deg");
            const Eigen::Vector3d a = r.Vec3(c["from"], "capsule from", unit);
            const Eigen::Vector3d b = r.Vec3(c["to"], "capsule to", unit);
            shape.X_LS.translation() = (a + b) / 2;
            if ((b - a).norm() > 1e-12)
              shape.X_LS.linear() = sim::RotationBetween(Eigen::Vector3d::UnitZ(), b - a);
            shape.shape = sim::Capsule(radius, (b - a).norm() / 2);
          } else {
            if (!c["half_length"]) r.Fail(c, "a capsule is missing 'half_length' (or from/to)");
            const double h = r.Number(c["half_length"], "capsule half_length") * unit;
            if (h < 0) r.Fail(c["half_length"], "capsule half_length must be >= 0");
            shape.shape = sim::Capsule(radius, h);
          }
        } else if (const YAML::Node b = s["rss"]) {
          r.Keys(b, "an rss", {"radius", "half_x", "half_y"}, {"radius", "half_x", "half_y"});
          const double hx = r.Number(b["half_x"], "rss half_x") * unit;
          const double hy = r.Number(b["half_y"], "rss half_y") * unit;
          if (hx < 0 || hy < 0) r.Fail(b, "rss half extents must be >= 0");
          shape.shape = sim::Rss(r.Positive(b["radius"], "rss radius") * unit, hx, hy);
        } else {
          r.Fail(s, "a shape needs 'capsule' or 'rss'");
        }
        link.shapes.push_back(shape);
      }
    }
    if (is_root) {
      add_link(link, n["name"]);
      continue;
    }
    // the joint: its DOFs in series; intermediate links between them
    const std::string parent = r.String(n["parent"], "parent");
    auto pit = link_index.find(parent);
    if (pit == link_index.end())
      r.Fail(n["parent"], "unknown parent link '" + parent + "' (expected a link listed earlier)");
    const YAML::Node jn = n["joint"];
    r.Keys(jn, "a joint", {"name", "position", "rpy_deg", "dofs"}, {"name", "dofs"});
    const std::string joint = r.String(jn["name"], "joint name");
    Eigen::Isometry3d X_LJ = Eigen::Isometry3d::Identity();
    if (jn["position"]) X_LJ.translation() = r.Vec3(jn["position"], "joint position", unit);
    if (jn["rpy_deg"]) X_LJ.linear() = r.Rpy(jn["rpy_deg"], "joint rpy_deg");
    const YAML::Node dn = jn["dofs"];
    if (!dn.IsSequence() || dn.size() == 0) r.Fail(dn, "dofs must be a non-empty list");
    int parent_link = pit->second;
    for (std::size_t k = 0; k < dn.size(); ++k) {
      const YAML::Node d = dn[k];
      r.Keys(d, "a dof", {"name", "axis", "limits_deg", "coupling"}, {"name", "axis", "limits_deg"});
      Dof dof;
      dof.name = r.String(d["name"], "dof name");
      if (dof_index.count(dof.name)) r.Fail(d["name"], "duplicate dof name '" + dof.name + "'");
      dof.joint = joint;
      dof.finger = link.finger;
      dof.axis_J = r.Unit(d["axis"], "dof axis");
      const auto lim = r.Numbers(d["limits_deg"], "limits_deg", 2);
      if (lim[0] > lim[1])
        r.Fail(d["limits_deg"], "limits reversed for dof '" + dof.name + "' (were [" +
                                    d["limits_deg"][0].Scalar() + ", " +
                                    d["limits_deg"][1].Scalar() + "], expected lower <= upper)");
      dof.lower = lim[0] * kDeg;
      dof.upper = lim[1] * kDeg;
      if (const YAML::Node c = d["coupling"]) {
        r.Keys(c, "a coupling", {"dof", "ratio", "offset_deg"}, {"dof", "ratio"});
        dof.coupling_ratio = r.Number(c["ratio"], "coupling ratio");
        dof.coupling_offset = c["offset_deg"] ? r.Number(c["offset_deg"], "offset_deg") * kDeg : 0;
        couplings.push_back({static_cast<int>(dofs.size()), r.String(c["dof"], "coupling dof"), c});
      }
      dof.parent_link = parent_link;
      dof.X_LJ = k == 0 ? X_LJ : Eigen::Isometry3d::Identity();
      const int j = static_cast<int>(dofs.size());
      dof_index[dof.name] = j;
      Link child;
      if (k + 1 < dn.size()) {
        child.name = dof.name;
        child.finger = link.finger;
        child.bone = false;
      } else {
        child = link;
      }
      child.joint = joint;
      child.parent_dof = j;
      child.parent_link = parent_link;
      dof.child_link = static_cast<int>(links.size());
      dofs.push_back(dof);
      parent_link = add_link(child, k + 1 < dn.size() ? d["name"] : n["name"]);
    }
  }
  for (const auto& c : couplings) {
    auto it = dof_index.find(c.master);
    if (it == dof_index.end())
      r.Fail(c.node["dof"], "coupling names unknown dof '" + c.master + "'");
    if (it->second == c.dof) r.Fail(c.node["dof"], "a dof cannot be coupled to itself");
    dofs[c.dof].coupled_to = it->second;
  }
  for (const auto& c : couplings)
    if (dofs[dofs[c.dof].coupled_to].coupled_to >= 0)
      r.Fail(c.node["dof"], "coupling to '" + c.master +
                                "', which is itself coupled (expected an independent dof)");

  // allowed contacts
  std::vector<std::pair<int, int>> allowed;
  if (const YAML::Node an = root["allowed_contacts"]) {
    if (!an.IsSequence()) r.Fail(an, "allowed_contacts must be a list of [link, link] pairs");
    for (const YAML::Node& p : an) {
      if (!p.IsSequence() || p.size() != 2) r.Fail(p, "an allowed contact is a pair [link, link]");
      int ids[2];
      for (int k = 0; k < 2; ++k) {
        const std::string ln_name = r.String(p[k], "link name");
        auto it = link_index.find(ln_name);
        if (it == link_index.end()) r.Fail(p[k], "unknown link '" + ln_name + "'");
        ids[k] = it->second;
      }
      if (ids[0] == ids[1]) r.Fail(p, "an allowed contact needs two different links");
      allowed.emplace_back(ids[0], ids[1]);
    }
  }

  // grips
  std::vector<std::string> fingers;
  for (const Dof& d : dofs)
    if (std::find(fingers.begin(), fingers.end(), d.finger) == fingers.end())
      fingers.push_back(d.finger);
  std::vector<Grip> grips;
  auto read_q = [&](const YAML::Node& n, const std::string& what) {
    Eigen::VectorXd q(static_cast<int>(dofs.size()));
    if (n.IsSequence()) {
      const auto v = r.Numbers(n, what, static_cast<int>(dofs.size()));
      for (std::size_t j = 0; j < v.size(); ++j) q[j] = v[j] * kDeg;
    } else if (n.IsMap()) {
      std::set<std::string> allowed_fingers(fingers.begin(), fingers.end());
      r.Keys(n, what, allowed_fingers, allowed_fingers);
      for (const std::string& f : fingers) {
        std::vector<int> ids;
        for (int j = 0; j < static_cast<int>(dofs.size()); ++j)
          if (dofs[j].finger == f) ids.push_back(j);
        const auto v = r.Numbers(n[f], what + " " + f, static_cast<int>(ids.size()));
        for (std::size_t k = 0; k < ids.size(); ++k) q[ids[k]] = v[k] * kDeg;
      }
    } else {
      r.Fail(n, what + " must be a list of angles or a map finger -> angles");
    }
    for (int j = 0; j < q.size(); ++j) {
      const Dof& d = dofs[j];
      if (q[j] < d.lower - 1e-9 || q[j] > d.upper + 1e-9) {
        std::ostringstream s;
        s << what << ": " << d.name << " outside limits (was " << q[j] / kDeg << " deg, expected "
          << d.lower / kDeg << " .. " << d.upper / kDeg << ")";
        r.Fail(n, s.str());
      }
    }
    for (int j = 0; j < q.size(); ++j) {
      const Dof& d = dofs[j];
      if (d.coupled_to < 0) continue;
      const double want = std::clamp(d.coupling_ratio * q[d.coupled_to] + d.coupling_offset,
                                     d.lower, d.upper);
      if (std::abs(q[j] - want) > 0.5 * kDeg) {
        std::ostringstream s;
        s << what << ": " << d.name << " breaks its coupling to " << dofs[d.coupled_to].name
          << " (was " << q[j] / kDeg << " deg, expected " << want / kDeg << ")";
        r.Fail(n, s.str());
      }
      q[j] = want;
    }
    return q;
  };
  if (const YAML::Node gn = root["grips"]) {
    if (!gn.IsSequence()) r.Fail(gn, "grips must be a list");
    std::set<std::string> names;
    for (const YAML::Node& g : gn) {
      r.Keys(g, "a grip",
             {"name", "description", "finger_order", "gcp", "open_deg", "closed_deg"},
             {"name", "finger_order", "gcp", "open_deg", "closed_deg"});
      Grip grip;
      grip.name = r.String(g["name"], "grip name");
      if (!names.insert(grip.name).second) r.Fail(g["name"], "duplicate grip '" + grip.name + "'");
      if (g["description"]) grip.description = r.String(g["description"], "description");
      const YAML::Node fo = g["finger_order"];
      if (!fo.IsSequence()) r.Fail(fo, "finger_order must be a list of fingers");
      for (const YAML::Node& f : fo) {
        const std::string s = r.String(f, "finger");
        if (std::find(fingers.begin(), fingers.end(), s) == fingers.end())
          r.Fail(f, "unknown finger '" + s + "' in finger_order");
        if (std::find(grip.finger_order.begin(), grip.finger_order.end(), s) !=
            grip.finger_order.end())
          r.Fail(f, "finger '" + s + "' listed twice in finger_order");
        grip.finger_order.push_back(s);
      }
      const YAML::Node gcp = g["gcp"];
      r.Keys(gcp, "a gcp", {"position", "rpy_deg", "approach", "x_axis"}, {"position"});
      grip.X_HG.translation() = r.Vec3(gcp["position"], "gcp position", unit);
      if (gcp["approach"] || gcp["x_axis"]) {
        if (!(gcp["approach"] && gcp["x_axis"]) || gcp["rpy_deg"])
          r.Fail(gcp, "a gcp orientation is given by approach + x_axis, or by rpy_deg");
        const Eigen::Vector3d a = r.Unit(gcp["approach"], "gcp approach");
        Eigen::Vector3d x = r.Unit(gcp["x_axis"], "gcp x_axis");
        x -= x.dot(a) * a;
        if (x.norm() < 1e-6) r.Fail(gcp["x_axis"], "gcp x_axis must not be parallel to approach");
        x.normalize();
        // y = (a + b)/sqrt2, z = (a - b)/sqrt2 with b = a x x: then (y + z)/sqrt2 = a
        const Eigen::Vector3d b = a.cross(x);
        grip.X_HG.linear().col(0) = x;
        grip.X_HG.linear().col(1) = (a + b) / std::sqrt(2.0);
        grip.X_HG.linear().col(2) = (a - b) / std::sqrt(2.0);
      } else if (gcp["rpy_deg"]) {
        grip.X_HG.linear() = r.Rpy(gcp["rpy_deg"], "gcp rpy_deg");
      }
      grip.q_open = read_q(g["open_deg"], "grip '" + grip.name + "' open_deg");
      grip.q_closed = read_q(g["closed_deg"], "grip '" + grip.name + "' closed_deg");
      grips.push_back(std::move(grip));
    }
  }
  try {
    return HandModel(name, side, size, std::move(links), std::move(dofs), std::move(grips),
                     std::move(allowed));
  } catch (const InputError& e) {
    throw InputError(source_name, 0, e.what());
  }
}

}  // namespace

HandModel ParseHand(const std::string& yaml_text, const std::string& source_name) {
  try {
    return ParseHandChecked(yaml_text, source_name);
  } catch (const YAML::Exception& e) {  // e.g. a key that is not a scalar
    throw InputError(source_name, e.mark.line + 1, "malformed hand file: " + e.msg);
  }
}

}  // namespace graspsim::hand
