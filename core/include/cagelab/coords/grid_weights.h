#pragma once
/// What the coordinate types optimised on the harmonic grid share (bounded_biharmonic.h,
/// local_barycentric.h): the grid, its classification and its Dirichlet values come from harmonic.h
/// (HarmonicSystem); the harmonic fields are the optimisers' start; the fields live per block of
/// kHandleBlock handles (#unknowns × K, the layout the multigrid solves in), and a node's values across
/// all handles are gathered from the blocks for the per-node projections; the solved fields end in a
/// HarmonicGrid, interpolated at points by harmonic_interpolate (trilinear, with the closest-point
/// values outside the cage and where it is thinner than a cell).
#include <Eigen/Core>
#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <string>
#include <utility>
#include <vector>

#include "harmonic.h"

namespace cagelab {

/// Limits of the grid optimisers; 0 takes the type's default.
struct GridSolverSettings {
  int max_iterations = 0;  ///< ADMM iterations before giving up (with a warning)
  double tolerance = 0;    ///< RMS of the primal and dual residuals at which the ADMM stops
};

namespace grid_weights_detail {

using namespace harmonic_detail;
constexpr int K = kHandleBlock;
using Fields = std::vector<Block<K>>;  ///< one #unknowns × K block per K handles

inline long handle_blocks(long nC) { return (nC + K - 1) / K; }

inline Fields zero_fields(long nU, long nC) {
  return Fields(static_cast<size_t>(handle_blocks(nC)), Block<K>::Zero(nU, K));
}

/// Runs fn(blk, worker) for every handle block on `threads` threads.
template <class Fn>
inline void for_handle_blocks(long nC, int threads, Fn&& fn) {
  parallel_blocks(handle_blocks(nC), 1, threads, {}, [&](long b, long e, int worker) {
    for (long blk = b; blk < e; ++blk) fn(blk, worker);
  });
}

/// Runs fn(u0, u1, worker) over chunks of the unknowns on `threads` threads.
template <class Fn>
inline void for_node_chunks(long nU, int threads, Fn&& fn) {
  parallel_blocks(nU, 512, threads, {}, fn);
}

/// Node u's values of all nC handles (v, #C) from the blocks, and back.
inline void gather_node(const Fields& X, long u, long nC, double* v) {
  for (long j = 0; j < nC; ++j) v[j] = X[static_cast<size_t>(j / K)](u, j % K);
}
inline void scatter_node(Fields& X, long u, long nC, const double* v) {
  for (long j = 0; j < nC; ++j) X[static_cast<size_t>(j / K)](u, j % K) = v[j];
}

/// The grid of `grid` cells and its harmonic fields, the optimisers' start (X, clamped to [0, 1]);
/// `A` keeps the 7-point Laplacian of the unknowns. Progress in [0, f1]. Warnings go to `result`.
inline Status grid_start(const Mesh& cage, int grid, HarmonicSystem& sys, SpMatR& A, Fields& X, Status& result,
                         const Progress& progress, int threads, const std::string& what, double f1) {
  Status s = harmonic_system(cage, grid, sys, result, progress, threads, what);
  if (!s) return s;
  A = sys.A;
  X = zero_fields(sys.unknowns(), sys.nC);
  return solve_handles(
      sys, result, progress, threads,
      [&](long blk, long, long, const Block<K>& Xb) { X[static_cast<size_t>(blk)] = Xb; }, what, 0.15, f1);
}

/// The multigrid hierarchy of A + shift·I on the unknowns of `sys`, with `sweeps` smoothing sweeps.
inline Status shifted_multigrid(const HarmonicSystem& sys, const SpMatR& A, double shift, int sweeps,
                                const std::string& what, Multigrid& mg) {
  SpMatR shifted = A;
  for (long u = 0; u < sys.unknowns(); ++u) shifted.coeffRef(u, u) += shift;
  // The shift keeps the coarse levels well conditioned: coarsen further, so that the LDLT solve, run in
  // every V-cycle, stays cheap.
  build_multigrid(sys.g, std::vector<long>(sys.unk_node), std::move(shifted), mg, 500);
  if (mg.coarse.info() != Eigen::Success)
    return Status::error(what + ": the coarse grid system could not be factorised");
  mg.sweeps = sweeps;
  return Status::success();
}

/// Moves the solved fields into `out` (the system without its operators).
inline void finish_grid(HarmonicSystem& sys, Fields& X, int grid, const std::string& what, HarmonicGrid& out) {
  HarmonicGrid hg;
  sys.A = SpMatR();
  sys.R = Eigen::SparseMatrix<double>();
  hg.system = std::move(sys);
  hg.X = std::move(X);
  hg.grid = grid;
  hg.name = what;
  out = std::move(hg);
}

/// The hat value of Dirichlet node d for each handle of block `blk` (#Dirichlet × K).
inline Block<K> dirichlet_values(const HarmonicSystem& sys, long blk) {
  const long nD = long(sys.dir_node.size());
  Block<K> B = Block<K>::Zero(nD, K);
  for (long d = 0; d < nD; ++d)
    for (int q = 0; q < 3; ++q) {
      const long j = sys.CF(sys.dir_tri[static_cast<size_t>(d)], q) - blk * K;
      if (j >= 0 && j < K) B(d, j) += sys.dir_bary(d, q);
    }
  return B;
}

/// node → Dirichlet number, -1 for the others.
inline std::vector<int> dirichlet_index(const HarmonicSystem& sys) {
  std::vector<int> dir(static_cast<size_t>(sys.g.size()), -1);
  for (size_t d = 0; d < sys.dir_node.size(); ++d) dir[static_cast<size_t>(sys.dir_node[d])] = int(d);
  return dir;
}

/// "…did not converge…" for an ADMM that ran out of iterations.
inline std::string unconverged_warning(const std::string& what, int iterations, double primal, double dual,
                                       double tol) {
  char text[160];
  std::snprintf(text, sizeof text, " iterations (primal and dual residuals %.2g and %.2g, tolerance %.2g)", primal,
                dual, tol);
  return what + ": the optimisation did not converge in " + std::to_string(iterations) + text +
         "; the weights are those of the last iteration";
}

/// The share of an ADMM done, for progress bars: the larger of the iterations' share of the limit and
/// the residual's way (on a log scale) from its first value to the tolerance, never going back.
struct AdmmProgress {
  double first = 0, done = 0;
  double fraction(int it, int max_iter, double residual, double tol) {
    if (!(first > 0) && residual > 0) first = std::max(residual, tol * 1.0001);
    double f = double(it) / max_iter;
    if (residual > 0 && first > tol) f = std::max(f, std::log(first / residual) / std::log(first / tol));
    done = std::clamp(std::max(done, f), 0.0, 1.0);
    return done;
  }
};

/// The outer loop of a grid type's ADMM: up to `max_iter` calls of iterate(), each one iteration that
/// returns the sums of the squared primal and dual changes over the count fields' values, until both
/// residuals (RMS; the dual one times ρ) are below `tol`. Progress runs from `base` to 1 by the
/// residuals' fall; running out of iterations adds a warning naming `what` to `result`. False when
/// cancelled.
template <class Iterate>
inline bool admm_iterations(const char* what, int max_iter, double tol, double rho, double count, double base,
                            const Progress& progress, Status& result, Iterate&& iterate) {
  double primal = 0, dual = 0;
  AdmmProgress bar;
  for (int it = 0; it < max_iter; ++it) {
    if (!report(progress, base + (1 - base) * bar.fraction(it, max_iter, std::max(primal, dual), tol))) return false;
    const std::pair<double, double> sums = iterate();
    primal = std::sqrt(sums.first / count);
    dual = rho * std::sqrt(sums.second / count);
    if (primal < tol && dual < tol) return true;
  }
  result.warnings.push_back(unconverged_warning(what, max_iter, primal, dual, tol));
  return true;
}

/// The frame of a grid type's solve: checks, the grid and its harmonic start (progress up to
/// `start_end`), then optimise(sys, A, X, result) on the fields (skipped without unknowns), into `out`.
template <class Optimise>
inline Status grid_solve(const Mesh& cage, int grid, const std::string& what, double start_end, HarmonicGrid& out,
                         const Progress& progress, int& threads, Optimise&& optimise) {
  Status s = check_harmonic_cage(cage, grid, what);
  if (!s) return s;
  threads = resolve_thread_count(threads);
  try {
    Status result;
    HarmonicSystem sys;
    SpMatR A;
    Fields X;
    s = grid_start(cage, grid, sys, A, X, result, progress, threads, what, start_end);
    if (!s) return s;
    if (sys.unknowns() > 0) {
      s = optimise(sys, A, X, result);
      if (!s) return s;
    }
    if (!report(progress, 1.0)) return Status::error("cancelled");
    finish_grid(sys, X, grid, what, out);
    return result;
  } catch (const std::bad_alloc&) {
    return Status::error(what + ": out of memory (grid " + std::to_string(grid) + ")");
  }
}

/// W (#V×#C) at the points V from the fields `solve` leaves in a HarmonicGrid; the warnings of both.
template <class Solve>
inline Status solve_and_interpolate(const Eigen::MatrixXd& V, const std::string& what, Eigen::MatrixXd& W,
                                    Solve&& solve) {
  Status s = check_harmonic_points(V, what);
  if (!s) return s;
  HarmonicGrid solved;
  s = solve(solved);
  if (!s) return s;
  Eigen::MatrixXd Wv;
  Status t = harmonic_interpolate(solved, V, Wv);
  if (!t) return t;
  for (std::string& w : t.warnings) s.warnings.push_back(std::move(w));
  W.swap(Wv);
  return s;
}

}  // namespace grid_weights_detail

}  // namespace cagelab
