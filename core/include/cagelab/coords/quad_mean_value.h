#pragma once
/// Mean value coordinates for cages of triangles and quads (Thiery, Memari, Boubekeur: "Mean value
/// coordinates for quad cages in 3D", ACM TOG 37(6), SIGGRAPH Asia 2018).
///
///   Eigen::MatrixXd W;                                          // #V×#C, rows sum to 1
///   Status s = quad_mean_value_coordinates(V, cage, W);        // cage.Q: its quads; then W * cage.V == V
///
/// Each face f contributes w_i = ∫ φ_i / |y − x| dσ(y) to the weight of its corner i, the integral over
/// the face's projection onto the unit sphere around the point x (signed: a face seen from behind
/// counts negatively), φ_i the face's basis: barycentric on a triangle, bilinear on a quad (a, b, c, d),
/// which stands for the patch y(u, v) = (1−u)(1−v)a + u(1−v)b + uv c + (1−u)v d, planar or not. Rows are
/// normalised to sum to 1.
///
/// Triangles get Ju's closed form through mean_value.h's per-face code, so a cage without quads gives
/// mean_value_coordinates exactly (the same function is called). A quad has no closed form; as in the
/// paper, three of its four integrals are exact and only the fourth is numerical:
///  - Σ_i w_i (p_i − x) = ∫ (y − x)/|y − x| dσ is the quad's mean vector, which depends only on the
///    boundary, so it is that of the two triangles (a, b, c), (a, c, d) of F, whose closed-form weights
///    w_T satisfy it exactly: w = w_T + λ ν, with ν the null vector of the 3×4 matrix [p_i − x]
///    (ν_i = ± det of the other three p_j − x);
///  - λ = (ν·I − ν·w_T) / |ν|², I the four integrals by tensor Gauss–Legendre rules on the (u, v)
///    square: 6×6, 8×8 or 12×12 points on the whole quad when the point is 4.5, 2.5 or 1.6 of its
///    bounding radii away (each to ~1e-10 of the quad's weights), else on the cells of a quadtree split
///    until each cell is far enough for one of them. The closed-form part and the whole-quad rules run
///    for eight points at once, one per vector lane; the closer pairs one at a time.
/// So every face's weights have the exact mean vector, and linear precision W·C = V holds to rounding
/// (~1e-15 of the cage's diagonal, as mean value coordinates, also within 1e-11 of a quad), whatever the
/// quadrature's error, which only sets how closely w follows the integrals. Close to a quad, where the
/// minors in ν lose their relative accuracy, the null direction is w_T − w_T' instead, with w_T' the
/// closed form of the other split (a, b, d), (b, c, d), and the smaller of the two is the base (the
/// other is large, and cancels, when x is near one of its triangles).
///
/// On the cage (within 1e-12 of the cage's diagonal): a cage vertex gets its hat (weight 1), a point on
/// a triangle its barycentric coordinates, a point on a quad's patch the bilinear basis at its (u, v)
/// (on an edge both are the linear interpolation along it). Elsewhere, outside the cage too, the weights
/// are the same signed integrals: the extension that mean_value.h uses, smooth off the cage, continuous
/// across it, linearly precise everywhere (negative weights can appear outside, in non-convex cages and
/// next to non-planar quads).
/// All tolerances are relative to the cage's diagonal, to a face's size, or dimensionless.
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "../precompiled.h"
#include "../aligned_storage.h"
#include "../mesh.h"
#include "../progress.h"
#include "../status.h"
#include "mean_value.h"
#include "parallel_blocks.h"
#include "point_lanes.h"

namespace cagelab {

namespace qmvc_detail {

/// The tensor Gauss–Legendre rules, by points per direction, and the smallest distance of a cell's
/// centre from the point, in bounding radii of the cell, at which each integrates the cell to ~1e-10 of
/// its largest integral (the worst over directions: 6×6 points from 4.5 radii, 8×8 from 2.5, 12×12
/// from 1.6). There is no cheaper rule for farther points: the lanes of a group each take their own
/// rule, and a group of points in no spatial order would then run one rule more for most quads.
inline constexpr int kRules = 3;
inline constexpr int kOrders[kRules] = {6, 8, 12};
inline constexpr double kRatios[kRules] = {4.5, 2.5, 1.6};
inline constexpr int kMaxOrder = 12;
/// Quadtree depth at which a cell is integrated whatever its distance (its size is then at rounding
/// of the quad's: only a point within 1e-12 of the diagonal of the patch gets there, and it is on it).
inline constexpr int kMaxDepth = 50;

/// The n-point Gauss–Legendre rule on [0, 1] (n ≤ kMaxOrder), computed in long double.
struct GaussRule {
  int n = 0;
  double x[kMaxOrder] = {};
  double w[kMaxOrder] = {};
};

inline GaussRule gauss_legendre_01(int n) {
  using R = long double;
  GaussRule g;
  g.n = n;
  const R pi = 3.141592653589793238462643383279502884L;
  for (int i = 0; i < n; ++i) {
    R z = std::cos(pi * (i + R(0.75)) / (n + R(0.5)));
    R dp = 1;
    for (int it = 0; it < 100; ++it) {
      R p0 = 1, p1 = z;
      for (int k = 2; k <= n; ++k) {
        const R p2 = ((2 * k - 1) * z * p1 - (k - 1) * p0) / k;
        p0 = p1, p1 = p2;
      }
      dp = n * (z * p1 - p0) / (z * z - 1);
      const R dz = p1 / dp;
      z -= dz;
      if (std::fabs(dz) <= R(1e-19)) break;
    }
    g.x[i] = static_cast<double>((1 - z) / 2);
    g.w[i] = static_cast<double>(1 / ((1 - z * z) * dp * dp));
  }
  return g;
}

/// Doubles per row of a cell's rule (see QuadMeanValueCage::rows).
inline constexpr int kRowSize = 12;

}  // namespace qmvc_detail

/// A cage of triangles and quads laid out for the quad mean value kernel.
struct QuadMeanValueCage {
  long nc = 0;         ///< #C
  long nq = 0;         ///< #Q
  double scale = 0;    ///< bounding-box diagonal of the cage
  MeanValueCage tris;  ///< the cage's triangles that are not halves of quads
  /// Four triangles per quad q = (a, b, c, d): rows 4q, 4q + 1 are F's split (a, b, c), (a, c, d),
  /// rows 4q + 2, 4q + 3 the other one, (a, b, d), (b, c, d).
  MeanValueCage halves;
  std::vector<int> corner[4];     ///< cage vertex of corner k of quad q
  std::vector<double> centre[3];  ///< (a + b + c + d) / 4, the patch's point at (½, ½)
  std::vector<double> radius;     ///< largest distance from the centre to a corner: the patch is inside
  /// m[3i + d][q]: M_i with ν_i = M_i·(p_1 − x) for i = 0 and M_i·(p_0 − x) otherwise, the cofactors
  /// of [p_0 − x … p_3 − x] that make Σ ν_i (p_i − x) = 0.
  std::vector<double> m[12];
  /// Per quad, for each rule r of kOrders, per row t of the rule (v = x_t) the twelve doubles A(3) B(3)
  /// P(3) Q(3): the sample at node u = x_s is A + u B and its normal times half its weight g_s P + g_s u Q
  /// (the row's weight g_t folded in).
  std::vector<double> rows[qmvc_detail::kRules];
  qmvc_detail::GaussRule rule[qmvc_detail::kRules];
  Eigen::MatrixXd C;  ///< #C×3

  QuadMeanValueCage() = default;
  /// For the cage vertices C (#C×3), its triangles that are not halves of quads T (#T×3), and its quads
  /// Q (#Q×4); indices already checked.
  QuadMeanValueCage(const Eigen::MatrixXd& C_, const Eigen::MatrixXi& T, const Eigen::MatrixXi& Q)
      : nc(C_.rows()), nq(Q.rows()), scale(bbox_diagonal(C_)), tris(C_, T), C(C_) {
    using qmvc_detail::kRowSize;
    Eigen::MatrixXi H(4 * nq, 3);
    for (long q = 0; q < nq; ++q) {
      const int a = Q(q, 0), b = Q(q, 1), c = Q(q, 2), d = Q(q, 3);
      H.row(4 * q) << a, b, c;
      H.row(4 * q + 1) << a, c, d;
      H.row(4 * q + 2) << a, b, d;
      H.row(4 * q + 3) << b, c, d;
    }
    halves = MeanValueCage(C, H);
    for (int r = 0; r < qmvc_detail::kRules; ++r) {
      rule[r] = qmvc_detail::gauss_legendre_01(qmvc_detail::kOrders[r]);
      rows[r].resize(static_cast<size_t>(kRowSize * qmvc_detail::kOrders[r] * nq));
    }
    for (auto& v : corner) v.resize(static_cast<size_t>(nq));
    for (auto& v : centre) v.resize(static_cast<size_t>(nq));
    for (auto& v : m) v.resize(static_cast<size_t>(nq));
    radius.resize(static_cast<size_t>(nq));
    for (long q = 0; q < nq; ++q) {
      const size_t i = static_cast<size_t>(q);
      Eigen::Vector3d p[4];
      for (int k = 0; k < 4; ++k) corner[k][i] = Q(q, k), p[k] = C.row(Q(q, k)).transpose();
      const Eigen::Vector3d mid = (p[0] + p[1] + p[2] + p[3]) / 4.0;
      double rad = 0;
      for (const auto& y : p) rad = std::max(rad, (y - mid).norm());
      for (int d = 0; d < 3; ++d) centre[d][i] = mid[d];
      radius[i] = rad;
      const Eigen::Vector3d M[4] = {(p[2] - p[1]).cross(p[3] - p[1]), -(p[2] - p[0]).cross(p[3] - p[0]),
                                    (p[1] - p[0]).cross(p[3] - p[0]), -(p[1] - p[0]).cross(p[2] - p[0])};
      for (int k = 0; k < 4; ++k)
        for (int d = 0; d < 3; ++d) m[3 * k + d][i] = M[k][d];
      const Eigen::Vector3d D = p[3] - p[0], E = p[0] - p[1] + p[2] - p[3];
      for (int r = 0; r < qmvc_detail::kRules; ++r) {
        const qmvc_detail::GaussRule& g = rule[r];
        for (int t = 0; t < g.n; ++t) {
          const double v = g.x[t];
          const Eigen::Vector3d A = (1 - v) * p[0] + v * p[3];
          const Eigen::Vector3d B = (1 - v) * (p[1] - p[0]) + v * (p[2] - p[3]);  // y_u on the row
          const Eigen::Vector3d P = 0.5 * g.w[t] * B.cross(D), Qv = 0.5 * g.w[t] * B.cross(E);
          double* row = rows[r].data() + kRowSize * (static_cast<size_t>(g.n) * i + static_cast<size_t>(t));
          for (int d = 0; d < 3; ++d) row[d] = A[d], row[3 + d] = B[d], row[6 + d] = P[d], row[9 + d] = Qv[d];
        }
      }
    }
  }
};

namespace qmvc_detail {

inline double sq(double x) { return x * x; }

/// Corner offsets a[k] = p_k − x of quad q.
inline void quad_offsets(const QuadMeanValueCage& cage, long q, const double* x, double a[4][3]) {
  for (int k = 0; k < 4; ++k)
    for (int d = 0; d < 3; ++d) a[k][d] = cage.C(cage.corner[k][static_cast<size_t>(q)], d) - x[d];
}

/// The patch's point relative to x at (u, v), from the corner offsets.
inline void patch_offset(const double a[4][3], double u, double v, double e[3]) {
  for (int d = 0; d < 3; ++d)
    e[d] = (1 - u) * (1 - v) * a[0][d] + u * (1 - v) * a[1][d] + u * v * a[2][d] + (1 - u) * v * a[3][d];
}

/// Half of ∫∫ φ_k(u, v) det(y_u, y_v, y − x) / |y − x|⁴ du dv (the kernel's scale for the k-th mean value
/// integral of the quad, k = 0..3) over the cell [u0, u0 + h] × [v0, v0 + h] by the N×N tensor rule g,
/// added to I; a[k] = p_k − x. Row by row (v fixed), vectorised over the row's samples: y = A + u B and
/// y_u × y_v = P + u Q on a row, and the per-sample sums carry the rows' v weights, so that one
/// reduction ends the cell.
template <int N>
inline void integrate_cell(const GaussRule& g, const double a[4][3], double u0, double v0, double h, double I[4]) {
  double ba[3], da[3], E[3];
  for (int d = 0; d < 3; ++d)
    ba[d] = a[1][d] - a[0][d], da[d] = a[3][d] - a[0][d], E[d] = a[0][d] - a[1][d] + a[2][d] - a[3][d];
  alignas(64) double xs[N], G0[N] = {}, G1[N] = {};
  for (int s = 0; s < N; ++s) xs[s] = g.x[s];
  for (int t = 0; t < N; ++t) {
    const double v = v0 + h * g.x[t], c0 = g.w[t] * (1 - v), c1 = g.w[t] * v;
    double B[3], A[3], Dv[3];
    for (int d = 0; d < 3; ++d) {
      B[d] = ba[d] + v * E[d];                 // y_u on the row
      A[d] = a[0][d] + v * da[d] + u0 * B[d];  // y − x at u = u0
      Dv[d] = da[d] + u0 * E[d];               // y_v at u = u0
    }
    const double P[3] = {B[1] * Dv[2] - B[2] * Dv[1], B[2] * Dv[0] - B[0] * Dv[2], B[0] * Dv[1] - B[1] * Dv[0]};
    const double Q[3] = {h * (B[1] * E[2] - B[2] * E[1]), h * (B[2] * E[0] - B[0] * E[2]),
                         h * (B[0] * E[1] - B[1] * E[0])};
    const double hB[3] = {h * B[0], h * B[1], h * B[2]};
#pragma omp simd
    for (int s = 0; s < N; ++s) {
      const double px = A[0] + xs[s] * hB[0], py = A[1] + xs[s] * hB[1], pz = A[2] + xs[s] * hB[2];
      const double nx = P[0] + xs[s] * Q[0], ny = P[1] + xs[s] * Q[1], nz = P[2] + xs[s] * Q[2];
      const double r2 = px * px + py * py + pz * pz;
      const double f = (nx * px + ny * py + nz * pz) / (r2 * r2);
      G0[s] += c0 * f;
      G1[s] += c1 * f;
    }
  }
  double s0 = 0, s1 = 0, s2 = 0, s3 = 0;
  for (int s = 0; s < N; ++s) {
    const double u = u0 + h * g.x[s], wu = g.w[s] * u, wo = g.w[s] * (1 - u);
    s0 += wo * G0[s], s1 += wu * G0[s], s2 += wu * G1[s], s3 += wo * G1[s];
  }
  const double scale = 0.5 * h * h;
  I[0] += scale * s0, I[1] += scale * s1, I[2] += scale * s2, I[3] += scale * s3;
}

/// integrate_cell by rule r of kOrders.
inline void integrate_cell_by(const QuadMeanValueCage& cage, int r, const double a[4][3], double u0, double v0,
                              double h, double I[4]) {
  if (r == 0) integrate_cell<kOrders[0]>(cage.rule[0], a, u0, v0, h, I);
  if (r == 1) integrate_cell<kOrders[1]>(cage.rule[1], a, u0, v0, h, I);
  if (r == 2) integrate_cell<kOrders[2]>(cage.rule[2], a, u0, v0, h, I);
}

/// The four half mean value integrals of the quad with corner offsets a[k] = p_k − x, by a quadtree of
/// cells: a cell is integrated by the cheapest rule of kOrders whose distance ratio it meets, and split
/// in four when it meets none. Returns false, with I unfinished, if a cell would be split below
/// `max_depth` (x is then within ~1e-6 of the patch's size of it when max_depth is 20).
inline bool adaptive_quad_integral(const QuadMeanValueCage& cage, const double a[4][3], double I[4], int max_depth) {
  struct Cell {
    double u0, v0, h;
    int depth;
    double e[4][3];  // the cell's corners relative to x: (u0, v0), (u0 + h, v0), (u0 + h, v0 + h), (u0, v0 + h)
  };
  Cell stack[3 * kMaxDepth + 4];
  int top = 0;
  stack[top] = {0.0, 0.0, 1.0, 0, {}};
  std::copy(&a[0][0], &a[0][0] + 12, &stack[top].e[0][0]);
  ++top;
  I[0] = I[1] = I[2] = I[3] = 0;
  while (top > 0) {
    const Cell c = stack[--top];
    double mid[3];
    for (int d = 0; d < 3; ++d) mid[d] = 0.25 * (c.e[0][d] + c.e[1][d] + c.e[2][d] + c.e[3][d]);
    double r2 = 0;
    for (int k = 0; k < 4; ++k)
      r2 = std::max(r2, sq(c.e[k][0] - mid[0]) + sq(c.e[k][1] - mid[1]) + sq(c.e[k][2] - mid[2]));
    const double d2 = sq(mid[0]) + sq(mid[1]) + sq(mid[2]);
    int r = 0;
    while (r < kRules && d2 < sq(kRatios[r]) * r2) ++r;
    if (r < kRules || c.depth >= kMaxDepth) {
      integrate_cell_by(cage, std::min(r, kRules - 1), a, c.u0, c.v0, c.h, I);
      continue;
    }
    if (c.depth >= max_depth) return false;
    // The children's corners: the bilinear patch is linear along each side, so midpoints are means.
    double m01[3], m12[3], m23[3], m30[3];
    for (int d = 0; d < 3; ++d) {
      m01[d] = 0.5 * (c.e[0][d] + c.e[1][d]), m12[d] = 0.5 * (c.e[1][d] + c.e[2][d]);
      m23[d] = 0.5 * (c.e[2][d] + c.e[3][d]), m30[d] = 0.5 * (c.e[3][d] + c.e[0][d]);
    }
    const double h = 0.5 * c.h;
    const double* corners[4][4] = {
        {c.e[0], m01, mid, m30}, {m01, c.e[1], m12, mid}, {mid, m12, c.e[2], m23}, {m30, mid, m23, c.e[3]}};
    const double origin[4][2] = {{c.u0, c.v0}, {c.u0 + h, c.v0}, {c.u0 + h, c.v0 + h}, {c.u0, c.v0 + h}};
    for (int k = 0; k < 4; ++k) {
      Cell& child = stack[top++];
      child.u0 = origin[k][0], child.v0 = origin[k][1], child.h = h, child.depth = c.depth + 1;
      for (int j = 0; j < 4; ++j) std::copy(corners[k][j], corners[k][j] + 3, child.e[j]);
    }
  }
  return true;
}

/// Whether x (corner offsets a[k] = p_k − x) is within `tol` of the patch: Gauss–Newton on
/// y(u, v) = x from the patch's centre and from the (u, v) that the null vector gives when x is on
/// the patch. Sets (u, v) to the nearest point found.
inline bool on_patch(const double a[4][3], double tol, double& u_out, double& v_out) {
  double best = std::numeric_limits<double>::infinity();
  const auto det3 = [&](int i, int j, int k) {
    return a[i][0] * (a[j][1] * a[k][2] - a[j][2] * a[k][1]) - a[i][1] * (a[j][0] * a[k][2] - a[j][2] * a[k][0]) +
           a[i][2] * (a[j][0] * a[k][1] - a[j][1] * a[k][0]);
  };
  const double nu[4] = {det3(1, 2, 3), -det3(0, 2, 3), det3(0, 1, 3), -det3(0, 1, 2)};
  const double sum = nu[0] + nu[1] + nu[2] + nu[3];
  double starts[2][2] = {{0.5, 0.5}, {0.5, 0.5}};
  if (sum != 0) {
    starts[1][0] = std::min(1.0, std::max(0.0, (nu[1] + nu[2]) / sum));
    starts[1][1] = std::min(1.0, std::max(0.0, (nu[2] + nu[3]) / sum));
  }
  for (const auto& s : starts) {
    double u = s[0], v = s[1];
    for (int it = 0; it < 40; ++it) {
      double e[3], yu[3], yv[3];
      patch_offset(a, u, v, e);
      for (int d = 0; d < 3; ++d) {
        yu[d] = (1 - v) * (a[1][d] - a[0][d]) + v * (a[2][d] - a[3][d]);
        yv[d] = (1 - u) * (a[3][d] - a[0][d]) + u * (a[2][d] - a[1][d]);
      }
      double g11 = 0, g12 = 0, g22 = 0, r1 = 0, r2 = 0;
      for (int d = 0; d < 3; ++d) {
        g11 += yu[d] * yu[d], g12 += yu[d] * yv[d], g22 += yv[d] * yv[d];
        r1 -= yu[d] * e[d], r2 -= yv[d] * e[d];
      }
      const double det = g11 * g22 - g12 * g12;
      if (!(det > 0)) break;
      const double du = (g22 * r1 - g12 * r2) / det, dv = (g11 * r2 - g12 * r1) / det;
      const double un = std::min(1.0, std::max(0.0, u + du)), vn = std::min(1.0, std::max(0.0, v + dv));
      const bool moved = std::abs(un - u) > 1e-15 || std::abs(vn - v) > 1e-15;
      u = un, v = vn;
      if (!moved) break;
    }
    double e[3];
    patch_offset(a, u, v, e);
    const double dist = std::sqrt(e[0] * e[0] + e[1] * e[1] + e[2] * e[2]);
    if (dist < best) best = dist, u_out = u, v_out = v;
  }
  return best <= tol;
}

/// Ju's weights (the kernel's scale) of row f of a MeanValueCage seen from x, redone in long double near
/// an edge's line as mean_value_point does; `inside` tells that x is in the triangle's plane and on it.
inline void triangle_weights(const MeanValueCage& t, long f, const double* x, double w[3], bool& inside) {
  const size_t i = static_cast<size_t>(f);
  double dm, am, sp;
  mvc_detail::face_weights(t.p[0][i] - x[0], t.p[1][i] - x[1], t.p[2][i] - x[2], t.p[3][i] - x[0], t.p[4][i] - x[1],
                           t.p[5][i] - x[2], t.p[6][i] - x[0], t.p[7][i] - x[1], t.p[8][i] - x[2], t.n[0][i], t.n[1][i],
                           t.n[2][i], w[0], w[1], w[2], dm, am, sp);
  if (mvc_detail::near_edge_line(am)) mvc_detail::face_weights_long_double(t, f, x, w);
  inside = mvc_detail::on_cage_face(sp);
}

/// The closed-form weights w_T of split s of quad q (0: (a, b, c), (a, c, d); 1: (a, b, d), (b, c, d));
/// `inside` when x is on one of its triangles (then they are not defined).
inline void split_weights(const QuadMeanValueCage& cage, long q, int s, const double* x, double wT[4], bool& inside) {
  double t[2][3];
  bool in[2];
  for (int h = 0; h < 2; ++h) triangle_weights(cage.halves, 4 * q + 2 * s + h, x, t[h], in[h]);
  if (s == 0)
    wT[0] = t[0][0] + t[1][0], wT[1] = t[0][1], wT[2] = t[0][2] + t[1][1], wT[3] = t[1][2];
  else
    wT[0] = t[0][0], wT[1] = t[0][1] + t[1][0], wT[2] = t[1][1], wT[3] = t[0][2] + t[1][2];
  inside = in[0] || in[1];
}

/// The null vector ν of [p_0 − x … p_3 − x] for quad q (see QuadMeanValueCage::m).
inline void null_vector(const QuadMeanValueCage& cage, long q, const double* x, double nu[4]) {
  const size_t i = static_cast<size_t>(q);
  const int base[4] = {1, 0, 0, 0};
  for (int k = 0; k < 4; ++k) {
    const int b = cage.corner[base[k]][i];
    nu[k] = cage.m[3 * k][i] * (cage.C(b, 0) - x[0]) + cage.m[3 * k + 1][i] * (cage.C(b, 1) - x[1]) +
            cage.m[3 * k + 2][i] * (cage.C(b, 2) - x[2]);
  }
}

/// w_T + λν with λ = (ν·I − ν·w_T) / |ν|² (see the header); λ = 0 when ν vanishes (x in a planar quad's
/// plane, where the quad's weights are 0 to rounding anyway).
inline void corrected_weights(const double wT[4], const double nu[4], const double I[4], double w[4]) {
  const double nn = nu[0] * nu[0] + nu[1] * nu[1] + nu[2] * nu[2] + nu[3] * nu[3];
  const double J = nu[0] * I[0] + nu[1] * I[1] + nu[2] * I[2] + nu[3] * I[3];
  const double nw = nu[0] * wT[0] + nu[1] * wT[1] + nu[2] * wT[2] + nu[3] * wT[3];
  const double lam = nn > 0 ? (J - nw) / nn : 0.0;
  for (int k = 0; k < 4; ++k) w[k] = wT[k] + lam * nu[k];
}

inline double abs_sum4(const double* s) { return std::abs(s[0]) + std::abs(s[1]) + std::abs(s[2]) + std::abs(s[3]); }

/// The weights (the kernel's scale) of quad q's corners for the point x, one pair at a time: the
/// adaptive quadrature, and the closed-form weights of both splits, w_A (`wT_in` when given, as the
/// eight-point kernel computed it) and w_B. Near the patch ν loses relative accuracy (all of [p_i − x]'s
/// minors are small when the quad is nearly planar), so the null direction is taken as w_A − w_B, which
/// the closed forms give to rounding, and the base as the smaller of the two (the other cancels when x
/// is near one of its triangles). Returns false, with (u, v), when x is on the patch (within 1e-12 of
/// the cage's diagonal), where the integrals do not exist; on_patch runs only for a point within ~1e-6
/// of the patch's size, where the quadtree goes deep.
inline bool quad_pair_weights(const QuadMeanValueCage& cage, long q, const double* x, const double* wT_in, double w[4],
                              double& u, double& v) {
  double a[4][3], I[4];
  quad_offsets(cage, q, x, a);
  // Only a point that close to the patch can be on it: then look for it there.
  if (!adaptive_quad_integral(cage, a, I, 20)) {
    if (on_patch(a, 1e-12 * cage.scale, u, v)) return false;
    adaptive_quad_integral(cage, a, I, kMaxDepth);
  }
  double wA[4], wB[4], nu[4];
  bool inA = false, inB = false;
  if (wT_in)
    std::copy(wT_in, wT_in + 4, wA);
  else
    split_weights(cage, q, 0, x, wA, inA);
  split_weights(cage, q, 1, x, wB, inB);
  if (inA || inB)
    null_vector(cage, q, x, nu);  // x on a triangle of a split (not the patch): that split is undefined
  else
    for (int k = 0; k < 4; ++k) nu[k] = wA[k] - wB[k];
  const bool useB = inA || (!inB && abs_sum4(wB) < abs_sum4(wA));
  corrected_weights(useB ? wB : wA, nu, I, w);
  return true;
}

/// The four half mean value integrals of quad q for the kPointLanes points (xs[l], ys[l], zs[l]) by the
/// N×N tensor rule g on the whole quad (rows: its rows of that rule, see QuadMeanValueCage::rows):
/// I[k·L + l].
template <int N>
inline void lane_quad_integral(const double* rows, const GaussRule& g, const double* xs, const double* ys,
                               const double* zs, double* I) {
  constexpr int L = kPointLanes;
  alignas(64) double I0[L] = {}, I1[L] = {}, I2[L] = {}, I3[L] = {};
  for (int t = 0; t < N; ++t) {
    const double* r = rows + kRowSize * t;
    // The row's samples first (the same for every lane), then each lane's sums over them.
    double X[N], Y[N], Z[N], NX[N], NY[N], NZ[N];
    for (int s = 0; s < N; ++s) {
      const double u = g.x[s], gs = g.w[s], gu = gs * u;
      X[s] = r[0] + u * r[3], Y[s] = r[1] + u * r[4], Z[s] = r[2] + u * r[5];
      NX[s] = gs * r[6] + gu * r[9], NY[s] = gs * r[7] + gu * r[10], NZ[s] = gs * r[8] + gu * r[11];
    }
    const double v = g.x[t], ov = 1 - v;
#pragma omp simd
    for (int l = 0; l < L; ++l) {
      double F0 = 0, F1 = 0;  // Σ_s (1 − u_s) f, Σ_s u_s f on the row
      for (int s = 0; s < N; ++s) {
        const double ex = X[s] - xs[l], ey = Y[s] - ys[l], ez = Z[s] - zs[l];
        const double r2 = ex * ex + ey * ey + ez * ez;
        const double f = (NX[s] * ex + NY[s] * ey + NZ[s] * ez) / (r2 * r2);
        F0 += (1 - g.x[s]) * f;
        F1 += g.x[s] * f;
      }
      I0[l] += ov * F0;
      I1[l] += ov * F1;
      I2[l] += v * F1;
      I3[l] += v * F0;
    }
  }
  std::copy(I0, I0 + L, I);
  std::copy(I1, I1 + L, I + L);
  std::copy(I2, I2 + L, I + 2 * L);
  std::copy(I3, I3 + L, I + 3 * L);
}

/// Adds the bilinear basis at (u, v) of quad q to w (#C).
inline void add_bilinear_basis(const QuadMeanValueCage& cage, long q, double u, double v, double* w) {
  const double phi[4] = {(1 - u) * (1 - v), u * (1 - v), u * v, (1 - u) * v};
  for (int k = 0; k < 4; ++k) w[cage.corner[k][static_cast<size_t>(q)]] += phi[k];
}

}  // namespace qmvc_detail

/// Doubles of scratch space quad_mean_value_point needs.
inline long quad_mean_value_scratch_size(const QuadMeanValueCage& cage) {
  return mean_value_scratch_size(cage.tris.nf);
}

/// Quad mean value coordinates of one point x (3 doubles): writes #C weights summing to 1 into `w`.
/// Handles every case (on the cage, near it); `scratch` holds quad_mean_value_scratch_size(cage) doubles.
inline void quad_mean_value_point(const QuadMeanValueCage& cage, const double* x, double* w, double* scratch) {
  const long nc = cage.nc;
  std::fill(w, w + nc, 0.0);
  const long j = mvc_detail::nearest_cage_vertex(cage.tris, x);
  if ((cage.C.row(j) - Eigen::RowVector3d(x[0], x[1], x[2])).norm() <= 1e-12 * cage.scale) {
    w[j] = 1.0;
    return;
  }
  double dmin = 0, amin = 1, smax = 0;
  if (cage.tris.nf > 0) mvc_detail::point_face_weights(cage.tris, x, scratch, dmin, amin, smax);
  if (cage.tris.nf > 0 && mvc_detail::on_cage_face(smax)) {
    mvc_detail::add_on_face_barycentric(cage.tris, x, w);
    return;
  }
  if (cage.tris.nf > 0) {
    if (mvc_detail::near_edge_line(amin)) mvc_detail::redo_near_edge_faces(cage.tris, x, scratch);
    cage.tris.corners.gather(scratch, w);
  }
  for (long q = 0; q < cage.nq; ++q) {
    double wq[4], u, v;
    if (!qmvc_detail::quad_pair_weights(cage, q, x, nullptr, wq, u, v)) {  // on the patch: its bilinear basis
      std::fill(w, w + nc, 0.0);
      qmvc_detail::add_bilinear_basis(cage, q, u, v, w);
      return;
    }
    for (int k = 0; k < 4; ++k) w[cage.corner[k][static_cast<size_t>(q)]] += wq[k];
  }
  double total = 0;
  for (long c = 0; c < nc; ++c) total += w[c];
  const double is = 1.0 / total;
  for (long c = 0; c < nc; ++c) w[c] *= is;
}

/// Per-thread working memory of quad_mean_value_points.
struct QuadMeanValueScratch {
  std::vector<double> acc;    ///< kPointLanes × #C accumulators
  std::vector<double> row;    ///< one point's #C weights
  std::vector<double> faces;  ///< quad_mean_value_point's scratch
  /// Quads and the lanes (a bit mask) that integrate them one pair at a time, with split 0's w_T of
  /// those lanes (4 × kPointLanes doubles each), or none where it must be redone in long double.
  std::vector<std::pair<long, unsigned>> near;
  std::vector<double> near_wT;

  explicit QuadMeanValueScratch(const QuadMeanValueCage& cage = QuadMeanValueCage())
      : acc(static_cast<size_t>(kPointLanes * cage.nc)),
        row(static_cast<size_t>(cage.nc)),
        faces(static_cast<size_t>(quad_mean_value_scratch_size(cage))) {}
};

/// Quad mean value coordinates of m ≤ kPointLanes points at once, point i at (px[i], py[i], pz[i]):
/// writes the weight of cage vertex j for point i to out[j·ld + i] (rows [0, m) of a column-major matrix
/// with leading dimension ld). Faces are the outer loop and points the vector lanes, as in
/// mean_value_points. Each lane takes, for each quad, the cheapest rule of kOrders on the whole quad that
/// its distance allows or, closer, quad_pair_weights; each rule that some lane takes is run for all
/// lanes, so that what a point gets depends on that point alone. Points on or near
/// the cage (a vertex, a face's plane inside it, a triangle's edge line, a patch) are redone by
/// quad_mean_value_point.
inline void quad_mean_value_points(const QuadMeanValueCage& cage, const double* px, const double* py, const double* pz,
                                   long m, double* out, long ld, QuadMeanValueScratch& scratch) {
  using namespace qmvc_detail;
  constexpr int L = kPointLanes;
  const long nc = cage.nc;
  const PointLanes pts(px, py, pz, m);
  const double *xs = pts.x, *ys = pts.y, *zs = pts.z;
  double* acc = scratch.acc.data();  // acc[L·j + l]: weight of cage vertex j for point l
  std::fill(acc, acc + L * nc, 0.0);
  alignas(64) double dmin[L], amin[L], smax[L];
  if (cage.tris.nf > 0) {
    mvc_detail::lane_face_weights(cage.tris, xs, ys, zs, acc, dmin, amin, smax);
  } else {
    std::fill(dmin, dmin + L, std::numeric_limits<double>::infinity());
    std::fill(amin, amin + L, 1.0);
    std::fill(smax, smax + L, 0.0);
  }
  scratch.near.clear();
  scratch.near_wT.clear();
  const MeanValueCage& hv = cage.halves;
  // tier[l]: r < kRules the rule r of kOrders on the whole quad, kRules one pair at a time with the
  // lanes' w_T, kRules + 1 one pair at a time redoing w_T (near an edge's line).
  constexpr int kPair = kRules, kPairRedo = kRules + 1;
  alignas(64) double wT[4][L], nu[4][L], tier[L], qdmin[L], qsmax[L];
  std::fill(qdmin, qdmin + L, std::numeric_limits<double>::infinity());
  std::fill(qsmax, qsmax + L, 0.0);
  alignas(64) double It[4 * L] = {}, I[4 * L] = {};
  for (long q = 0; q < cage.nq; ++q) {
    const size_t i = static_cast<size_t>(q), f0 = 4 * i, f1 = 4 * i + 1;
    const double a0x = hv.p[0][f0], a0y = hv.p[1][f0], a0z = hv.p[2][f0];  // a
    const double a1x = hv.p[3][f0], a1y = hv.p[4][f0], a1z = hv.p[5][f0];  // b
    const double a2x = hv.p[6][f0], a2y = hv.p[7][f0], a2z = hv.p[8][f0];  // c
    const double a3x = hv.p[6][f1], a3y = hv.p[7][f1], a3z = hv.p[8][f1];  // d
    const double n0x = hv.n[0][f0], n0y = hv.n[1][f0], n0z = hv.n[2][f0];
    const double n1x = hv.n[0][f1], n1y = hv.n[1][f1], n1z = hv.n[2][f1];
    double M[12], lim[kRules];
    for (int k = 0; k < 12; ++k) M[k] = cage.m[k][i];
    for (int r = 0; r < kRules; ++r) lim[r] = sq(kRatios[r] * cage.radius[i]);
    const double cx = cage.centre[0][i], cy = cage.centre[1][i], cz = cage.centre[2][i];
#pragma omp simd
    for (int l = 0; l < L; ++l) {
      const double x = xs[l], y = ys[l], z = zs[l];
      double t0, t1, t2, s0, s1, s2, dm0, am0, sp0, dm1, am1, sp1;
      mvc_detail::face_weights(a0x - x, a0y - y, a0z - z, a1x - x, a1y - y, a1z - z, a2x - x, a2y - y, a2z - z, n0x,
                               n0y, n0z, t0, t1, t2, dm0, am0, sp0);
      mvc_detail::face_weights(a0x - x, a0y - y, a0z - z, a2x - x, a2y - y, a2z - z, a3x - x, a3y - y, a3z - z, n1x,
                               n1y, n1z, s0, s1, s2, dm1, am1, sp1);
      wT[0][l] = t0 + s0;
      wT[1][l] = t1;
      wT[2][l] = t2 + s1;
      wT[3][l] = s2;
      nu[0][l] = M[0] * (a1x - x) + M[1] * (a1y - y) + M[2] * (a1z - z);
      nu[1][l] = M[3] * (a0x - x) + M[4] * (a0y - y) + M[5] * (a0z - z);
      nu[2][l] = M[6] * (a0x - x) + M[7] * (a0y - y) + M[8] * (a0z - z);
      nu[3][l] = M[9] * (a0x - x) + M[10] * (a0y - y) + M[11] * (a0z - z);
      // The first rule whose distance the lane meets (counted without a loop, which would stop the
      // vectoriser), else one pair at a time.
      const double d2 = sq(cx - x) + sq(cy - y) + sq(cz - z);
      const double tr = kRules - (d2 >= lim[2] ? 1.0 : 0.0) - (d2 >= lim[1] ? 1.0 : 0.0) - (d2 >= lim[0] ? 1.0 : 0.0);
      tier[l] = mvc_detail::near_edge_line(std::min(am0, am1)) ? double(kPairRedo) : tr;
      qdmin[l] = std::min(qdmin[l], std::min(dm0, dm1));
      qsmax[l] = std::max(qsmax[l], std::max(sp0, sp1));
    }
    unsigned mask[kRules + 2] = {};
    for (int l = 0; l < L; ++l) mask[static_cast<int>(tier[l])] |= 1u << l;
    const unsigned pairs = mask[kPair] | mask[kPairRedo];
    if (pairs) {
      scratch.near.emplace_back(q, pairs);
      for (int k = 0; k < 4; ++k)
        for (int l = 0; l < L; ++l)
          scratch.near_wT.push_back((mask[kPairRedo] >> l) & 1u ? std::numeric_limits<double>::quiet_NaN() : wT[k][l]);
    }
    if (pairs == (1u << L) - 1) continue;
    for (int r = 0; r < kRules; ++r) {
      if (!mask[r]) continue;
      const double* rows = cage.rows[r].data() + kRowSize * static_cast<size_t>(kOrders[r]) * i;
      if (r == 0) lane_quad_integral<kOrders[0]>(rows, cage.rule[0], xs, ys, zs, It);
      if (r == 1) lane_quad_integral<kOrders[1]>(rows, cage.rule[1], xs, ys, zs, It);
      if (r == 2) lane_quad_integral<kOrders[2]>(rows, cage.rule[2], xs, ys, zs, It);
      for (int l = 0; l < L; ++l)
        if ((mask[r] >> l) & 1u)
          for (int k = 0; k < 4; ++k) I[k * L + l] = It[k * L + l];
    }
    double* c0 = acc + L * cage.corner[0][i];  // not restrict: four accumulators of one array
    double* c1 = acc + L * cage.corner[1][i];
    double* c2 = acc + L * cage.corner[2][i];
    double* c3 = acc + L * cage.corner[3][i];
#pragma omp simd
    for (int l = 0; l < L; ++l) {
      const double v0 = nu[0][l], v1 = nu[1][l], v2 = nu[2][l], v3 = nu[3][l];
      const double J = v0 * I[l] + v1 * I[L + l] + v2 * I[2 * L + l] + v3 * I[3 * L + l];
      const double nn = v0 * v0 + v1 * v1 + v2 * v2 + v3 * v3;
      const double nw = v0 * wT[0][l] + v1 * wT[1][l] + v2 * wT[2][l] + v3 * wT[3][l];
      const double lam = nn > 0 ? (J - nw) / nn : 0.0;
      const bool keep = tier[l] < kPair;
      c0[l] += keep ? wT[0][l] + lam * v0 : 0.0;
      c1[l] += keep ? wT[1][l] + lam * v1 : 0.0;
      c2[l] += keep ? wT[2][l] + lam * v2 : 0.0;
      c3[l] += keep ? wT[3][l] + lam * v3 : 0.0;
    }
  }
  bool redo[L];
  for (int l = 0; l < L; ++l)
    redo[l] = mvc_detail::on_cage_vertex(cage.tris, std::min(dmin[l], qdmin[l])) ||
              mvc_detail::on_cage_face(std::max(smax[l], qsmax[l])) || mvc_detail::near_edge_line(amin[l]);
  for (size_t e = 0; e < scratch.near.size(); ++e) {
    const long q = scratch.near[e].first;
    const unsigned lanes = scratch.near[e].second;
    for (long l = 0; l < m; ++l) {
      if (!((lanes >> l) & 1u) || redo[l]) continue;
      const double x[3] = {xs[l], ys[l], zs[l]};
      double wl[4], w[4], u, v;
      for (int k = 0; k < 4; ++k) wl[k] = scratch.near_wT[4 * L * e + static_cast<size_t>(k * L + l)];
      if (!quad_pair_weights(cage, q, x, std::isnan(wl[0]) ? nullptr : wl, w, u, v)) {
        redo[l] = true;
        continue;
      }
      for (int k = 0; k < 4; ++k) acc[L * cage.corner[k][static_cast<size_t>(q)] + l] += w[k];
    }
  }
  pts.store_normalised(acc, nc, out, ld);
  for (long l = 0; l < m; ++l) {
    if (!redo[l]) continue;
    const double x[3] = {xs[l], ys[l], zs[l]};
    quad_mean_value_point(cage, x, scratch.row.data(), scratch.faces.data());
    for (long j = 0; j < nc; ++j) out[j * ld + l] = scratch.row[static_cast<size_t>(j)];
  }
}

namespace qmvc_detail {

inline std::string quad_name(const Mesh& cage, long q) {
  std::string s = "quad " + std::to_string(q) + " (corners";
  for (int k = 0; k < 4; ++k) s += " " + std::to_string(cage.Q(q, k));
  return s + ")";
}

/// Empty when quad q is a proper bilinear patch; else why not (repeated corner, no area, or a normal
/// y_u × y_v that vanishes somewhere on the patch, i.e. a folded quad).
inline std::string degenerate_quad(const Mesh& cage, long q) {
  Eigen::Vector3d p[4];
  for (int k = 0; k < 4; ++k) p[k] = cage.V.row(cage.Q(q, k)).transpose();
  for (int i = 0; i < 4; ++i)
    for (int j = i + 1; j < 4; ++j)
      if (cage.Q(q, i) == cage.Q(q, j) || p[i] == p[j]) return quad_name(cage, q) + " repeats a corner";
  // The normal is affine in (u, v): n00 + u·nu + v·nv, its corner values the corners' normals.
  const Eigen::Vector3d E = p[0] - p[1] + p[2] - p[3];
  const Eigen::Vector3d n00 = (p[1] - p[0]).cross(p[3] - p[0]), nu = (p[1] - p[0]).cross(E), nv = E.cross(p[3] - p[0]);
  const Eigen::Vector3d nk[4] = {n00, n00 + nu, n00 + nu + nv, n00 + nv};
  double nmax = 0;
  for (const auto& n : nk) nmax = std::max(nmax, n.norm());
  double diam = 0;
  for (int i = 0; i < 4; ++i)
    for (int j = i + 1; j < 4; ++j) diam = std::max(diam, (p[i] - p[j]).norm());
  if (nmax <= 1e-12 * diam * diam) return quad_name(cage, q) + " has no area";
  // Smallest |n| on the square: the unconstrained minimum if inside, else the smallest on an edge.
  double best = std::numeric_limits<double>::infinity(), bu = 0, bv = 0;
  const auto consider = [&](double u, double v) {
    u = std::min(1.0, std::max(0.0, u)), v = std::min(1.0, std::max(0.0, v));
    const double len = (n00 + u * nu + v * nv).norm();
    if (len < best) best = len, bu = u, bv = v;
  };
  const double a = nu.dot(nu), b = nu.dot(nv), c = nv.dot(nv), det = a * c - b * b;
  if (det > 0) consider((-c * nu.dot(n00) + b * nv.dot(n00)) / det, (b * nu.dot(n00) - a * nv.dot(n00)) / det);
  for (int side = 0; side < 2; ++side) {
    const Eigen::Vector3d nv0 = n00 + side * nv, nu0 = n00 + side * nu;
    consider(a > 0 ? -nu.dot(nv0) / a : 0.0, side);  // v = side
    consider(side, c > 0 ? -nv.dot(nu0) / c : 0.0);  // u = side
  }
  if (best <= 1e-12 * nmax)
    return quad_name(cage, q) + " is folded: the normal of its bilinear patch vanishes at (u, v) = (" +
           std::to_string(bu) + ", " + std::to_string(bv) + ")";
  return {};
}

/// Empty when the cage can be bound: finite positions, indices in range, quads laid out as mesh.h says
/// and none degenerate.
inline std::string cage_error(const Mesh& cage) {
  const long nc = cage.vertex_count();
  if (!cage.V.allFinite()) return "the cage has a position that is not finite";
  for (Eigen::Index f = 0; f < cage.F.rows(); ++f)
    for (int k = 0; k < 3; ++k)
      if (cage.F(f, k) < 0 || cage.F(f, k) >= nc)
        return "triangle " + std::to_string(f) + " has a vertex index out of range (" + std::to_string(nc) +
               " vertices)";
  if (cage.Q.rows() == 0) return {};
  if (cage.Q.cols() != 4 || cage.QF.size() != cage.Q.rows()) return "the quad matrices have the wrong shape";
  for (Eigen::Index q = 0; q < cage.Q.rows(); ++q)
    for (int k = 0; k < 4; ++k)
      if (cage.Q(q, k) < 0 || cage.Q(q, k) >= nc)
        return "quad " + std::to_string(q) + " has a vertex index out of range (" + std::to_string(nc) + " vertices)";
  const std::string layout = quad_layout_error(cage);
  if (!layout.empty()) return layout;
  for (Eigen::Index q = 0; q < cage.Q.rows(); ++q) {
    std::string e = degenerate_quad(cage, q);
    if (!e.empty()) return e;
  }
  return {};
}

}  // namespace qmvc_detail

/// Quad mean value coordinates W (#V×#C, column-major, rows sum to 1) of the points V (#V×3) with
/// respect to the closed, outward-oriented cage of triangles and quads `cage` (V #C×3, F, and Q, QF for
/// its quads), on `threads` threads (0 = all). A cage without quads gives mean_value_coordinates.
/// Fails, leaving W untouched, on empty input, on non-finite positions, on indices out of range or quads
/// that do not match F, on a degenerate quad (repeated corner, no area, or a folded bilinear patch: the
/// message names the quad and its corners), and when `progress` cancels ("cancelled").
CAGELAB_INLINE Status quad_mean_value_coordinates(const Eigen::MatrixXd& V, const Mesh& cage, Eigen::MatrixXd& W,
                                                  const Progress& progress = {}, int threads = 0);

// Definitions: here in the header-only core, compiled once by core/precompiled/ when
// CAGELAB_PRECOMPILED (precompiled.h).
#if !defined(CAGELAB_PRECOMPILED) || defined(CAGELAB_COMPILE_QUAD_MEAN_VALUE)

CAGELAB_INLINE Status quad_mean_value_coordinates(const Eigen::MatrixXd& V, const Mesh& cage, Eigen::MatrixXd& W,
                                                  const Progress& progress, int threads) {
  if (V.rows() == 0 || V.cols() != 3) return Status::error("quad mean value coordinates: no character vertices");
  if (cage.V.rows() == 0 || cage.V.cols() != 3 || cage.F.rows() == 0 || cage.F.cols() != 3)
    return Status::error("quad mean value coordinates: empty cage");
  if (!V.allFinite()) return Status::error("quad mean value coordinates: a character position is not finite");
  const std::string bad = qmvc_detail::cage_error(cage);
  if (!bad.empty()) return Status::error("quad mean value coordinates: " + bad);
  if (!cage.has_quads()) return mean_value_coordinates(V, cage.V, cage.F, W, progress, threads);

  std::vector<int> tri;
  for (const PolygonFace& p : polygon_faces(cage))
    if (p.corners == 3) tri.insert(tri.end(), p.v, p.v + 3);
  Eigen::MatrixXi T(static_cast<Eigen::Index>(tri.size() / 3), 3);
  for (Eigen::Index f = 0; f < T.rows(); ++f)
    for (int k = 0; k < 3; ++k) T(f, k) = tri[static_cast<size_t>(3 * f + k)];
  const QuadMeanValueCage qcage(cage.V, T, cage.Q);
  const long nv = V.rows(), nc = qcage.nc;
  Eigen::MatrixXd out;
  resize_uninitialized_huge(out, nv, nc);
  constexpr long block = 32;
  const int nthreads = resolve_thread_count(threads);
  std::vector<QuadMeanValueScratch> scratch(static_cast<size_t>(nthreads), QuadMeanValueScratch(qcage));
  const double* X = V.data();
  const bool done = parallel_blocks(
      nv, block, nthreads, progress,
      [&](long b, long e, int t) {
        auto& buf = scratch[static_cast<size_t>(t)];
        for (long v = b; v < e; v += kPointLanes)
          quad_mean_value_points(qcage, X + v, X + nv + v, X + 2 * nv + v, std::min<long>(kPointLanes, e - v),
                                 out.data() + v, nv, buf);
      },
      kBlocksPerClaim);
  if (!done) return Status::error("cancelled");
  W.swap(out);
  return Status::success();
}

#endif  // CAGELAB_COMPILE_QUAD_MEAN_VALUE

}  // namespace cagelab
