// Qhull on 6D wrench sets: the full hull (reference and complete evaluations) and the
// closest-facet search that builds only the part of the hull near the origin.

#include "planner/quality/wrench_hull.h"

#include <libqhull_r/qhull_ra.h>
#include <libqhullcpp/QhullQh.h>

#include <algorithm>
#include <cmath>
#include <csetjmp>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <memory>

namespace graspsim::planner {
namespace {

constexpr int kDim = 6;

// Builds the hull of num_points points as qh_new_qhull does, behind its own setjmp; returns 0
// or Qhull's exit code. Only plain C data lives in this frame (Qhull's longjmp lands here).
int BuildGuarded(qhT* qh, char* command, int num_points, double* coords) {
  int code = setjmp(qh->errexit);
  if (code != 0) {
    qh->NOerrexit = True;
    return code;
  }
  qh->NOerrexit = False;
  qh_initflags(qh, command);
  qh_init_B(qh, coords, num_points, kDim, False);
  qh_qhull(qh);
  qh_check_output(qh);
  qh_prepare_output(qh);
  qh->NOerrexit = True;
  return 0;
}

// One Qhull instance; frees everything on destruction. It is a libqhullcpp QhullQh so that
// either qh_fprintf works: libqhullcpp's (which a program linking libqhullcpp gets, and which
// requires a QhullQh) collects messages in the QhullQh, libqhull_r's writes them to ferr, here
// an in-memory stream. Either way they end up in ErrorText(), never on the terminal.
class QhullSession {
 public:
  QhullSession() : qh_(std::make_unique<orgQhull::QhullQh>()) {
    err_ = open_memstream(&err_text_, &err_size_);
    if (err_ != nullptr) {
      qh_->ferr = err_;
      qh_->qhmem.ferr = err_;
    }
  }
  ~QhullSession() {
    qh_.reset();  // frees Qhull's memory (QhullQh's destructor)
    if (err_ != nullptr) std::fclose(err_);
    std::free(err_text_);
  }
  QhullSession(const QhullSession&) = delete;
  QhullSession& operator=(const QhullSession&) = delete;

  qhT* qh() { return qh_.get(); }

  // Hull of the first num_points points of coords (kept alive by the caller) with the Qhull
  // options; returns Qhull's exit code (0 = success).
  int Run(const std::string& options, int num_points, double* coords) {
    if (err_ == nullptr) return qh_ERRmem;
    std::string command = "qhull " + options;
    std::vector<char> buffer(command.begin(), command.end());
    buffer.push_back('\0');
    return BuildGuarded(qh_.get(), buffer.data(), num_points, coords);
  }

  // The first line of Qhull's messages that names an error, else the first line.
  std::string ErrorText() {
    if (err_ == nullptr) return "out of memory for the qhull error stream";
    std::fflush(err_);
    std::string text = qh_->qhullMessage();
    if (err_text_ != nullptr) text.append(err_text_, err_size_);
    std::size_t start = 0;
    std::string first;
    while (start < text.size()) {
      std::size_t end = text.find('\n', start);
      if (end == std::string::npos) end = text.size();
      std::string line = text.substr(start, end - start);
      if (first.empty() && !line.empty()) first = line;
      if (line.find("error") != std::string::npos) return line;
      start = end + 1;
    }
    return first.empty() ? "qhull failed without a message" : first;
  }

 private:
  std::unique_ptr<orgQhull::QhullQh> qh_;
  FILE* err_ = nullptr;
  char* err_text_ = nullptr;
  std::size_t err_size_ = 0;
};

// min over facets of -offset (the origin's signed distance inside each facet).
double ScanEpsilon(qhT* qh, int* num_facets) {
  double epsilon = std::numeric_limits<double>::infinity();
  int count = 0;
  facetT* facet;
  FORALLfacets {
    if (facet->visible) continue;
    epsilon = std::min(epsilon, -facet->offset);
    ++count;
  }
  *num_facets = count;
  return epsilon;
}

// The facet nearest the origin (smallest -offset); nullptr when there is none.
facetT* ClosestFacet(qhT* qh) {
  facetT* best = nullptr;
  facetT* facet;
  FORALLfacets {
    if (facet->visible) continue;
    if (best == nullptr || facet->offset > best->offset) best = facet;
  }
  return best;
}

double Distance(const facetT* facet, const double* p) {
  double d = facet->offset;
  for (int k = 0; k < kDim; ++k) d += facet->normal[k] * p[k];
  return d;
}

// State of the closest-facet loop, kept in memory (not in registers) across a Qhull longjmp.
struct LoopState {
  double* coords;     // all points, row-major, kDim per point
  int num_points;
  char* used;         // 1 once a point was given to Qhull or found inside
  double tolerance;   // a point counts as beyond a facet when farther than this
  int completion;     // 0 never, 1 always, 2 if the settled epsilon is <= settle_tolerance
  double settle_tolerance;
  int completed;      // set when every point was added
  int num_added;
};

// Adds the point farthest beyond the closest facet until none is; then, if complete, every
// remaining point beyond some facet. Returns 0 or the Qhull exit code of a failure. Only plain C
// data lives in this frame, so Qhull's longjmp back to the setjmp below is well defined.
int RunClosestFacetLoop(qhT* qh, LoopState* state) {
  int code = setjmp(qh->errexit);
  if (code != 0) {
    qh->NOerrexit = True;
    return code;
  }
  qh->NOerrexit = False;
  for (;;) {
    facetT* closest = ClosestFacet(qh);
    if (closest == nullptr) break;
    int best = -1;
    double best_distance = state->tolerance;
    for (int i = 0; i < state->num_points; ++i) {
      if (state->used[i]) continue;
      double d = Distance(closest, state->coords + kDim * i);
      if (d > best_distance) {
        best_distance = d;
        best = i;
      }
    }
    if (best < 0) break;
    state->used[best] = 1;
    ++state->num_added;
    qh_addpoint(qh, state->coords + kDim * best, closest, False);
  }
  state->completed = 0;
  if (state->completion == 1 ||
      (state->completion == 2 && ClosestFacet(qh) != nullptr &&
       -ClosestFacet(qh)->offset <= state->settle_tolerance)) {
    state->completed = 1;
    for (int i = 0; i < state->num_points; ++i) {
      if (state->used[i]) continue;
      state->used[i] = 1;
      // the facet the point is farthest beyond (a point beyond none is inside)
      double* p = state->coords + kDim * i;
      facetT* best = nullptr;
      double best_distance = state->tolerance;
      facetT* facet;
      FORALLfacets {
        if (facet->visible) continue;
        double d = Distance(facet, p);
        if (d > best_distance) {
          best_distance = d;
          best = facet;
        }
      }
      if (best == nullptr) continue;
      ++state->num_added;
      qh_addpoint(qh, p, best, False);
    }
  }
  qh_check_output(qh);
  qh->NOerrexit = True;
  return 0;
}

// qh_getarea (sets qh->totvol) behind its own setjmp; returns 0 or Qhull's exit code.
int GetAreaGuarded(qhT* qh) {
  int code = setjmp(qh->errexit);
  if (code != 0) {
    qh->NOerrexit = True;
    return code;
  }
  qh->NOerrexit = False;
  qh_getarea(qh, qh->facet_list);
  qh->NOerrexit = True;
  return 0;
}

std::vector<double> Coordinates(const std::vector<Wrench>& wrenches) {
  std::vector<double> coords(wrenches.size() * kDim);
  for (std::size_t i = 0; i < wrenches.size(); ++i) {
    for (int k = 0; k < kDim; ++k) coords[kDim * i + k] = wrenches[i][k];
  }
  return coords;
}

}  // namespace

WrenchHull FullWrenchHull(const std::vector<Wrench>& wrenches, const std::string& options,
                          bool need_volume) {
  WrenchHull result;
  std::vector<double> coords = Coordinates(wrenches);
  QhullSession session;
  int code = session.Run(options, static_cast<int>(wrenches.size()), coords.data());
  if (code != 0) {
    result.error = session.ErrorText();
    return result;
  }
  qhT* qh = session.qh();
  result.epsilon = ScanEpsilon(qh, &result.num_facets);
  result.complete = true;
  result.num_points_used = static_cast<int>(wrenches.size());
  if (need_volume) {
    // qh_getarea reports errors through qh_errexit: guard it like qh_new_qhull does
    if (GetAreaGuarded(qh) != 0) {
      result.error = session.ErrorText();
      return result;
    }
    result.volume = qh->totvol;
  }
  result.ok = true;
  return result;
}

namespace {

// The full hull of the wrenches (Qhull "Q0", "Qt" if that fails), visit(n, offset) for each of
// its facets (outward unit normal n, n . w + offset = 0); false with *error set when Qhull fails.
template <class Visit>
bool ForEachFullHullFacet(const std::vector<Wrench>& wrenches, std::string* error, Visit visit) {
  std::vector<double> coords = Coordinates(wrenches);
  for (const char* options : {"Q0", "Qt"}) {
    QhullSession session;
    if (session.Run(options, static_cast<int>(wrenches.size()), coords.data()) != 0) {
      *error = session.ErrorText();
      continue;
    }
    qhT* qh = session.qh();
    facetT* facet;
    FORALLfacets {
      visit(Eigen::Map<const Eigen::Matrix<double, 6, 1>>(facet->normal), facet->offset);
    }
    error->clear();
    return true;
  }
  return false;
}

}  // namespace

double SubspaceInradius(const std::vector<Wrench>& wrenches,
                        const Eigen::Matrix<double, 6, Eigen::Dynamic>& basis, std::string* error) {
  double rho = std::numeric_limits<double>::infinity();
  const bool ok = ForEachFullHullFacet(wrenches, error, [&](const auto& n, double offset) {
    const double reach = (basis.transpose() * n).norm();
    if (reach > 1e-12) rho = std::min(rho, -offset / reach);
  });
  return ok ? rho : 0.0;
}

std::vector<double> RayScales(const std::vector<Wrench>& wrenches,
                              const std::vector<Wrench>& directions, std::string* error) {
  std::vector<double> scale(directions.size(), std::numeric_limits<double>::infinity());
  const bool ok = ForEachFullHullFacet(wrenches, error, [&](const auto& n, double offset) {
    const double inside = std::max(-offset, 0.0);
    for (std::size_t k = 0; k < directions.size(); ++k) {
      const double towards = n.dot(directions[k]);
      if (towards > 1e-15) scale[k] = std::min(scale[k], inside / towards);
    }
  });
  return ok ? scale : std::vector<double>{};
}

WrenchHull ClosestFacetWrenchHull(const std::vector<Wrench>& wrenches, bool merge,
                                  Completion completion, double tolerance, bool need_volume) {
  WrenchHull result;
  const int n = static_cast<int>(wrenches.size());
  // seed: the wrenches extreme along +-each axis, then (if those are flat) the wrench farthest
  // from their affine span until it is 6D, so Qhull's initial simplex exists
  std::vector<int> order;
  for (int k = 0; k < kDim; ++k) {
    int lo = 0;
    int hi = 0;
    for (int i = 1; i < n; ++i) {
      if (wrenches[i][k] < wrenches[lo][k]) lo = i;
      if (wrenches[i][k] > wrenches[hi][k]) hi = i;
    }
    order.push_back(lo);
    order.push_back(hi);
  }
  std::sort(order.begin(), order.end());
  order.erase(std::unique(order.begin(), order.end()), order.end());
  {
    // orthonormal basis of the seed's affine span (Gram-Schmidt on differences from order[0])
    std::vector<Wrench> basis;
    double scale = 0.0;
    for (const Wrench& w : wrenches) scale = std::max(scale, (w - wrenches[order[0]]).norm());
    const double flat = 1e-9 * std::max(scale, 1e-300);
    auto residual = [&](int i) {
      Wrench r = wrenches[i] - wrenches[order[0]];
      for (const Wrench& b : basis) r -= b.dot(r) * b;
      return r;
    };
    for (std::size_t j = 1; j < order.size(); ++j) {
      Wrench r = residual(order[j]);
      if (r.norm() > flat && static_cast<int>(basis.size()) < kDim) basis.push_back(r.normalized());
    }
    while (static_cast<int>(basis.size()) < kDim) {
      int best = -1;
      double best_norm = flat;
      for (int i = 0; i < n; ++i) {
        double norm = residual(i).norm();
        if (norm > best_norm) {
          best_norm = norm;
          best = i;
        }
      }
      if (best < 0) break;  // the whole set is flat: Qhull will say so
      basis.push_back(residual(best).normalized());
      if (std::find(order.begin(), order.end(), best) == order.end()) order.push_back(best);
    }
  }
  const int num_seed = static_cast<int>(order.size());
  std::vector<char> used(n, 0);
  for (int i : order) used[i] = 1;
  for (int i = 0; i < n; ++i) {
    if (!used[i]) order.push_back(i);
  }
  std::vector<double> coords(static_cast<std::size_t>(n) * kDim);
  for (int j = 0; j < n; ++j) {
    for (int k = 0; k < kDim; ++k) coords[kDim * j + k] = wrenches[order[j]][k];
  }
  std::fill(used.begin(), used.end(), 0);
  std::fill(used.begin(), used.begin() + num_seed, 1);

  QhullSession session;
  int code = session.Run(merge ? "" : "Q0", num_seed, coords.data());
  if (code != 0) {
    result.error = session.ErrorText();
    return result;
  }
  qhT* qh = session.qh();
  double scale = 0.0;
  for (double c : coords) scale = std::max(scale, std::abs(c));
  LoopState state{coords.data(), n,   used.data(),
                  std::max({2.0 * qh->DISTround, 2.0 * qh->MINvisible, 1e-14 * scale}),
                  completion == Completion::kNever ? 0 : (completion == Completion::kAlways ? 1 : 2),
                  tolerance, 0, 0};
  code = RunClosestFacetLoop(qh, &state);
  if (code != 0) {
    result.error = session.ErrorText();
    return result;
  }
  result.epsilon = ScanEpsilon(qh, &result.num_facets);
  result.complete = state.completed != 0;
  result.num_points_used = num_seed + state.num_added;
  if (result.complete && need_volume) {
    if (GetAreaGuarded(qh) != 0) {
      result.error = session.ErrorText();
      return result;
    }
    result.volume = qh->totvol;
  }
  result.ok = true;
  return result;
}

WrenchGauge::WrenchGauge(const std::vector<Wrench>& wrenches) : points_(wrenches) {
  if (wrenches.size() < kDim + 1) {
    error_ = "fewer than 7 wrenches";
    return;
  }
  std::vector<double> coords = Coordinates(wrenches);
  QhullSession session;
  if (session.Run("Qt", static_cast<int>(wrenches.size()), coords.data()) != 0) {
    error_ = session.ErrorText();
    return;
  }
  qhT* qh = session.qh();
  facetT* facet;
  FORALLfacets {
    if (facet->visible) continue;
    std::array<int, kDim> v{};
    int count = 0;
    vertexT* vertex;
    vertexT** vertexp;
    FOREACHvertex_(facet->vertices) {
      if (count < kDim) v[count] = qh_pointid(qh, vertex->point);
      ++count;
    }
    if (count != kDim) continue;  // (Qt makes every facet a simplex)
    normals_.push_back(Eigen::Map<const Wrench>(facet->normal));
    offsets_.push_back(facet->offset);
    vertices_.push_back(v);
  }
  if (offsets_.empty()) {
    error_ = "the wrench hull has no simplicial facets";
    return;
  }
  ok_ = true;
}

int WrenchGauge::ExitFacet(const Wrench& w, double* gauge) const {
  // the ray s w (s >= 0) inside the hull: s_in <= s <= s_out, over the facets it enters and
  // leaves by (a facet the origin lies beyond and w points further out of: it never enters)
  if (w.isZero()) return *gauge = 0, -1;
  int best = -1;
  double s_in = 0, s_out = std::numeric_limits<double>::infinity();
  for (std::size_t f = 0; f < offsets_.size(); ++f) {
    const double towards = normals_[f].dot(w), inside = -offsets_[f];
    if (towards > 0) {
      if (inside <= 0) return *gauge = -1, -1;
      if (inside < s_out * towards) s_out = inside / towards, best = static_cast<int>(f);
    } else if (inside < 0) {
      if (towards == 0) return *gauge = -1, -1;
      s_in = std::max(s_in, inside / towards);
    }
  }
  if (best < 0 || s_in > s_out * (1 + 1e-9)) return *gauge = -1, -1;
  *gauge = 1 / s_out;
  return best;
}

bool WrenchGauge::Reaches(const Wrench& w) const {
  double gauge = 0;
  ExitFacet(w, &gauge);
  return gauge >= 0;
}

double WrenchGauge::Gauge(const Wrench& w) const {
  double gauge = 0;
  ExitFacet(w, &gauge);
  return gauge;
}

Eigen::VectorXd WrenchGauge::Decompose(const Wrench& w) const {
  Eigen::VectorXd lambda = Eigen::VectorXd::Zero(static_cast<int>(points_.size()));
  double gauge = 0;
  if (ExitFacet(w, &gauge) < 0) return lambda;  // w = 0, or out of reach
  // the exit point w / gauge as a convex combination of the vertices of a facet it lies on:
  // among the facets of (nearly) the same gauge (Qt splits a flat facet into simplices), the one
  // whose barycentric weights are least negative
  const Wrench x = w / gauge;
  double best_min = -std::numeric_limits<double>::infinity();
  Eigen::Matrix<double, kDim, 1> best_mu = Eigen::Matrix<double, kDim, 1>::Zero();
  int best = -1;
  for (std::size_t f = 0; f < offsets_.size(); ++f) {
    if (!(-offsets_[f] > 0)) continue;
    const double g = normals_[f].dot(w) / -offsets_[f];
    if (g < gauge * (1 - 1e-9)) continue;
    Eigen::Matrix<double, kDim, kDim> V;
    for (int k = 0; k < kDim; ++k) V.col(k) = points_[vertices_[f][k]];
    const Eigen::Matrix<double, kDim, 1> mu = V.fullPivLu().solve(x);
    // (a degenerate simplex of a triangulated facet has no exact solution)
    if (!mu.allFinite() || (V * mu - x).norm() > 1e-9 * x.norm()) continue;
    if (mu.minCoeff() > best_min) {
      best_min = mu.minCoeff();
      best_mu = mu;
      best = static_cast<int>(f);
    }
    if (best_min >= -1e-12) break;
  }
  if (best < 0) return lambda;
  // rounding: no negative weights, the sum kept at the gauge
  best_mu = best_mu.cwiseMax(0.0);
  const double sum = best_mu.sum();
  if (sum > 0) best_mu /= sum;
  for (int k = 0; k < kDim; ++k) lambda[vertices_[best][k]] += gauge * best_mu[k];
  return lambda;
}

}  // namespace graspsim::planner
