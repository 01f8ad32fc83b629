#pragma once
/// Maximum likelihood coordinates for closed triangle cages (Chang, Deng, Hormann: "Maximum Likelihood
/// Coordinates", SGP 2023).
///
///   Eigen::MatrixXd W;                                        // #V×#C, rows sum to 1
///   Status s = maximum_likelihood_coordinates(V, cage, W);    // then W * C == V
///
/// Per point x: the cage is projected onto the unit sphere around x (u_i = (c_i − x) / |c_i − x|). Each
/// triangle's spherical image gets the integral m_f of the sphere's unit normal over it (its mean vector
/// ½ Σ_edges θ_e n_e, pointing into the image whichever side of the face x sees), and each vertex the
/// direction of the integral over the images of its faces, ν̄_i = M_i / |M_i| with M_i = Σ_{f ∋ i} m_f.
/// The maximum likelihood weights of these directions maximise Σ log ŵ_i subject to Σ ŵ_i = 1 and
/// Σ ŵ_i ν̄_i = 0: ŵ_i = 1 / (n + λ·ν̄_i) with λ ∈ R³ minimising the convex F(λ) = −Σ log(n + λ·ν̄_i)
/// on {n + λ·ν̄_i > 0} (n = #C); a damped Newton solve on λ (3×3 Hessian, backtracking line search),
/// bounded in steps (point_solve.h). In a convex cage Σ_i |M_i| ν̄_i = 3 Σ_f m_f = 0 (the images tile
/// the sphere), so 0 lies inside the directions' hull and the solution exists; in a non-convex one the
/// images seen from behind overlap, and a point whose directions end up in a half-space (λ diverging,
/// detected by Σ ŵ_i ≠ 1) is reported and gets the fallback. (Normalising each m_f first, as some
/// implementations do, loses the tiling: near a corner of a box the directions then lie in a half-space
/// and linear precision fails by a few percent of the diagonal.) Writing m_f = Σ_{j ∈ f} β_fj (c_j − x)
/// with β_fj ≥ 0 (Ju's face weights, sign-corrected for faces seen from behind) carries ŵ back to the
/// cage: w_j ∝ Σ_{f ∋ j} β_fj Σ_{i ∈ f} ŵ_i / |M_i| ≥ 0, with Σ w_j (c_j − x) = Σ ŵ_i ν̄_i = 0 at the
/// solution. The M_i are summed from these same combinations, so linear precision holds to the solve's
/// tolerance whatever the rounding of the face weights. Everything is a direction or an angle: the
/// coordinates do not depend on the scene's scale.
///
/// On the cage (within 1e-13 of its diagonal) a point gets the barycentric coordinates of
/// its closest point's triangle: on a cage vertex that vertex's hat, on an edge the edge's linear
/// interpolation. A point outside the cage gets the values of its closest point on the cage, and the
/// Status warns how many did. A point whose solve does not converge gets its mean value coordinates
/// with negative weights set to 0, renormalised; the Status and the report name them. The kernel
/// evaluates eight points at once, one per vector lane: a pass over the faces (directions, face
/// weights and the winding number), then the Newton iterations, each a pass over the vertices.
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <vector>

#include "../precompiled.h"
#include "../mesh.h"
#include "../progress.h"
#include "../status.h"
#include "mean_value.h"
#include "point_lanes.h"
#include "point_solve.h"
#include "simd_math.h"

namespace cagelab {

namespace mlc_detail {

/// Doubles of scratch space solve_group needs for a cage of nc vertices and nf faces.
inline long scratch_size(long nc, long nf) { return kPointLanes * (6 * nc + 3 * nf); }

/// Maximum likelihood coordinates of m ≤ kPointLanes points (unit frame) into rows [0, m) of out.
inline void solve_group(const MeanValueCage& cage, const point_solve_detail::Frame& frame,
                        const point_solve_detail::Limits& limits, const double* px, const double* py, const double* pz,
                        long m, double* out, long ld, double* scratch, point_solve_detail::LaneOutcome& outcome) {
  using namespace point_solve_detail;
  constexpr int L = kPointLanes;
  const long nf = cage.nf, nc = cage.nc;
  const PointLanes pts(px, py, pz, m);
  const double *xs = pts.x, *ys = pts.y, *zs = pts.z;
  double* __restrict dir = scratch;                // dir[L·(3j + d) + l]: Σ m_f, then ν̄_j
  double* __restrict ilen = scratch + 3 * L * nc;  // 1 / |Σ m_f| of vertex j
  double* __restrict what = ilen + L * nc;         // ŵ_j at the solution
  double* __restrict wacc = what + L * nc;         // the weights of the cage vertices
  double* __restrict beta = wacc + L * nc;         // beta[L·(3f + k) + l]: corner k's share of m_f
  std::fill(dir, dir + 3 * L * nc, 0.0);
  alignas(64) double omega_sum[L] = {}, dmin[L], splane[L] = {};
  std::fill(dmin, dmin + L, std::numeric_limits<double>::infinity());
  const int* k1 = cage.corner[0].data();
  const int* k2 = cage.corner[1].data();
  const int* k3 = cage.corner[2].data();
  for (long f = 0; f < nf; ++f) {
    const double p1x = cage.p[0][f], p1y = cage.p[1][f], p1z = cage.p[2][f];
    const double p2x = cage.p[3][f], p2y = cage.p[4][f], p2z = cage.p[5][f];
    const double p3x = cage.p[6][f], p3y = cage.p[7][f], p3z = cage.p[8][f];
    const double nx = cage.n[0][f], ny = cage.n[1][f], nz = cage.n[2][f];
    double* a1 = dir + 3 * L * k1[f];  // not restrict: a degenerate face may repeat a vertex
    double* a2 = dir + 3 * L * k2[f];
    double* a3 = dir + 3 * L * k3[f];
    double* __restrict b = beta + 3 * L * f;
#pragma omp simd
    for (int l = 0; l < L; ++l) {
      const double ax = p1x - xs[l], ay = p1y - ys[l], az = p1z - zs[l];
      const double bx = p2x - xs[l], by = p2y - ys[l], bz = p2z - zs[l];
      const double cx = p3x - xs[l], cy = p3y - ys[l], cz = p3z - zs[l];
      double w1, w2, w3, dm, am, sp;
      mvc_detail::face_weights(ax, ay, az, bx, by, bz, cx, cy, cz, nx, ny, nz, w1, w2, w3, dm, am, sp);
      // The face's mean vector Σ w_k (c_k − x) (signed by the face's orientation seen from x), in Ju's
      // weights; the factor they share with every face of the point cancels in ν̄.
      const double sg = w1 + w2 + w3 >= 0 ? 1.0 : -1.0;
      const double q1 = std::max(0.0, sg * w1), q2 = std::max(0.0, sg * w2), q3 = std::max(0.0, sg * w3);
      const double mx = q1 * ax + q2 * bx + q3 * cx, my = q1 * ay + q2 * by + q3 * cy, mz = q1 * az + q2 * bz + q3 * cz;
      b[l] = q1, b[L + l] = q2, b[2 * L + l] = q3;
      a1[l] += mx, a1[L + l] += my, a1[2 * L + l] += mz;
      a2[l] += mx, a2[L + l] += my, a2[2 * L + l] += mz;
      a3[l] += mx, a3[L + l] += my, a3[2 * L + l] += mz;
      // The signed solid angle, for the winding number (van Oosterom & Strackee).
      const double ra = std::sqrt(ax * ax + ay * ay + az * az), rb = std::sqrt(bx * bx + by * by + bz * bz);
      const double rc = std::sqrt(cx * cx + cy * cy + cz * cz);
      const double ea = nx * ax + ny * ay + nz * az, eb = nx * bx + ny * by + nz * bz, ec = nx * cx + ny * cy + nz * cz;
      const double N = ((ra <= rb) & (ra <= rc)) ? ea : (rb <= rc ? eb : ec);
      const double D = ra * rb * rc + ra * (bx * cx + by * cy + bz * cz) + rb * (cx * ax + cy * ay + cz * az) +
                       rc * (ax * bx + ay * by + az * bz);
      omega_sum[l] += 2.0 * simd::atan2(N + 0.0, D);
      dmin[l] = std::min(dmin[l], dm);
      splane[l] = std::max(splane[l], sp);
    }
  }
  for (long j = 0; j < nc; ++j) {
    double* d = dir + 3 * L * j;
#pragma omp simd
    for (int l = 0; l < L; ++l) {
      const double len = std::sqrt(d[l] * d[l] + d[L + l] * d[L + l] + d[2 * L + l] * d[2 * L + l]);
      const double r = 1.0 / std::max(len, 1e-300);
      const double il = len > 0 ? r : 0.0;
      d[l] *= il, d[L + l] *= il, d[2 * L + l] *= il;
      ilen[L * j + l] = il;
    }
  }
  bool near[L], skip[L];
  for (int l = 0; l < L; ++l) near[l] = !(dmin[l] > 1e-12) || splane[l] > 0;
  classify_lanes(frame, pts, near, omega_sum, skip, outcome);
  const double n = static_cast<double>(nc);
  // F(λ) = −Σ_j log(n + λ·ν̄_j), +∞ outside its domain; its gradient and Hessian.
  auto eval = [&](const double(*lam)[L], double* F, double(*g)[L], double(*H)[L]) {
    alignas(64) double S[L] = {}, tmin[L], G0[L] = {}, G1[L] = {}, G2[L] = {};
    alignas(64) double H0[L] = {}, H1[L] = {}, H2[L] = {}, H3[L] = {}, H4[L] = {}, H5[L] = {};
    std::fill(tmin, tmin + L, std::numeric_limits<double>::infinity());
    for (long j = 0; j < nc; ++j) {
      const double* d = dir + 3 * L * j;
#pragma omp simd
      for (int l = 0; l < L; ++l) {
        const double vx = d[l], vy = d[L + l], vz = d[2 * L + l];
        const double t = n + lam[0][l] * vx + lam[1][l] * vy + lam[2][l] * vz;
        const double it = 1.0 / t, it2 = it * it;
        tmin[l] = std::min(tmin[l], t);
        S[l] += simd::log(t);  // |t| where t ≤ 0: such a λ is rejected below
        G0[l] += vx * it, G1[l] += vy * it, G2[l] += vz * it;
        H0[l] += vx * vx * it2, H1[l] += vx * vy * it2, H2[l] += vx * vz * it2;
        H3[l] += vy * vy * it2, H4[l] += vy * vz * it2, H5[l] += vz * vz * it2;
      }
    }
    for (int l = 0; l < L; ++l) {
      F[l] = tmin[l] > 0 ? -S[l] : std::numeric_limits<double>::infinity();
      g[0][l] = -G0[l], g[1][l] = -G1[l], g[2][l] = -G2[l];
      H[0][l] = H0[l], H[1][l] = H1[l], H[2][l] = H2[l], H[3][l] = H3[l], H[4][l] = H4[l], H[5][l] = H5[l];
    }
  };
  double(*lam)[L] = outcome.lam;
  bool converged[L];
  newton_lanes(eval, limits, skip, lam, outcome.iterations, converged);
  // ŵ at the solution, carried back to the cage vertices through the faces. Σ ŵ = 1 + λ·∇F / n is 1
  // at a true solution; it is not when λ runs off to infinity (no solution), where ∇F → 0 too.
  alignas(64) double wsum[L] = {};
  for (long j = 0; j < nc; ++j) {
    const double* d = dir + 3 * L * j;
#pragma omp simd
    for (int l = 0; l < L; ++l) {
      const double wh = 1.0 / (n + lam[0][l] * d[l] + lam[1][l] * d[L + l] + lam[2][l] * d[2 * L + l]);
      wsum[l] += wh;
      what[L * j + l] = ilen[L * j + l] * wh;
      wacc[L * j + l] = 0.0;
    }
  }
  for (int l = 0; l < L; ++l) converged[l] = converged[l] && std::abs(wsum[l] - 1.0) <= 1e-9;
  for (long f = 0; f < nf; ++f) {
    double* a1 = wacc + L * k1[f];
    double* a2 = wacc + L * k2[f];
    double* a3 = wacc + L * k3[f];
    const double* h1 = what + L * k1[f];
    const double* h2 = what + L * k2[f];
    const double* h3 = what + L * k3[f];
    const double* __restrict b = beta + 3 * L * f;
#pragma omp simd
    for (int l = 0; l < L; ++l) {
      const double s = h1[l] + h2[l] + h3[l];
      a1[l] += s * b[l];
      a2[l] += s * b[L + l];
      a3[l] += s * b[2 * L + l];
    }
  }
  pts.store_normalised(wacc, nc, out, ld);
  mark_failed(m, converged, outcome);
}

/// maximum_likelihood_coordinates with explicit solve limits (tests force non-convergence with them).
CAGELAB_INLINE Status maximum_likelihood_coordinates_limited(const Eigen::MatrixXd& V, const Mesh& cage,
                                                             Eigen::MatrixXd& W, const Progress& progress, int threads,
                                                             PointSolveReport* report,
                                                             const point_solve_detail::Limits& limits);

}  // namespace mlc_detail

/// Maximum likelihood coordinates W (#V×#C, column-major, rows sum to 1, non-negative) of the points V
/// (#V×3) with respect to the closed, outward-oriented triangle cage (cage.V #C×3, cage.F #CF×3), on
/// `threads` threads (0 = all). Points on and outside the cage, and points whose solve does not
/// converge, get the values described at the top of this file; the Status warns about the latter two,
/// and `report` (if given) counts the Newton iterations and lists the points that did not converge.
/// Fails on empty, non-finite or out-of-range input, or when `progress` cancels; W is then left
/// untouched.
CAGELAB_INLINE Status maximum_likelihood_coordinates(const Eigen::MatrixXd& V, const Mesh& cage, Eigen::MatrixXd& W,
                                                     const Progress& progress = {}, int threads = 0,
                                                     PointSolveReport* report = nullptr);

// Definitions: here in the header-only core, compiled once by core/precompiled/ when
// CAGELAB_PRECOMPILED (precompiled.h).
#if !defined(CAGELAB_PRECOMPILED) || defined(CAGELAB_COMPILE_MAX_LIKELIHOOD)

CAGELAB_INLINE Status mlc_detail::maximum_likelihood_coordinates_limited(const Eigen::MatrixXd& V, const Mesh& cage,
                                                                         Eigen::MatrixXd& W, const Progress& progress,
                                                                         int threads, PointSolveReport* report,
                                                                         const point_solve_detail::Limits& limits) {
  constexpr const char* name = "maximum likelihood coordinates";
  Status s = point_solve_detail::check_input(name, V, cage);
  if (!s) return s;
  const point_solve_detail::Frame frame(cage);
  const MeanValueCage mc(frame.C, frame.F);
  return point_solve_detail::solve_points(
      name, V, frame, scratch_size(mc.nc, mc.nf), W, progress, threads, report,
      [&](const double* px, const double* py, const double* pz, long m, double* out, long ld, double* scratch,
          point_solve_detail::LaneOutcome& o) { solve_group(mc, frame, limits, px, py, pz, m, out, ld, scratch, o); });
}

CAGELAB_INLINE Status maximum_likelihood_coordinates(const Eigen::MatrixXd& V, const Mesh& cage, Eigen::MatrixXd& W,
                                                     const Progress& progress, int threads, PointSolveReport* report) {
  return mlc_detail::maximum_likelihood_coordinates_limited(V, cage, W, progress, threads, report,
                                                            point_solve_detail::Limits{});
}

#endif  // CAGELAB_COMPILE_MAX_LIKELIHOOD

}  // namespace cagelab
