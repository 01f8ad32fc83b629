#pragma once
/// Local barycentric coordinates (Zhang, Deng, Liu, Patanè, Bouaziz, Hormann, Liu: "Local Barycentric
/// Coordinates", ACM TOG 33(6), SIGGRAPH Asia 2014), solved on the harmonic grid (harmonic.h) instead of
/// a tetrahedral mesh.
///
///   Eigen::MatrixXd W;                                                        // #V×#C
///   Status s = local_barycentric_coordinates(character.V, cage, 64, LbcWeighting::Square, W, progress);
///
/// Problem. On the domain nodes (the unknowns inside the cage and the Dirichlet nodes next to them, whose
/// values are the hat functions of the cage vertices at their closest cage points) minimise the weighted
/// total variation Σ_j Σ_s ω_j(s) |∇w_j(s)| (∇ at node s: its three forward differences, an edge present
/// when both ends are domain nodes and one is an unknown) subject to, at every unknown node x,
/// w(x) ≥ 0, Σ_j w_j(x) = 1 and Σ_j w_j(x) c_j = x (partition of unity and linear reproduction).
/// Weighting ω_j(s) (the paper's choices): constant 1, or d_j(s) / max d, its square or its square root,
/// with d_j the geodesic distance inside the cage from cage vertex j (shortest paths on the grid's
/// 26-neighbourhood, through domain nodes only); the square is the paper's default.
///
/// Solver: the paper's ADMM. The affine constraints are kept exactly by writing each node's weights as
/// w = H(x) + n with H(x) = Kᵀ(KKᵀ)⁻¹[x; 1] (K = [C'; 1ᵀ], 4 × #C) and n in the null space of K; the
/// TV term is split per node gradient (X = ∇w, a group shrinkage per node and handle) and the bounds per
/// value (W = w, a clamp), with scaled duals d1, d2:
///   X = shrink(∇w + E + d1, ω/ρ),  W = clamp(w + d2, 0, 1),  d1 += ∇w − X,  d2 += w − W,
///   w = argmin ‖∇w − (X − d1)‖² + ‖w − (W − d2)‖² over the affine set: (GᵀG + I) n = Π(rhs), with
///   GᵀG the 7-point Laplacian A of the unknowns and Π the per-node projection onto null(K) (which
///   commutes with the per-handle operator, as the paper's null-space basis does).
/// One operator A + I for every handle (well conditioned), solved inexactly by one step of block CG
/// (multigrid::descent_step) warm-started from the previous iterate and preconditioned by one V-cycle of
/// a multigrid hierarchy shared by all handles and threads. The start
/// is the harmonic solution made affine (the paper starts from harmonic coordinates too).
/// Cost: a harmonic solve, the geodesic distances (one shortest-path search per cage vertex, unless the
/// weighting is constant), then per ADMM iteration and handle block a few V-cycles and a pass over the
/// node gradients; memory: the fields w, (A + I) w, d2 and the right-hand sides (#unknowns × #C doubles
/// each), the gradient duals d1 and the weights ω (floats, 3 × and 1 × #domain nodes × #C).
///
/// Properties: W ≥ 0, partition of unity exactly (rows are normalised after interpolation), linear
/// reproduction and the hat functions on the cage to the grid's accuracy (exact at the nodes up to the
/// clamp of the last iterate's tiny negative values).
#include <Eigen/Core>
#include <Eigen/LU>
#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <numeric>
#include <string>
#include <utility>
#include <vector>

#include "../precompiled.h"
#include "grid_weights.h"

namespace cagelab {

/// How local barycentric coordinates weight the total variation of handle j at a point: by the geodesic
/// distance d from cage vertex j (normalised by the largest), d^0, d, d² or √d.
enum class LbcWeighting { Constant = 0, Linear = 1, Square = 2, SquareRoot = 3 };

namespace lbc_detail {

using namespace grid_weights_detail;

constexpr const char* kLbcName = "local barycentric coordinates";
constexpr int kLbcMaxIterations = 500;
constexpr double kLbcTolerance = 5e-4;
constexpr double kLbcRho = 2.0;  ///< ADMM penalty: shrinkage threshold ω/ρ against unit-spaced differences

using FloatBlock = Eigen::Matrix<float, Eigen::Dynamic, K, Eigen::RowMajor>;

/// The domain: unknowns first (0 … nU−1), then the Dirichlet nodes; each node's forward neighbours.
struct LbcDomain {
  long nU = 0, nB = 0;
  std::vector<int> index;               ///< grid node → domain index, -1 outside the domain
  std::vector<std::array<int, 3>> fwd;  ///< domain index → its +x, +y, +z neighbour with an edge, or -1
  long size() const { return nU + nB; }
  long node(const HarmonicSystem& sys, long d) const {
    return d < nU ? sys.unk_node[static_cast<size_t>(d)] : sys.dir_node[static_cast<size_t>(d - nU)];
  }
};

inline LbcDomain lbc_domain(const HarmonicSystem& sys) {
  LbcDomain dom;
  dom.nU = sys.unknowns();
  dom.nB = long(sys.dir_node.size());
  dom.index.assign(static_cast<size_t>(sys.g.size()), -1);
  for (long d = 0; d < dom.size(); ++d) dom.index[static_cast<size_t>(dom.node(sys, d))] = int(d);
  dom.fwd.assign(static_cast<size_t>(dom.size()), {-1, -1, -1});
  const Grid& g = sys.g;
  for (long d = 0; d < dom.size(); ++d) {
    int ijk[3];
    g.coords(dom.node(sys, d), ijk[0], ijk[1], ijk[2]);
    for (int a = 0; a < 3; ++a) {
      int n[3] = {ijk[0], ijk[1], ijk[2]};
      if (++n[a] >= g.n[a]) continue;
      const int t = dom.index[static_cast<size_t>(g.index(n[0], n[1], n[2]))];
      if (t >= 0 && (d < dom.nU || t < dom.nU)) dom.fwd[static_cast<size_t>(d)][a] = t;
    }
  }
  return dom;
}

/// The 26-neighbourhood of the domain nodes as a graph (compressed rows: neighbour and edge length),
/// built once for all the shortest-path searches.
struct DomainGraph {
  std::vector<int> start;          ///< node d's edges are start[d] … start[d + 1] − 1
  std::vector<uint32_t> edge;      ///< neighbour << 2 | squared length in cells (1, 2 or 3): 4 bytes an edge
  float length[4] = {0, 0, 0, 0};  ///< by squared length in cells
};

inline DomainGraph domain_graph(const HarmonicSystem& sys, const LbcDomain& dom) {
  const Grid& g = sys.g;
  DomainGraph graph;
  graph.start.reserve(static_cast<size_t>(dom.size()) + 1);
  graph.start.push_back(0);
  graph.edge.reserve(26 * static_cast<size_t>(dom.size()));
  for (int c = 1; c < 4; ++c) graph.length[c] = float(g.h * std::sqrt(double(c)));
  for (long d = 0; d < dom.size(); ++d) {
    int i, jj, k;
    g.coords(dom.node(sys, d), i, jj, k);
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const int x = i + dx, y = jj + dy, z = k + dz;
          if ((dx | dy | dz) == 0 || x < 0 || y < 0 || z < 0 || x >= g.n[0] || y >= g.n[1] || z >= g.n[2]) continue;
          const int v = dom.index[static_cast<size_t>(g.index(x, y, z))];
          if (v < 0) continue;
          graph.edge.push_back(uint32_t(v) << 2 | uint32_t(dx * dx + dy * dy + dz * dz));
        }
    graph.start.push_back(int(graph.edge.size()));
  }
  return graph;
}

/// Geodesic distance inside the cage from cage vertex j to every domain node (shortest paths on the
/// 26-neighbourhood of the domain nodes, from the nodes within two cells of the vertex).
inline void geodesic_distance(const HarmonicSystem& sys, const LbcDomain& dom, const DomainGraph& graph, long j,
                              std::vector<float>& dist) {
  const Grid& g = sys.g;
  dist.assign(static_cast<size_t>(dom.size()), std::numeric_limits<float>::infinity());
  // Dinitz's bucketed Dijkstra: buckets as wide as the shortest edge (h), so that every node in the
  // lowest non-empty bucket already has its final distance; an edge (at most √3·h) reaches at most three
  // buckets ahead, so a ring of eight buckets holds every pending node.
  const float width = float(g.h);
  constexpr long kRing = 8;
  std::array<std::vector<int>, kRing> ring;
  std::vector<char> done(dist.size(), 0);
  long pending = 0, first = std::numeric_limits<long>::max();
  const auto bucket_of = [&](float d) { return static_cast<long>(d / width); };
  const auto push = [&](int v, long at_least) {
    const long bkt = std::max(at_least, bucket_of(dist[static_cast<size_t>(v)]));
    ring[static_cast<size_t>(bkt % kRing)].push_back(v);
    ++pending;
    first = std::min(first, bkt);
  };
  const Vec3 c = sys.C[static_cast<size_t>(j)];
  int lo[3], hi[3];
  for (int a = 0; a < 3; ++a) {
    const double t = (c[a] - g.origin[a]) / g.h;
    lo[a] = std::max(0, int(std::floor(t)) - 1);
    hi[a] = std::min(g.n[a] - 1, int(std::ceil(t)) + 1);
  }
  for (int k = lo[2]; k <= hi[2]; ++k)
    for (int jj = lo[1]; jj <= hi[1]; ++jj)
      for (int i = lo[0]; i <= hi[0]; ++i) {
        const int d = dom.index[static_cast<size_t>(g.index(i, jj, k))];
        if (d < 0) continue;
        dist[static_cast<size_t>(d)] = float((g.position(i, jj, k) - c).norm());
        push(d, 0);
      }
  if (pending == 0) {  // a vertex at the tip of a spike thinner than a cell: start from the closest node
    int best = 0;
    double best_d = std::numeric_limits<double>::infinity();
    for (long d = 0; d < dom.size(); ++d) {
      int i, jj, k;
      g.coords(dom.node(sys, d), i, jj, k);
      const double e = (g.position(i, jj, k) - c).norm();
      if (e < best_d) best_d = e, best = int(d);
    }
    dist[static_cast<size_t>(best)] = float(best_d);
    push(best, 0);
  }
  for (long k = first; pending > 0; ++k) {
    std::vector<int>& bucket = ring[static_cast<size_t>(k % kRing)];
    for (const int u : bucket) {  // relaxations land in later buckets, never in this one
      --pending;
      if (done[static_cast<size_t>(u)]) continue;
      done[static_cast<size_t>(u)] = 1;
      const float du = dist[static_cast<size_t>(u)];
      for (int e = graph.start[static_cast<size_t>(u)]; e < graph.start[static_cast<size_t>(u) + 1]; ++e) {
        const uint32_t edge = graph.edge[static_cast<size_t>(e)];
        const int v = int(edge >> 2);
        const float nd = du + graph.length[edge & 3];
        if (nd < dist[static_cast<size_t>(v)] && !done[static_cast<size_t>(v)]) {
          dist[static_cast<size_t>(v)] = nd;
          push(v, k + 1);
        }
      }
    }
    bucket.clear();
  }
}

/// ω per domain node and handle, per block of handles (constant weighting: 1 everywhere).
inline std::vector<FloatBlock> tv_weights(const HarmonicSystem& sys, const LbcDomain& dom, LbcWeighting scheme,
                                          int threads, const Progress& progress, bool& cancelled) {
  const long nC = sys.nC, nblk = handle_blocks(nC);
  std::vector<FloatBlock> w(static_cast<size_t>(nblk), FloatBlock::Ones(dom.size(), K));
  cancelled = false;
  if (scheme == LbcWeighting::Constant) return w;
  const DomainGraph graph = domain_graph(sys, dom);
  if (!run_tasks(nC, threads, progress, 0.3, 0.4, [&](long j, int, const std::atomic<bool>&) {
        std::vector<float> dist;
        geodesic_distance(sys, dom, graph, j, dist);
        FloatBlock& b = w[static_cast<size_t>(j / K)];
        for (long d = 0; d < dom.size(); ++d) b(d, j % K) = dist[static_cast<size_t>(d)];
      })) {
    cancelled = true;
    return w;
  }
  float top = 0;
  for (const FloatBlock& b : w)
    for (long d = 0; d < b.rows(); ++d)
      for (int k = 0; k < K; ++k)
        if (std::isfinite(b(d, k))) top = std::max(top, b(d, k));
  if (!(top > 0)) top = 1;
  for (FloatBlock& b : w)
    for (long d = 0; d < b.rows(); ++d)
      for (int k = 0; k < K; ++k) {
        const float t = std::isfinite(b(d, k)) ? b(d, k) / top : 1.0f;  // unreached: as far as the farthest
        b(d, k) = scheme == LbcWeighting::Linear ? t : scheme == LbcWeighting::Square ? t * t : std::sqrt(t);
      }
  return w;
}

/// The ADMM on the grid; X holds the harmonic start on entry and the coordinates on return.
inline Status lbc_admm(const HarmonicSystem& sys, const SpMatR& A, LbcWeighting scheme, Fields& X, Status& result,
                       const Progress& progress, int threads, const GridSolverSettings& settings) {
  const long nU = sys.unknowns(), nC = sys.nC, nblk = handle_blocks(nC);
  const int max_iter = settings.max_iterations > 0 ? settings.max_iterations : kLbcMaxIterations;
  const double tol = settings.tolerance > 0 ? settings.tolerance : kLbcTolerance;
  const double rho = kLbcRho;
  // The affine constraints K w = [x; 1] and the projection onto null(K), in the frame centred on the
  // cage's box with its longest side 1: K Kᵀ then has entries near 1 at any scale of the scene.
  Eigen::Vector3d lo = sys.C.front(), hi = sys.C.front();
  for (const Eigen::Vector3d& c : sys.C) lo = lo.cwiseMin(c), hi = hi.cwiseMax(c);
  const Eigen::Vector3d centre = 0.5 * (lo + hi);
  const double unit = 1.0 / std::max((hi - lo).maxCoeff(), std::numeric_limits<double>::min());
  Eigen::MatrixXd Km(4, nC);
  for (long j = 0; j < nC; ++j) Km.col(j) << (sys.C[static_cast<size_t>(j)] - centre) * unit, 1.0;
  const Eigen::Matrix4d KKt = Km * Km.transpose();
  const Eigen::FullPivLU<Eigen::Matrix4d> lu(KKt);
  if (lu.rank() < 4) return Status::error(std::string(kLbcName) + ": the cage's vertices are coplanar");
  const Eigen::MatrixXd Kp = Km.transpose() * lu.inverse();  // #C × 4
  auto node_b = [&](long u) {
    int i, j, k;
    sys.g.coords(sys.unk_node[static_cast<size_t>(u)], i, j, k);
    Eigen::Vector4d b;
    b << (sys.g.position(i, j, k) - centre) * unit, 1.0;
    return b;
  };
  auto project_rows = [&](Fields& F, bool affine) {  // rows onto null(K), or onto the affine set
    for_node_chunks(nU, threads, [&](long u0, long u1, int) {
      Eigen::VectorXd v(nC);
      for (long u = u0; u < u1; ++u) {
        gather_node(F, u, nC, v.data());
        Eigen::Vector4d r = Km * v;
        if (affine) r -= node_b(u);
        v -= Kp * r;
        scatter_node(F, u, nC, v.data());
      }
    });
  };
  // The offset H(x) of block blk at node u.
  auto offset = [&](long blk, long u) {
    const Eigen::Vector4d b = node_b(u);
    Eigen::Matrix<double, 1, K> h = Eigen::Matrix<double, 1, K>::Zero();
    for (int k = 0; k < K && blk * K + k < nC; ++k) h[k] = Kp.row(blk * K + k).dot(b);
    return h;
  };

  const LbcDomain dom = lbc_domain(sys);
  bool cancelled = false;
  const std::vector<FloatBlock> omega = tv_weights(sys, dom, scheme, threads, progress, cancelled);
  if (cancelled) return Status::error("cancelled");
  Multigrid mg;
  const Status ms = shifted_multigrid(sys, A, 1.0, 1, kLbcName, mg);
  if (!ms) return ms;
  const int solvers = int(std::min<long>(threads, nblk));
  std::vector<MgWork<K>> work;
  std::vector<StepWork<K>> steps(static_cast<size_t>(solvers));
  for (int t = 0; t < solvers; ++t) work.emplace_back(mg);
  const SpMatR& Af = mg.levels[0].A;  // A + I

  // S = w − H(x): the null-space part, from the harmonic start.
  project_rows(X, true);
  Fields& S = X;
  for_handle_blocks(nC, threads, [&](long blk, int) {
    for (long u = 0; u < nU; ++u) S[static_cast<size_t>(blk)].row(u) -= offset(blk, u);
  });
  const long nDom = dom.size();
  // The gradient duals in single precision: the largest fields, read and written every iteration; the
  // tolerance is far above float's resolution, and the constraints are kept in double by S.
  std::vector<std::array<FloatBlock, 3>> D1(static_cast<size_t>(nblk));
  for (auto& d : D1)
    for (auto& c : d) c = FloatBlock::Zero(nDom, K);
  Fields D2 = zero_fields(nU, nC), RHS = zero_fields(nU, nC), AS = zero_fields(nU, nC);  // AS = (A + I) S
  for_handle_blocks(nC, threads,
                    [&](long blk, int) { AS[static_cast<size_t>(blk)].noalias() = Af * S[static_cast<size_t>(blk)]; });
  std::vector<Block<K>> values(static_cast<size_t>(threads));  // w at the unknowns, per thread
  std::vector<double> primal_part(static_cast<size_t>(nblk)), dual_part(static_cast<size_t>(nblk));
  const auto iterate = [&] {
    // Shrinkage of the gradients, clamp of the values, and the right-hand sides, block by block.
    for_handle_blocks(nC, threads, [&](long blk, int worker) {
      const size_t b = static_cast<size_t>(blk);
      const Block<K> hat = dirichlet_values(sys, blk);
      Block<K>& Wv = values[static_cast<size_t>(worker)];  // w = S + H at the unknowns
      Wv.resize(nU, K);
      for (long u = 0; u < nU; ++u) Wv.row(u) = S[b].row(u) + offset(blk, u);
      auto value = [&](long d) -> Eigen::Matrix<double, 1, K> {
        if (d < nU) return Wv.row(d);
        return hat.row(d - nU);
      };
      Block<K>& rhs = RHS[b];
      rhs.setZero();
      double p = 0;
      using Row = Eigen::Array<double, 1, K>;
      for (long s = 0; s < nDom; ++s) {
        const auto& f = dom.fwd[static_cast<size_t>(s)];
        if (f[0] < 0 && f[1] < 0 && f[2] < 0) continue;
        Row v[3], n2 = Row::Zero();
        for (int a = 0; a < 3; ++a) {
          v[a] = f[a] >= 0 ? Row(value(f[a]) - value(s) + D1[b][a].row(s).cast<double>()) : Row(Row::Zero());
          n2 += v[a] * v[a];
        }
        const Row tau = omega[b].row(s).cast<double>().array() / rho;
        const Row norm = n2.sqrt();
        const Row keep = (norm <= tau).select(Row::Ones(), tau / norm.max(1e-300));
        for (int a = 0; a < 3; ++a) {
          if (f[a] < 0) continue;
          const Row d1 = v[a] * keep;
          p += (d1 - D1[b][a].row(s).array().cast<double>()).square().sum();
          D1[b][a].row(s) = d1.matrix().cast<float>();
          const Row P = v[a] - 2.0 * d1;
          if (f[a] < nU) rhs.row(f[a]) += P.matrix();
          if (s < nU) rhs.row(s) -= P.matrix();
        }
      }
      const long j0 = blk * K, cols = std::min<long>(K, nC - j0);
      for (long c = 0; c < cols; ++c)
        for (Eigen::SparseMatrix<double>::InnerIterator e(sys.R, j0 + c); e; ++e) rhs(e.row(), c) += e.value();
      for (long u = 0; u < nU; ++u) {
        const Row v2 = Wv.row(u).array() + D2[b].row(u).array();
        const Row w = v2.max(0.0).min(1.0);
        p += (Wv.row(u).array() - w).square().sum();
        D2[b].row(u) = (v2 - w).matrix();
        rhs.row(u) += (2.0 * w - v2).matrix();
        // (A + I)(S + H) = rhs  ⇒  (A + I) S = rhs − (A + I) H: the H part is dropped by Π below, since
        // every row of H lies in the row space of K; the Dirichlet part r of ∇ᵀE is already in rhs.
      }
      primal_part[b] = p;
    });
    project_rows(RHS, false);
    for_handle_blocks(nC, solvers, [&](long blk, int worker) {
      const size_t b = static_cast<size_t>(blk), t = static_cast<size_t>(worker);
      dual_part[b] = descent_step<K>([&](const Block<K>& P, Block<K>& AP) { AP.noalias() = Af * P; },
                                     [&](const Block<K>& R, Block<K>& Zp) { vcycle<K>(mg, R, Zp, work[t]); }, RHS[b],
                                     S[b], AS[b], steps[t]);
    });
    return std::make_pair(std::accumulate(primal_part.begin(), primal_part.end(), 0.0),
                          std::accumulate(dual_part.begin(), dual_part.end(), 0.0));
  };
  if (!admm_iterations(kLbcName, max_iter, tol, rho, double(nU) * double(nC), 0.4, progress, result, iterate))
    return Status::error("cancelled");
  // w = Π(S) + H, clamped to [0, 1].
  project_rows(S, false);
  for_handle_blocks(nC, threads, [&](long blk, int) {
    Block<K>& w = S[static_cast<size_t>(blk)];
    for (long u = 0; u < nU; ++u) w.row(u) += offset(blk, u);
    w = w.cwiseMax(0.0).cwiseMin(1.0);
  });
  return Status::success();
}

}  // namespace lbc_detail

/// Solves the local barycentric coordinates of `cage` (cage.V #C×3, cage.F #CF×3, closed) with the
/// weighting `scheme` on a grid of `grid` cells along the longest side of its bounding box
/// (harmonic_grid_min … harmonic_grid_max) into `out`, to interpolate with harmonic_interpolate.
/// Warnings (an open cage, a cage thinner than a cell everywhere, an optimisation that did not converge
/// within settings.max_iterations) come back in the Status. Fails, leaving `out` untouched, on a bad cage
/// or grid, coplanar cage vertices, running out of memory, or when cancelled through `progress`
/// ("cancelled"). `threads` ≤ 0: all hardware threads.
CAGELAB_INLINE Status lbc_grid_solve(const Mesh& cage, int grid, LbcWeighting scheme, HarmonicGrid& out,
                                     const Progress& progress = {}, int threads = 0,
                                     const GridSolverSettings& settings = {});

/// Local barycentric coordinates W (#V×#C) of the points V (#V×3) in the cage (see lbc_grid_solve):
/// W ≥ 0, rows sum to 1, W·C ≈ V and the hat functions on the cage to the grid's accuracy. Points
/// outside the cage or where it is thinner than a cell get the closest cage point's values (a warning
/// counts them). Fails like lbc_grid_solve, or on empty / non-finite points, leaving W untouched.
CAGELAB_INLINE Status local_barycentric_coordinates(const Eigen::MatrixXd& V, const Mesh& cage, int grid,
                                                    LbcWeighting scheme, Eigen::MatrixXd& W,
                                                    const Progress& progress = {}, int threads = 0,
                                                    const GridSolverSettings& settings = {});

// Definitions: here in the header-only core, compiled once by core/precompiled/ when
// CAGELAB_PRECOMPILED (precompiled.h).
#if !defined(CAGELAB_PRECOMPILED) || defined(CAGELAB_COMPILE_LOCAL_BARYCENTRIC)

CAGELAB_INLINE Status lbc_grid_solve(const Mesh& cage, int grid, LbcWeighting scheme, HarmonicGrid& out,
                                     const Progress& progress, int threads, const GridSolverSettings& settings) {
  using namespace lbc_detail;
  return grid_solve(cage, grid, kLbcName, 0.3, out, progress, threads,
                    [&](HarmonicSystem& sys, const SpMatR& A, Fields& X, Status& result) {
                      return lbc_admm(sys, A, scheme, X, result, progress, threads, settings);
                    });
}

CAGELAB_INLINE Status local_barycentric_coordinates(const Eigen::MatrixXd& V, const Mesh& cage, int grid,
                                                    LbcWeighting scheme, Eigen::MatrixXd& W, const Progress& progress,
                                                    int threads, const GridSolverSettings& settings) {
  return grid_weights_detail::solve_and_interpolate(V, lbc_detail::kLbcName, W, [&](HarmonicGrid& solved) {
    return lbc_grid_solve(cage, grid, scheme, solved, progress, threads, settings);
  });
}

#endif  // CAGELAB_COMPILE_LOCAL_BARYCENTRIC

}  // namespace cagelab
