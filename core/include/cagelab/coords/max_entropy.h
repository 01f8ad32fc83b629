#pragma once
/// Maximum entropy coordinates for closed triangle cages (Hormann, Sukumar: "Maximum Entropy Coordinates
/// for Arbitrary Polytopes", SGP 2008).
///
///   Eigen::MatrixXd W;                                                       // #V×#C, rows sum to 1
///   Status s = maximum_entropy_coordinates(V, cage, MaxEntropyPrior::Area, W);   // then W * C == V
///
/// Per point x the weights maximise the entropy relative to a prior m_i(x), −Σ w_i log(w_i / m_i),
/// subject to Σ w_i = 1 and Σ w_i c_i = x. They are w_i = m_i e^{−λ·(c_i − x)} / Z with the Lagrange
/// multiplier λ ∈ R³ minimising the convex F(λ) = log Σ m_i e^{−λ·(c_i − x)}: a damped Newton solve on λ
/// (3×3 Hessian, backtracking line search), bounded in steps (point_solve.h). Positive inside the cage.
///
/// Priors (the paper's construction for polytopes, made independent of the vertices' valence):
/// m_i ∝ Π_{faces f ∋ i} 1/ρ̂_f(x), with a face function ρ̂_f = ρ_f / (ρ_f + δ_f) that vanishes exactly on
/// the closed triangle f, is positive elsewhere and tends to 1 away from f, so that the coordinates
/// reduce to the triangle's barycentric coordinates on it. δ_f is ρ_f's size at about the face's own
/// size (below). With the paper's plain Π 1/ρ_f, a vertex of valence k gets a prior about ρ^{−k}
/// everywhere: the 25-face pole of a UV-sphere cage outweighs the other vertices by e^80 in the cage's
/// interior, the weights crowd onto the poles and a third of the points need more than 80 Newton steps.
/// With ρ̂ the prior is near 1 for every vertex away from the cage and grows as the paper's near it.
///  - Area (default): ρ_f = A(x,a,b) + A(x,b,c) + A(x,c,a) − A(a,b,c), the surface area of the tetrahedron
///    (x, f) less that of f; the 3D form of the paper's first edge function |v_i − x| + |v_{i+1} − x| −
///    |v_i v_{i+1}|. Evaluated as ½ Σ_k |e_k| (√(h² + d_k²) − d_k), h the height over f's plane and d_k
///    the in-plane distance to edge k, without cancellation near the face. δ_f = A(a,b,c).
///  - SolidAngle: ρ_f = |q| + Re q = |q| (1 + cos(Ω_f / 2)), q = D + iN the complex number whose argument
///    is half the solid angle Ω_f of f (van Oosterom–Strackee: N = det[a b c], D = r_a r_b r_c + r_a b·c +
///    r_b c·a + r_c a·b, with |q|² = 2 Π_edges (r_a r_b + a·b)); the 3D form of the paper's second edge
///    function r_i r_{i+1} + (v_i − x)·(v_{i+1} − x) = r_i r_{i+1} (1 + cos α_i). δ_f = A(a,b,c)^{3/2}.
/// Scale invariance: ρ_f and δ_f scale alike, so ρ̂_f does not change with the scene's scale; the priors
/// are summed in logarithms (log m_i = −Σ log ρ̂_f, log-sum-exp), so that nothing overflows.
///
/// On the cage (within 1e-13 of its diagonal) a point gets the barycentric coordinates of its closest
/// point's triangle: on a cage vertex that vertex's hat, on an edge the edge's linear interpolation,
/// which is the limit of the coordinates there. A point outside the cage gets the values of its
/// closest point on the cage, and the Status warns how many did. A point whose solve does not converge
/// gets its mean value coordinates with negative weights set to 0, renormalised; the Status and the
/// report name them. The kernel evaluates eight points at once, one per vector lane: a pass over the
/// faces for the priors and the winding number, then the Newton iterations, each a pass over the
/// vertices for all lanes.
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <string>
#include <type_traits>
#include <vector>

#include "../precompiled.h"
#include "../mesh.h"
#include "../progress.h"
#include "../status.h"
#include "green.h"
#include "point_lanes.h"
#include "point_solve.h"
#include "simd_math.h"

namespace cagelab {

/// The prior functions of maximum entropy coordinates (see the top of max_entropy.h).
enum class MaxEntropyPrior { Area, SolidAngle };

/// The command-line token of a prior: "area" or "solid-angle".
inline const char* max_entropy_prior_token(MaxEntropyPrior p) {
  return p == MaxEntropyPrior::Area ? "area" : "solid-angle";
}

/// Reads a prior's token; false (and `p` unchanged) for anything else.
inline bool parse_max_entropy_prior(const std::string& token, MaxEntropyPrior& p) {
  if (token == "area") return p = MaxEntropyPrior::Area, true;
  if (token == "solid-angle") return p = MaxEntropyPrior::SolidAngle, true;
  return false;
}

/// Cage data for the maximum entropy kernel, in the unit frame: Green's per-face layout (corners, unit
/// normals, in-plane edge normals, areas), the edges' lengths and each face's δ_f for the prior.
struct MaxEntropyCage {
  GreenCage g;
  std::vector<double> len[3];  ///< length of edge k (opposite corner k); 0 for a face without area
  std::vector<double> flat;    ///< 1 for a face without area (it carries no prior), else 0
  std::vector<double> delta;   ///< δ_f of the prior `prior`; 0 for a face without area

  MaxEntropyCage(const Eigen::MatrixXd& C, const Eigen::MatrixXi& F, MaxEntropyPrior prior) : g(C, F) {
    for (auto& l : len) l.resize(static_cast<size_t>(g.nf));
    flat.resize(static_cast<size_t>(g.nf));
    delta.resize(static_cast<size_t>(g.nf));
    for (long f = 0; f < g.nf; ++f) {
      flat[f] = g.two_area[f] > 0 ? 0.0 : 1.0;
      const double area = 0.5 * g.two_area[f];
      delta[f] = prior == MaxEntropyPrior::Area ? area : area * std::sqrt(area);
      for (int k = 0; k < 3; ++k)
        len[k][f] = g.two_area[f] > 0 ? (C.row(F(f, (k + 2) % 3)) - C.row(F(f, (k + 1) % 3))).norm() : 0.0;
    }
  }
};

namespace mec_detail {

/// The paper's face function ρ_f of one face seen from one point (corners a, b, c relative to the
/// point), and the face's signed solid angle Ω. Inlined into the vectorised loop over the points.
template <bool kArea>
__attribute__((always_inline)) inline void face_prior(const MaxEntropyCage& cage, long f, double ax, double ay,
                                                      double az, double bx, double by, double bz, double cx, double cy,
                                                      double cz, double& rho, double& omega) {
  const double ra = std::sqrt(ax * ax + ay * ay + az * az);
  const double rb = std::sqrt(bx * bx + by * by + bz * bz);
  const double rc = std::sqrt(cx * cx + cy * cy + cz * cz);
  const GreenCage& g = cage.g;
  const double nx = g.n[0][f], ny = g.n[1][f], nz = g.n[2][f];
  // The height over the face's plane from the nearest corner (accurate close to the face), and
  // det[a b c] = 2·area·h.
  const double ea = nx * ax + ny * ay + nz * az, eb = nx * bx + ny * by + nz * bz, ec = nx * cx + ny * cy + nz * cz;
  const double h = ((ra <= rb) & (ra <= rc)) ? ea : (rb <= rc ? eb : ec);
  const double N = g.two_area[f] * h;
  const double D = ra * rb * rc + ra * (bx * cx + by * cy + bz * cz) + rb * (cx * ax + cy * ay + cz * az) +
                   rc * (ax * bx + ay * by + az * bz);
  omega = 2.0 * simd::atan2(N + 0.0, D);
  if constexpr (kArea) {
    const double h2 = h * h;
    // In-plane distances to the edges' lines (positive inside), from the nearer corner of each edge.
    const double d1b = g.m[0][f] * bx + g.m[1][f] * by + g.m[2][f] * bz;
    const double d1c = g.m[0][f] * cx + g.m[1][f] * cy + g.m[2][f] * cz;
    const double d2c = g.m[3][f] * cx + g.m[4][f] * cy + g.m[5][f] * cz;
    const double d2a = g.m[3][f] * ax + g.m[4][f] * ay + g.m[5][f] * az;
    const double d3a = g.m[6][f] * ax + g.m[7][f] * ay + g.m[8][f] * az;
    const double d3b = g.m[6][f] * bx + g.m[7][f] * by + g.m[8][f] * bz;
    const double d1 = rb <= rc ? d1b : d1c, d2 = rc <= ra ? d2c : d2a, d3 = ra <= rb ? d3a : d3b;
    const double q1 = std::sqrt(h2 + d1 * d1), q2 = std::sqrt(h2 + d2 * d2), q3 = std::sqrt(h2 + d3 * d3);
    // √(h² + d²) − d, as h² / (√(h² + d²) + d) where that does not cancel (both evaluated: a division
    // inside a conditional would keep the loop scalar).
    const double t1 = h2 / (q1 + d1), t2 = h2 / (q2 + d2), t3 = h2 / (q3 + d3);
    const double g1 = d1 > 0 ? t1 : q1 - d1, g2 = d2 > 0 ? t2 : q2 - d2, g3 = d3 > 0 ? t3 : q3 - d3;
    rho = 0.5 * (cage.len[0][f] * g1 + cage.len[1][f] * g2 + cage.len[2][f] * g3) + cage.flat[f];
  } else {
    const double q = std::sqrt(N * N + D * D);
    const double t = N * N / (q - D);
    const double r = D >= 0 ? q + D : t;  // |q| + D without cancellation
    rho = cage.flat[f] > 0 ? 1.0 : r;
  }
}

/// Points whose smallest face function is below this go through the exact on-cage test: it holds every
/// point within point_solve_detail::kOnCage of the cage (ρ_f is at most about the distance there).
constexpr double kNearFace = 1e-12;

/// Doubles of scratch space solve_group needs.
inline long scratch_size(long nc) { return 2 * kPointLanes * nc; }

/// Maximum entropy coordinates of m ≤ kPointLanes points (unit frame) into rows [0, m) of out.
template <bool kArea>
void solve_group(const MaxEntropyCage& cage, const point_solve_detail::Frame& frame,
                 const point_solve_detail::Limits& limits, const double* px, const double* py, const double* pz, long m,
                 double* out, long ld, double* scratch, point_solve_detail::LaneOutcome& outcome) {
  using namespace point_solve_detail;
  constexpr int L = kPointLanes;
  const long nf = cage.g.nf, nc = cage.g.nc;
  const PointLanes pts(px, py, pz, m);
  const double *xs = pts.x, *ys = pts.y, *zs = pts.z;
  double* __restrict ell = scratch;          // ell[L·j + l]: log prior of vertex j for point l
  double* __restrict tb = scratch + L * nc;  // per-vertex exponents of one evaluation
  std::fill(ell, ell + L * nc, 0.0);
  alignas(64) double omega_sum[L] = {}, rho_min[L];
  std::fill(rho_min, rho_min + L, std::numeric_limits<double>::infinity());
  const int* k1 = cage.g.corner[0].data();
  const int* k2 = cage.g.corner[1].data();
  const int* k3 = cage.g.corner[2].data();
  for (long f = 0; f < nf; ++f) {
    const double p1x = cage.g.p[0][f], p1y = cage.g.p[1][f], p1z = cage.g.p[2][f];
    const double p2x = cage.g.p[3][f], p2y = cage.g.p[4][f], p2z = cage.g.p[5][f];
    const double p3x = cage.g.p[6][f], p3y = cage.g.p[7][f], p3z = cage.g.p[8][f];
    double* a1 = ell + L * k1[f];  // not restrict: a degenerate face may repeat a vertex
    double* a2 = ell + L * k2[f];
    double* a3 = ell + L * k3[f];
#pragma omp simd
    for (int l = 0; l < L; ++l) {
      double rho, om;
      mec_detail::face_prior<kArea>(cage, f, p1x - xs[l], p1y - ys[l], p1z - zs[l], p2x - xs[l], p2y - ys[l],
                                    p2z - zs[l], p3x - xs[l], p3y - ys[l], p3z - zs[l], rho, om);
      omega_sum[l] += om;
      rho_min[l] = std::min(rho_min[l], rho);
      // log ρ̂ (ρ ≥ 0, ρ̂ = 1 on a face without area); + 1e-300 keeps log's argument normal where ρ = 0 (a
      // std::max here stops GCC 12 vectorising the loop).
      const double lr = simd::log(rho / (rho + cage.delta[f]) + 1e-300);
      a1[l] -= lr;
      a2[l] -= lr;
      a3[l] -= lr;
    }
  }
  bool near[L], skip[L];
  for (int l = 0; l < L; ++l) near[l] = !(rho_min[l] >= kNearFace);
  classify_lanes(frame, pts, near, omega_sum, skip, outcome);
  const double* cx = cage.g.C.col(0).data();  // column-major: the vertices' x, y and z are consecutive
  const double* cy = cage.g.C.col(1).data();
  const double* cz = cage.g.C.col(2).data();
  // F(λ) = log Σ_j exp(ell_j − λ·(c_j − x)), by log-sum-exp; its gradient and Hessian. The moments are
  // taken about the heaviest vertex (the largest exponent): the Hessian is a covariance, and when one
  // vertex carries nearly all the weight (a point near it) E[d dᵀ] − E[d] E[d]ᵀ about x would cancel.
  // tb = ell_j − λ·(c_j − x) per vertex and lane, its largest value `top` and that vertex (sx, sy, sz).
  auto exponents = [&](const double(*lam)[L], double* top, double* sx, double* sy, double* sz) {
    std::fill(top, top + L, -std::numeric_limits<double>::infinity());
    for (long j = 0; j < nc; ++j) {
      const double qx = cx[j], qy = cy[j], qz = cz[j];
#pragma omp simd
      for (int l = 0; l < L; ++l) {
        const double t =
            ell[L * j + l] - (lam[0][l] * (qx - xs[l]) + lam[1][l] * (qy - ys[l]) + lam[2][l] * (qz - zs[l]));
        tb[L * j + l] = t;
        const bool up = t > top[l];
        top[l] = up ? t : top[l];
        sx[l] = up ? qx : sx[l], sy[l] = up ? qy : sy[l], sz[l] = up ? qz : sz[l];
      }
    }
  };
  auto eval = [&](const double(*lam)[L], double* F, double(*g)[L], double(*H)[L]) {
    alignas(64) double top[L], sx[L] = {}, sy[L] = {}, sz[L] = {}, Z[L] = {}, G0[L] = {}, G1[L] = {}, G2[L] = {};
    alignas(64) double H0[L] = {}, H1[L] = {}, H2[L] = {}, H3[L] = {}, H4[L] = {}, H5[L] = {};
    exponents(lam, top, sx, sy, sz);
    for (long j = 0; j < nc; ++j) {
      const double qx = cx[j], qy = cy[j], qz = cz[j];
#pragma omp simd
      for (int l = 0; l < L; ++l) {
        const double e = simd::exp(tb[L * j + l] - top[l]);
        const double dx = qx - sx[l], dy = qy - sy[l], dz = qz - sz[l];
        const double ex = e * dx, ey = e * dy, ez = e * dz;
        Z[l] += e;
        G0[l] += ex, G1[l] += ey, G2[l] += ez;
        H0[l] += ex * dx, H1[l] += ex * dy, H2[l] += ex * dz, H3[l] += ey * dy, H4[l] += ey * dz, H5[l] += ez * dz;
      }
    }
#pragma omp simd
    for (int l = 0; l < L; ++l) {
      const double iz = 1.0 / Z[l];
      const double m0 = G0[l] * iz, m1 = G1[l] * iz, m2 = G2[l] * iz;  // Σ w (c − heaviest vertex)
      F[l] = top[l] + simd::log(Z[l]);                                 // Z ≥ 1: the heaviest vertex's term is e⁰
      g[0][l] = -(m0 + (sx[l] - xs[l])), g[1][l] = -(m1 + (sy[l] - ys[l])), g[2][l] = -(m2 + (sz[l] - zs[l]));
      H[0][l] = H0[l] * iz - m0 * m0, H[1][l] = H1[l] * iz - m0 * m1, H[2][l] = H2[l] * iz - m0 * m2;
      H[3][l] = H3[l] * iz - m1 * m1, H[4][l] = H4[l] * iz - m1 * m2, H[5][l] = H5[l] * iz - m2 * m2;
    }
  };
  double(*lam)[L] = outcome.lam;
  bool converged[L];
  newton_lanes(eval, limits, skip, lam, outcome.iterations, converged);
  // The weights at the solution.
  alignas(64) double top[L], sx[L] = {}, sy[L] = {}, sz[L] = {};
  exponents(lam, top, sx, sy, sz);
  for (long j = 0; j < nc; ++j) {
#pragma omp simd
    for (int l = 0; l < L; ++l) tb[L * j + l] = simd::exp(tb[L * j + l] - top[l]);
  }
  pts.store_normalised(tb, nc, out, ld);
  mark_failed(m, converged, outcome);
}

/// maximum_entropy_coordinates with explicit solve limits (tests force non-convergence with them).
CAGELAB_INLINE Status maximum_entropy_coordinates_limited(const Eigen::MatrixXd& V, const Mesh& cage,
                                                          MaxEntropyPrior prior, Eigen::MatrixXd& W,
                                                          const Progress& progress, int threads,
                                                          PointSolveReport* report,
                                                          const point_solve_detail::Limits& limits);

}  // namespace mec_detail

/// Maximum entropy coordinates W (#V×#C, column-major, rows sum to 1, non-negative) of the points V
/// (#V×3) with respect to the closed, outward-oriented triangle cage (cage.V #C×3, cage.F #CF×3) and the
/// prior `prior`, on `threads` threads (0 = all). Points on and outside the cage, and points whose solve
/// does not converge, get the values described at the top of this file; the Status warns about the
/// latter two, and `report` (if given) counts the Newton iterations and lists the points that did not
/// converge. Fails on empty, non-finite or out-of-range input, or when `progress` cancels; W is then
/// left untouched.
CAGELAB_INLINE Status maximum_entropy_coordinates(const Eigen::MatrixXd& V, const Mesh& cage, MaxEntropyPrior prior,
                                                  Eigen::MatrixXd& W, const Progress& progress = {}, int threads = 0,
                                                  PointSolveReport* report = nullptr);

// Definitions: here in the header-only core, compiled once by core/precompiled/ when
// CAGELAB_PRECOMPILED (precompiled.h).
#if !defined(CAGELAB_PRECOMPILED) || defined(CAGELAB_COMPILE_MAX_ENTROPY)

CAGELAB_INLINE Status mec_detail::maximum_entropy_coordinates_limited(const Eigen::MatrixXd& V, const Mesh& cage,
                                                                      MaxEntropyPrior prior, Eigen::MatrixXd& W,
                                                                      const Progress& progress, int threads,
                                                                      PointSolveReport* report,
                                                                      const point_solve_detail::Limits& limits) {
  constexpr const char* name = "maximum entropy coordinates";
  Status s = point_solve_detail::check_input(name, V, cage);
  if (!s) return s;
  const point_solve_detail::Frame frame(cage);
  const MaxEntropyCage mc(frame.C, frame.F, prior);
  const long size = scratch_size(mc.g.nc);
  auto run = [&](auto area) {
    return point_solve_detail::solve_points(
        name, V, frame, size, W, progress, threads, report,
        [&](const double* px, const double* py, const double* pz, long m, double* out, long ld, double* scratch,
            point_solve_detail::LaneOutcome& o) {
          solve_group<decltype(area)::value>(mc, frame, limits, px, py, pz, m, out, ld, scratch, o);
        });
  };
  return prior == MaxEntropyPrior::Area ? run(std::true_type{}) : run(std::false_type{});
}

CAGELAB_INLINE Status maximum_entropy_coordinates(const Eigen::MatrixXd& V, const Mesh& cage, MaxEntropyPrior prior,
                                                  Eigen::MatrixXd& W, const Progress& progress, int threads,
                                                  PointSolveReport* report) {
  return mec_detail::maximum_entropy_coordinates_limited(V, cage, prior, W, progress, threads, report,
                                                         point_solve_detail::Limits{});
}

#endif  // CAGELAB_COMPILE_MAX_ENTROPY

}  // namespace cagelab
