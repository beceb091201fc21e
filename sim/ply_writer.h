#pragma once
// Binary PLY (little endian) of a triangle mesh with per-vertex colours and one named scalar,
// as MeshLab and ParaView read them; and atomic file writing for every output of `color`.

#include <Eigen/Core>
#include <string>

#include "sim/atomic_file.h"
#include <vector>

#include "sim/triangle_mesh.h"

namespace graspsim::sim {

/// What goes into a coloured PLY besides the mesh. Every vector is empty or has one entry per
/// vertex.
struct PlyVertexData {
  std::vector<Eigen::Vector3d> normals;                   ///< written as float nx ny nz
  std::vector<Eigen::Matrix<unsigned char, 3, 1>> colors;  ///< written as uchar red green blue
  std::string scalar_name;                                ///< e.g. "psd"; the float property
  std::vector<double> scalar;                             ///< also written as "quality" (MeshLab)
};

/// The bytes of a binary little-endian PLY: vertices x y z (float), then the optional
/// properties of `data`, faces as "list uchar int vertex_indices". Throws InputError when a
/// vector of `data` has the wrong length or the scalar name is not a PLY identifier.
std::string EncodePly(const TriangleMesh& mesh, const PlyVertexData& data,
                      const std::string& comment = "");


}  // namespace graspsim::sim
