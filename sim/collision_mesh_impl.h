#pragma once
// Private to sim/: what a CollisionMesh holds (Bullet types), shared by the collision world and
// the dynamics world, which collides against the same read-only BVH.

#include <BulletCollision/BroadphaseCollision/btQuantizedBvh.h>
#include <btBulletCollisionCommon.h>

#include <Eigen/Core>
#include <memory>
#include <vector>

#include "sim/collision_world.h"

namespace graspsim::sim {

struct CollisionMesh::Impl {
  TriangleMesh mesh;              // owned copy; Bullet indexes into it in place
  std::vector<Eigen::Vector3d> normals;  // unit winding normal per triangle (zero if degenerate)
  // a bounding sphere per triangle (centroid, radius): Bullet's leaf boxes are padded to at least
  // 2 mm per axis and quantized, too loose to cull millimetre triangles one by one
  std::vector<Eigen::Vector4d> spheres;
  std::unique_ptr<btTriangleIndexVertexArray> arrays;
  std::unique_ptr<btBvhTriangleMeshShape> bvh_shape;    // quantized BVH in millimetres, read-only
  std::unique_ptr<btScaledBvhTriangleMeshShape> shape;  // the same in metres, for Bullet queries
  const btQuantizedBvhNode* nodes = nullptr;            // the BVH's nodes in stackless order
  Eigen::Vector3d bvh_origin, bvh_cell;                        // dequantization of node bounds
};

}  // namespace graspsim::sim
