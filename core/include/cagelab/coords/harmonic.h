#pragma once
/// Harmonic coordinates (Joshi, Meyer, DeRose, Green, Sanocki: "Harmonic Coordinates for Character
/// Articulation", SIGGRAPH 2007), computed on a regular grid without a tetrahedral mesher.
///
///   Eigen::MatrixXd W;                                    // #V×#C
///   Status s = harmonic_coordinates(character.V, cage, 64, W, progress);
///   Eigen::MatrixXd V_posed = W * C_posed;
///
/// Method. The cage's bounding box is covered by a regular grid whose longest side has `grid` cells
/// (plus two cells of padding on each side). Every grid node is classified inside / outside the cage
/// with the generalized winding number (Jacobson, Kavan, Sorkine-Hornung 2013; cage_check.h). Handle
/// j's weight field solves Laplace's equation (7-point stencil) at the inside nodes, with Dirichlet
/// values on the outside nodes next to them (26-neighbourhood) and on the inside nodes closer than half
/// a cell to the surface: the hat function of cage vertex j at the node's closest point on the cage,
/// i.e. the barycentric coordinates of that point in its triangle. All handles share one operator,
/// solved by conjugate gradients preconditioned with one symmetric V-cycle of a Galerkin multigrid
/// hierarchy built once (coarsest level: a sparse LDLT); the handles' right-hand sides are solved in
/// parallel. The weights at character vertices are the trilinear interpolation of the grid values.
///
/// Properties (all tested):
/// - Non-negative: the 7-point stencil obeys the discrete maximum principle, so the exact grid
///   solution lies in [0, 1]; values outside that range can only be solver error (relative residual
///   1e-10) and are clamped to it. Boundary values and trilinear weights are non-negative: W ≥ 0.
/// - Partition of unity exact: after interpolation each row is divided by its sum (which differs from
///   1 only by the solver tolerance), so rows sum to 1 to rounding.
/// - Linear reproduction W·C ≈ V to the grid's accuracy, first order in the cell size h: the boundary
///   values next to the unknowns come from cage points at most h/2 away (exact where grid nodes lie
///   on the cage); largest within a cell of the cage, where the interpolation also uses closest-point
///   values of outside nodes.
///
/// Vertices outside the cage, or in cells with no unknown corner (parts of the cage thinner than a
/// cell), get the interpolated closest-point values; a warning in the returned Status counts them.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>
#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <new>
#include <string>
#include <thread>
#include <vector>

#include "../precompiled.h"
#include "../cage_check.h"
#include "../closest_point.h"
#include "multigrid.h"
#include "../mesh.h"
#include "../progress.h"
#include "../status.h"
#include "parallel_blocks.h"

namespace cagelab {

/// Smallest and largest accepted `grid` (the viewer offers 32–128).
constexpr int harmonic_grid_min = 8;
constexpr int harmonic_grid_max = 256;

namespace harmonic_detail {

using Vec3 = Eigen::Vector3d;
using namespace multigrid;

/// Runs body(i, worker, stop) for i in [0, count) through parallel_blocks (worker in [0, threads)),
/// with progress mapped to [f0, f1]; `stop` turns true once the user cancelled, so that a long body can
/// return early. False when cancelled; an exception of a body (out of memory) is rethrown.
template <class Body>
inline bool run_tasks(long count, int threads, const Progress& progress, double f0, double f1, Body&& body) {
  std::atomic<bool> stop{false};
  const Progress sub = [&](double t) {
    if (report(progress, f0 + (f1 - f0) * t)) return true;
    stop.store(true);
    return false;
  };
  return parallel_blocks(count, 1, threads, sub, [&](long b, long e, int worker) {
    for (long i = b; i < e && !stop.load(); ++i) body(i, worker, stop);
  });
}

}  // namespace harmonic_detail

namespace harmonic_detail {

/// Handles solved together (right-hand sides per CG solve); it does not depend on the thread count,
/// so neither do the results.
constexpr int kHandleBlock = 4;

/// The name the grid types' messages start with (harmonic coordinates unless told otherwise).
constexpr const char* kHarmonicName = "harmonic coordinates";

/// Fails on a cage or grid a grid type (`what`: its name in messages) cannot use.
inline Status check_harmonic_cage(const Mesh& cage, int grid, const std::string& what = kHarmonicName) {
  if (cage.V.rows() < 4 || cage.F.rows() < 4 || cage.V.cols() != 3 || cage.F.cols() != 3)
    return Status::error(what + ": the cage needs at least 4 vertices and 4 triangles");
  if (!cage.V.allFinite()) return Status::error(what + ": non-finite cage coordinates");
  const long nC = cage.V.rows();
  if (cage.F.minCoeff() < 0 || cage.F.maxCoeff() >= nC)
    return Status::error(what + ": cage face index out of range (" + std::to_string(nC) + " vertices)");
  if (grid < harmonic_grid_min || grid > harmonic_grid_max)
    return Status::error(what + ": grid " + std::to_string(grid) + " out of range (" +
                         std::to_string(harmonic_grid_min) + "–" + std::to_string(harmonic_grid_max) + ")");
  const Eigen::RowVector3d lo = cage.V.colwise().minCoeff(), hi = cage.V.colwise().maxCoeff();
  if (!((hi - lo).maxCoeff() > 0)) return Status::error(what + ": the cage has no extent");
  return Status::success();
}

inline Status check_harmonic_points(const Eigen::MatrixXd& V, const std::string& what = kHarmonicName) {
  if (V.rows() == 0) return Status::error(what + ": no points to bind");
  if (V.cols() != 3) return Status::error(what + ": points must be #V×3");
  if (!V.allFinite()) return Status::error(what + ": non-finite point coordinates");
  return Status::success();
}

/// The closest cage point of node s: its face (returned) and barycentric coordinates b3[0..2] (with
/// stride `ld`), from the face found within reach or, for a node farther away, from every face.
inline int closest_node_point(const Grid& g, const std::vector<Vec3>& C, const Eigen::MatrixXi& CF,
                              const std::vector<int>& tri, long s, double* bary, long ld) {
  int i, j, k;
  g.coords(s, i, j, k);
  const Vec3 p = g.position(i, j, k);
  long f0 = tri[s], f1 = f0 + 1;
  if (f0 < 0) f0 = 0, f1 = CF.rows();
  double best = std::numeric_limits<double>::infinity(), b3[3];
  int face = 0;
  for (long f = f0; f < f1; ++f) {
    const double d2 = closest_point_on_triangle(p, C[CF(f, 0)], C[CF(f, 1)], C[CF(f, 2)], b3);
    if (d2 < best) {
      best = d2;
      face = int(f);
      for (int c = 0; c < 3; ++c) bary[c * ld] = b3[c];
    }
  }
  return face;
}

/// A cage on its grid, classified, with the Laplace system of its unknowns: what the solve and the
/// interpolation at points need.
struct HarmonicSystem {
  Grid g;
  long nC = 0;
  std::vector<Vec3> C;
  Eigen::MatrixXi CF;
  std::vector<int> unk;           ///< node → unknown number, -1 for the others
  std::vector<long> unk_node;     ///< unknown → node
  std::vector<int> tri;           ///< node → face of its closest cage point when within reach, else -1
  std::vector<long> dir_node;     ///< Dirichlet node (not an unknown, 26-adjacent to one) → node
  std::vector<int> dir_tri;       ///< Dirichlet node → face of its closest cage point
  Eigen::MatrixXd dir_bary;       ///< #Dirichlet×3: that point's barycentric coordinates in the face
  SpMatR A;                       ///< the 7-point Laplacian of the unknowns
  Eigen::SparseMatrix<double> R;  ///< nU × nC, column j: handle j's right-hand side
  long unknowns() const { return long(unk_node.size()); }
};

/// Builds the grid of `grid` cells on the cage's longest side, classifies its nodes and sets up the
/// system; progress in [0, 0.15]. Warnings (an open cage) go to `result`.
inline Status harmonic_system(const Mesh& cage, int grid, HarmonicSystem& sys, Status& result, const Progress& progress,
                              int threads, const std::string& what = kHarmonicName) {
  const long nC = cage.V.rows();
  const Eigen::RowVector3d lo = cage.V.colwise().minCoeff(), hi = cage.V.colwise().maxCoeff();
  const double longest = (hi - lo).maxCoeff();
  {
    const std::vector<Vec3> C = [&] {
      std::vector<Vec3> c(static_cast<size_t>(nC));
      for (long i = 0; i < nC; ++i) c[i] = cage.V.row(i).transpose();
      return c;
    }();
    const Eigen::MatrixXi& CF = cage.F;
    const long nF = CF.rows();

    // ---- grid: `grid` cells on the longest side, two cells of padding all around ----
    Grid g;
    g.h = longest / grid;
    constexpr int pad = 2;
    for (int d = 0; d < 3; ++d) {
      const int cells = std::max(1, int(std::ceil((hi[d] - lo[d]) / g.h - 1e-9)));
      g.n[d] = cells + 1 + 2 * pad;
      g.origin[d] = 0.5 * (lo[d] + hi[d]) - 0.5 * (g.n[d] - 1) * g.h;
    }
    const long N = g.size();

    // ---- closest cage point of every node within `reach` of the surface ----
    // A Dirichlet node (outside, 26-adjacent to an inside node) is at most √3 h from the surface.
    const double reach = 1.75 * g.h;
    std::vector<double> dist2(static_cast<size_t>(N), std::numeric_limits<double>::infinity());
    std::vector<int> tri(static_cast<size_t>(N), -1);
    std::vector<Vec3> tmin(static_cast<size_t>(nF)), tmax(static_cast<size_t>(nF));
    for (long f = 0; f < nF; ++f) {
      tmin[f] = C[CF(f, 0)].cwiseMin(C[CF(f, 1)]).cwiseMin(C[CF(f, 2)]);
      tmax[f] = C[CF(f, 0)].cwiseMax(C[CF(f, 1)]).cwiseMax(C[CF(f, 2)]);
    }
    auto node_range = [&](double a, double b, int d, int& i0, int& i1) {
      i0 = std::max(0, int(std::ceil((a - reach - g.origin[d]) / g.h)));
      i1 = std::min(g.n[d] - 1, int(std::floor((b + reach - g.origin[d]) / g.h)));
    };
    // One z-slab per task: no two threads write the same node.
    if (!run_tasks(g.n[2], threads, progress, 0.0, 0.04, [&](long k, int, const std::atomic<bool>&) {
          const double z = g.origin[2] + k * g.h;
          double b3[3];
          for (long f = 0; f < nF; ++f) {
            if (z < tmin[f][2] - reach || z > tmax[f][2] + reach) continue;
            int i0, i1, j0, j1;
            node_range(tmin[f][0], tmax[f][0], 0, i0, i1);
            node_range(tmin[f][1], tmax[f][1], 1, j0, j1);
            for (int j = j0; j <= j1; ++j)
              for (int i = i0; i <= i1; ++i) {
                const long id = g.index(i, j, int(k));
                const double d2 =
                    closest_point_on_triangle(g.position(i, j, int(k)), C[CF(f, 0)], C[CF(f, 1)], C[CF(f, 2)], b3);
                if (d2 < dist2[id] && d2 <= reach * reach) dist2[id] = d2, tri[id] = int(f);
              }
          }
        }))
      return Status::error("cancelled");

    // ---- inside / outside by the generalized winding number ----
    std::vector<char> inside(static_cast<size_t>(N), 0);
    const CageReport topology = check_cage(cage);
    const bool closed = topology.closed && topology.consistently_oriented;
    if (!closed)
      result.warnings.push_back(what +
                                ": the cage is not a closed, consistently oriented surface; inside/outside "
                                "follows its generalized winding number");
    // Nodes to evaluate: all of them for an open cage; for a closed one, the nodes near the surface and
    // one node per connected region of the others (the winding number is constant on each region,
    // since two neighbouring far nodes are joined by a segment that cannot cross the surface).
    std::vector<long> eval;
    std::vector<int> region;        // node → region id (far nodes of a closed cage), -1 otherwise
    std::vector<long> region_seed;  // region id → node evaluated for it
    if (closed) {
      region.assign(static_cast<size_t>(N), -1);
      std::vector<long> queue;
      for (long s = 0; s < N; ++s) {
        if (tri[s] >= 0) {
          eval.push_back(s);
          continue;
        }
        if (region[s] >= 0) continue;
        const int id = int(region_seed.size());
        region_seed.push_back(s);
        eval.push_back(s);
        queue.assign(1, s);
        region[s] = id;
        while (!queue.empty()) {
          const long q = queue.back();
          queue.pop_back();
          int i, j, k;
          g.coords(q, i, j, k);
          const int nb[6][3] = {{i - 1, j, k}, {i + 1, j, k}, {i, j - 1, k},
                                {i, j + 1, k}, {i, j, k - 1}, {i, j, k + 1}};
          for (const auto& c : nb) {
            if (c[0] < 0 || c[1] < 0 || c[2] < 0 || c[0] >= g.n[0] || c[1] >= g.n[1] || c[2] >= g.n[2]) continue;
            const long r = g.index(c[0], c[1], c[2]);
            if (tri[r] >= 0 || region[r] >= 0) continue;
            region[r] = id;
            queue.push_back(r);
          }
        }
      }
    } else {
      eval.resize(static_cast<size_t>(N));
      for (long s = 0; s < N; ++s) eval[s] = s;
    }
    std::vector<char> eval_inside(eval.size(), 0);
    constexpr long chunk = 256;
    if (!run_tasks((long(eval.size()) + chunk - 1) / chunk, threads, progress, 0.04, 0.12,
                   [&](long c, int, const std::atomic<bool>&) {
                     const long e1 = std::min<long>(long(eval.size()), (c + 1) * chunk);
                     for (long e = c * chunk; e < e1; ++e) {
                       int i, j, k;
                       g.coords(eval[e], i, j, k);
                       // |w|: an inward-oriented cage has winding number -1 inside.
                       eval_inside[e] = std::abs(winding_number(cage.V, CF, g.position(i, j, k).transpose())) > 0.5;
                     }
                   }))
      return Status::error("cancelled");
    std::vector<char> seed_inside(region_seed.size(), 0);
    for (size_t e = 0; e < eval.size(); ++e) {
      inside[eval[e]] = eval_inside[e];
      if (closed && tri[eval[e]] < 0) seed_inside[region[eval[e]]] = eval_inside[e];
    }
    if (closed)
      for (long s = 0; s < N; ++s)
        if (tri[s] < 0) inside[s] = seed_inside[region[s]];
    region.clear(), region.shrink_to_fit();
    // From here on `inside` marks the unknowns. Border nodes are never unknowns: every unknown then has
    // all its neighbours on the grid. Inside nodes closer than half a cell to the surface take their
    // closest-point value too: then every Dirichlet neighbour of an unknown is within h/2 of its
    // boundary value's location (an outside neighbour, h away from a node ≥ h/2 deep, is within h/2 of
    // the surface), which halves the boundary error and makes nodes lying on the cage exact.
    const double snap2 = 0.25 * g.h * g.h;
    for (long s = 0; s < N; ++s) {
      int i, j, k;
      g.coords(s, i, j, k);
      if (i == 0 || j == 0 || k == 0 || i == g.n[0] - 1 || j == g.n[1] - 1 || k == g.n[2] - 1 || dist2[s] < snap2)
        inside[s] = 0;
    }

    // ---- unknowns and the Dirichlet nodes next to them ----
    std::vector<int> unk(static_cast<size_t>(N), -1), dir(static_cast<size_t>(N), -1);
    std::vector<long> unk_node, dir_node;
    for (long s = 0; s < N; ++s)
      if (inside[s]) {
        unk[s] = int(unk_node.size());
        unk_node.push_back(s);
      }
    auto mark_dirichlet = [&](long s) {
      if (!inside[s] && dir[s] < 0) {
        dir[s] = int(dir_node.size());
        dir_node.push_back(s);
      }
    };
    for (long s : unk_node) {
      int i, j, k;
      g.coords(s, i, j, k);
      for (int dz = -1; dz <= 1; ++dz)
        for (int dy = -1; dy <= 1; ++dy)
          for (int dx = -1; dx <= 1; ++dx) mark_dirichlet(g.index(i + dx, j + dy, k + dz));
    }
    inside.clear(), inside.shrink_to_fit();
    dist2.clear(), dist2.shrink_to_fit();

    // Closest cage point of every Dirichlet node (brute force for the few far from the surface).
    const long nD = long(dir_node.size());
    Eigen::MatrixXd dir_bary(nD, 3);
    std::vector<int> dir_tri(static_cast<size_t>(nD));
    if (!run_tasks((nD + chunk - 1) / chunk, threads, progress, 0.12, 0.15, [&](long c, int, const std::atomic<bool>&) {
          const long e1 = std::min<long>(nD, (c + 1) * chunk);
          for (long e = c * chunk; e < e1; ++e)
            dir_tri[e] = closest_node_point(g, C, CF, tri, dir_node[e], &dir_bary(e, 0), nD);
        }))
      return Status::error("cancelled");

    // ---- operator, right-hand sides ----
    const long nU = long(unk_node.size());
    SpMatR A(nU, nU);
    Eigen::SparseMatrix<double> R(nU, nC);  // column j: handle j's right-hand side
    {
      std::vector<Eigen::Triplet<double, int>> ta, tr;
      ta.reserve(static_cast<size_t>(nU) * 7);
      for (long u = 0; u < nU; ++u) {
        int i, j, k;
        g.coords(unk_node[u], i, j, k);
        ta.emplace_back(int(u), int(u), 6.0);
        const long nb[6] = {g.index(i - 1, j, k), g.index(i + 1, j, k), g.index(i, j - 1, k),
                            g.index(i, j + 1, k), g.index(i, j, k - 1), g.index(i, j, k + 1)};
        for (long s : nb) {
          if (unk[s] >= 0)
            ta.emplace_back(int(u), unk[s], -1.0);
          else
            for (int q = 0; q < 3; ++q) tr.emplace_back(int(u), CF(dir_tri[dir[s]], q), dir_bary(dir[s], q));
        }
      }
      A.setFromTriplets(ta.begin(), ta.end());
      R.setFromTriplets(tr.begin(), tr.end());
    }
    sys.g = g;
    sys.nC = nC;
    sys.C = C;
    sys.CF = CF;
    sys.unk = std::move(unk);
    sys.unk_node = std::move(unk_node);
    sys.tri = std::move(tri);
    sys.dir_node = std::move(dir_node);
    sys.dir_tri = std::move(dir_tri);
    sys.dir_bary = std::move(dir_bary);
    sys.A = std::move(A);
    sys.R = std::move(R);
  }
  return Status::success();
}

/// The interpolation of the grid values at points V (#V×3): Wn (#V×#C) holds the part of the nodes
/// with boundary values, Wint (#V × #unknowns) the trilinear weights of the unknown corners.
struct HarmonicRows {
  Eigen::MatrixXd Wn;
  SpMatR Wint;
  long uncovered = 0;  ///< points in cells without an unknown corner
};

inline void harmonic_rows(const HarmonicSystem& sys, const Eigen::MatrixXd& V, HarmonicRows& out) {
  const Grid& g = sys.g;
  const long nV = V.rows();
  // Trilinear cells of the points, clamped to the grid.
  std::vector<long> cell(static_cast<size_t>(nV));
  std::vector<Eigen::Vector3d> frac(static_cast<size_t>(nV));
  for (long v = 0; v < nV; ++v) {
    int c[3];
    for (int d = 0; d < 3; ++d) {
      const double t = std::clamp((V(v, d) - g.origin[d]) / g.h, 0.0, double(g.n[d] - 1));
      c[d] = std::min(int(std::floor(t)), g.n[d] - 2);
      frac[v][d] = t - c[d];
    }
    cell[v] = g.index(c[0], c[1], c[2]);
  }
  auto corner = [&](long base, int q) {
    return base + (q & 1) + long(g.n[0]) * (((q >> 1) & 1) + long(g.n[1]) * ((q >> 2) & 1));
  };
  out.uncovered = 0;
  out.Wn = Eigen::MatrixXd::Zero(nV, sys.nC);
  out.Wint = SpMatR(nV, std::max<long>(sys.unknowns(), 0));
  std::vector<Eigen::Triplet<double, int>> tw;
  for (long v = 0; v < nV; ++v) {
    bool any_inside = false;
    for (int q = 0; q < 8; ++q) {
      const long s = corner(cell[v], q);
      any_inside |= sys.unk[s] >= 0;
      const double t = ((q & 1) ? frac[v][0] : 1 - frac[v][0]) * ((q & 2) ? frac[v][1] : 1 - frac[v][1]) *
                       ((q & 4) ? frac[v][2] : 1 - frac[v][2]);
      if (t == 0.0) continue;
      if (sys.unk[s] >= 0) {
        tw.emplace_back(int(v), sys.unk[s], t);
      } else {
        double bary[3];
        const int f = closest_node_point(g, sys.C, sys.CF, sys.tri, s, bary, 1);
        for (int c = 0; c < 3; ++c) out.Wn(v, sys.CF(f, c)) += t * bary[c];
      }
    }
    out.uncovered += !any_inside;
  }
  out.Wint.setFromTriplets(tw.begin(), tw.end());
}

inline std::string uncovered_warning(long uncovered, const std::string& what = kHarmonicName) {
  return what + ": " + std::to_string(uncovered) +
         " vertices lie outside the cage or where it is thinner than a grid cell; their weights are those of the "
         "closest cage point";
}

/// Adds the interpolated values of handles [j0, j0 + cols) (their grid solution X, #unknowns × K).
template <int K>
inline void add_handles(HarmonicRows& rows, const Block<K>& X, long j0, long cols) {
  const Block<K> Y = rows.Wint * X;
  rows.Wn.middleCols(j0, cols) += Y.leftCols(cols);
}

/// Rows sum to 1 up to the solver tolerance; make it exact.
inline void normalise_rows(Eigen::MatrixXd& Wn) {
  const Eigen::VectorXd sums = Wn.rowwise().sum();
  for (long v = 0; v < Wn.rows(); ++v)
    if (sums[v] > 0) Wn.row(v) /= sums[v];
}

/// The warning of a cage with no grid node inside (thinner than a cell everywhere).
inline std::string no_unknowns_warning(const std::string& what = kHarmonicName) {
  return what +
         ": no grid node lies inside the cage: it is thinner than a grid cell everywhere (raise the grid); "
         "the weights are those of the closest cage point";
}

/// Solves every handle's field (multigrid-preconditioned CG, kHandleBlock handles per solve) and hands
/// each block of clamped solutions to sink(block, j0, cols, X) on the solving thread; progress in
/// [f0, f1]. Frees the system's operator. Warnings (not converged, no unknowns) go to `result`.
template <class Sink>
inline Status solve_handles(HarmonicSystem& sys, Status& result, const Progress& progress, int threads, Sink&& sink,
                            const std::string& what = kHarmonicName, double f0 = 0.2, double f1 = 1.0) {
  constexpr int K = kHandleBlock;
  const long nU = sys.unknowns(), nC = sys.nC;
  if (nU == 0) {
    result.warnings.push_back(no_unknowns_warning(what));
    if (!report(progress, f1)) return Status::error("cancelled");
    return Status::success();
  }
  Multigrid mg;
  build_multigrid(sys.g, std::vector<long>(sys.unk_node), std::move(sys.A), mg);
  if (mg.coarse.info() != Eigen::Success)
    return Status::error(what + ": the coarse grid system could not be factorised");
  const long blocks = (nC + K - 1) / K;
  // Each solving thread holds about ten blocks of #unknowns × K doubles on the fine level (plus
  // a share more on the coarse ones); cap the threads so that these stay within the budget.
  const double per_solver = 11.5 * double(nU) * K * sizeof(double);
  const long by_memory = std::max(1L, long(1.5e9 / per_solver));
  const int solvers = int(std::min<long>({long(threads), blocks, by_memory}));
  std::vector<MgWork<K>> work;
  for (int t = 0; t < solvers; ++t) work.emplace_back(mg);
  std::atomic<bool> unconverged{false};
  const Eigen::SparseMatrix<double>& R = sys.R;
  if (!run_tasks(blocks, solvers, progress, f0, f1, [&](long blk, int worker, const std::atomic<bool>& stop) {
        const long j0 = blk * K, cols = std::min<long>(K, nC - j0);
        Block<K> B = Block<K>::Zero(nU, K), X;
        for (long c = 0; c < cols; ++c)
          for (Eigen::SparseMatrix<double>::InnerIterator it(R, j0 + c); it; ++it) B(it.row(), c) = it.value();
        const double rel = pcg<K>(mg, B, X, 1e-10, 200, work[worker], stop);
        if (rel < 0) return;  // stopped
        if (rel > 1e-6) unconverged.store(true);
        X = X.cwiseMax(0.0).cwiseMin(1.0);
        sink(blk, j0, cols, X);
      }))
    return Status::error("cancelled");
  if (unconverged.load()) result.warnings.push_back(what + ": the grid solver did not fully converge");
  return Status::success();
}

}  // namespace harmonic_detail

/// Harmonic coordinates of the points V (#V×3) with respect to the closed triangle cage (cage.V #C×3,
/// cage.F #CF×3, outward-oriented), on a grid of `grid` cells along the longest side of the cage's
/// bounding box (harmonic_grid_min … harmonic_grid_max; 32–128 in practice). On success W is #V×#C
/// (column j: handle j's weight field), W ≥ 0 and each row sums to 1; the Status may carry warnings
/// (an open cage, vertices outside the cage). `threads` ≤ 0 means all hardware threads. Fails, leaving
/// W untouched, on empty / non-finite input, face indices out of range, a grid out of range, running
/// out of memory, or when cancelled through `progress` (message "cancelled").
/// Cost: one multigrid-preconditioned CG solve (multigrid.h) per cage vertex, four handles at a time
/// per thread; memory grows with the grid³ nodes, and the solving threads are capped so that their
/// scratch stays within a fixed budget. The results do not depend on the thread count.
CAGELAB_INLINE Status harmonic_coordinates(const Eigen::MatrixXd& V, const Mesh& cage, int grid, Eigen::MatrixXd& W,
                                           const Progress& progress = {}, int threads = 0);

/// A cage's harmonic fields solved on their grid once, to interpolate at any points later
/// (harmonic_interpolate): what streamed binding (stream_bind.h) keeps instead of W. Holds the grid
/// solution of every handle (#unknowns × #C doubles) and two ints per grid node.
struct HarmonicGrid {
  harmonic_detail::HarmonicSystem system;
  std::vector<harmonic_detail::Block<harmonic_detail::kHandleBlock>> X;  ///< per block of handles
  int grid = 0;
  std::string name = harmonic_detail::kHarmonicName;  ///< the type's name in messages
};

/// Solves the harmonic fields of `cage` on a grid of `grid` cells (see harmonic_coordinates) into
/// `out`. Warnings (an open cage, an unconverged solve) come back in the Status. Fails like
/// harmonic_coordinates, leaving `out` untouched.
CAGELAB_INLINE Status harmonic_grid_solve(const Mesh& cage, int grid, HarmonicGrid& out, const Progress& progress = {},
                                          int threads = 0);

/// Harmonic coordinates W (#V×#C) of the points V (#V×3) from a solved grid: row for row what
/// harmonic_coordinates gives for the same cage and grid, bit for bit. The other grid types
/// (bounded_biharmonic.h, local_barycentric.h) interpolate their solved grids with it too. A warning counts the points
/// outside the cage or in parts thinner than a cell.
CAGELAB_INLINE Status harmonic_interpolate(const HarmonicGrid& solved, const Eigen::MatrixXd& V, Eigen::MatrixXd& W);

// Definitions: here in the header-only core, compiled once by core/precompiled/ when
// CAGELAB_PRECOMPILED (precompiled.h).
#if !defined(CAGELAB_PRECOMPILED) || defined(CAGELAB_COMPILE_HARMONIC)

CAGELAB_INLINE Status harmonic_coordinates(const Eigen::MatrixXd& V, const Mesh& cage, int grid, Eigen::MatrixXd& W,
                                           const Progress& progress, int threads) {
  using namespace harmonic_detail;
  Status s = check_harmonic_points(V);
  if (s) s = check_harmonic_cage(cage, grid);
  if (!s) return s;
  if (threads <= 0) threads = int(std::max(1u, std::thread::hardware_concurrency()));
  try {
    Status result;
    HarmonicSystem sys;
    s = harmonic_system(cage, grid, sys, result, progress, threads);
    if (!s) return s;
    HarmonicRows rows;
    harmonic_rows(sys, V, rows);
    if (rows.uncovered > 0) result.warnings.push_back(uncovered_warning(rows.uncovered));
    sys.tri.clear(), sys.tri.shrink_to_fit();
    sys.unk.clear(), sys.unk.shrink_to_fit();
    if (!report(progress, 0.17)) return Status::error("cancelled");
    s = solve_handles(sys, result, progress, threads,
                      [&](long, long j0, long cols, const Block<kHandleBlock>& X) { add_handles(rows, X, j0, cols); });
    if (!s) return s;
    normalise_rows(rows.Wn);
    W.swap(rows.Wn);
    return result;
  } catch (const std::bad_alloc&) {
    return Status::error("harmonic coordinates: out of memory (grid " + std::to_string(grid) + ")");
  }
}

CAGELAB_INLINE Status harmonic_grid_solve(const Mesh& cage, int grid, HarmonicGrid& out, const Progress& progress,
                                          int threads) {
  using namespace harmonic_detail;
  Status s = check_harmonic_cage(cage, grid);
  if (!s) return s;
  if (threads <= 0) threads = int(std::max(1u, std::thread::hardware_concurrency()));
  try {
    Status result;
    HarmonicGrid hg;
    hg.grid = grid;
    s = harmonic_system(cage, grid, hg.system, result, progress, threads);
    if (!s) return s;
    hg.X.resize(static_cast<size_t>((hg.system.nC + kHandleBlock - 1) / kHandleBlock));
    s = solve_handles(hg.system, result, progress, threads,
                      [&](long blk, long, long, const Block<kHandleBlock>& X) { hg.X[static_cast<size_t>(blk)] = X; });
    if (!s) return s;
    hg.system.A = SpMatR();
    hg.system.R = Eigen::SparseMatrix<double>();
    out = std::move(hg);
    return result;
  } catch (const std::bad_alloc&) {
    return Status::error("harmonic coordinates: out of memory (grid " + std::to_string(grid) + ")");
  }
}

CAGELAB_INLINE Status harmonic_interpolate(const HarmonicGrid& solved, const Eigen::MatrixXd& V, Eigen::MatrixXd& W) {
  using namespace harmonic_detail;
  Status s = check_harmonic_points(V, solved.name);
  if (!s) return s;
  try {
    HarmonicRows rows;
    harmonic_rows(solved.system, V, rows);
    if (rows.uncovered > 0) s.warnings.push_back(uncovered_warning(rows.uncovered, solved.name));
    for (size_t blk = 0; blk < solved.X.size() && solved.system.unknowns() > 0; ++blk) {
      const long j0 = long(blk) * kHandleBlock;
      add_handles(rows, solved.X[blk], j0, std::min<long>(kHandleBlock, solved.system.nC - j0));
    }
    normalise_rows(rows.Wn);
    W.swap(rows.Wn);
    return s;
  } catch (const std::bad_alloc&) {
    return Status::error(solved.name + ": out of memory (grid " + std::to_string(solved.grid) + ")");
  }
}

#endif  // CAGELAB_COMPILE_HARMONIC

}  // namespace cagelab
