#include "hand/hand_skin.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <variant>

#include "hand/kinematics.h"
#include "sim/error.h"
#include "sim/iso_surface.h"

namespace graspsim::hand {
namespace {

using Eigen::Isometry3d;
using Eigen::Matrix3d;
using Eigen::Vector3d;
using Eigen::Vector3i;

// A link shape ready for many distance queries: the inverse of its pose and its core (a segment
// along z of half length hz, or a rectangle of half extents hx, hy in the xy plane).
struct Core {
  Matrix3d R_SW;
  Vector3d p_SW;
  double hx = 0, hy = 0, hz = 0, radius = 0;
  int link = 0;

  double Distance(const Vector3d& p_W) const {
    const Vector3d p = R_SW * p_W + p_SW;
    const Vector3d c(std::clamp(p.x(), -hx, hx), std::clamp(p.y(), -hy, hy),
                     std::clamp(p.z(), -hz, hz));
    return (p - c).norm() - radius;
  }
};

Core MakeCore(const sim::ConvexShape& shape, const Isometry3d& X_WS, int link) {
  Core core;
  const Isometry3d X_SW = X_WS.inverse();
  core.R_SW = X_SW.linear();
  core.p_SW = X_SW.translation();
  core.link = link;
  if (const auto* capsule = std::get_if<sim::Capsule>(&shape)) {
    core.radius = capsule->radius();
    core.hz = capsule->half_length();
  } else {
    const sim::Rss& rss = std::get<sim::Rss>(shape);
    core.radius = rss.radius();
    core.hx = rss.half_x();
    core.hy = rss.half_y();
  }
  return core;
}

std::vector<Core> PlacedCores(const HandModel& hand, const Isometry3d& X_WH,
                              const Eigen::VectorXd& q) {
  std::vector<Core> cores;
  for (const PlacedShape& placed : ShapePoses(hand, LinkPoses(hand, X_WH, q)))
    cores.push_back(
        MakeCore(hand.links()[placed.link].shapes[placed.shape].shape, placed.X_WS, placed.link));
  return cores;
}

// Polynomial smooth minimum (Quilez): equals min(a, b) when |a - b| >= k, at most k / 4 below it.
double SmoothMin(double a, double b, double k) {
  const double h = std::max(k - std::abs(a - b), 0.0) / k;
  return std::min(a, b) - 0.25 * k * h * h;
}

// Shape pairs that blend: shapes of one link, of a bone and its parent bone, and of two bones
// hanging from the root (the metacarpals form one palm).
std::vector<std::pair<int, int>> BlendPairs(const HandModel& hand, const std::vector<Core>& cores) {
  std::vector<std::pair<int, int>> pairs;
  for (int i = 0; i < static_cast<int>(cores.size()); ++i) {
    for (int j = i + 1; j < static_cast<int>(cores.size()); ++j) {
      const int a = cores[i].link, b = cores[j].link;
      const bool family = a == b || hand.ParentBone(a) == b || hand.ParentBone(b) == a;
      const bool palm = a != 0 && b != 0 && hand.ParentBone(a) == 0 && hand.ParentBone(b) == 0;
      if (family || palm) pairs.emplace_back(i, j);
    }
  }
  return pairs;
}

// World bounds of a shape's surface.
void GrowBounds(const Core& core, Vector3d& lo, Vector3d& hi) {
  const Matrix3d R_WS = core.R_SW.transpose();
  const Vector3d p_WS = -R_WS * core.p_SW;
  for (int c = 0; c < 8; ++c) {
    const Vector3d corner_S((c & 1 ? 1 : -1) * core.hx, (c & 2 ? 1 : -1) * core.hy,
                            (c & 4 ? 1 : -1) * core.hz);
    const Vector3d p = R_WS * corner_S + p_WS;
    lo = lo.cwiseMin(p - Vector3d::Constant(core.radius));
    hi = hi.cwiseMax(p + Vector3d::Constant(core.radius));
  }
}

void CheckParams(const SkinParams& p) {
  if (!(std::isfinite(p.cell_m) && p.cell_m > 0 && std::isfinite(p.blend_m) && p.blend_m >= 0 &&
        std::isfinite(p.offset_m) && p.offset_m >= 0)) {
    std::ostringstream s;
    s << "skin parameters should have cell > 0, blend >= 0 and offset >= 0 (were " << p.cell_m
      << ", " << p.blend_m << " and " << p.offset_m << " m)";
    throw InputError(s.str());
  }
}

}  // namespace

double ShapeSignedDistance(const sim::ConvexShape& shape, const Isometry3d& X_WS,
                           const Vector3d& p_W) {
  return MakeCore(shape, X_WS, 0).Distance(p_W);
}

sim::TriangleMesh HandSkin(const HandModel& hand, const Isometry3d& X_WH, const Eigen::VectorXd& q,
                           const SkinParams& params) {
  CheckParams(params);
  const std::vector<Core> cores = PlacedCores(hand, X_WH, q);
  if (cores.empty()) return {};
  const std::vector<std::pair<int, int>> pairs =
      params.blend_m > 0 ? BlendPairs(hand, cores) : std::vector<std::pair<int, int>>{};
  const double k = params.blend_m, cell = params.cell_m, level = params.offset_m;

  // the grid: every shape's bounds padded so that the boundary samples are all outside
  Vector3d lo = Vector3d::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (const Core& core : cores) GrowBounds(core, lo, hi);
  const double pad = level + 2 * cell;
  lo -= Vector3d::Constant(pad);
  hi += Vector3d::Constant(pad);
  sim::ScalarGrid grid;
  grid.origin = lo;
  grid.cell = cell;
  for (int a = 0; a < 3; ++a) grid.size[a] = static_cast<int>(std::ceil((hi[a] - lo[a]) / cell)) + 1;
  constexpr double kMaxSamples = 5e7;
  if (double(grid.size.x()) * grid.size.y() * grid.size.z() > kMaxSamples) {
    std::ostringstream s;
    s << "skin grid too fine for this hand (was " << grid.size.transpose() << " samples at cell "
      << cell << " m, expected at most " << kMaxSamples << ")";
    throw InputError(s.str());
  }
  grid.values.assign(static_cast<std::size_t>(grid.size.prod()), 0.0);

  // blocks of kBlock^3 samples evaluate only the shapes that can decide a value near the
  // surface there: a farther shape is at least `band` away, which is more than the blend radius
  // beyond any value that matters, so dropping it changes neither sign nor interpolated position
  constexpr int kBlock = 8;
  const double band = level + 3 * cell + 1.25 * k;
  const double half_diagonal = 0.5 * (kBlock - 1) * cell * std::sqrt(3.0);
  const int n = static_cast<int>(cores.size());
  std::vector<char> near(n);
  std::vector<double> d(n);
  for (int bk = 0; bk < grid.size.z(); bk += kBlock) {
    for (int bj = 0; bj < grid.size.y(); bj += kBlock) {
      for (int bi = 0; bi < grid.size.x(); bi += kBlock) {
        const Vector3i end(std::min(bi + kBlock, grid.size.x()), std::min(bj + kBlock, grid.size.y()),
                           std::min(bk + kBlock, grid.size.z()));
        const Vector3d centre = grid.origin + cell * (Vector3d(bi, bj, bk) +
                                                      0.5 * (kBlock - 1) * Vector3d::Ones());
        std::vector<int> active;
        for (int s = 0; s < n; ++s) {
          near[s] = cores[s].Distance(centre) - half_diagonal < band;
          if (near[s]) active.push_back(s);
        }
        std::vector<std::pair<int, int>> blends;
        for (const auto& [a, b] : pairs)
          if (near[a] && near[b]) blends.emplace_back(a, b);
        for (int kk = bk; kk < end.z(); ++kk) {
          for (int jj = bj; jj < end.y(); ++jj) {
            for (int ii = bi; ii < end.x(); ++ii) {
              const Vector3d p = grid.point(ii, jj, kk);
              double f = band;
              for (const int s : active) f = std::min(f, d[s] = cores[s].Distance(p));
              for (const auto& [a, b] : blends) f = std::min(f, SmoothMin(d[a], d[b], k));
              grid.values[grid.index(ii, jj, kk)] = f;
            }
          }
        }
      }
    }
  }
  return sim::IsoSurface(grid, level);
}

std::vector<int> NearestLinks(const HandModel& hand, const Isometry3d& X_WH, const Eigen::VectorXd& q,
                              const std::vector<Vector3d>& p_W) {
  const std::vector<Core> cores = PlacedCores(hand, X_WH, q);
  std::vector<int> links(p_W.size(), 0);
  for (std::size_t v = 0; v < p_W.size(); ++v) {
    double best = std::numeric_limits<double>::infinity();
    for (const Core& core : cores) {
      const double dist = core.Distance(p_W[v]);
      if (dist < best) {
        best = dist;
        links[v] = core.link;
      }
    }
  }
  return links;
}

}  // namespace graspsim::hand
