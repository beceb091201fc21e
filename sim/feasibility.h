#pragma once
// Feasibility colouring of a part among obstacles (Li, Kressin, Vajedi & Carlson 2017): per part
// vertex, how much room a hand has there, minimised over the poses of an assembly path.
//
//   Pointwise Shortest Distance (PSD): distance from the vertex to the nearest obstacle triangle.
//   Environment Clearance (EC): free distance along the vertex's outward normal to the first
//   obstacle hit (optionally the minimum over a cone of rays about the normal).
//
// Obstacle triangles are two-sided and may be cracked, flipped or non-manifold: no step assumes
// a closed mesh. EC needs outward vertex normals: orient the part first (visibility-based
// orientation), then pass the mesh or its VertexNormals. Results are capped at `range` and are
// bitwise identical for any number of threads. Embree (float BVH, double-precision refinement
// of every distance) does the queries; a Bullet ray test is kept as a reference for EC.
//
//   sim::FeasibilityParams params;  params.range = 0.3;
//   std::vector<double> psd = sim::PointwiseShortestDistance(part, {X_WP}, obstacles, params);
//   params.method = sim::FeasibilityMethod::kEnvironmentClearance;
//   std::vector<double> ec = sim::ComputeFeasibility(part, path, obstacles, params);

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <memory>
#include <string>
#include <vector>

#include "sim/triangle_mesh.h"

namespace graspsim::sim {

/// An obstacle: a triangle mesh (its own frame B) placed in the world at X_WB.
struct Obstacle {
  TriangleMesh mesh;
  Eigen::Isometry3d X_WB{Eigen::Isometry3d::Identity()};
};

enum class FeasibilityMethod { kPointwiseShortestDistance, kEnvironmentClearance };

/// Which ray caster answers EC queries: Embree (fast) or Bullet's BVH triangle-mesh ray test
/// (reference, for cross-checks and benchmarks). PSD always uses Embree's point query.
enum class RayBackend { kEmbree, kBulletReference };

/// "psd" or "clearance" (the scalar's name in PLY/CSV files and on the command line).
std::string FeasibilityMethodName(FeasibilityMethod method);
/// Parses "psd" or "clearance"; throws InputError naming the value otherwise.
FeasibilityMethod ParseFeasibilityMethod(const std::string& name);

struct FeasibilityParams {
  FeasibilityMethod method{FeasibilityMethod::kPointwiseShortestDistance};
  /// Values are capped here (m): "nothing within range" reads as `range`. Must be > 0.
  double range{1.0};
  /// EC cone: half-angle about the normal (rad, in [0, pi/2)); 0 = the single normal ray.
  double cone_half_angle{0.0};
  /// EC cone: rays on the cone's rim (evenly spaced in azimuth) besides the central ray; >= 3
  /// when cone_half_angle > 0.
  int cone_rays{8};
  /// Worker threads; 0 = all hardware threads. Results do not depend on it.
  int threads{0};
  RayBackend backend{RayBackend::kEmbree};
};

/// Obstacles prepared for feasibility queries: world-frame copies and their BVH, built once
/// (the Bullet reference BVH on first use), read-only afterwards and safe to query from many
/// threads. Throws InputError on indices out of range or non-finite coordinates or poses.
class FeasibilityScene {
 public:
  /// `threads` bounds the BVH build (0 = all hardware threads).
  explicit FeasibilityScene(const std::vector<Obstacle>& obstacles, int threads = 0);
  ~FeasibilityScene();
  FeasibilityScene(const FeasibilityScene&) = delete;
  FeasibilityScene& operator=(const FeasibilityScene&) = delete;

  /// As the free function PointwiseShortestDistance below, against these obstacles.
  std::vector<double> PointwiseShortestDistance(const TriangleMesh& part,
                                                const std::vector<Eigen::Isometry3d>& X_WP_path,
                                                const FeasibilityParams& params = {}) const;
  /// As the free function EnvironmentClearance below, against these obstacles.
  std::vector<double> EnvironmentClearance(const TriangleMesh& part,
                                           const std::vector<Eigen::Vector3d>& n_P,
                                           const std::vector<Eigen::Isometry3d>& X_WP_path,
                                           const FeasibilityParams& params = {}) const;
  /// PSD or EC (with VertexNormals of the oriented part) as params.method says.
  std::vector<double> Compute(const TriangleMesh& part,
                              const std::vector<Eigen::Isometry3d>& X_WP_path,
                              const FeasibilityParams& params) const;
  int num_triangles() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Per part vertex, the distance (m) to the nearest point of any obstacle triangle, minimised
/// over the part poses X_WP_path, capped at params.range. Throws InputError on an empty path,
/// bad params, indices out of range or non-finite coordinates.
std::vector<double> PointwiseShortestDistance(const TriangleMesh& part,
                                              const std::vector<Eigen::Isometry3d>& X_WP_path,
                                              const std::vector<Obstacle>& obstacles,
                                              const FeasibilityParams& params = {});

/// Per part vertex, the free distance (m) from the vertex along its outward unit normal n_P
/// (part frame; or the minimum over the cone of rays about it) to the first obstacle hit,
/// minimised over X_WP_path, capped at params.range. A vertex with a zero normal (used by no
/// non-degenerate triangle) gets NaN. Throws InputError as PointwiseShortestDistance, and when
/// n_P does not have one normal per vertex.
std::vector<double> EnvironmentClearance(const TriangleMesh& part,
                                         const std::vector<Eigen::Vector3d>& n_P,
                                         const std::vector<Eigen::Isometry3d>& X_WP_path,
                                         const std::vector<Obstacle>& obstacles,
                                         const FeasibilityParams& params = {});

/// As above with n_P = VertexNormals(part): the part must already be oriented outward.
std::vector<double> EnvironmentClearance(const TriangleMesh& part,
                                         const std::vector<Eigen::Isometry3d>& X_WP_path,
                                         const std::vector<Obstacle>& obstacles,
                                         const FeasibilityParams& params = {});

/// Per part vertex, the free distance (m) along its outward unit normal n_P (or the cone about
/// it, as params say) to the part's own surface, capped at params.range: a hand cannot reach a
/// face that the part itself covers (the inside of a channel, the underside of a shell). The
/// part is rigid, so this does not depend on its pose; combine it with EnvironmentClearance by a
/// per-vertex minimum. Rays start 1e-6 of the part's size off the surface so that the vertex's
/// own triangles are not hit. Throws InputError as EnvironmentClearance.
std::vector<double> SelfClearance(const TriangleMesh& part, const std::vector<Eigen::Vector3d>& n_P,
                                  const FeasibilityParams& params = {});

/// PSD or EC (VertexNormals of the oriented part) as params.method says.
std::vector<double> ComputeFeasibility(const TriangleMesh& part,
                                       const std::vector<Eigen::Isometry3d>& X_WP_path,
                                       const std::vector<Obstacle>& obstacles,
                                       const FeasibilityParams& params);

/// A copy of the mesh whose edges are at most max_edge long (m): edges longer than that are
/// split at their midpoints, repeatedly, and every triangle is re-triangulated from its split
/// edges (shared edges are split once, so the result has no new cracks). The original vertices
/// keep their indices and come first; windings are kept. Per-vertex colouring needs this on
/// CAD meshes, whose flat faces are a few long triangles. Throws InputError unless
/// max_edge > 0 and the mesh's indices are valid.
TriangleMesh SubdivideLongEdges(const TriangleMesh& mesh, double max_edge);

/// An approach point suggested by the colouring: the centre of a connected surface patch whose
/// values all reach the threshold.
struct ApproachSuggestion {
  Eigen::Vector3d p_P;  ///< the patch's centre vertex (part frame, m), see SuggestApproachPoints
  Eigen::Vector3d n_P;  ///< outward unit normal at p_P (part frame)
  int vertex;           ///< index of that vertex
  double area;          ///< patch area (m^2): a third of each triangle's area per patch vertex
  int num_vertices;     ///< vertices in the patch
  double min_value;     ///< smallest value in the patch (m)
};

/// The largest (by area, descending; ties by smallest vertex index) patches of vertices with
/// value >= threshold (NaN never qualifies), connected through triangle edges whose end
/// vertices' normals differ by at most 30 degrees (so one patch is one face of the part); at
/// most max_count of them. A patch's centre is its vertex farthest (along edges) from the
/// patch's rim, or, for a patch without a rim, the vertex nearest its area-weighted centroid.
/// n_P as for EnvironmentClearance.
std::vector<ApproachSuggestion> SuggestApproachPoints(const TriangleMesh& part,
                                                      const std::vector<Eigen::Vector3d>& n_P,
                                                      const std::vector<double>& values,
                                                      double threshold, int max_count);

}  // namespace graspsim::sim
