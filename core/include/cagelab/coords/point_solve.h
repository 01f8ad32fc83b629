#pragma once
/// What the coordinate kernels that solve a small optimisation problem per point (maximum entropy,
/// maximum likelihood) share: the report of their Newton solves, the damped Newton iteration on a
/// 3-vector per vector lane, the cage in a frame of unit size, the values on and outside the cage,
/// the fallback for a point that does not converge, and the loop over the points.
///
/// Every such kernel works in the frame where the cage's bounding box is centred at the origin and has
/// diagonal 1 (Frame), so that all its tolerances are dimensionless and scaling the scene changes
/// nothing but rounding.
#include <Eigen/Core>
#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <mutex>
#include <string>
#include <vector>

#include "../aligned_storage.h"
#include "../closest_point.h"
#include "../mesh.h"
#include "../progress.h"
#include "../status.h"
#include "mean_value.h"
#include "parallel_blocks.h"
#include "point_lanes.h"

namespace cagelab {

/// How the per-point solves of a kernel went.
struct PointSolveReport {
  long points = 0, iterations = 0;  ///< points solved; total Newton iterations over all points
  int max_iterations = 0;           ///< most iterations any point took
  std::vector<long> failed;         ///< indices of points that did not converge (got the fallback), ascending
};

namespace point_solve_detail {

/// Bounds of one point's Newton solve. The iteration stops when |∇F| ≤ tolerance (dimensionless: in the
/// unit frame this is the linear precision error |Σ w_i c_i − x| in units of the cage's diagonal, up to
/// a factor near 1).
struct Limits {
  int max_iterations = 80;  ///< Newton steps
  int max_halvings = 60;    ///< step halvings of one line search
  double max_step = 10;     ///< a step moves λ by at most max_step · (1 + |λ|)
  double tolerance = 1e-13;
};

/// Points within this distance (in units of the cage's diagonal) of the cage take the values of their
/// closest point on it: the coordinates' boundary values, then exact to this distance.
constexpr double kOnCage = 1e-13;

/// The cage moved and scaled so that its bounding box is centred at the origin with diagonal 1.
struct Frame {
  Eigen::RowVector3d origin = Eigen::RowVector3d::Zero();
  double scale = 1;   ///< the cage's bounding-box diagonal
  Eigen::MatrixXd C;  ///< #C×3 cage vertices in the frame
  Eigen::MatrixXi F;  ///< #CF×3

  explicit Frame(const Mesh& cage) : F(cage.F) {
    const BoundingBox box = bounding_box(cage.V);
    origin = box.centre();
    scale = box.diagonal();
    C = (cage.V.rowwise() - origin) / scale;
  }
  /// V (#V×3) in the frame.
  Eigen::MatrixXd points(const Eigen::MatrixXd& V) const { return (V.rowwise() - origin) / scale; }
};

/// Empty, non-finite or out-of-range input: a message naming `what`, else success.
inline Status check_input(const char* what, const Eigen::MatrixXd& V, const Mesh& cage) {
  const std::string w(what);
  if (V.rows() == 0 || V.cols() != 3) return Status::error(w + ": no character vertices");
  if (cage.V.rows() == 0 || cage.V.cols() != 3 || cage.F.rows() == 0 || cage.F.cols() != 3)
    return Status::error(w + ": empty cage");
  if (!V.allFinite()) return Status::error(w + ": the character has non-finite coordinates");
  if (!cage.V.allFinite()) return Status::error(w + ": the cage has non-finite coordinates");
  for (Eigen::Index f = 0; f < cage.F.rows(); ++f)
    for (int k = 0; k < 3; ++k)
      if (cage.F(f, k) < 0 || cage.F(f, k) >= cage.V.rows())
        return Status::error(w + ": cage face " + std::to_string(f) + " uses vertex " + std::to_string(cage.F(f, k)) +
                             " (" + std::to_string(cage.V.rows()) + " vertices)");
  if (!(bbox_diagonal(cage.V) > 0)) return Status::error(w + ": the cage is a single point");
  return Status::success();
}

/// The closest point on the cage to a point: its face, barycentric coordinates in it, and distance.
struct CagePoint {
  long face = -1;
  double bary[3] = {1, 0, 0};
  double distance = std::numeric_limits<double>::infinity();
};

inline CagePoint closest_on_cage(const Frame& frame, const double* x) {
  const Eigen::Vector3d X(x[0], x[1], x[2]);
  CagePoint best;
  for (Eigen::Index f = 0; f < frame.F.rows(); ++f) {
    double bary[3];
    const double d2 =
        closest_point_on_triangle(X, frame.C.row(frame.F(f, 0)).transpose(), frame.C.row(frame.F(f, 1)).transpose(),
                                  frame.C.row(frame.F(f, 2)).transpose(), bary);
    if (d2 < best.distance) {
      best.distance = d2, best.face = static_cast<long>(f);
      std::copy(bary, bary + 3, best.bary);
    }
  }
  best.distance = std::sqrt(best.distance);
  return best;
}

/// Where a point lies, for the kernels' special cases.
enum class PointKind { Inside, OnCage, Outside };

/// A point the fast path flagged (near the cage, or a winding number `winding` not 1): on the cage when
/// its closest point is within kOnCage, else outside when the winding number is below ½, else inside.
inline PointKind classify(const Frame& frame, const double* x, double winding, CagePoint& closest) {
  closest = closest_on_cage(frame, x);
  if (closest.distance <= kOnCage) return PointKind::OnCage;
  return winding < 0.5 ? PointKind::Outside : PointKind::Inside;
}

/// The values of a point on the cage: the barycentric coordinates of its triangle (on a vertex its hat,
/// on an edge the edge's linear interpolation). Writes w[j·ld], j < #C.
inline void cage_point_weights(const Frame& frame, const CagePoint& p, double* w, long ld) {
  for (Eigen::Index j = 0; j < frame.C.rows(); ++j) w[j * ld] = 0.0;
  for (int k = 0; k < 3; ++k) w[frame.F(p.face, k) * ld] += p.bary[k];
}

/// The fallback of a point whose solve did not converge: its mean value coordinates, negative weights
/// set to 0 and the rest renormalised (non-negative, summing to 1; linearly precise where no weight was
/// negative, e.g. in convex cages). Writes w[j·ld]; `row` holds #C + mean_value_scratch_size(#CF).
inline void fallback_weights(const MeanValueCage& mvc, const double* x, double* w, long ld, double* row) {
  mean_value_point(mvc, x, row, row + mvc.nc);
  double sum = 0;
  for (long j = 0; j < mvc.nc; ++j) sum += std::max(0.0, row[j]);
  for (long j = 0; j < mvc.nc; ++j) w[j * ld] = std::max(0.0, row[j]) / sum;
}

/// What happened to each lane of a group of points.
enum class LaneResult { Solved, Failed, OnCage, Outside };

struct LaneOutcome {
  LaneResult result[kPointLanes];
  int iterations[kPointLanes];
  CagePoint closest[kPointLanes];  ///< for OnCage and Outside
  /// In: the λ each lane's solve starts from (the previous group's solution in the same lane: points
  /// with consecutive indices are mostly close). Out: the lane's solution, or 0 where there is none.
  alignas(64) double lam[3][kPointLanes] = {};
};

/// The first step of a group of points after the kernel's pass over the faces: the lanes in use that
/// the pass flagged (`near[l]`: possibly on the cage) or whose winding number (from the faces' solid
/// angles, `omega_sum[l]` / 4π) is not 1 are classified exactly; those on or outside the cage are
/// skipped by the solve (`skip[l]`, also set for the unused lanes) and recorded in `outcome`.
inline void classify_lanes(const Frame& frame, const PointLanes& pts, const bool* near, const double* omega_sum,
                           bool* skip, LaneOutcome& outcome) {
  for (int l = 0; l < kPointLanes; ++l) {
    skip[l] = l >= pts.m;
    outcome.result[l] = LaneResult::Solved;
    outcome.iterations[l] = 0;
    if (skip[l]) continue;
    const double w = omega_sum[l] * (1.0 / (4.0 * M_PI));
    if (!near[l] && std::abs(w - 1.0) <= 1e-6) continue;
    const double x[3] = {pts.x[l], pts.y[l], pts.z[l]};
    const PointKind k = classify(frame, x, w, outcome.closest[l]);
    if (k == PointKind::Inside) continue;
    skip[l] = true;
    outcome.result[l] = k == PointKind::OnCage ? LaneResult::OnCage : LaneResult::Outside;
  }
}

/// The last step: lanes solved but not converged become Failed.
inline void mark_failed(long m, const bool* converged, LaneOutcome& outcome) {
  for (long l = 0; l < m; ++l)
    if (outcome.result[l] == LaneResult::Solved && !converged[l]) outcome.result[l] = LaneResult::Failed;
}

/// Damped Newton on a smooth convex F: R³ → R ∪ {+∞} for kPointLanes independent problems at once.
/// `eval(lam, F, g, H)` evaluates, for every lane l, F, its gradient g[d][l] and Hessian H[k][l] (xx xy
/// xz yy yz zz) at lam[d][l]; lanes whose F is +∞ (or NaN) are outside F's domain. Lanes with
/// `skip[l]` are left alone. Starting from the λ in `lam` (or 0, see below), each lane
/// takes Newton steps (a gradient step where the Hessian is not positive definite; either capped in
/// length) with a backtracking line search (Armijo, step halved) until |g| ≤ tolerance. The lanes move
/// independently: every evaluation serves each lane's next need, a new step or a shorter trial of the
/// last one, so a group costs about as many evaluations as its slowest lane needs, not the sum over its
/// steps of the most halvings any lane needed. On return lam holds the last iterate, iterations[l] the
/// Newton steps taken and converged[l] whether the lane converged within the limits.
template <class Eval>
void newton_lanes(Eval&& eval, const Limits& limits, const bool* skip, double (*lam)[kPointLanes], int* iterations,
                  bool* converged) {
  constexpr int L = kPointLanes;
  constexpr double sigma = 1e-4;
  alignas(64) double F[L], g[3][L], H[6][L], Ft[L], gt[3][L], Ht[6][L], trial[3][L], dir[3][L], alpha[L], slope[L];
  bool active[L], fresh[L];
  int halvings[L];
  auto gnorm = [](const double(*v)[L], int l) {
    return std::sqrt(v[0][l] * v[0][l] + v[1][l] * v[1][l] + v[2][l] * v[2][l]);
  };
  // Lane l's iterate becomes the evaluated point (at, Fe, ge, He).
  auto adopt = [&](int l, const double(*at)[L], const double* Fe, const double(*ge)[L], const double(*He)[L]) {
    for (int d = 0; d < 3; ++d) lam[d][l] = at[d][l], g[d][l] = ge[d][l];
    for (int k = 0; k < 6; ++k) H[k][l] = He[k][l];
    F[l] = Fe[l];
  };
  // The start: the given λ, or 0 where F is infinite at it or its gradient is larger there than at 0
  // (λ comes from another point, which may be far away: from a λ near the edge of F's domain, a barrier,
  // a point can need many damped steps, where from 0 it would need a few).
  eval(lam, F, g, H);
  bool warm = false;
  for (int l = 0; l < L; ++l) warm = warm || (!skip[l] && (lam[0][l] != 0.0 || lam[1][l] != 0.0 || lam[2][l] != 0.0));
  if (warm) {
    alignas(64) double zero[3][L] = {};
    eval(zero, Ft, gt, Ht);
    for (int l = 0; l < L; ++l) {
      if (!skip[l] && !(std::isfinite(F[l]) && gnorm(g, l) <= gnorm(gt, l))) adopt(l, zero, Ft, gt, Ht);
    }
  }
  // active: still solving; fresh: just arrived at a new iterate (test it, then take a new direction).
  for (int l = 0; l < L; ++l) active[l] = fresh[l] = !skip[l], iterations[l] = halvings[l] = 0, converged[l] = false;
  for (;;) {
    bool any = false;
    for (int l = 0; l < L; ++l) {
      if (fresh[l]) {
        const double n = gnorm(g, l);
        if (n <= limits.tolerance)
          active[l] = fresh[l] = false, converged[l] = true;
        else if (iterations[l] >= limits.max_iterations || !(n < std::numeric_limits<double>::infinity()) ||
                 !std::isfinite(F[l]))
          active[l] = fresh[l] = false;
      }
      any = any || active[l];
    }
    if (!any) return;
      // The Newton direction of every fresh lane (a Cholesky factorisation of the 3×3 Hessian, branch
      // free); the gradient direction where the Hessian is not positive definite.
#pragma omp simd
    for (int l = 0; l < L; ++l) {
      const double a = H[0][l], b = H[1][l], c = H[2][l], e = H[3][l], f = H[4][l], h = H[5][l];
      const double scale = std::max(a, std::max(e, h));
      const double l11 = std::sqrt(std::max(a, 0.0)), i11 = 1.0 / (l11 > 0 ? l11 : 1.0);
      const double l21 = b * i11, l31 = c * i11, p22 = e - l21 * l21;
      const double l22 = std::sqrt(std::max(p22, 0.0)), i22 = 1.0 / (l22 > 0 ? l22 : 1.0);
      const double l32 = (f - l31 * l21) * i22, p33 = h - l31 * l31 - l32 * l32;
      const double l33 = std::sqrt(std::max(p33, 0.0)), i33 = 1.0 / (l33 > 0 ? l33 : 1.0);
      const double y1 = -g[0][l] * i11, y2 = (-g[1][l] - l21 * y1) * i22, y3 = (-g[2][l] - l31 * y1 - l32 * y2) * i33;
      const double n2 = y3 * i33, n1 = (y2 - l32 * n2) * i22, n0 = (y1 - l21 * n1 - l31 * n2) * i11;
      const double nn = n0 * n0 + n1 * n1 + n2 * n2;
      const bool pd = (a > 0) & (p22 > 1e-30 * scale) & (p33 > 1e-30 * scale) & (nn < 1e300);
      double d0 = pd ? n0 : -g[0][l], d1 = pd ? n1 : -g[1][l], d2 = pd ? n2 : -g[2][l];
      // Far from the solution (a Hessian almost singular, e.g. for a point near a cage vertex) the
      // Newton step can be orders of magnitude too long: its length is capped, relative to |λ|.
      const double len = std::sqrt(d0 * d0 + d1 * d1 + d2 * d2);
      const double cap =
          limits.max_step * (1.0 + std::sqrt(lam[0][l] * lam[0][l] + lam[1][l] * lam[1][l] + lam[2][l] * lam[2][l]));
      const double shrink = len > cap ? cap / len : 1.0;
      d0 *= shrink, d1 *= shrink, d2 *= shrink;
      const bool take = fresh[l];
      dir[0][l] = take ? d0 : dir[0][l], dir[1][l] = take ? d1 : dir[1][l], dir[2][l] = take ? d2 : dir[2][l];
      slope[l] = take ? g[0][l] * d0 + g[1][l] * d1 + g[2][l] * d2 : slope[l];
      alpha[l] = take ? 1.0 : alpha[l];
    }
    for (int l = 0; l < L; ++l) {
      if (fresh[l]) halvings[l] = 0, fresh[l] = false;
      for (int d = 0; d < 3; ++d) trial[d][l] = active[l] ? lam[d][l] + alpha[l] * dir[d][l] : lam[d][l];
    }
    eval(trial, Ft, gt, Ht);
    for (int l = 0; l < L; ++l) {
      if (!active[l]) continue;
      // Armijo's decrease, with room for the rounding of F; in the quadratic region near the solution
      // (Newton decrement below 1e-12) F's change is rounding, and a full step that reduces |g| is taken.
      const bool finite = std::isfinite(Ft[l]);
      const bool armijo = Ft[l] <= F[l] + sigma * alpha[l] * slope[l] + 4e-16 * std::abs(F[l]);
      const bool quadratic = alpha[l] == 1.0 && -slope[l] <= 1e-12 && gnorm(gt, l) < gnorm(g, l);
      if (finite && (armijo || quadratic)) {
        adopt(l, trial, Ft, gt, Ht);
        fresh[l] = true, ++iterations[l];
      } else if (++halvings[l] > limits.max_halvings) {
        active[l] = false, ++iterations[l];  // no acceptable step: stalled
      } else {
        alpha[l] *= 0.5;
      }
    }
  }
}

/// Totals over the threads of one kernel run.
struct Tally {
  std::atomic<long> iterations{0}, outside{0};
  std::atomic<int> max_iterations{0};
  std::mutex mutex;
  std::vector<long> failed;
};

/// Runs a per-point solve over V (#V×3) in groups of kPointLanes points on `threads` threads and
/// assembles W (#V×#C), the report and the Status. `solve_group(px, py, pz, m, out, ld, scratch, outcome)`
/// solves m ≤ kPointLanes points (in the unit frame) into rows [0, m) of out (column-major, leading
/// dimension ld) and says per lane what happened; this function then writes the cage values of the
/// points on or outside the cage and the fallback of the failed ones. `scratch_size` doubles of scratch
/// per thread. `name` starts every message.
template <class SolveGroup>
Status solve_points(const char* name, const Eigen::MatrixXd& V, const Frame& frame, long scratch_size,
                    Eigen::MatrixXd& W, const Progress& progress, int threads, PointSolveReport* report,
                    SolveGroup&& solve_group) {
  const Eigen::MatrixXd X = frame.points(V);
  const long nv = X.rows(), nc = frame.C.rows();
  const MeanValueCage mvc(frame.C, frame.F);
  Eigen::MatrixXd out;
  resize_uninitialized_huge(out, nv, nc);
  const int nthreads = resolve_thread_count(threads);
  std::vector<std::vector<double>> scratch(static_cast<size_t>(nthreads));
  Tally tally;
  const double* P = X.data();
  constexpr long block = 32;
  const bool done = parallel_blocks(
      nv, block, nthreads, progress,
      [&](long b, long e, int t) {
        auto& buf = scratch[static_cast<size_t>(t)];
        buf.resize(static_cast<size_t>(scratch_size + nc + mean_value_scratch_size(mvc.nf)));
        double* row = buf.data() + scratch_size;
        long iters = 0, outside = 0;
        int most = 0;
        std::vector<long> failed;
        LaneOutcome o;  // its λ carries each lane's solution to the next group of the block
        for (long v = b; v < e; v += kPointLanes) {
          const long m = std::min<long>(kPointLanes, e - v);
          solve_group(P + v, P + nv + v, P + 2 * nv + v, m, out.data() + v, nv, buf.data(), o);
          for (int l = 0; l < kPointLanes; ++l)
            if (l >= m || o.result[l] != LaneResult::Solved) o.lam[0][l] = o.lam[1][l] = o.lam[2][l] = 0.0;
          for (long l = 0; l < m; ++l) {
            const double x[3] = {P[v + l], P[nv + v + l], P[2 * nv + v + l]};
            double* w = out.data() + v + l;
            switch (o.result[l]) {
              case LaneResult::Solved:
                break;
              case LaneResult::Failed:
                fallback_weights(mvc, x, w, nv, row), failed.push_back(v + l);
                break;
              case LaneResult::Outside:
                ++outside;
                [[fallthrough]];
              case LaneResult::OnCage:
                cage_point_weights(frame, o.closest[l], w, nv);
                break;
            }
            iters += o.iterations[l];
            most = std::max(most, o.iterations[l]);
          }
        }
        tally.iterations += iters;
        tally.outside += outside;
        for (int cur = tally.max_iterations.load();
             most > cur && !tally.max_iterations.compare_exchange_weak(cur, most);) {
        }
        if (!failed.empty()) {
          std::lock_guard<std::mutex> lock(tally.mutex);
          tally.failed.insert(tally.failed.end(), failed.begin(), failed.end());
        }
      },
      kBlocksPerClaim);
  if (!done) return Status::error("cancelled");
  W.swap(out);
  std::sort(tally.failed.begin(), tally.failed.end());
  Status s = Status::success();
  if (tally.outside > 0)
    s.warnings.push_back(std::to_string(tally.outside.load()) + " of " + std::to_string(nv) +
                         " character vertices lie outside the cage; their " + name +
                         " are those of their closest point on the cage");
  if (!tally.failed.empty()) {
    std::string first;
    for (size_t i = 0; i < std::min<size_t>(5, tally.failed.size()); ++i)
      first += (i ? ", " : "") + std::to_string(tally.failed[i]);
    s.warnings.push_back(std::to_string(tally.failed.size()) + " of " + std::to_string(nv) + " character vertices (" +
                         first + (tally.failed.size() > 5 ? ", ..." : "") + ") did not converge to their " + name +
                         "; they got mean value coordinates with negative weights set to 0, renormalised");
  }
  if (report) {
    report->points = nv;
    report->iterations = tally.iterations.load();
    report->max_iterations = tally.max_iterations.load();
    report->failed = std::move(tally.failed);
  }
  return s;
}

}  // namespace point_solve_detail
}  // namespace cagelab
