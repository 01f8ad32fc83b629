#pragma once
/// Green coordinates for closed triangle cages (Lipman, Levin, Cohen-Or: "Green Coordinates",
/// SIGGRAPH 2008).
///
///   Eigen::MatrixXd Phi, Psi;                               // #V×#C and #V×#CF
///   Status s = green_coordinates(V, C, CF, Phi, Psi);       // Phi·C + Psi·N == V at rest
///   V_posed = Phi * C_posed + Psi * green_face_terms(C, C_posed, CF);
///
/// φ_i(η) = ∫ Γ_i ∂G/∂n and ψ_j(η) = −∫_{t_j} G with G(ξ, η) = −1/(4π|ξ − η|), evaluated in closed form
/// per face instead of with the paper's GCTriInt quadrature-like pseudo-code: with h the signed height
/// of η below the face's plane, d_k the in-plane distance from η's foot to edge k (positive inside),
/// I_k = ∫_{edge k} 1/|ξ − η| dl (one log), Ω the signed solid angle (one atan2), m_k the edges' in-plane
/// outward normals and g_k = |e_k| / (2·area):
///   4π ψ   = Σ_k d_k I_k − h Ω
///   4π φ_j = g_j (d_j Ω + h Σ_k (m_j·m_k) I_k)
/// Every term stays bounded near the face, its edges and its plane, so points arbitrarily close to the
/// cage keep ~1e-15 accuracy; a point exactly in a face's plane but outside the triangle gets Ω = 0,
/// a point on the face the interior limit Ω = 2π. Points on an edge or a vertex, and points outside
/// the cage, use the principal value plus (1 − w) times the point's affine frame in its nearest face
/// (w = total solid angle / 4π): for exterior points this is the paper's extension through the face
/// that sees them, for boundary points the interior limit. Rest positions are then reproduced
/// everywhere.
/// The binding evaluates eight points at once, one per vector lane, face after face (green_points);
/// green_point is the same for one point, vectorised over the faces, for the points near an edge's
/// line, on the cage or outside it.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "../precompiled.h"
#include "../aligned_storage.h"
#include "../closest_point.h"
#include "../mesh.h"
#include "../progress.h"
#include "../status.h"
#include "corner_gather.h"
#include "green_like.h"
#include "parallel_blocks.h"
#include "point_lanes.h"
#include "simd_math.h"

namespace cagelab {

/// Cage data laid out for the Green kernel: one array per per-face quantity.
struct GreenCage {
  long nc = 0, nf = 0;
  double scale = 0;              ///< bounding-box diagonal of the cage
  std::vector<double> p[9];      ///< corner k coordinate d: p[3k+d][f]
  std::vector<double> n[3];      ///< unit outward normal
  std::vector<double> t[9];      ///< unit tangent of edge k (opposite corner k, from corner k+1 to k+2): t[3k+d]
  std::vector<double> m[9];      ///< in-plane outward normal of edge k: t_k × n
  std::vector<double> g[3];      ///< |e_k| / (2·area) / (4π)
  std::vector<double> M[6];      ///< g_j (m_j·m_k) (with g's 1/(4π)) for (j,k) = (0,1) (0,2) (1,0) (1,2) (2,0) (2,1)
  std::vector<double> two_area;  ///< 2·area
  std::vector<double> floor1, floor2;  ///< underflow guards ~1e-200 of the face size (lengths, lengths²)
  std::vector<double> H[3];            ///< height of the triangle over edge k (2·area / |e_k|)
  std::vector<double> tau[3];          ///< t_k · (corner k − start of edge k)
  std::vector<int> corner[3];
  CornerGather corners;  ///< sums the per-corner φ terms into the cage vertices
  Eigen::MatrixXd C;
  Eigen::MatrixXi F;

  GreenCage() = default;
  GreenCage(const Eigen::MatrixXd& C_, const Eigen::MatrixXi& F_) : nc(C_.rows()), nf(F_.rows()), C(C_), F(F_) {
    scale = bbox_diagonal(C);
    for (auto* arr : {p, t, m})
      for (int i = 0; i < 9; ++i) arr[i].resize(nf);
    for (int i = 0; i < 3; ++i) n[i].resize(nf), g[i].resize(nf), corner[i].resize(nf);
    for (auto& a : M) a.resize(nf);
    two_area.resize(nf), floor1.resize(nf), floor2.resize(nf);
    for (int i = 0; i < 3; ++i) H[i].resize(nf), tau[i].resize(nf);
    for (long f = 0; f < nf; ++f) {
      Eigen::Vector3d v[3];
      for (int k = 0; k < 3; ++k) {
        corner[k][f] = F(f, k);
        v[k] = C.row(F(f, k)).transpose();
        for (int d = 0; d < 3; ++d) p[3 * k + d][f] = v[k][d];
      }
      const Eigen::Vector3d N = (v[1] - v[0]).cross(v[2] - v[0]);
      const double A2 = N.norm();
      const Eigen::Vector3d nn = A2 > 0 ? Eigen::Vector3d(N / A2) : Eigen::Vector3d::Zero();
      two_area[f] = A2;
      Eigen::Vector3d mk[3];
      double lmax = 0;
      for (int k = 0; k < 3; ++k) {
        const Eigen::Vector3d e = v[(k + 2) % 3] - v[(k + 1) % 3];
        const double len = e.norm();
        lmax = std::max(lmax, len);
        const Eigen::Vector3d tk = len > 0 ? Eigen::Vector3d(e / len) : Eigen::Vector3d::Zero();
        mk[k] = tk.cross(nn);
        for (int d = 0; d < 3; ++d) t[3 * k + d][f] = tk[d], m[3 * k + d][f] = mk[k][d];
        g[k][f] = A2 > 0 ? len / A2 : 0.0;
        H[k][f] = len > 0 ? A2 / len : 0.0;
        tau[k][f] = tk.dot(v[k] - v[(k + 1) % 3]);
      }
      for (int d = 0; d < 3; ++d) n[d][f] = nn[d];
      const int pairs[6][2] = {{0, 1}, {0, 2}, {1, 0}, {1, 2}, {2, 0}, {2, 1}};
      for (int k = 0; k < 3; ++k) g[k][f] *= 1.0 / (4.0 * M_PI);  // the kernel's φ terms carry 1/(4π)
      for (int i = 0; i < 6; ++i) M[i][f] = g[pairs[i][0]][f] * mk[pairs[i][0]].dot(mk[pairs[i][1]]);
      floor1[f] = 1e-200 * lmax;
      floor2[f] = 1e-200 * lmax * lmax;
    }
    corners = CornerGather(F, nc);
  }
};

namespace green_detail {

/// ψ, the three φ contributions and the solid angle of face f at x (the kernel's formulas, frames
/// included) in long double. Used for the rare faces whose edge line passes within 1e-4 (relative) of
/// the point: there the rounding of each face's own normal and height (eps·r) is no longer small
/// against the distance to the edge, and neighbouring faces would see slightly different points.
inline void face_terms_long_double(const GreenCage& cage, long f, const double* x, double& psi, double* phi,
                                   double& omega) {
  using R = long double;
  const size_t ff = static_cast<size_t>(f);
  R v[3][3], q[3][3], r[3];
  for (int k = 0; k < 3; ++k) {
    for (int c = 0; c < 3; ++c) v[k][c] = cage.p[3 * k + c][ff], q[k][c] = v[k][c] - R(x[c]);
    r[k] = std::sqrt(q[k][0] * q[k][0] + q[k][1] * q[k][1] + q[k][2] * q[k][2]);
  }
  auto dot = [](const R* a, const R* b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; };
  R e1[3], e2[3];
  for (int c = 0; c < 3; ++c) e1[c] = v[1][c] - v[0][c], e2[c] = v[2][c] - v[0][c];
  const R N[3] = {e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2], e1[0] * e2[1] - e1[1] * e2[0]};
  const R A2 = std::sqrt(dot(N, N));
  if (!(A2 > 0)) {
    psi = 0, phi[0] = phi[1] = phi[2] = 0, omega = 0;
    return;
  }
  const R n[3] = {N[0] / A2, N[1] / A2, N[2] / A2};
  const int near = (r[0] <= r[1] && r[0] <= r[2]) ? 0 : (r[1] <= r[2] ? 1 : 2);
  const R h = dot(n, q[near]);
  R t[3][3], m[3][3], L[3], d[3], sa[3], sb[3], I[3];
  for (int k = 0; k < 3; ++k) {
    const int a = (k + 1) % 3, b = (k + 2) % 3;
    for (int c = 0; c < 3; ++c) t[k][c] = v[b][c] - v[a][c];
    L[k] = std::sqrt(dot(t[k], t[k]));
    for (int c = 0; c < 3; ++c) t[k][c] /= L[k];
    m[k][0] = t[k][1] * n[2] - t[k][2] * n[1];
    m[k][1] = t[k][2] * n[0] - t[k][0] * n[2];
    m[k][2] = t[k][0] * n[1] - t[k][1] * n[0];
    d[k] = dot(m[k], r[a] <= r[b] ? q[a] : q[b]);
    sa[k] = dot(t[k], q[a]), sb[k] = dot(t[k], q[b]);
    const R rho2 = d[k] * d[k] + h * h;
    const R floor1 = R(1e-200) * L[k], floor2 = floor1 * L[k];
    R num, den;
    if (sa[k] >= 0)
      num = r[b] + sb[k], den = r[a] + sa[k];
    else if (sb[k] <= 0)
      num = r[a] - sa[k], den = r[b] - sb[k];
    else
      num = (r[b] + sb[k]) * (r[a] - sa[k]), den = rho2;
    const bool mixed = sa[k] < 0 && sb[k] > 0;
    I[k] = std::log(std::max(num, mixed ? floor2 : floor1) / std::max(den, mixed ? floor2 : floor1));
  }
  // Solid angle with the denominator in the frame of the nearest edge line (as in the kernel).
  int k = 0;
  R best = d[0] * d[0] + h * h;
  for (int j = 1; j < 3; ++j)
    if (d[j] * d[j] + h * h < best) best = d[j] * d[j] + h * h, k = j;
  const int a = (k + 1) % 3, b = (k + 2) % 3;
  const R rho2 = best, rs = r[a], re = r[b], ro = r[k], ss = sa[k], se = sb[k];
  const R Ps = ss >= 0 ? rs + ss : rho2 / (rs - ss), Me = se <= 0 ? re - se : rho2 / (re + se);
  const R X = ss * se < 0 ? (Ps * (re + se) + (rs - ss) * Me) / 2 + rho2 : rs * re + ss * se + rho2;
  const R H = A2 / L[k];
  R opp[3];
  for (int c = 0; c < 3; ++c) opp[c] = v[k][c] - v[a][c];
  const R tc = ss + dot(t[k], opp);
  const R den = ro * X + tc * (re * Ps - rs * Me) + (rs + re) * (rho2 - d[k] * H);
  const R om = 2 * std::atan2(A2 * h + R(0), den);
  const R inv4pi = 1 / (4 * R(M_PI));
  psi = static_cast<double>(inv4pi * (d[0] * I[0] + d[1] * I[1] + d[2] * I[2] - h * om));
  for (int j = 0; j < 3; ++j) {
    R sum = 0;
    for (int e = 0; e < 3; ++e) sum += dot(m[j], m[e]) * I[e];
    phi[j] = static_cast<double>(inv4pi * (L[j] / A2) * (d[j] * om + h * sum));
  }
  omega = static_cast<double>(om);
}

/// Raw pointers to a GreenCage's per-face arrays, for the kernels' inner loops.
struct FaceArrays {
  const double *p[9], *n[3], *t[9], *m[9], *g[3], *M[6], *two_area, *floor1, *floor2, *H[3], *tau[3];
  explicit FaceArrays(const GreenCage& c)
      : two_area(c.two_area.data()), floor1(c.floor1.data()), floor2(c.floor2.data()) {
    for (int i = 0; i < 9; ++i) p[i] = c.p[i].data(), t[i] = c.t[i].data(), m[i] = c.m[i].data();
    for (int i = 0; i < 3; ++i)
      n[i] = c.n[i].data(), g[i] = c.g[i].data(), H[i] = c.H[i].data(), tau[i] = c.tau[i].data();
    for (int i = 0; i < 6; ++i) M[i] = c.M[i].data();
  }
  Eigen::Vector3d corner(int k, long f) const { return {p[3 * k][f], p[3 * k + 1][f], p[3 * k + 2][f]}; }
  Eigen::Vector3d normal(long f) const { return {n[0][f], n[1][f], n[2][f]}; }
};

/// The winding number of the cage around a point, from the sum of its faces' solid angles: 1 inside,
/// 0 outside, in between on the cage.
inline double winding_number(double omega_sum) { return omega_sum * (1.0 / (4.0 * M_PI)); }
/// Inside the cage, where no frame correction is needed away from edges (green_point's test).
inline bool strictly_inside(double w) { return std::abs(w - 1.0) <= 1e-9; }

/// The closed-form terms of face f seen from the point (x0, x1, x2): ψ, the three corners' φ terms
/// o1, o2, o3 and the signed solid angle Ω (all with their 1/(4π) but Ω), and whether an edge line
/// passes within 1e-4 (relative) of the point (`near_edge` 1, else 0). Inlined into the vectorised
/// loops over faces (one point) and over points (one face).
__attribute__((always_inline)) inline void face_terms(const FaceArrays& A, long f, double x0, double x1, double x2,
                                                      double& psi, double& o1, double& o2, double& o3, double& omega,
                                                      double& near_edge) {
  constexpr double inv4pi = 1.0 / (4.0 * M_PI);
  const double ax = A.p[0][f] - x0, ay = A.p[1][f] - x1, az = A.p[2][f] - x2;
  const double bx = A.p[3][f] - x0, by = A.p[4][f] - x1, bz = A.p[5][f] - x2;
  const double cx = A.p[6][f] - x0, cy = A.p[7][f] - x1, cz = A.p[8][f] - x2;
  const double ra = std::sqrt(ax * ax + ay * ay + az * az);
  const double rb = std::sqrt(bx * bx + by * by + bz * bz);
  const double rc = std::sqrt(cx * cx + cy * cy + cz * cz);
  // Heights and in-plane offsets from the nearest corner: equal in exact arithmetic, but only the
  // nearest keeps its relative accuracy when the point is close to a corner or an edge.
  const double ha = A.n[0][f] * ax + A.n[1][f] * ay + A.n[2][f] * az,
               hb = A.n[0][f] * bx + A.n[1][f] * by + A.n[2][f] * bz;
  const double hc = A.n[0][f] * cx + A.n[1][f] * cy + A.n[2][f] * cz;
  const double h = ((ra <= rb) & (ra <= rc)) ? ha : (rb <= rc ? hb : hc);  // > 0 below (inside of) the face
  const double h2 = h * h;
  // Edge 1: corner 2 → corner 3; edge 2: 3 → 1; edge 3: 1 → 2.
  const double d1b = A.m[0][f] * bx + A.m[1][f] * by + A.m[2][f] * bz,
               d1c = A.m[0][f] * cx + A.m[1][f] * cy + A.m[2][f] * cz;
  const double d2c = A.m[3][f] * cx + A.m[4][f] * cy + A.m[5][f] * cz,
               d2a = A.m[3][f] * ax + A.m[4][f] * ay + A.m[5][f] * az;
  const double d3a = A.m[6][f] * ax + A.m[7][f] * ay + A.m[8][f] * az,
               d3b = A.m[6][f] * bx + A.m[7][f] * by + A.m[8][f] * bz;
  const double d1 = rb <= rc ? d1b : d1c, d2 = rc <= ra ? d2c : d2a, d3 = ra <= rb ? d3a : d3b;
  const double s1a = A.t[0][f] * bx + A.t[1][f] * by + A.t[2][f] * bz,
               s1b = A.t[0][f] * cx + A.t[1][f] * cy + A.t[2][f] * cz;
  const double s2a = A.t[3][f] * cx + A.t[4][f] * cy + A.t[5][f] * cz,
               s2b = A.t[3][f] * ax + A.t[4][f] * ay + A.t[5][f] * az;
  const double s3a = A.t[6][f] * ax + A.t[7][f] * ay + A.t[8][f] * az,
               s3b = A.t[6][f] * bx + A.t[7][f] * by + A.t[8][f] * bz;
  // I = log((r_b + s_b) / (r_a + s_a)), with whichever of the equal forms has no cancellation.
  const double fl1 = A.floor1[f], fl2 = A.floor2[f];
  const double n1 = s1a >= 0 ? rc + s1b : (s1b <= 0 ? rb - s1a : (rc + s1b) * (rb - s1a));
  const double q1 = s1a >= 0 ? rb + s1a : (s1b <= 0 ? rc - s1b : d1 * d1 + h2);
  const double n2 = s2a >= 0 ? ra + s2b : (s2b <= 0 ? rc - s2a : (ra + s2b) * (rc - s2a));
  const double q2 = s2a >= 0 ? rc + s2a : (s2b <= 0 ? ra - s2b : d2 * d2 + h2);
  const double n3 = s3a >= 0 ? rb + s3b : (s3b <= 0 ? ra - s3a : (rb + s3b) * (ra - s3a));
  const double q3 = s3a >= 0 ? ra + s3a : (s3b <= 0 ? rb - s3b : d3 * d3 + h2);
  const bool c1 = (s1a < 0) & (s1b > 0), c2 = (s2a < 0) & (s2b > 0), c3 = (s3a < 0) & (s3b > 0);
  const double I1 = simd::log(std::max(n1, c1 ? fl2 : fl1) / std::max(q1, c1 ? fl2 : fl1));
  const double I2 = simd::log(std::max(n2, c2 ? fl2 : fl1) / std::max(q2, c2 ? fl2 : fl1));
  const double I3 = simd::log(std::max(n3, c3 ? fl2 : fl1) / std::max(q3, c3 ? fl2 : fl1));
  // Signed solid angle (van Oosterom & Strackee); +0 in the plane so that "on the face" means inside.
  const double det = A.two_area[f] * h + 0.0;
  // det / den = tan(Ω/2) (van Oosterom & Strackee), with den written in the frame of the edge line
  // nearest to the point: r_c (r_a r_b + a·b) + r_a r_b c·(û_a + û_b) in terms of that edge's arc
  // coordinates s, distance ρ and in-plane offset d. Unlike the plain sum of products it does not
  // cancel when the point approaches the edge, and it stays consistent with h and d.
  const double p1 = d1 * d1 + h2, p2 = d2 * d2 + h2, p3 = d3 * d3 + h2;  // ρ_k²
  const bool e1 = (p1 <= p2) & (p1 <= p3), e2 = (!e1) & (p2 <= p3);
  const double rs = e1 ? rb : (e2 ? rc : ra), re = e1 ? rc : (e2 ? ra : rb), ro = e1 ? ra : (e2 ? rb : rc);
  const double ss = e1 ? s1a : (e2 ? s2a : s3a), se = e1 ? s1b : (e2 ? s2b : s3b);
  const double rho2 = e1 ? p1 : (e2 ? p2 : p3), dk = e1 ? d1 : (e2 ? d2 : d3);
  const double h1 = A.H[0][f], h2e = A.H[1][f], h3 = A.H[2][f], ta1 = A.tau[0][f], ta2 = A.tau[1][f], ta3 = A.tau[2][f];
  const double Hk = e1 ? h1 : (e2 ? h2e : h3), tk = e1 ? ta1 : (e2 ? ta2 : ta3);
  // (Both branches are evaluated: a division inside a conditional would keep the loop scalar.)
  const double ps_far = rho2 / (rs - ss), me_far = rho2 / (re + se);
  const double Ps = ss >= 0 ? rs + ss : ps_far;  // r_s + s_s without cancellation
  const double Me = se <= 0 ? re - se : me_far;  // r_e − s_e
  const double x_between = 0.5 * (Ps * (re + se) + (rs - ss) * Me) + rho2, x_beyond = rs * re + ss * se + rho2;
  const double X = ss * se < 0 ? x_between : x_beyond;  // (a `&` of two comparisons here defeats if-conversion)
  const double den = ro * X + (ss + tk) * (re * Ps - rs * Me) + (rs + re) * (rho2 - dk * Hk);
  omega = 2.0 * simd::atan2(det, den);
  near_edge = rho2 < 1e-8 * rs * re ? 1.0 : 0.0;
  psi = inv4pi * (d1 * I1 + d2 * I2 + d3 * I3 - h * omega);
  o1 = A.g[0][f] * (d1 * omega + h * I1) + h * (A.M[0][f] * I2 + A.M[1][f] * I3);
  o2 = A.g[1][f] * (d2 * omega + h * I2) + h * (A.M[2][f] * I1 + A.M[3][f] * I3);
  o3 = A.g[2][f] * (d3 * omega + h * I3) + h * (A.M[4][f] * I1 + A.M[5][f] * I2);
}

/// Face f's terms for the kPointLanes points (xs, ys, zs), one per vector lane: its φ terms added into
/// the lanes a1, a2, a3 of its corners (not restrict: a degenerate face may repeat a vertex), its ψ
/// stored into pf; then each(l, Ω, near_edge) for lane l, inlined into the same vector loop.
template <class Each>
__attribute__((always_inline)) inline void face_lanes(const FaceArrays& A, long f, const double* xs, const double* ys,
                                                      const double* zs, double* a1, double* a2, double* a3,
                                                      double* __restrict pf, Each&& each) {
#pragma omp simd
  for (int l = 0; l < kPointLanes; ++l) {
    double o1, o2, o3, om, ne;
    face_terms(A, f, xs[l], ys[l], zs[l], pf[l], o1, o2, o3, om, ne);
    a1[l] += o1;
    a2[l] += o2;
    a3[l] += o3;
    each(l, om, ne);
  }
}

}  // namespace green_detail

/// Doubles of scratch space green_point needs for a cage of `nf` faces.
inline long green_scratch_size(long nf) { return 4 * nf + 1; }

/// What green_point found out about one point.
enum class GreenPointKind { Inside, Boundary, Outside };

/// Green coordinates of one point x (3 doubles): writes #C values φ into `phi` and #CF values ψ into
/// `psi`. `scratch` holds at least green_scratch_size(#CF) doubles. Points outside the cage or on it get the extension
/// described at the top of this file.
inline GreenPointKind green_point(const GreenCage& cage, const double* x, double* phi, double* psi, double* scratch) {
  const long nf = cage.nf;
  const double x0 = x[0], x1 = x[1], x2 = x[2];
  const green_detail::FaceArrays A(cage);
  double* __restrict o1 = scratch;
  double* __restrict o2 = scratch + nf;
  double* __restrict o3 = scratch + 2 * nf;
  double* __restrict OM = scratch + 3 * nf + 1;  // scratch[3 nf] is the corner gather's padding
  double* __restrict ps = psi;
  double omega_sum = 0.0;
  double near_edge = 0.0;

#pragma omp simd reduction(+ : omega_sum) reduction(max : near_edge)
  for (long f = 0; f < nf; ++f) {
    double om, ne;
    green_detail::face_terms(A, f, x0, x1, x2, ps[f], o1[f], o2[f], o3[f], om, ne);
    omega_sum += om;
    OM[f] = om;
    near_edge = std::max(near_edge, ne);
  }

  // Within 1e-4 (relative) of an edge's line, redo those few faces in long double.
  long closest = -1;  // the face whose edge line passes closest to x, if any is close
  double closest_ratio = std::numeric_limits<double>::infinity();
  if (near_edge > 0) {
    for (long f = 0; f < nf; ++f) {
      double q[3][3], r[3];
      for (int k = 0; k < 3; ++k) {
        for (int c = 0; c < 3; ++c) q[k][c] = cage.p[3 * k + c][static_cast<size_t>(f)] - x[c];
        r[k] = std::sqrt(q[k][0] * q[k][0] + q[k][1] * q[k][1] + q[k][2] * q[k][2]);
      }
      bool close = false;
      for (int k = 0; k < 3; ++k) {
        const double* qa = q[(k + 1) % 3];
        const double* qb = q[(k + 2) % 3];
        const double cr[3] = {qa[1] * qb[2] - qa[2] * qb[1], qa[2] * qb[0] - qa[0] * qb[2],
                              qa[0] * qb[1] - qa[1] * qb[0]};
        double e2 = 0;
        for (int c = 0; c < 3; ++c) e2 += (qb[c] - qa[c]) * (qb[c] - qa[c]);
        const double rho2 = (cr[0] * cr[0] + cr[1] * cr[1] + cr[2] * cr[2]) / e2;
        const double ratio = rho2 / (r[(k + 1) % 3] * r[(k + 2) % 3]);
        close = close || ratio < 2e-8;
        if (ratio < closest_ratio) closest_ratio = ratio, closest = f;
      }
      if (!close) continue;
      double p3[3], om;
      green_detail::face_terms_long_double(cage, f, x, ps[f], p3, om);
      o1[f] = p3[0], o2[f] = p3[1], o3[f] = p3[2];
      omega_sum += om - OM[f];
    }
  }

  cage.corners.gather(scratch, phi);  // o1, o2, o3 are consecutive in scratch
  const int* k1 = cage.corner[0].data();
  const int* k2 = cage.corner[1].data();
  const int* k3 = cage.corner[2].data();
  const double w = green_detail::winding_number(omega_sum);
  const Eigen::Vector3d X(x0, x1, x2);
  // Per face, the solid-angle terms reproduce exactly (Ω_f / 4π)·x, whatever rounding Ω_f carries, so
  // adding (1 − w) × (x in the affine frame of one face) makes Σ φ_i v_i + Σ ψ_j n_j = x exact again.
  auto add_frame = [&](long f, double k) {
    const Eigen::Vector3d a = A.corner(0, f), b = A.corner(1, f), c = A.corner(2, f), nn = A.normal(f);
    const Eigen::Vector3d& near = (X - a).squaredNorm() <= (X - b).squaredNorm()
                                      ? ((X - a).squaredNorm() <= (X - c).squaredNorm() ? a : c)
                                      : ((X - b).squaredNorm() <= (X - c).squaredNorm() ? b : c);
    const double beta = nn.dot(X - near);
    const Eigen::Vector3d foot = X - beta * nn;
    const Eigen::Vector3d N = (b - a).cross(c - a);
    const double iN = 1.0 / N.squaredNorm();
    const double l1 = N.dot((b - foot).cross(c - foot)) * iN;
    const double l2 = N.dot((c - foot).cross(a - foot)) * iN;
    const double l3 = N.dot((a - foot).cross(b - foot)) * iN;
    phi[k1[f]] += k * l1;
    phi[k2[f]] += k * l2;
    phi[k3[f]] += k * l3;
    psi[f] += k * beta;
  };
  if (green_detail::strictly_inside(w)) {
    // Inside. Close to an edge the faces' solid angles carry the rounding of their own frames.
    if (closest >= 0 && cage.two_area[closest] > 0) add_frame(closest, 1.0 - w);
    return GreenPointKind::Inside;
  }

  // Outside or on the cage: add (1 − w) × (x in the affine frame of the face that sees it, else of the
  // nearest face: the paper's extension).
  ExtensionFace ext;
  for (long f = 0; f < nf; ++f)
    ext.consider_triangle(f, X, A.corner(0, f), A.corner(1, f), A.corner(2, f), A.normal(f), cage.scale);
  const long best = ext.face;
  if (best >= 0 && cage.two_area[best] > 0) add_frame(best, 1.0 - w);
  return w < 0.5 ? GreenPointKind::Outside : GreenPointKind::Boundary;
}

/// Doubles of scratch space green_points needs for a cage of `nc` vertices and `nf` faces.
inline long green_points_scratch_size(long nc, long nf) {
  return (kPointLanes + 1) * (nc + nf) + green_scratch_size(nf);
}

/// Green coordinates of m ≤ kPointLanes points at once, point i at (px[i], py[i], pz[i]): writes φ_j of
/// point i to phi[j·ld + i] and ψ_f to psi[f·ld + i] (rows [0, m) of column-major matrices with leading
/// dimension ld). The faces are the outer loop and the points the vector lanes: each face's φ terms are
/// added straight into per-vertex accumulators of kPointLanes lanes, and every column's rows are
/// written together. Points near an edge's line, on the cage or outside it are redone by green_point;
/// `outside` and `boundary` count those it classified so. `scratch` holds
/// green_points_scratch_size(#C, #CF) doubles.
inline void green_points(const GreenCage& cage, const double* px, const double* py, const double* pz, long m,
                         double* phi, double* psi, long ld, double* scratch, long& outside, long& boundary) {
  constexpr int L = kPointLanes;
  const long nf = cage.nf, nc = cage.nc;
  const PointLanes pts(px, py, pz, m);
  const double *xs = pts.x, *ys = pts.y, *zs = pts.z;
  double* __restrict acc = scratch;          // acc[L·j + l]: φ of cage vertex j for point l
  double* __restrict ps = scratch + L * nc;  // ps[L·f + l]: ψ of face f for point l
  std::fill(acc, acc + L * nc, 0.0);
  alignas(64) double omega_sum[L] = {}, near_edge[L] = {};
  const green_detail::FaceArrays A(cage);
  const int* c1 = cage.corner[0].data();
  const int* c2 = cage.corner[1].data();
  const int* c3 = cage.corner[2].data();
  for (long f = 0; f < nf; ++f)
    green_detail::face_lanes(A, f, xs, ys, zs, acc + L * c1[f], acc + L * c2[f], acc + L * c3[f], ps + L * f,
                             [&](int l, double om, double ne) {
                               omega_sum[l] += om;
                               near_edge[l] = std::max(near_edge[l], ne);
                             });
  for (long j = 0; j < nc; ++j) pts.store(acc + L * j, phi + j * ld);
  for (long f = 0; f < nf; ++f) pts.store(ps + L * f, psi + f * ld);
  double* row_phi = scratch + L * (nc + nf);
  double* row_psi = row_phi + nc;
  for (long l = 0; l < m; ++l) {
    if (near_edge[l] == 0 && green_detail::strictly_inside(green_detail::winding_number(omega_sum[l]))) continue;
    const double x[3] = {xs[l], ys[l], zs[l]};
    const GreenPointKind k = green_point(cage, x, row_phi, row_psi, row_psi + nf);
    outside += k == GreenPointKind::Outside;
    boundary += k == GreenPointKind::Boundary;
    for (long j = 0; j < nc; ++j) phi[j * ld + l] = row_phi[j];
    for (long f = 0; f < nf; ++f) psi[f * ld + l] = row_psi[f];
  }
}

/// Per-face terms s_j n'_j (#CF×3) of the Green deformation for a posed cage: the unit normal of the
/// posed face times its stretch factor s_j = ‖(u', v')‖ / ‖(u, v)‖ of Lipman et al. (2008), eq. (4):
/// sqrt(|u'|²|v|² − 2(u'·v')(u·v) + |v'|²|u|²) / (√8 · rest area), with u, v (u', v') the rest
/// (posed) triangle's edge vectors. C_rest and C_posed are #C×3, CF #CF×3.
inline Eigen::MatrixXd green_face_terms(const Eigen::MatrixXd& C_rest, const Eigen::MatrixXd& C_posed,
                                        const Eigen::MatrixXi& CF) {
  Eigen::MatrixXd S(CF.rows(), 3);
  for (Eigen::Index f = 0; f < CF.rows(); ++f) {
    const Eigen::Vector3d a = C_rest.row(CF(f, 0)), b = C_rest.row(CF(f, 1)), c = C_rest.row(CF(f, 2));
    const Eigen::Vector3d A = C_posed.row(CF(f, 0)), B = C_posed.row(CF(f, 1)), Cc = C_posed.row(CF(f, 2));
    const Eigen::Vector3d u = b - a, v = c - a, up = B - A, vp = Cc - A;
    const double rest_area = 0.5 * u.cross(v).norm();
    const Eigen::Vector3d Np = up.cross(vp);
    const double np = Np.norm();
    const double num =
        up.squaredNorm() * v.squaredNorm() - 2.0 * up.dot(vp) * u.dot(v) + vp.squaredNorm() * u.squaredNorm();
    const double s = rest_area > 0 ? std::sqrt(std::max(0.0, num)) / (std::sqrt(8.0) * rest_area) : 0.0;
    S.row(f) = np > 0 ? Eigen::RowVector3d((s / np) * Np.transpose()) : Eigen::RowVector3d::Zero();
  }
  return S;
}

/// Green coordinates Phi (#V×#C) and Psi (#V×#CF) of the points V (#V×3) with respect to the closed,
/// outward-oriented triangle cage C (#C×3), CF (#CF×3), on `threads` threads (0 = all). Points outside
/// the cage are reported as a warning (their coordinates use the exterior extension). Fails on empty
/// input or when `progress` cancels; Phi and Psi are then left untouched.
CAGELAB_INLINE Status green_coordinates(const Eigen::MatrixXd& V, const Eigen::MatrixXd& C, const Eigen::MatrixXi& CF,
                                        Eigen::MatrixXd& Phi, Eigen::MatrixXd& Psi, const Progress& progress = {},
                                        int threads = 0);

// Definitions: here in the header-only core, compiled once by core/precompiled/ when
// CAGELAB_PRECOMPILED (precompiled.h).
#if !defined(CAGELAB_PRECOMPILED) || defined(CAGELAB_COMPILE_GREEN)

CAGELAB_INLINE Status green_coordinates(const Eigen::MatrixXd& V, const Eigen::MatrixXd& C, const Eigen::MatrixXi& CF,
                                        Eigen::MatrixXd& Phi, Eigen::MatrixXd& Psi, const Progress& progress,
                                        int threads) {
  if (V.rows() == 0 || V.cols() != 3) return Status::error("Green coordinates: no character vertices");
  if (C.rows() == 0 || C.cols() != 3 || CF.rows() == 0 || CF.cols() != 3)
    return Status::error("Green coordinates: empty cage");
  const GreenCage cage(C, CF);
  const long nv = V.rows(), nc = cage.nc, nf = cage.nf;
  Eigen::MatrixXd phi_out, psi_out;
  resize_uninitialized_huge(phi_out, nv, nc);
  resize_uninitialized_huge(psi_out, nv, nf);
  long outside = 0;
  const bool done = for_green_like_points(
      V, threads, progress, green_points_scratch_size(nc, nf), outside,
      [&](const double* x, const double* y, const double* z, long m, long row, double* buf, long& out, long& bnd) {
        green_points(cage, x, y, z, m, phi_out.data() + row, psi_out.data() + row, nv, buf, out, bnd);
      });
  if (!done) return Status::error("cancelled");
  Phi.swap(phi_out);
  Psi.swap(psi_out);
  Status s = Status::success();
  if (outside > 0)
    s.warnings.push_back(
        outside_warning(outside, nv, "Green coordinates use the exterior extension through the nearest face"));
  return s;
}

#endif  // CAGELAB_COMPILE_GREEN

}  // namespace cagelab
