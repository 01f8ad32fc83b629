#pragma once
/// A Galerkin multigrid solver for SPD systems on the nodes of a regular 3D grid, used as the
/// preconditioner of a block conjugate gradient: K right-hand sides are solved together, so that every
/// sparse matrix read serves K values. The grid-based coordinate types (harmonic.h) solve one system per
/// cage vertex with it; the optimised ones (bounded_biharmonic.h, local_barycentric.h) precondition
/// their own operators with it (pcg_solve), warm-started.
///
///   multigrid::Multigrid mg;
///   multigrid::build_multigrid(grid, unknown_nodes, A, mg);     // once per operator
///   multigrid::MgWork<4> work(mg);                              // per solving thread
///   double rel = multigrid::pcg<4>(mg, B, X, 1e-10, 200, work, stop);
///
/// Coarsening: each coarse node covers 2³ fine cells, trilinear prolongation P, coarse operator Pᵀ A P;
/// the coarsest level (at most a few thousand unknowns) is factorised with a sparse LDLT.
#include <Eigen/Core>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>
#include <algorithm>
#include <atomic>
#include <vector>

namespace cagelab::multigrid {

using Vec3 = Eigen::Vector3d;
using SpMatR = Eigen::SparseMatrix<double, Eigen::RowMajor, int>;

/// A regular grid of nodes origin + h·(i, j, k), i < nx, j < ny, k < nz.
struct Grid {
  Vec3 origin = Vec3::Zero();
  double h = 1;
  int n[3] = {0, 0, 0};
  long size() const { return long(n[0]) * n[1] * n[2]; }
  long index(int i, int j, int k) const { return i + long(n[0]) * (j + long(n[1]) * k); }
  void coords(long id, int& i, int& j, int& k) const {
    i = int(id % n[0]);
    j = int((id / n[0]) % n[1]);
    k = int(id / (long(n[0]) * n[1]));
  }
  Vec3 position(int i, int j, int k) const { return origin + h * Vec3(i, j, k); }
};

/// One level of the multigrid hierarchy: the operator on this level's unknowns (grid nodes) and the
/// trilinear prolongation from the next coarser level.
struct MgLevel {
  int n[3] = {0, 0, 0};      ///< grid dimensions of this level
  std::vector<long> node;    ///< unknown → node index on this level's grid
  SpMatR A;                  ///< #unknowns square, SPD (semi-definite on coarse levels at most)
  Eigen::VectorXd inv_diag;  ///< 1 / diag(A)
  SpMatR P, Pt;              ///< #unknowns × #coarse unknowns, and its transpose
};

/// Galerkin multigrid hierarchy; one symmetric V-cycle is the conjugate-gradient preconditioner.
struct Multigrid {
  std::vector<MgLevel> levels;
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> coarse;
  int sweeps = 2;  ///< Gauss-Seidel sweeps before and after each coarse correction
};

/// K right-hand sides solved together: every sparse matrix read then serves K values (one SIMD row).
template <int K>
using Block = Eigen::Matrix<double, Eigen::Dynamic, K, Eigen::RowMajor>;

/// Scratch blocks of one solving thread, per level.
template <int K>
struct MgWork {
  std::vector<Block<K>> x, b, r;
  explicit MgWork(const Multigrid& mg) {
    for (const auto& l : mg.levels) {
      const Eigen::Index m = l.A.rows(), kept = x.empty() ? 0 : m;  // level 0 is the caller's r and z
      x.emplace_back(kept, K), b.emplace_back(kept, K), r.emplace_back(m, K);
    }
  }
};

/// One Gauss-Seidel sweep on x, forward or backward; `from_zero`: a forward sweep that takes x = 0 on
/// entry without reading it (only the rows above have values yet), so x need not be cleared first.
template <int K>
inline void gauss_seidel(const MgLevel& l, const Block<K>& b, Block<K>& x, bool forward, bool from_zero = false) {
  const Eigen::Index m = l.A.rows();
  const int* outer = l.A.outerIndexPtr();
  const int* inner = l.A.innerIndexPtr();
  const double* val = l.A.valuePtr();
  if (from_zero) {  // rows of a compressed row-major matrix keep their columns in order
    x.resize(m, K);
    for (Eigen::Index i = 0; i < m; ++i) {
      Eigen::Matrix<double, 1, K> acc = b.row(i);
      for (int k = outer[i]; k < outer[i + 1] && inner[k] < i; ++k) acc -= val[k] * x.row(inner[k]);
      x.row(i) = acc * l.inv_diag[i];
    }
    return;
  }
  for (Eigen::Index s = 0; s < m; ++s) {
    const Eigen::Index i = forward ? s : m - 1 - s;
    Eigen::Matrix<double, 1, K> acc = b.row(i);
    for (int k = outer[i]; k < outer[i + 1]; ++k)
      if (inner[k] != i) acc -= val[k] * x.row(inner[k]);
    x.row(i) = acc * l.inv_diag[i];
  }
}

/// z = M⁻¹ r: one V-cycle from zero, forward Gauss-Seidel before and backward after each coarse
/// correction, exact coarsest solve; hence a symmetric preconditioner. r and z are the finest level's
/// right-hand side and solution (not copied); they must be different blocks.
template <int K>
inline void vcycle(const Multigrid& mg, const Block<K>& r, Block<K>& z, MgWork<K>& w) {
  const size_t L = mg.levels.size();
  const auto rhs = [&](size_t l) -> const Block<K>& { return l == 0 ? r : w.b[l]; };
  const auto sol = [&](size_t l) -> Block<K>& { return l == 0 ? z : w.x[l]; };
  for (size_t l = 0; l + 1 < L; ++l) {
    const MgLevel& lv = mg.levels[l];
    for (int s = 0; s < mg.sweeps; ++s) gauss_seidel<K>(lv, rhs(l), sol(l), true, s == 0);
    if (mg.sweeps == 0) sol(l).setZero(lv.A.rows(), K);
    w.r[l].noalias() = rhs(l) - lv.A * sol(l);
    w.b[l + 1].noalias() = lv.Pt * w.r[l];
  }
  sol(L - 1) = mg.coarse.solve(rhs(L - 1));
  for (size_t l = L - 1; l-- > 0;) {
    const MgLevel& lv = mg.levels[l];
    sol(l).noalias() += lv.P * w.x[l + 1];
    for (int s = 0; s < mg.sweeps; ++s) gauss_seidel<K>(lv, rhs(l), sol(l), false);
  }
}

/// Preconditioned conjugate gradients on an SPD operator, column by column (each with its own step
/// sizes): apply(P, AP) writes AP = A·P, precondition(R, Z) writes Z = M⁻¹R. X holds the start (#rows × K;
/// `zero_start`: X is 0 and is not applied) and the result: every column ends with ‖r‖ ≤ tol·‖b‖
/// (columns with b = 0 keep a zero start). Returns the largest relative residual reached, or a
/// negative value when stopped early through `stop`.
template <int K, class Apply, class Precondition>
inline double pcg_solve(const Apply& apply, const Precondition& precondition, const Block<K>& B, Block<K>& X,
                        bool zero_start, double tol, int max_iter, const std::atomic<bool>& stop) {
  using Row = Eigen::Array<double, 1, K>;
  const Eigen::Index n = B.rows();
  if (zero_start) X.setZero(n, K);
  const Row bn = B.colwise().norm().array();
  Block<K> R = B, Z(n, K), P(n, K), AP(n, K);
  if (!zero_start) {
    apply(X, AP);
    R -= AP;
  }
  Eigen::Array<bool, 1, K> active = bn > 0.0;
  Row rel = Row::Zero();
  if (!zero_start)
    for (int k = 0; k < K; ++k) {
      const double rn = R.col(k).norm();
      rel[k] = rn / (bn[k] > 0.0 ? bn[k] : 1.0);
      active[k] = rel[k] > tol;
    }
  if (!active.any()) return rel.maxCoeff();
  const Row scale = (bn > 0.0).select(bn, 1.0);
  precondition(R, Z);
  P = Z;
  Row rz = (R.array() * Z.array()).colwise().sum();
  for (int it = 0; it < max_iter; ++it) {
    if (stop.load()) return -1.0;
    apply(P, AP);
    const Row pAp = (P.array() * AP.array()).colwise().sum();
    const Row alpha = (active && pAp > 0.0).select(rz / pAp, 0.0);
    X.noalias() += P * alpha.matrix().asDiagonal();
    R.noalias() -= AP * alpha.matrix().asDiagonal();
    for (int k = 0; k < K; ++k)
      if (active[k]) {
        rel[k] = R.col(k).norm() / scale[k];
        active[k] = rel[k] > tol && pAp[k] > 0.0;
      }
    if (!active.any() || it + 1 == max_iter) break;
    precondition(R, Z);
    const Row rz_new = (R.array() * Z.array()).colwise().sum();
    const Row beta = active.select(rz_new / rz, 0.0);
    P = Z + P * beta.matrix().asDiagonal();
    rz = rz_new;
  }
  return rel.maxCoeff();
}

/// Scratch blocks of descent_step for one thread, kept across calls (no allocation per step).
template <int K>
struct StepWork {
  Block<K> R, Z, AZ;
};

/// One preconditioned steepest-descent step on an SPD operator, column by column: X += α·M⁻¹(B − A·X)
/// with the exact line search α (the first step of pcg_solve from X). AX must hold A·X on entry and is
/// kept up to date from A·Z, so that a step costs one product and one preconditioning; an inexact ADMM
/// takes one such step per iteration. Returns ‖ΔX‖² (all columns).
template <int K, class Apply, class Precondition>
inline double descent_step(const Apply& apply, const Precondition& precondition, const Block<K>& B, Block<K>& X,
                           Block<K>& AX, StepWork<K>& w) {
  using Row = Eigen::Array<double, 1, K>;
  w.R.noalias() = B - AX;
  precondition(w.R, w.Z);
  apply(w.Z, w.AZ);
  const Row rz = (w.R.array() * w.Z.array()).colwise().sum();
  const Row zaz = (w.Z.array() * w.AZ.array()).colwise().sum();
  const Row alpha = (zaz > 0.0).select(rz / zaz, 0.0);
  X.noalias() += w.Z * alpha.matrix().asDiagonal();
  AX.noalias() += w.AZ * alpha.matrix().asDiagonal();
  return (alpha.square() * w.Z.array().square().colwise().sum()).sum();
}

/// pcg_solve on the finest operator of `mg`, preconditioned with one V-cycle, from X = 0.
template <int K>
inline double pcg(const Multigrid& mg, const Block<K>& B, Block<K>& X, double tol, int max_iter, MgWork<K>& w,
                  const std::atomic<bool>& stop) {
  const SpMatR& A = mg.levels[0].A;
  return pcg_solve<K>([&](const Block<K>& P, Block<K>& AP) { AP.noalias() = A * P; },
                      [&](const Block<K>& R, Block<K>& Z) { vcycle<K>(mg, R, Z, w); }, B, X, true, tol, max_iter, stop);
}

/// Builds the hierarchy on top of the fine operator A0 whose unknowns are the grid nodes `node`, coarsening
/// until at most `coarse_size` unknowns are left for the sparse LDLT.
inline void build_multigrid(const Grid& g, std::vector<long> node, SpMatR A0, Multigrid& mg,
                            Eigen::Index coarse_size = 3000) {
  mg.levels.clear();
  mg.levels.emplace_back();
  {
    MgLevel& l0 = mg.levels.back();
    l0.n[0] = g.n[0], l0.n[1] = g.n[1], l0.n[2] = g.n[2];
    l0.node = std::move(node);
    l0.A = std::move(A0);
  }
  for (;;) {
    MgLevel& f = mg.levels.back();
    f.A.makeCompressed();
    f.inv_diag = f.A.diagonal().cwiseInverse();
    const bool small = f.A.rows() <= coarse_size || std::min({f.n[0], f.n[1], f.n[2]}) < 4 || mg.levels.size() >= 12;
    if (small) break;
    MgLevel c;
    for (int d = 0; d < 3; ++d) c.n[d] = f.n[d] / 2 + 1;
    const long cn = long(c.n[0]) * c.n[1] * c.n[2];
    std::vector<int> cid(static_cast<size_t>(cn), -1);
    auto parents = [&](long id, auto&& visit) {
      const int i = int(id % f.n[0]), j = int((id / f.n[0]) % f.n[1]), k = int(id / (long(f.n[0]) * f.n[1]));
      const int ii[3] = {i, j, k};
      int lo[3], hi[3];
      for (int d = 0; d < 3; ++d) lo[d] = ii[d] / 2, hi[d] = (ii[d] + 1) / 2;
      for (int z = lo[2]; z <= hi[2]; ++z)
        for (int y = lo[1]; y <= hi[1]; ++y)
          for (int x = lo[0]; x <= hi[0]; ++x) {
            const double wgt =
                (lo[0] == hi[0] ? 1.0 : 0.5) * (lo[1] == hi[1] ? 1.0 : 0.5) * (lo[2] == hi[2] ? 1.0 : 0.5);
            visit(x + long(c.n[0]) * (y + long(c.n[1]) * z), wgt);
          }
    };
    for (long id : f.node) parents(id, [&](long cnode, double) { cid[cnode] = 0; });
    for (long id = 0; id < cn; ++id)
      if (cid[id] == 0) {
        cid[id] = int(c.node.size());
        c.node.push_back(id);
      }
    std::vector<Eigen::Triplet<double, int>> trip;
    trip.reserve(f.node.size() * 4);
    for (size_t u = 0; u < f.node.size(); ++u)
      parents(f.node[u], [&](long cnode, double wgt) { trip.emplace_back(int(u), cid[cnode], wgt); });
    f.P.resize(Eigen::Index(f.node.size()), Eigen::Index(c.node.size()));
    f.P.setFromTriplets(trip.begin(), trip.end());
    f.Pt = f.P.transpose();
    const SpMatR AP = f.A * f.P;
    c.A = f.Pt * AP;
    mg.levels.push_back(std::move(c));
  }
  // Coarsest level: exact sparse LDLT. A tiny diagonal shift keeps it definite where the Galerkin
  // operator is only semi-definite (coarse nodes whose fine supports coincide at thin features).
  Eigen::SparseMatrix<double> Ac = mg.levels.back().A;
  const double shift = 1e-10 * (Ac.rows() ? Ac.diagonal().maxCoeff() : 1.0);
  for (Eigen::Index i = 0; i < Ac.rows(); ++i) Ac.coeffRef(i, i) += shift;
  mg.coarse.compute(Ac);
}

}  // namespace cagelab::multigrid
