#pragma once
// Offscreen rendering of scenes (part and obstacle meshes, hand capsules and RSS, contact points,
// friction cones, the approach arrow) to images. Headless: Mesa's OSMesa software rasteriser
// behind this one class (no display, no GPU), so the same code could later move to EGL.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <memory>
#include <string>
#include <vector>

#include "sim/collision_world.h"
#include "sim/image.h"
#include "sim/shapes.h"
#include "sim/triangle_mesh.h"

namespace graspsim::sim {

/// sRGB colour, components in [0, 1].
using Colour = Eigen::Vector3f;

/// kSmooth interpolates normals across edges whose faces meet at less than 40 degrees (creases of
/// CAD parts stay sharp); kFlat gives every triangle its own normal.
enum class Shading { kSmooth, kFlat };

/// A triangle mesh at a pose, one colour or one colour per vertex.
struct RenderMesh {
  TriangleMesh mesh;                                        ///< in its frame M (m)
  Eigen::Isometry3d X_WM = Eigen::Isometry3d::Identity();   ///< pose of M in the world
  Colour colour{0.70f, 0.72f, 0.76f};                       ///< used when vertex_colours is empty
  std::vector<Colour> vertex_colours;                       ///< empty or one per vertex
  Shading shading = Shading::kSmooth;
  float opacity = 1.0f;  ///< in (0, 1]; below 1 drawn see-through after all opaque items
  bool outline = true;   ///< dark lines on silhouettes, creases and open edges (opaque only)
  /// With outline: creases too (false for a smooth surface meshed from a field, whose sharp
  /// seams and thin triangles would draw ragged lines); silhouettes and open edges always.
  bool outline_creases = true;
  /// Spheres and cones (contacts, friction cones) show over this opaque mesh (a hand's skin)
  /// wherever no other mesh hides them: they are drawn after it against the other meshes' depth.
  bool markers_over = false;
};

/// Default colour of hand links.
inline const Colour kSkinColour{0.89f, 0.72f, 0.60f};

/// A capsule (hand link) at pose X_WS, outlined like meshes.
struct RenderCapsule {
  Capsule capsule;
  Eigen::Isometry3d X_WS = Eigen::Isometry3d::Identity();
  Colour colour = kSkinColour;
  float opacity = 1.0f;
};

/// A rectangle swept sphere (palm, finger pads) at pose X_WS, outlined like meshes.
struct RenderRss {
  Rss rss;
  Eigen::Isometry3d X_WS = Eigen::Isometry3d::Identity();
  Colour colour = kSkinColour;
  float opacity = 1.0f;
};

/// A small sphere, e.g. a contact point.
struct RenderSphere {
  Eigen::Vector3d p_W;  ///< centre (m)
  double radius;        ///< (m), > 0
  Colour colour{0.10f, 0.55f, 0.20f};
};

/// A circular cone with its apex at p_W opening along axis_W; the side surface only.
struct RenderCone {
  Eigen::Vector3d p_W;     ///< apex (m)
  Eigen::Vector3d axis_W;  ///< direction the cone opens along (any length > 0)
  double half_angle;       ///< (rad), in [0, pi/2)
  double height;           ///< along the axis (m), > 0
  Colour colour{0.95f, 0.75f, 0.10f};
  float opacity = 0.55f;
};

/// An arrow whose tip is at p_W pointing along direction_W: shaft and conical head.
struct RenderArrow {
  Eigen::Vector3d p_W;          ///< tip (m)
  Eigen::Vector3d direction_W;  ///< direction it points along (any length > 0)
  double length;                ///< tip to tail (m), > 0
  double radius = 0;            ///< shaft radius (m); 0 = length / 40
  Colour colour{0.85f, 0.12f, 0.10f};
};

/// Everything to draw, as plain values. The background is a vertical gradient from top to
/// bottom colour (equal colours: plain).
struct RenderScene {
  std::vector<RenderMesh> meshes;
  std::vector<RenderCapsule> capsules;
  std::vector<RenderRss> rsses;
  std::vector<RenderSphere> spheres;
  std::vector<RenderCone> cones;
  std::vector<RenderArrow> arrows;
  Colour background_top{0.97f, 0.97f, 0.98f};
  Colour background_bottom{0.80f, 0.82f, 0.85f};
};

/// Adds a collision primitive (a hand link's capsule or RSS) at pose X_WS to the scene.
void AddShape(RenderScene& scene, const ConvexShape& shape, const Eigen::Isometry3d& X_WS,
              const Colour& colour = kSkinColour, float opacity = 1.0f);

/// The friction cone at a contact: apex at p_W, opening out of the part (along -n_W, where n_W
/// is the inward unit normal), half angle atan(mu). Throws InputError unless mu >= 0 (finite)
/// and n_W is non-zero.
RenderCone FrictionCone(const Eigen::Vector3d& p_W, const Eigen::Vector3d& n_W, double mu,
                        double height, const Colour& colour = {0.95f, 0.75f, 0.10f});

/// A perspective camera at eye looking at target; up is projected to be perpendicular.
struct Camera {
  Eigen::Vector3d eye{1, -1, 1};
  Eigen::Vector3d target{0, 0, 0};
  Eigen::Vector3d up{0, 0, 1};
  double fov_y_deg = 30.0;  ///< vertical field of view (degrees)
};

/// Standard views in a z-up world: approach looks along the approach direction turned
/// kApproachViewTurnDeg towards the iso eye (looking exactly along it hides the arrow and the
/// depth of the part), iso from (+x, -y, +z), front along +y, side along -x (from +x), top along
/// -z (with +y up).
enum class View { kApproach, kIso, kFront, kSide, kTop };
inline constexpr double kApproachViewTurnDeg = 25.0;

/// "approach", "iso", "front", "side" or "top"; throws InputError naming the accepted names.
View ParseView(const std::string& name);
/// The name ParseView accepts.
std::string ViewName(View view);
/// Unit direction the camera looks along for a view (approach_W is used only by kApproach).
Eigen::Vector3d ViewDirection(View view, const Eigen::Vector3d& approach_W);

/// Camera looking along view_dir_W that frames every point with a margin (fraction of the image
/// on each side) at the given aspect (width / height) and field of view. Up is world +z unless
/// the view is nearly vertical, then +y. Throws InputError for a zero direction or bad aspect.
Camera FramePoints(const std::vector<Eigen::Vector3d>& p_W, const Eigen::Vector3d& view_dir_W,
                   double aspect, double fov_y_deg = 30.0, double margin = 0.05);

/// World points whose convex hull contains everything the scene draws.
std::vector<Eigen::Vector3d> FramingPoints(const RenderScene& scene);

/// FramePoints of the scene's FramingPoints for a standard view.
Camera FrameScene(const RenderScene& scene, View view, double aspect,
                  const Eigen::Vector3d& approach_W = -Eigen::Vector3d::UnitZ());

/// Renders scenes to width x height images, drawing supersample^2 samples per pixel and
/// averaging them (box filter) for anti-aliased edges. Lighting: a key and a fill light fixed to
/// the camera plus a sky/ground ambient, two-sided (flipped normals of flawed meshes still look
/// right); a surface facing the camera shows its own colour. Output is deterministic: the same
/// scene and camera give the same bytes. Not thread-safe; use one Renderer per thread.
class Renderer {
 public:
  /// Throws InputError unless 0 < width, height and 1 <= supersample <= 4 with
  /// width * supersample and height * supersample within OSMesa's limit (16384);
  /// std::runtime_error if no OSMesa context can be created.
  Renderer(int width, int height, int supersample = 3);
  ~Renderer();
  Renderer(Renderer&&) noexcept;
  Renderer& operator=(Renderer&&) noexcept;
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  int width() const;
  int height() const;
  int supersample() const;
  /// width / height, for framing a camera.
  double aspect() const;

  /// Draws the scene from the camera. Throws InputError naming the item for a mesh with
  /// out-of-range indices or a vertex colour count that differs from its vertex count, a
  /// non-positive size, or a camera whose eye equals its target.
  Image Render(const RenderScene& scene, const Camera& camera);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace graspsim::sim
