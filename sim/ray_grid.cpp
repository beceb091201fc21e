#include "sim/ray_grid.h"

#include <algorithm>
#include <cmath>

namespace graspsim::sim {

using Eigen::Vector3d;

std::optional<double> RayTriangle(const Vector3d& o, const Vector3d& d, const Vector3d& a,
                                  const Vector3d& b, const Vector3d& c) {
  const Vector3d e1 = b - a, e2 = c - a;
  const Vector3d pv = d.cross(e2);
  const double det = e1.dot(pv);
  if (std::abs(det) < 1e-300) return std::nullopt;
  const double inv = 1.0 / det;
  const Vector3d tv = o - a;
  const double u = tv.dot(pv) * inv;
  if (u < -1e-12 || u > 1 + 1e-12) return std::nullopt;
  const Vector3d qv = tv.cross(e1);
  const double v = d.dot(qv) * inv;
  if (v < -1e-12 || u + v > 1 + 1e-12) return std::nullopt;
  const double t = e2.dot(qv) * inv;
  if (t < 0) return std::nullopt;
  return t;
}

ParallelRays::ParallelRays(const TriangleMesh& mesh, const Vector3d& d)
    : mesh_(mesh), d_(d) {
  const int n_tri = static_cast<int>(mesh.triangles.size());
  if (n_tri == 0) return;
  u_ = d_.unitOrthogonal();
  v_ = d_.normalized().cross(u_);
  // each triangle's bounds across the ray, grown by more than the rounding of these dot products
  // and RayTriangle's 1e-12 barycentric slack, so that no hit is lost to the binning
  std::vector<Eigen::Vector4d> box(n_tri);  // lo u, lo v, hi u, hi v
  double glo_u = 1e300, glo_v = 1e300, ghi_u = -1e300, ghi_v = -1e300;
  for (int t = 0; t < n_tri; ++t) {
    double lu = 1e300, lv = 1e300, hu = -1e300, hv = -1e300, scale = 0;
    for (int k = 0; k < 3; ++k) {
      const Vector3d& x = mesh.vertices[mesh.triangles[t][k]];
      const double a = x.dot(u_), b = x.dot(v_);
      lu = std::min(lu, a), hu = std::max(hu, a), lv = std::min(lv, b), hv = std::max(hv, b);
      scale = std::max(scale, x.cwiseAbs().maxCoeff());
    }
    const double pad = 1e-9 * (scale + (hu - lu) + (hv - lv)) + 1e-300;
    box[t] = Eigen::Vector4d(lu - pad, lv - pad, hu + pad, hv + pad);
    glo_u = std::min(glo_u, box[t][0]), glo_v = std::min(glo_v, box[t][1]);
    ghi_u = std::max(ghi_u, box[t][2]), ghi_v = std::max(ghi_v, box[t][3]);
  }
  n_ = std::max(1, static_cast<int>(std::sqrt(static_cast<double>(n_tri))));
  lo_u_ = glo_u, lo_v_ = glo_v;
  inv_u_ = n_ / std::max(ghi_u - glo_u, 1e-300);
  inv_v_ = n_ / std::max(ghi_v - glo_v, 1e-300);
  // two passes: count per cell, then fill (one flat array)
  std::vector<int> count(static_cast<std::size_t>(n_) * n_ + 1, 0);
  for (int pass = 0; pass < 2; ++pass) {
    if (pass == 1) {
      start_.assign(count.size(), 0);
      for (std::size_t c = 1; c < count.size(); ++c) start_[c] = start_[c - 1] + count[c - 1];
      index_.assign(start_.back(), 0);
      std::fill(count.begin(), count.end(), 0);
    }
    for (int t = 0; t < n_tri; ++t) {
      for (int i = CellU(box[t][0]); i <= CellU(box[t][2]); ++i) {
        for (int j = CellV(box[t][1]); j <= CellV(box[t][3]); ++j) {
          const std::size_t c = static_cast<std::size_t>(i) * n_ + j;
          if (pass == 1) index_[start_[c] + count[c]] = t;
          ++count[c];
        }
      }
    }
  }
}

int ParallelRays::CellU(double a) const {
  return std::clamp(static_cast<int>((a - lo_u_) * inv_u_), 0, n_ - 1);
}
int ParallelRays::CellV(double b) const {
  return std::clamp(static_cast<int>((b - lo_v_) * inv_v_), 0, n_ - 1);
}

std::span<const int> ParallelRays::Candidates(const Vector3d& o) const {
  if (n_ == 0) return {};
  const double a = o.dot(u_), b = o.dot(v_);
  if ((a - lo_u_) * inv_u_ < 0 || (a - lo_u_) * inv_u_ > n_ || (b - lo_v_) * inv_v_ < 0 ||
      (b - lo_v_) * inv_v_ > n_) {
    return {};  // beside every triangle's bounds
  }
  const std::size_t c = static_cast<std::size_t>(CellU(a)) * n_ + CellV(b);
  return std::span<const int>(index_.data() + start_[c], index_.data() + start_[c + 1]);
}

std::optional<double> ParallelRays::Cast(const Vector3d& o) const {
  std::optional<double> best;
  for (const int k : Candidates(o)) {
    const Eigen::Vector3i& f = mesh_.triangles[k];
    const std::optional<double> t =
        RayTriangle(o, d_, mesh_.vertices[f[0]], mesh_.vertices[f[1]], mesh_.vertices[f[2]]);
    if (t && (!best || *t < *best)) best = t;
  }
  return best;
}

}  // namespace graspsim::sim
