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
/// threads; (A + √ρ I)² is spectrally close to LᵀL + ρI. The start is
/// the harmonic solution (feasible). The result is z: every node's weights are exactly on the simplex,
/// so W ≥ 0, W ≤ 1 and rows sum to 1 after the trilinear interpolation (which is then normalised).
/// Cost: a harmonic solve, then per ADMM iteration and handle block two V-cycles and one product with
/// LᵀL (the step keeps (LᵀL + ρI) x up to date), and a simplex projection per node (tens of
/// iterations); memory: four copies of the fields (x, z, u and (LᵀL + ρI) x: #unknowns × #C doubles
/// each). Per-handle bounded solves would keep one copy but need an active set per handle (no shared
/// operator) and lose the partition of unity until normalised.
///
/// Properties: non-negative and bounded by 1 exactly, partition of unity exactly, the hat functions on
/// the cage to the grid's accuracy. Not linearly precise: W·C ≠ V at rest in general (the paper's
/// weights reproduce only constants); binding_layout.h deforms with W·C' like the other scalar types.
#include <Eigen/Core>
#include <algorithm>
#include <atomic>
#include <cmath>
#include <numeric>
#include <string>
#include <vector>

#include "../precompiled.h"
#include "grid_weights.h"

namespace cagelab {

namespace bbw_detail {

using namespace grid_weights_detail;

constexpr const char* kBbwName = "bounded biharmonic weights";
constexpr int kBbwMaxIterations = 400;
constexpr double kBbwTolerance = 1e-4;
/// ADMM penalty ρ = kBbwRhoScale / n², n the grid's nodes on its longest side: the smooth fields' LᵀL
/// eigenvalues fall as n⁻⁴ (the largest stay near 150), and ρ near their geometric mean converges in the
/// fewest iterations (about 0.4 at grid 24, 0.07 at grid 64).
constexpr double kBbwRhoScale = 300.0;
constexpr double kBbwAlpha = 1.6;  ///< over-relaxation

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

/// The ADMM on the grid; X holds the harmonic start on entry and the weights (z) on return.
inline Status bbw_admm(const HarmonicSystem& sys, const SpMatR& A, Fields& X, Status& result, const Progress& progress,
                       int threads, const GridSolverSettings& settings) {
  const long nU = sys.unknowns(), nC = sys.nC, nblk = handle_blocks(nC);
  const int max_iter = settings.max_iterations > 0 ? settings.max_iterations : kBbwMaxIterations;
  const double tol = settings.tolerance > 0 ? settings.tolerance : kBbwTolerance;
  const double longest = double(std::max({sys.g.n[0], sys.g.n[1], sys.g.n[2]}));
  const double rho = kBbwRhoScale / (longest * longest), alpha = kBbwAlpha;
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
      for (long c = 0; c < cols; ++c)
        for (Eigen::SparseMatrix<double>::InnerIterator e(F, j0 + c); e; ++e) w.B(e.row(), c) += e.value();
      descent_step<K>([&](const Block<K>& P, Block<K>& QP) { apply(w, P, QP); },
                      [&](const Block<K>& R, Block<K>& Zp) {
                        vcycle<K>(mg, R, w.mid, w.mg);
                        vcycle<K>(mg, w.mid, Zp, w.mg);
                      },
                      w.B, X[b], QX[b], w.step);
    });
    // z- and u-updates, node by node.
    parallel_blocks(nU, chunk, threads, {}, [&](long u0, long u1, int) {
      std::vector<double> x(static_cast<size_t>(nC)), z(static_cast<size_t>(nC)), u(static_cast<size_t>(nC)),
          v(static_cast<size_t>(nC)), zn(static_cast<size_t>(nC)), scratch;
      double p = 0, d = 0;
      for (long n = u0; n < u1; ++n) {
        gather_node(X, n, nC, x.data());
        gather_node(Z, n, nC, z.data());
        gather_node(U, n, nC, u.data());
        for (long j = 0; j < nC; ++j) v[j] = alpha * x[j] + (1 - alpha) * z[j] + u[j];
        std::copy(v.begin(), v.end(), zn.begin());
        project_simplex(zn.data(), nC, scratch);
        for (long j = 0; j < nC; ++j) {
          u[j] = v[j] - zn[j];
          p += (x[j] - zn[j]) * (x[j] - zn[j]);
          d += (zn[j] - z[j]) * (zn[j] - z[j]);
        }
        scatter_node(Z, n, nC, zn.data());
        scatter_node(U, n, nC, u.data());
      }
      primal_part[static_cast<size_t>(u0 / chunk)] = p;
      dual_part[static_cast<size_t>(u0 / chunk)] = d;
    });
    return std::make_pair(std::accumulate(primal_part.begin(), primal_part.end(), 0.0),
                          std::accumulate(dual_part.begin(), dual_part.end(), 0.0));
  };
  if (!admm_iterations(kBbwName, max_iter, tol, rho, double(nU) * double(nC), 0.3, progress, result, iterate))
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
CAGELAB_INLINE Status bbw_grid_solve(const Mesh& cage, int grid, HarmonicGrid& out, const Progress& progress = {},
                                     int threads = 0, const GridSolverSettings& settings = {});

/// Bounded biharmonic weights W (#V×#C) of the points V (#V×3) in the cage (see bbw_grid_solve): W ≥ 0,
/// W ≤ 1, rows sum to 1; the hat functions on the cage to the grid's accuracy; not linearly precise.
/// Points outside the cage or where it is thinner than a cell get the closest cage point's values (a
/// warning counts them). Fails like bbw_grid_solve, or on empty / non-finite points, leaving W untouched.
CAGELAB_INLINE Status bounded_biharmonic_weights(const Eigen::MatrixXd& V, const Mesh& cage, int grid,
                                                 Eigen::MatrixXd& W, const Progress& progress = {}, int threads = 0,
                                                 const GridSolverSettings& settings = {});

// Definitions: here in the header-only core, compiled once by core/precompiled/ when
// CAGELAB_PRECOMPILED (precompiled.h).
#if !defined(CAGELAB_PRECOMPILED) || defined(CAGELAB_COMPILE_BOUNDED_BIHARMONIC)

CAGELAB_INLINE Status bbw_grid_solve(const Mesh& cage, int grid, HarmonicGrid& out, const Progress& progress,
                                     int threads, const GridSolverSettings& settings) {
  using namespace bbw_detail;
  return grid_solve(cage, grid, kBbwName, 0.3, out, progress, threads,
                    [&](HarmonicSystem& sys, const SpMatR& A, Fields& X, Status& result) {
                      return bbw_admm(sys, A, X, result, progress, threads, settings);
                    });
}

CAGELAB_INLINE Status bounded_biharmonic_weights(const Eigen::MatrixXd& V, const Mesh& cage, int grid,
                                                 Eigen::MatrixXd& W, const Progress& progress, int threads,
                                                 const GridSolverSettings& settings) {
  return grid_weights_detail::solve_and_interpolate(V, bbw_detail::kBbwName, W, [&](HarmonicGrid& solved) {
    return bbw_grid_solve(cage, grid, solved, progress, threads, settings);
  });
}

#endif  // CAGELAB_COMPILE_BOUNDED_BIHARMONIC

}  // namespace cagelab
