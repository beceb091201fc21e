#include "sim/primitive_distance.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace graspsim::sim {
namespace {

using Eigen::Vector3d;

double Clamp01(double x) { return std::clamp(x, 0.0, 1.0); }

ClosestPoints Make(const Vector3d& p, const Vector3d& q) { return {p, q, (p - q).norm()}; }

// keeps the nearer of two results (the first one on ties, so results are deterministic)
void KeepNearer(ClosestPoints& best, const ClosestPoints& candidate) {
  if (candidate.distance < best.distance) best = candidate;
}

// swaps the roles of the two sets
ClosestPoints Swapped(const ClosestPoints& c) { return {c.q, c.p, c.distance}; }

std::array<Vector3d, 4> RectangleCorners(double hx, double hy) {
  return {Vector3d(-hx, -hy, 0), Vector3d(hx, -hy, 0), Vector3d(hx, hy, 0), Vector3d(-hx, hy, 0)};
}

}  // namespace

ClosestPoints PointSegmentClosest(const Vector3d& x, const Vector3d& a, const Vector3d& b) {
  const Vector3d ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0 ? Clamp01((x - a).dot(ab) / len2) : 0.0;
  return Make(x, a + t * ab);
}

ClosestPoints PointRectangleClosest(const Vector3d& x_R, double hx, double hy) {
  return Make(x_R, Vector3d(std::clamp(x_R.x(), -hx, hx), std::clamp(x_R.y(), -hy, hy), 0.0));
}

ClosestPoints SegmentSegmentClosest(const Vector3d& p0, const Vector3d& p1, const Vector3d& q0,
                                    const Vector3d& q1) {
  // the closest pair is either interior to both segments (the common perpendicular of their
  // lines, only when they are not parallel) or has an end point of one of them
  const Vector3d d1 = p1 - p0;
  const Vector3d d2 = q1 - q0;
  const double a = d1.squaredNorm();
  const double e = d2.squaredNorm();
  if (a > 0.0 && e > 0.0) {
    const Vector3d r = p0 - q0;
    const double b = d1.dot(d2);
    const double c = d1.dot(r);
    const double f = d2.dot(r);
    const double denom = a * e - b * b;
    // well-conditioned only when the lines are at least 1e-7 rad apart; closer to parallel the
    // end points below are exact to within the (negligible) skew
    if (denom > 1e-14 * a * e) {
      const double s = (b * f - c * e) / denom;
      const double t = (a * f - b * c) / denom;
      if (s >= 0.0 && s <= 1.0 && t >= 0.0 && t <= 1.0) return Make(p0 + s * d1, q0 + t * d2);
    }
  }
  ClosestPoints best = PointSegmentClosest(p0, q0, q1);
  KeepNearer(best, PointSegmentClosest(p1, q0, q1));
  KeepNearer(best, Swapped(PointSegmentClosest(q0, p0, p1)));
  KeepNearer(best, Swapped(PointSegmentClosest(q1, p0, p1)));
  return best;
}

ClosestPoints PointTriangleClosest(const Vector3d& x, const Vector3d& a, const Vector3d& b,
                                   const Vector3d& c) {
  // Ericson 5.1.5: Voronoi regions of the vertices, then edges, then the face
  const Vector3d ab = b - a;
  const Vector3d ac = c - a;
  const Vector3d ax = x - a;
  const double d1 = ab.dot(ax);
  const double d2 = ac.dot(ax);
  if (d1 <= 0.0 && d2 <= 0.0) return Make(x, a);
  const Vector3d bx = x - b;
  const double d3 = ab.dot(bx);
  const double d4 = ac.dot(bx);
  if (d3 >= 0.0 && d4 <= d3) return Make(x, b);
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) {
    const double den = d1 - d3;
    if (den > 0.0) return Make(x, a + (d1 / den) * ab);
  }
  const Vector3d cx = x - c;
  const double d5 = ab.dot(cx);
  const double d6 = ac.dot(cx);
  if (d6 >= 0.0 && d5 <= d6) return Make(x, c);
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) {
    const double den = d2 - d6;
    if (den > 0.0) return Make(x, a + (d2 / den) * ac);
  }
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0) {
    const double den = (d4 - d3) + (d5 - d6);
    if (den > 0.0) return Make(x, b + ((d4 - d3) / den) * (c - b));
  }
  const double sum = va + vb + vc;
  if (!(sum > 0.0)) {
    // degenerate (zero-area) triangle: it is the union of its edges
    ClosestPoints best = PointSegmentClosest(x, a, b);
    KeepNearer(best, PointSegmentClosest(x, b, c));
    KeepNearer(best, PointSegmentClosest(x, c, a));
    return best;
  }
  const double v = vb / sum;
  const double w = vc / sum;
  return Make(x, a + v * ab + w * ac);
}

ClosestPoints SegmentTriangleClosest(const Vector3d& p0, const Vector3d& p1, const Vector3d& a,
                                     const Vector3d& b, const Vector3d& c) {
  // a crossing of the triangle's plane inside the triangle: distance 0
  const Vector3d n = (b - a).cross(c - a);
  const double h0 = n.dot(p0 - a);
  const double h1 = n.dot(p1 - a);
  if (((h0 <= 0.0 && h1 >= 0.0) || (h0 >= 0.0 && h1 <= 0.0)) && h0 != h1) {
    const Vector3d x = p0 + (h0 / (h0 - h1)) * (p1 - p0);
    if (n.dot((b - a).cross(x - a)) >= 0.0 && n.dot((c - b).cross(x - b)) >= 0.0 &&
        n.dot((a - c).cross(x - c)) >= 0.0) {
      return {x, x, 0.0};
    }
  }
  // otherwise the closest pair involves an end point or a triangle edge
  ClosestPoints best = PointTriangleClosest(p0, a, b, c);
  KeepNearer(best, PointTriangleClosest(p1, a, b, c));
  KeepNearer(best, SegmentSegmentClosest(p0, p1, a, b));
  KeepNearer(best, SegmentSegmentClosest(p0, p1, b, c));
  KeepNearer(best, SegmentSegmentClosest(p0, p1, c, a));
  return best;
}

ClosestPoints SegmentRectangleClosest(const Vector3d& p0_R, const Vector3d& p1_R, double half_x,
                                      double half_y) {
  const double z0 = p0_R.z();
  const double z1 = p1_R.z();
  if (((z0 <= 0.0 && z1 >= 0.0) || (z0 >= 0.0 && z1 <= 0.0)) && z0 != z1) {
    const Vector3d x = p0_R + (z0 / (z0 - z1)) * (p1_R - p0_R);
    if (std::abs(x.x()) <= half_x && std::abs(x.y()) <= half_y) {
      const Vector3d on_plane(x.x(), x.y(), 0.0);
      return {on_plane, on_plane, 0.0};
    }
  }
  ClosestPoints best = PointRectangleClosest(p0_R, half_x, half_y);
  KeepNearer(best, PointRectangleClosest(p1_R, half_x, half_y));
  const auto corners = RectangleCorners(half_x, half_y);
  for (int i = 0; i < 4; ++i) {
    KeepNearer(best, SegmentSegmentClosest(p0_R, p1_R, corners[i], corners[(i + 1) % 4]));
  }
  return best;
}

ClosestPoints RectangleTriangleClosest(double half_x, double half_y, const Vector3d& a_R,
                                       const Vector3d& b_R, const Vector3d& c_R) {
  const auto corners = RectangleCorners(half_x, half_y);
  // rectangle edges against the triangle (p on the rectangle)
  ClosestPoints best = SegmentTriangleClosest(corners[0], corners[1], a_R, b_R, c_R);
  for (int i = 1; i < 4 && best.distance > 0.0; ++i) {
    KeepNearer(best, SegmentTriangleClosest(corners[i], corners[(i + 1) % 4], a_R, b_R, c_R));
  }
  // triangle edges against the rectangle (p on the triangle: swap)
  const std::array<const Vector3d*, 3> tri{&a_R, &b_R, &c_R};
  for (int i = 0; i < 3 && best.distance > 0.0; ++i) {
    KeepNearer(best, Swapped(SegmentRectangleClosest(*tri[i], *tri[(i + 1) % 3], half_x, half_y)));
  }
  return best;
}

ClosestPoints RectangleRectangleClosest(double ax, double ay, const Eigen::Matrix3d& R_AB,
                                        const Eigen::Vector3d& p_AB, double bx, double by) {
  // edges of B (in A) against rectangle A
  const auto corners_B = RectangleCorners(bx, by);
  std::array<Vector3d, 4> corners_B_A;
  for (int i = 0; i < 4; ++i) corners_B_A[i] = R_AB * corners_B[i] + p_AB;
  ClosestPoints best = Swapped(SegmentRectangleClosest(corners_B_A[0], corners_B_A[1], ax, ay));
  for (int i = 1; i < 4 && best.distance > 0.0; ++i) {
    KeepNearer(best,
               Swapped(SegmentRectangleClosest(corners_B_A[i], corners_B_A[(i + 1) % 4], ax, ay)));
  }
  // edges of A (in B) against rectangle B, mapped back to A
  const Eigen::Matrix3d R_BA = R_AB.transpose();
  const auto corners_A = RectangleCorners(ax, ay);
  for (int i = 0; i < 4 && best.distance > 0.0; ++i) {
    const ClosestPoints c_B = SegmentRectangleClosest(
        R_BA * (corners_A[i] - p_AB), R_BA * (corners_A[(i + 1) % 4] - p_AB), bx, by);
    if (c_B.distance < best.distance) {
      best = {R_AB * c_B.p + p_AB, R_AB * c_B.q + p_AB, c_B.distance};
    }
  }
  return best;
}

double SegmentBoxDistance(const Vector3d& p0, const Vector3d& p1, const Vector3d& lo,
                          const Vector3d& hi) {
  // f(t) = |p(t) - clamp(p(t), lo, hi)|^2 is convex and C1; its derivative is piecewise linear
  // with breaks where p(t) crosses a face plane, so the root lies between the two nearest breaks
  // of opposite slope and linear interpolation there is exact
  const Vector3d d = p1 - p0;
  auto excess = [&](double t, int i) {
    const double x = p0[i] + t * d[i];
    return x < lo[i] ? x - lo[i] : (x > hi[i] ? x - hi[i] : 0.0);
  };
  auto squared = [&](double t) {
    double f = 0.0;
    for (int i = 0; i < 3; ++i) f += excess(t, i) * excess(t, i);
    return f;
  };
  auto slope = [&](double t) {
    double g = 0.0;
    for (int i = 0; i < 3; ++i) g += excess(t, i) * d[i];
    return g;
  };
  double ta = 0.0, ga = slope(0.0);
  if (ga >= 0.0) return std::sqrt(squared(0.0));
  double tb = 1.0, gb = slope(1.0);
  if (gb <= 0.0) return std::sqrt(squared(1.0));
  for (int i = 0; i < 3; ++i) {
    if (d[i] == 0.0) continue;
    for (const double bound : {lo[i], hi[i]}) {
      const double t = (bound - p0[i]) / d[i];
      if (!(t > ta && t < tb)) continue;
      const double g = slope(t);
      if (g < 0.0) {
        ta = t;
        ga = g;
      } else if (g > 0.0) {
        tb = t;
        gb = g;
      } else {
        return std::sqrt(squared(t));
      }
    }
  }
  return std::sqrt(squared(ta - ga * (tb - ta) / (gb - ga)));
}

SweptTriangleContact SweptTriangleSignedDistance(const ClosestPoints& core, double radius,
                                                 const Vector3d& n, const Vector3d* core_vertices,
                                                 int num_core_vertices) {
  SweptTriangleContact out;
  out.p_T = core.q;
  if (core.distance > 0.0) {
    // the core is clear of the triangle: exact signed distance of the swept sphere
    const Vector3d dir = (core.p - core.q) / core.distance;
    out.p_S = core.p - radius * dir;
    out.distance = core.distance - radius;
    if (n.squaredNorm() == 0.0) {
      out.n = dir;
    } else {
      // orient the face normal towards the core (winding normal when the core is in the plane)
      out.n = n.dot(dir) < -1e-9 ? Vector3d(-n) : n;
    }
    return out;
  }
  // the core touches the triangle: push it off the triangle's plane the shorter way
  const Vector3d normal = n.squaredNorm() == 0.0 ? Vector3d::UnitZ() : n;
  double lowest = 0.0;   // most negative height (<= 0)
  double highest = 0.0;  // most positive height (>= 0)
  int lowest_index = 0;
  int highest_index = 0;
  for (int i = 0; i < num_core_vertices; ++i) {
    const double h = normal.dot(core_vertices[i] - core.q);
    if (h < lowest) {
      lowest = h;
      lowest_index = i;
    }
    if (h > highest) {
      highest = h;
      highest_index = i;
    }
  }
  const bool push_up = -lowest <= highest;
  const double push = push_up ? -lowest : highest;
  out.n = push_up ? normal : Vector3d(-normal);
  const Vector3d deepest =
      push == 0.0 ? core.p : core_vertices[push_up ? lowest_index : highest_index];
  out.p_S = deepest - radius * out.n;
  out.distance = -(radius + push);
  return out;
}

}  // namespace graspsim::sim
