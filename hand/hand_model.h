#pragma once
// A hand as an immutable model: a tree of rigid links connected by single-axis revolute
// degrees of freedom (an anatomical joint with 2 DOF, e.g. MCP flexion + abduction, is two DOFs
// in series), collision primitives per link, and the grip types. Configurations are plain
// vectors q (rad), one entry per DOF, in model order.
//
// A joint with several DOFs is expanded into a chain: every DOF but the last moves a massless
// intermediate link (bone == false, no shapes) named after the DOF; the last DOF moves the bone.
// So links() = root + bones + intermediate links, and every link except the root has exactly one
// parent DOF. Links are stored parents first (a link's parent has a smaller index).

#include <Eigen/Geometry>
#include <string>
#include <utility>
#include <vector>

#include "sim/collision_world.h"

namespace graspsim::hand {

/// Which hand: a left hand is the mirror image of a right hand about the palm's sagittal plane.
enum class Side { kRight, kLeft };

/// External hand size (m): hand length = distal wrist crease to the tip of the middle finger;
/// hand breadth = across the palm at the metacarpal heads (ANSUR definitions).
struct HandSize {
  double length_m = 0.194;  ///< 50th-percentile male, ANSUR II (2012): ~194 mm
  double breadth_m = 0.089; ///< 50th-percentile male, ANSUR II (2012): ~89 mm
};

/// A collision primitive fixed to a link: shape placed at X_LS in the link frame L.
struct LinkShape {
  sim::ConvexShape shape = sim::Capsule(0.01, 0.0);
  Eigen::Isometry3d X_LS = Eigen::Isometry3d::Identity();
};

struct Link {
  std::string name;        ///< e.g. "index_proximal"; the root link is the palm
  std::string finger;      ///< "palm", "thumb", "index", "middle", "ring", "little"
  int parent_dof = -1;     ///< DOF that moves this link relative to its parent (-1: root)
  std::vector<LinkShape> shapes;
  int parent_link = -1;    ///< link the parent DOF is fixed to (-1: root)
  bool bone = true;        ///< false for the intermediate link of a multi-DOF joint
  std::string joint;       ///< anatomical joint that moves it ("" for the root)
};

/// One revolute degree of freedom: child link frame = parent frame * X_LJ * Rot(axis_J, q).
struct Dof {
  std::string name;          ///< e.g. "index_mcp_flex"
  std::string joint;         ///< anatomical joint it belongs to, e.g. "index_mcp"
  std::string finger;        ///< finger it moves (closing order works per finger)
  int parent_link = 0;       ///< link the joint frame is fixed to
  int child_link = 1;        ///< link it moves
  Eigen::Isometry3d X_LJ = Eigen::Isometry3d::Identity();  ///< joint frame in the parent link
  Eigen::Vector3d axis_J = Eigen::Vector3d::UnitZ();        ///< unit axis in the joint frame
  double lower = 0, upper = 0;  ///< limits (rad)
  int coupled_to = -1;          ///< if >= 0: q[this] = ratio * q[coupled_to] + offset
  double coupling_ratio = 1, coupling_offset = 0;
};

/// A grip type: open and closed configurations, the Grasp Center Point frame G in the palm
/// frame H (its unit vector (y+z)/sqrt(2) is the approach direction), and the closing order.
struct Grip {
  std::string name;                      ///< e.g. "Spherical Grip"
  Eigen::VectorXd q_open, q_closed;      ///< one value per DOF (rad), within limits
  Eigen::Isometry3d X_HG = Eigen::Isometry3d::Identity();
  std::vector<std::string> finger_order; ///< fingers closed one by one, e.g. {"thumb", "index", ...}
  std::string description;               ///< one line: what the grip holds and how
};

/// The approach direction of a GCP frame G expressed in its parent frame: (y_G + z_G)/sqrt(2).
Eigen::Vector3d ApproachDirection(const Eigen::Isometry3d& X_HG);

/// Everything the loader produced, checked: a tree of links and DOFs, limits, couplings, grips.
class HandModel {
 public:
  /// Checks the structure (parents first, one parent DOF per non-root link, limits ordered,
  /// couplings to uncoupled DOFs, grip vectors of length num_dofs() within limits, allowed
  /// pairs naming existing links) and throws InputError naming the offending element.
  HandModel(std::string name, Side side, HandSize reference_size, std::vector<Link> links,
            std::vector<Dof> dofs, std::vector<Grip> grips,
            std::vector<std::pair<int, int>> allowed_contacts);

  const std::string& name() const { return name_; }
  Side side() const { return side_; }
  /// The size the geometry describes (the hand file's reference size, or the scaled size).
  const HandSize& size() const { return size_; }
  const std::vector<Link>& links() const { return links_; }
  const std::vector<Dof>& dofs() const { return dofs_; }
  const std::vector<Grip>& grips() const { return grips_; }
  int num_links() const { return static_cast<int>(links_.size()); }
  int num_dofs() const { return static_cast<int>(dofs_.size()); }
  /// Links that are bones (the root counts when it is a bone: the palm is not counted).
  int num_bones() const;
  /// Anatomical joints (distinct Dof::joint names).
  int num_joints() const;
  /// Distinct fingers that own DOFs, in model order.
  const std::vector<std::string>& fingers() const { return fingers_; }

  int FindLink(const std::string& name) const;  ///< index or -1
  int FindDof(const std::string& name) const;   ///< index or -1
  /// The grip with this name; throws InputError listing the known grips if there is none.
  const Grip& GetGrip(const std::string& name) const;
  /// The nearest ancestor of `link` that carries shapes or is a bone (skips intermediate links).
  int ParentBone(int link) const;
  /// True when links a and b may touch: parent and child bones, or a listed allowed pair.
  bool AllowedToTouch(int a, int b) const;
  const std::vector<std::pair<int, int>>& allowed_contacts() const { return allowed_; }

 private:
  std::string name_;
  Side side_;
  HandSize size_;
  std::vector<Link> links_;
  std::vector<Dof> dofs_;
  std::vector<Grip> grips_;
  std::vector<std::pair<int, int>> allowed_;
  std::vector<std::string> fingers_;
};

/// The model scaled: every offset and extent in each link frame scales by (breadth_factor,
/// length_factor, breadth_factor) along the link's (x, y, z) axes (y runs along the bone),
/// radii by breadth_factor; angles unchanged. Throws InputError unless both factors are > 0.
HandModel ScaleHand(const HandModel& model, double length_factor, double breadth_factor);

/// The mirror image about the palm's sagittal plane (x -> -x in every frame): positions and
/// shapes reflected, rotation axes negated-and-reflected so that the same q gives the mirrored
/// posture (flexion still curls toward the palm). The side flips.
HandModel MirrorHand(const HandModel& model);

/// Reads a hand file (YAML; format in README "Hand model and hand files"). Throws InputError
/// "file:line: what (was X, expected Y)" on any error.
HandModel LoadHand(const std::string& path);

/// Parses hand-file text; `source_name` is used as the file name in error messages.
HandModel ParseHand(const std::string& yaml_text, const std::string& source_name = "<hand>");

/// Names of the built-in hands ("human").
std::vector<std::string> BuiltInHandNames();

/// Path of the built-in hand file for `name`: GRASPSIM_DATA_DIR, else <exe>/../share/graspsim/
/// hands. Throws InputError if the name is unknown or the file is not found.
std::string BuiltInHandPath(const std::string& name);

/// A built-in hand of the given side, scaled from the file's reference size to `size`.
/// Throws InputError for an unknown name or a non-positive size.
HandModel BuiltInHand(const std::string& name, Side side = Side::kRight,
                      const HandSize& size = HandSize{});

}  // namespace graspsim::hand
