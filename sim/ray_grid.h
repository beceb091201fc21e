#pragma once
// Rays against a triangle mesh: the Moeller-Trumbore test of one triangle, and a grid that bins a
// mesh's triangles across one ray direction, so that many parallel rays each test only the few
// triangles their line can cross.

#include <Eigen/Core>
#include <optional>
#include <span>
#include <vector>

#include "sim/triangle_mesh.h"

namespace graspsim::sim {

/// The parameter t >= 0 at which the ray o + t d meets triangle abc (either side; barycentric
/// slack 1e-12), or nullopt.
std::optional<double> RayTriangle(const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                                  const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                  const Eigen::Vector3d& c);

/// A mesh's triangles binned on a grid across the direction d (about one triangle per cell, by
/// their bounds grown by more than rounding and RayTriangle's slack, so no crossing is lost).
/// Keeps a reference to the mesh.
class ParallelRays {
 public:
  ParallelRays(const TriangleMesh& mesh, const Eigen::Vector3d& d);
  /// The triangles the line through o along d can cross (indices into mesh.triangles, in
  /// increasing order; empty beside every triangle's bounds).
  std::span<const int> Candidates(const Eigen::Vector3d& o) const;
  /// The nearest RayTriangle hit of the ray o + t d, or nullopt: the same value, bit for bit, as
  /// testing every triangle.
  std::optional<double> Cast(const Eigen::Vector3d& o) const;

 private:
  const TriangleMesh& mesh_;
  Eigen::Vector3d d_, u_, v_;   // the direction and two unit axes across it
  double lo_u_ = 0, lo_v_ = 0, inv_u_ = 0, inv_v_ = 0;
  int n_ = 0;                   // cells per side (0: an empty mesh)
  std::vector<int> start_;      // cell c's triangles: index_[start_[c] .. start_[c + 1])
  std::vector<int> index_;
  int CellU(double a) const;
  int CellV(double b) const;
};

}  // namespace graspsim::sim
