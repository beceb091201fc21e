#pragma once
// Exact closest-point kernels between the cores of swept-sphere primitives (points, segments,
// rectangles) and triangles, and the signed distances of capsules and RSS built on them.
// All inputs are in one common frame F (the caller picks it); every result is exact up to
// floating-point rounding: no iteration, no tolerance. Degenerate inputs (zero-length segments,
// zero-area triangles, zero-size rectangles) are handled, never divided by.

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace graspsim::sim {

/// The closest point pair between two sets in frame F: p on the first set, q on the second,
/// distance = |p - q| (m), 0 when the sets intersect (then p == q is a common point).
struct ClosestPoints {
  Eigen::Vector3d p;
  Eigen::Vector3d q;
  double distance;
};

/// Closest point of segment [a, b] (q) to point x (p).
ClosestPoints PointSegmentClosest(const Eigen::Vector3d& x, const Eigen::Vector3d& a,
                                  const Eigen::Vector3d& b);

/// Closest point of the solid rectangle [-half_x, half_x] x [-half_y, half_y] x {0} of frame R
/// (q) to point x_R (p); everything in frame R.
ClosestPoints PointRectangleClosest(const Eigen::Vector3d& x_R, double half_x, double half_y);

/// Closest points between segments [p0, p1] (p) and [q0, q1] (q).
ClosestPoints SegmentSegmentClosest(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1,
                                    const Eigen::Vector3d& q0, const Eigen::Vector3d& q1);

/// Closest point of triangle (a, b, c) (q) to point x (p).
ClosestPoints PointTriangleClosest(const Eigen::Vector3d& x, const Eigen::Vector3d& a,
                                   const Eigen::Vector3d& b, const Eigen::Vector3d& c);

/// Closest points between segment [p0, p1] (p) and the solid triangle (a, b, c) (q); distance 0
/// when the segment crosses or touches the triangle.
ClosestPoints SegmentTriangleClosest(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1,
                                     const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                     const Eigen::Vector3d& c);

/// Closest points between segment [p0_R, p1_R] (p) and the solid rectangle
/// [-half_x, half_x] x [-half_y, half_y] x {0} of frame R (q); everything in frame R.
ClosestPoints SegmentRectangleClosest(const Eigen::Vector3d& p0_R, const Eigen::Vector3d& p1_R,
                                      double half_x, double half_y);

/// Closest points between the solid rectangle [-half_x, half_x] x [-half_y, half_y] x {0} of
/// frame R (p) and the solid triangle (a_R, b_R, c_R) (q); everything in frame R. Exact: the
/// minimum over every edge of either polygon against the other polygon.
ClosestPoints RectangleTriangleClosest(double half_x, double half_y, const Eigen::Vector3d& a_R,
                                       const Eigen::Vector3d& b_R, const Eigen::Vector3d& c_R);

/// Closest points between rectangle A ([-ax, ax] x [-ay, ay] x {0} of frame A, p) and rectangle B
/// (same form in frame B, placed by X_AB, q); results in frame A.
ClosestPoints RectangleRectangleClosest(double ax, double ay, const Eigen::Matrix3d& R_AB,
                                        const Eigen::Vector3d& p_AB, double bx, double by);

/// Distance (m) between segment [p0, p1] and the solid axis-aligned box [lo, hi] (0 when they
/// meet): the exact minimum of the convex, piecewise quadratic squared distance along the segment.
double SegmentBoxDistance(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1,
                          const Eigen::Vector3d& lo, const Eigen::Vector3d& hi);

/// Signed distance of a swept sphere of radius r around a core to a triangle whose core-triangle
/// closest points are `core` (p on the core, q on the triangle), with the triangle's unit
/// winding normal n (zero for a degenerate triangle) and the core's vertices (segment ends or
/// rectangle corners, same frame) for the depth estimate when the core touches the triangle.
struct SweptTriangleContact {
  Eigen::Vector3d p_S;  ///< point on the swept shape's surface (the deepest one when penetrating)
  Eigen::Vector3d p_T;  ///< point on the triangle
  Eigen::Vector3d n;    ///< triangle normal oriented towards the side of the shape's core
  double distance;      ///< signed: distance - r when the core is clear of the triangle; when the
                        ///< core touches it, -(r + the shortest push of the core off the
                        ///< triangle's plane along +-n) (an estimate, always < 0)
};
SweptTriangleContact SweptTriangleSignedDistance(const ClosestPoints& core, double radius,
                                                 const Eigen::Vector3d& n,
                                                 const Eigen::Vector3d* core_vertices,
                                                 int num_core_vertices);

}  // namespace graspsim::sim
