#pragma once
// Level sets of a scalar field sampled on a regular grid, as closed triangle meshes (marching
// tetrahedra). Used for smooth surfaces defined implicitly, such as the skin over a hand's links.

#include <Eigen/Core>
#include <vector>

#include "sim/triangle_mesh.h"

namespace graspsim::sim {

/// Samples of a scalar field f at the points origin + cell * (i, j, k), 0 <= i < size.x() etc.,
/// stored with i fastest: values[i + size.x() * (j + size.y() * k)].
struct ScalarGrid {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();  ///< position of sample (0, 0, 0) (m)
  double cell = 1.0;                                 ///< spacing of the samples (m), > 0
  Eigen::Vector3i size = Eigen::Vector3i::Zero();    ///< samples along x, y, z (each >= 2)
  std::vector<double> values;                        ///< size.prod() samples

  int index(int i, int j, int k) const { return i + size.x() * (j + size.y() * k); }
  Eigen::Vector3d point(int i, int j, int k) const {
    return origin + cell * Eigen::Vector3d(i, j, k);
  }
};

/// The surface f = level between samples inside (f < level) and outside (f >= level), by
/// marching tetrahedra: every grid cube is split into six tetrahedra around its main diagonal
/// (the same way in every cube, so neighbours share their faces' splits), each grid edge that
/// changes sign gets one vertex, linearly interpolated. The result is an edge-manifold mesh wound
/// so that normals point towards increasing f; it is closed when every sample on the grid's
/// boundary is outside. Throws InputError for a grid whose values do not match its size, a size
/// below 2 or a non-positive cell.
TriangleMesh IsoSurface(const ScalarGrid& grid, double level);

}  // namespace graspsim::sim
