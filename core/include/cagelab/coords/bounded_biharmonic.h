#pragma once
/// Bounded biharmonic weights (Jacobson, Baran, Popović, Sorkine: "Bounded Biharmonic Weights for Real-Time
/// Deformation", SIGGRAPH 2011) with the cage vertices as handles, solved on the harmonic grid
/// (harmonic.h) instead of a tetrahedral mesh.
///
///   Eigen::MatrixXd W;                                          // #V×#C
///   Status s = bounded_biharmonic_weights(character.V, cage, 64, W, progress);
///
/// Problem. On the grid nodes of the domain (the unknowns inside the cage and the Dirichlet nodes next to
/// them, harmonic.h) let L be the graph Laplacian of the 6-neighbourhood restricted to the domain, with a
/// lumped (uniform) mass. Each weight field w_j minimises ½ w_jᵀ LᵀL w_j (the paper's Q = L M⁻¹ L,
/// including the Laplacian rows of the boundary nodes, without which the minimiser would be harmonic)
/// with w_j = the hat function of cage vertex j at the Dirichlet nodes (the barycentric coordinates of
/// their closest cage point), subject to 0 ≤ w_j ≤ 1 and Σ_j w_j = 1 at every node.
///
/// Choice: the coupled problem (the constraints of all handles at once, which the paper mentions as the
/// exact alternative to per-handle bounded solves followed by normalisation), by ADMM: with x = z,
///   x-update  (Q + ρI) x_j = f_j + ρ (z_j − u_j)   for every handle, one shared operator;
///   z-update  z = projection of (α x + (1 − α) z + u) onto the simplex {z ≥ 0, Σ z = 1}, node by node;
///   u-update  u += α x + (1 − α) z_old − z (over-relaxation α).
/// The x-update is one step of block conjugate gradients (an inexact ADMM: the warm start from the
/// previous x makes one step enough), preconditioned by two V-cycles of one multigrid hierarchy of
/// A + √ρ I (A: the 7-point Laplacian of the unknowns), built once and shared by all handles and
/// threads; (A + √ρ I)² is spectrally close to LᵀL + ρI. ρ follows the lowest eigenvalue of A (a
/// Lanczos estimate): the thinner the domain in cells, the larger. Coarse to fine: on a grid of at
/// least 2·kBbwCoarsestGrid cells the start is the solution on the grid of half the cells
/// (interpolated, feasible), with the duals estimated from its gradient; the coarsest grid starts from
/// the harmonic solution (feasible). The supports' shapes, which the ADMM is slow to find, are then
/// found where an iteration costs an eighth, and the finest grid needs no harmonic solve. The result is z: every node's
/// weights are exactly on the simplex, so W ≥ 0, W ≤ 1 and rows sum to 1 after the trilinear interpolation (which is
/// then normalised). Cost: a harmonic solve on the coarsest grid, then per ADMM iteration and handle block two V-cycles
/// and one product with LᵀL (the step keeps (LᵀL + ρI) x up to date), and a simplex projection per node (tens of
/// iterations); memory: four copies of the fields (x, z, u and (LᵀL + ρI) x: #unknowns × #C doubles
/// each). Per-handle bounded solves would keep one copy but need an active set per handle (no shared
/// operator) and lose the partition of unity until normalised.
///
/// Properties: non-negative and bounded by 1 exactly, partition of unity exactly, the hat functions on
/// the cage to the grid's accuracy. Not linearly precise: W·C ≠ V at rest in general (the paper's
/// weights reproduce only constants); binding_layout.h deforms with W·C' like the other scalar types.
#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <numeric>
#include <string>
#include <vector>

#include "grid_weights.h"

namespace cagelab {

namespace bbw_detail {

using namespace grid_weights_detail;

constexpr const char* kBbwName = "bounded biharmonic weights";
constexpr int kBbwMaxIterations = 400;
constexpr double kBbwTolerance = 1.5e-4;
/// ADMM penalty ρ = kBbwRhoEigen · λ_min(A), A the 7-point Laplacian of the unknowns: LᵀL's eigenvalues
/// run from about λ_min(A)² to about 150, and ρ near their geometric mean converges in the fewest
/// iterations. λ_min(A) follows the domain's thickness in cells, not the grid's: a thin limb needs a
/// larger ρ than a round blob on the same grid.
constexpr double kBbwRhoEigen = 12.0;
constexpr double kBbwAlpha = 1.6;  ///< over-relaxation
/// Grids of fewer cells start from the harmonic fields, finer ones from the solution on half the cells.
constexpr int kBbwCoarsestGrid = 16;
constexpr double kBbwCoarseShare = 0.2;  ///< the progress bar's share of the coarser grids

/// Euclidean projection of v (n values) onto the probability simplex, in place (Held, Wolfe, Crowder;
/// only the entries above max − 1 can be positive, so only those are sorted).
inline void project_simplex(double* v, long n, std::vector<double>& scratch) {
  // Michelot's algorithm: the threshold τ of the kept entries, dropping those at or below it, until
  // none is dropped. τ starts above max − 1 and the mean bound, so that few entries are kept at all.
  double top = v[0], total = 0;
  for (long i = 0; i < n; ++i) top = std::max(top, v[i]), total += v[i];
  const double lower = std::max(top - 1.0, (total - 1.0) / double(n));
  scratch.clear();
  double sum = 0;
  for (long i = 0; i < n; ++i)
    if (v[i] > lower) scratch.push_back(v[i]), sum += v[i];
  double tau = (sum - 1.0) / double(scratch.size());
  for (;;) {
    size_t kept = 0;
    sum = 0;
    for (double x : scratch)
      if (x > tau) scratch[kept++] = x, sum += x;
    const bool stable = kept == scratch.size();
    scratch.resize(kept);
    if (stable || kept == 0) break;
    tau = (sum - 1.0) / double(kept);
  }
  for (long i = 0; i < n; ++i) v[i] = std::max(0.0, v[i] - tau);
}

/// The boundary rows of the domain Laplacian: E (#Dirichlet × #unknowns, +1 at a node's unknown
/// neighbours), and the constant part Cb (#Dirichlet × #C) of those rows from the hat values.
inline void boundary_rows(const HarmonicSystem& sys, SpMatR& E, Eigen::SparseMatrix<double>& Cb) {
  const Grid& g = sys.g;
  const std::vector<int> dir = dirichlet_index(sys);
  const long nD = long(sys.dir_node.size());
  std::vector<Eigen::Triplet<double, int>> te, tc;
  for (long d = 0; d < nD; ++d) {
    int i, j, k;
    g.coords(sys.dir_node[static_cast<size_t>(d)], i, j, k);
    const int nb[6][3] = {{i - 1, j, k}, {i + 1, j, k}, {i, j - 1, k}, {i, j + 1, k}, {i, j, k - 1}, {i, j, k + 1}};
    int degree = 0;
    auto hat = [&](long dd, double scale) {
      for (int q = 0; q < 3; ++q)
        tc.emplace_back(int(d), sys.CF(sys.dir_tri[static_cast<size_t>(dd)], q), scale * sys.dir_bary(dd, q));
    };
    for (const auto& c : nb) {
      if (c[0] < 0 || c[1] < 0 || c[2] < 0 || c[0] >= g.n[0] || c[1] >= g.n[1] || c[2] >= g.n[2]) continue;
      const long s = g.index(c[0], c[1], c[2]);
      if (sys.unk[static_cast<size_t>(s)] >= 0) {
        te.emplace_back(int(d), sys.unk[static_cast<size_t>(s)], 1.0);
        ++degree;
      } else if (dir[static_cast<size_t>(s)] >= 0) {
        hat(dir[static_cast<size_t>(s)], 1.0);
        ++degree;
      }
    }
    hat(d, -double(degree));
  }
  E.resize(nD, sys.unknowns());
  E.setFromTriplets(te.begin(), te.end());
  Cb.resize(nD, sys.nC);
  Cb.setFromTriplets(tc.begin(), tc.end());
}

/// An estimate of the lowest eigenvalue of the SPD matrix A: the lowest Ritz value of a Lanczos run from the constant
/// vector.
inline double lowest_eigenvalue(const SpMatR& A, int steps = 60) {
  const long n = A.rows();
  Eigen::VectorXd q = Eigen::VectorXd::Constant(n, 1.0 / std::sqrt(double(n))), prev = Eigen::VectorXd::Zero(n), w;
  std::vector<double> a, b;
  double beta = 0;
  for (int i = 0; i < steps; ++i) {
    w.noalias() = A * q;
    w -= beta * prev;
    a.push_back(q.dot(w));
    w -= a.back() * q;
    beta = w.norm();
    if (!(beta > 1e-12 * std::abs(a.back()))) break;
    b.push_back(beta);
    prev.swap(q);
    q = w / beta;
  }
  const long m = long(a.size());
  Eigen::MatrixXd T = Eigen::MatrixXd::Zero(m, m);
  for (long i = 0; i < m; ++i) {
    T(i, i) = a[static_cast<size_t>(i)];
    if (i + 1 < m) T(i, i + 1) = T(i + 1, i) = b[static_cast<size_t>(i)];
  }
  return Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(T, Eigen::EigenvaluesOnly).eigenvalues()[0];
}

/// Adds columns j0 … j0 + cols − 1 of the sparse F (#unknowns × #C), times `scale`, to the block B.
inline void add_columns(const Eigen::SparseMatrix<double>& F, long j0, long cols, double scale, Block<K>& B) {
  for (long c = 0; c < cols; ++c)
    for (Eigen::SparseMatrix<double>::InnerIterator e(F, j0 + c); e; ++e) B(e.row(), c) += scale * e.value();
}

/// The ADMM on the grid; X holds the start on entry (the harmonic fields, or with `warm` a coarser
/// grid's solution) and the weights (z) on return.
inline Status bbw_admm(const HarmonicSystem& sys, const SpMatR& A, Fields& X, Status& result, const Progress& progress,
                       int threads, const GridSolverSettings& settings, bool warm) {
  const long nU = sys.unknowns(), nC = sys.nC, nblk = handle_blocks(nC);
  const int max_iter = settings.max_iterations > 0 ? settings.max_iterations : kBbwMaxIterations;
  const double tol = settings.tolerance > 0 ? settings.tolerance : kBbwTolerance;
  const double rho = kBbwRhoEigen * lowest_eigenvalue(A);
  const double alpha = kBbwAlpha;
  SpMatR E;
  Eigen::SparseMatrix<double> Cb;
  boundary_rows(sys, E, Cb);
  const SpMatR Et = E.transpose();
  // f = Aᵀ r − Eᵀ c: the linear term of ½‖A x − r‖² + ½‖E x + c‖².
  const Eigen::SparseMatrix<double> F = Eigen::SparseMatrix<double>(A) * sys.R - Eigen::SparseMatrix<double>(Et) * Cb;
  Multigrid mg;  // one sweep: with one CG step per x-update a cheaper V-cycle serves as well
  const Status ms = shifted_multigrid(sys, A, std::sqrt(rho), 1, kBbwName, mg);
  if (!ms) return ms;
  const int solvers = int(std::min<long>(threads, nblk));
  // Per solving thread: the V-cycle's and the step's scratch, and the products' temporaries.
  struct XWork {
    MgWork<K> mg;
    StepWork<K> step;
    Block<K> B, A_P, E_P, Et_E_P, mid;
  };
  std::vector<XWork> xw;
  for (int t = 0; t < solvers; ++t) xw.push_back({MgWork<K>(mg), {}, {}, {}, {}, {}, {}});
  const auto apply = [&](XWork& w, const Block<K>& P, Block<K>& QP) {  // QP = (LᵀL + ρI) P
    w.A_P.noalias() = A * P;
    QP.noalias() = A * w.A_P;
    w.E_P.noalias() = E * P;
    w.Et_E_P.noalias() = Et * w.E_P;
    QP += w.Et_E_P + rho * P;
  };
  Fields QX = zero_fields(nU, nC);  // (LᵀL + ρI) X, kept up to date by the descent steps
  for_handle_blocks(nC, solvers, [&](long blk, int worker) {
    apply(xw[static_cast<size_t>(worker)], X[static_cast<size_t>(blk)], QX[static_cast<size_t>(blk)]);
  });
  Fields Z = X, U = zero_fields(nU, nC);
  // From a coarser grid's solution: the scaled dual for which x = z solves the x-update, u = −∇E(z) / ρ
  // = (f − LᵀL z) / ρ, reduced to its normal-cone part at z (the multipliers' estimate: equal on a
  // node's positive weights, at most that on its zeros), so that the first z-update keeps the supports.
  if (warm)
    for_handle_blocks(nC, solvers, [&](long blk, int) {
      const size_t b = static_cast<size_t>(blk);
      U[b] = X[b] - QX[b] / rho;
      add_columns(F, blk * K, std::min<long>(K, nC - blk * K), 1.0 / rho, U[b]);
    });
  if (warm)
    parallel_blocks(nU, 512, threads, {}, [&](long u0, long u1, int) {
      std::vector<double> z(static_cast<size_t>(nC)), g(static_cast<size_t>(nC));
      for (long n = u0; n < u1; ++n) {
        gather_node(Z, n, nC, z.data());
        gather_node(U, n, nC, g.data());
        double c = 0;
        int m = 0;
        for (long j = 0; j < nC; ++j)
          if (z[j] > 0) c += g[j], ++m;
        c = m ? c / m : 0;
        for (long j = 0; j < nC; ++j) g[j] = z[j] > 0 ? c : std::min(g[j], c);
        scatter_node(U, n, nC, g.data());
      }
    });
  // Residual sums per chunk of nodes (not per thread): the results do not depend on the thread count.
  constexpr long chunk = 512;
  std::vector<double> primal_part(static_cast<size_t>((nU + chunk - 1) / chunk)), dual_part(primal_part.size());
  const auto iterate = [&] {
    // x-update, block by block of handles.
    for_handle_blocks(nC, solvers, [&](long blk, int worker) {
      XWork& w = xw[static_cast<size_t>(worker)];
      const size_t b = static_cast<size_t>(blk);
      const long j0 = blk * K, cols = std::min<long>(K, nC - j0);
      w.B.noalias() = rho * (Z[b] - U[b]);
      add_columns(F, j0, cols, 1.0, w.B);
      descent_step<K>([&](const Block<K>& P, Block<K>& QP) { apply(w, P, QP); },
                      [&](const Block<K>& R, Block<K>& Zp) {
                        vcycle<K>(mg, R, w.mid, w.mg);
                        vcycle<K>(mg, w.mid, Zp, w.mg);
                      },
                      w.B, X[b], QX[b], w.step);
    });
    // z- and u-updates, node by node: a node's values are the rows of the K-wide blocks, in order.
    parallel_blocks(nU, chunk, threads, {}, [&](long u0, long u1, int) {
      std::vector<double> v(static_cast<size_t>(nC)), zn(static_cast<size_t>(nC)), scratch;
      scratch.reserve(static_cast<size_t>(nC));
      double p = 0, d = 0;
      for (long n = u0; n < u1; ++n) {
        for (long b = 0, j = 0; b < nblk; ++b) {
          const double *x = X[static_cast<size_t>(b)].data() + n * K, *z = Z[static_cast<size_t>(b)].data() + n * K,
                       *u = U[static_cast<size_t>(b)].data() + n * K;
          for (int c = 0; c < K && j < nC; ++c, ++j) v[j] = alpha * x[c] + (1 - alpha) * z[c] + u[c];
        }
        std::copy(v.begin(), v.end(), zn.begin());
        project_simplex(zn.data(), nC, scratch);
        for (long b = 0, j = 0; b < nblk; ++b) {
          const double* x = X[static_cast<size_t>(b)].data() + n * K;
          double *z = Z[static_cast<size_t>(b)].data() + n * K, *u = U[static_cast<size_t>(b)].data() + n * K;
          for (int c = 0; c < K && j < nC; ++c, ++j) {
            p += (x[c] - zn[j]) * (x[c] - zn[j]);
            d += (zn[j] - z[c]) * (zn[j] - z[c]);
            u[c] = v[j] - zn[j];
            z[c] = zn[j];
          }
        }
      }
      primal_part[static_cast<size_t>(u0 / chunk)] = p;
      dual_part[static_cast<size_t>(u0 / chunk)] = d;
    });
    return std::make_pair(std::accumulate(primal_part.begin(), primal_part.end(), 0.0),
                          std::accumulate(dual_part.begin(), dual_part.end(), 0.0));
  };
  if (!admm_iterations(kBbwName, max_iter, tol, rho, double(nU) * double(nC), warm ? 0.15 : 0.3, progress, result,
                       iterate))
    return Status::error("cancelled");
  X = std::move(Z);
  return Status::success();
}

}  // namespace bbw_detail

/// Solves the bounded biharmonic weights of `cage` (cage.V #C×3, cage.F #CF×3, closed) on a grid of
/// `grid` cells along the longest side of its bounding box (harmonic_grid_min … harmonic_grid_max) into
/// `out`, to interpolate with harmonic_interpolate. Warnings (an open cage, a cage thinner than a cell
/// everywhere, an optimisation that did not converge within settings.max_iterations) come back in the
/// Status. Fails, leaving `out` untouched, on a bad cage or grid, running out of memory, or when
/// cancelled through `progress` (message "cancelled"). `threads` ≤ 0: all hardware threads.
inline Status bbw_grid_solve(const Mesh& cage, int grid, HarmonicGrid& out, const Progress& progress = {},
                             int threads = 0, const GridSolverSettings& settings = {}) {
  using namespace bbw_detail;
  // Coarse to fine: the solution on the grid of half the cells is the start, so that the supports'
  // shapes, slow for the ADMM to find, are found where an iteration costs an eighth.
  const int coarse_grid = grid / 2;
  if (coarse_grid < kBbwCoarsestGrid || check_harmonic_cage(cage, grid, kBbwName).ok == false)
    return grid_solve(cage, grid, kBbwName, 0.3, out, progress, threads,
                      [&](HarmonicSystem& sys, const SpMatR& A, Fields& X, Status& result) {
                        return bbw_admm(sys, A, X, result, progress, threads, settings, false);
                      });
  HarmonicGrid coarse;
  const Progress coarse_progress = [&](double f) { return report(progress, kBbwCoarseShare * f); };
  GridSolverSettings coarse_settings = settings;
  coarse_settings.max_iterations = kBbwMaxIterations;
  const Status cs = bbw_grid_solve(cage, coarse_grid, coarse, coarse_progress, threads, coarse_settings);
  if (!cs) return cs;
  const Progress fine_progress = [&](double f) {
    return report(progress, kBbwCoarseShare + (1 - kBbwCoarseShare) * f);
  };
  return grid_solve(
      cage, grid, kBbwName, 0.15, out, fine_progress, threads,
      [&](HarmonicSystem& sys, const SpMatR& A, Fields& X, Status& result) {
        return bbw_admm(sys, A, X, result, fine_progress, threads, settings, true);
      },
      &coarse);
}

/// Bounded biharmonic weights W (#V×#C) of the points V (#V×3) in the cage (see bbw_grid_solve): W ≥ 0,
/// W ≤ 1, rows sum to 1; the hat functions on the cage to the grid's accuracy; not linearly precise.
/// Points outside the cage or where it is thinner than a cell get the closest cage point's values (a
/// warning counts them). Fails like bbw_grid_solve, or on empty / non-finite points, leaving W untouched.
inline Status bounded_biharmonic_weights(const Eigen::MatrixXd& V, const Mesh& cage, int grid, Eigen::MatrixXd& W,
                                         const Progress& progress = {}, int threads = 0,
                                         const GridSolverSettings& settings = {}) {
  return grid_weights_detail::solve_and_interpolate(V, bbw_detail::kBbwName, W, [&](HarmonicGrid& solved) {
    return bbw_grid_solve(cage, grid, solved, progress, threads, settings);
  });
}

}  // namespace cagelab
