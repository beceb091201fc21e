#pragma once
// Convex hulls of 6D wrench sets with Qhull (reentrant API, one qhT per call, so any number of
// threads may compute hulls at once). Plain values in, plain values out; Qhull stays in the .cpp.

#include <Eigen/Core>
#include <array>
#include <string>
#include <vector>

namespace graspsim::planner {

/// A wrench [force; torque / torque_scale] (force components in N per unit normal force).
using Wrench = Eigen::Matrix<double, 6, 1>;

/// What a hull computation found. Facet hyperplanes are n . w + offset = 0 with outward unit
/// normal n, so -offset is the signed distance of the origin inside the facet.
struct WrenchHull {
  bool ok = false;           ///< false: Qhull failed, `error` says why (nothing else is valid)
  double epsilon = 0.0;      ///< min over the facets inspected of -offset
  bool complete = false;     ///< every input point was given to Qhull (epsilon over all facets)
  double volume = 0.0;       ///< hull volume, when complete and requested
  int num_facets = 0;        ///< facets of the final hull
  int num_points_used = 0;   ///< input points Qhull saw
  std::string error;         ///< Qhull's first error line when !ok
};

/// Full hull of all wrenches with the Qhull options `options` (e.g. "Qt" or "Q0"), then a scan of
/// every facet; the volume only when need_volume. Never throws on Qhull failure (ok = false).
WrenchHull FullWrenchHull(const std::vector<Wrench>& wrenches, const std::string& options,
                          bool need_volume);

/// Full hull (Qhull "Q0", "Qt" if that fails) of the wrenches, then min over its facets of
/// -offset / |basis^T n| (facets with basis^T n = 0 skipped): for a hull containing the origin,
/// the largest rho with basis * e inside the hull for every |e| <= rho. Sets *error and returns
/// 0 when Qhull fails.
double SubspaceInradius(const std::vector<Wrench>& wrenches,
                        const Eigen::Matrix<double, 6, Eigen::Dynamic>& basis, std::string* error);

/// Full hull (Qhull "Q0", "Qt" if that fails) of the wrenches, then for each direction w_k the
/// largest s >= 0 with s w_k inside the hull: min over facets with n . w_k > 0 of -offset / n . w_k
/// (+infinity for a zero direction). Meaningful for a hull holding the origin (a force-closure
/// grasp); 0 for directions whose ray leaves at once. Sets *error and returns an empty vector when
/// Qhull fails.
std::vector<double> RayScales(const std::vector<Wrench>& wrenches,
                              const std::vector<Wrench>& directions, std::string* error);

/// When ClosestFacetWrenchHull goes on to the full hull.
enum class Completion {
  kNever,          ///< stop once the closest facet is settled (no volume)
  kAlways,         ///< always build the full hull (epsilon over all facets, volume possible)
  kIfNotPositive,  ///< build the full hull only if the settled epsilon is <= tolerance
};

/// Closest-facet search: starts from the hull of a few extreme wrenches and adds, while the
/// facet nearest the origin has wrenches beyond it, the farthest of those, until that facet is a
/// facet of the full hull. If the result's epsilon is > 0 it equals the full hull's epsilon (the
/// small hull lies inside the full one, so the full one's closest facet cannot be nearer); if
/// it is <= 0 the origin is not inside the full hull (that facet separates it) and the value is
/// an upper bound of the full hull's epsilon. When `completion` asks for it, every remaining
/// wrench is then added, so epsilon is over all facets and the volume can be computed
/// (need_volume). Points within `tolerance` of a facet count as on it.
/// `merge` selects Qhull's default merging (C-0, Qx) instead of "Q0". Never throws on Qhull
/// failure (ok = false).
WrenchHull ClosestFacetWrenchHull(const std::vector<Wrench>& wrenches, bool merge,
                                  Completion completion, double tolerance, bool need_volume);

/// The grasp's least-force decomposition of a wrench: the full hull (Qhull "Qt", simplicial
/// facets) of the wrenches w_k, kept to write any wrench w as a non-negative combination
/// sum_k lambda_k w_k = w with the least sum of weights: the linear program min sum lambda,
/// lambda >= 0 (6 rows), whose value is the hull's gauge of w, solved on the facet through which
/// the ray along w leaves the hull (at most 6 weights are non-zero). With friction-cone edge
/// wrenches of unit normal force (FrictionConeWrenches), the weights are the contacts' forces
/// along their cone edges and the sum is the least total normal force that exerts w: the
/// grasp-force optimisation of a force-closure grasp (Kerr & Roth 1986, Int J Robot Res 4(4):3,
/// linearised). Thread-safe once built.
class WrenchGauge {
 public:
  /// Builds the hull. ok() is false (and error() says why) when Qhull fails (fewer than 7
  /// wrenches, or all of them in a hyperplane).
  explicit WrenchGauge(const std::vector<Wrench>& wrenches);
  bool ok() const { return ok_; }
  const std::string& error() const { return error_; }
  /// Whether w is a non-negative combination of the wrenches (always, when the origin is
  /// strictly inside the hull: force closure). Requires ok().
  bool Reaches(const Wrench& w) const;
  /// The least sum of weights that exerts w (0 for w = 0); -1 when w is out of reach. Requires
  /// ok().
  double Gauge(const Wrench& w) const;
  /// The weights, one per wrench given to the constructor, >= 0, with sum_k lambda_k w_k = w
  /// (to rounding) and sum_k lambda_k = Gauge(w); all 0 for w = 0 or out of reach. Requires
  /// ok().
  Eigen::VectorXd Decompose(const Wrench& w) const;

 private:
  // the facet the ray along w leaves by and its gauge (-1 for w = 0)
  int ExitFacet(const Wrench& w, double* gauge) const;
  std::vector<Wrench> points_;
  std::vector<Wrench> normals_;               // outward unit normals
  std::vector<double> offsets_;               // n . x + offset = 0 (< 0: the origin inside)
  std::vector<std::array<int, 6>> vertices_;  // each facet's 6 vertices (point indices)
  bool ok_ = false;
  std::string error_;
};

}  // namespace graspsim::planner
