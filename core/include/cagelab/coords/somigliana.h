#pragma once
/// Somigliana coordinates for closed, outward triangle cages (Chen, de Goes, Desbrun: "Somigliana
/// Coordinates: an Elasticity-Derived Approach for Cage Deformation", SIGGRAPH 2023), with closed-form
/// face integrals in the manner of Thiery, Michel, Chen: "Biharmonic Coordinates and their Derivatives
/// for Triangular 3D Cages" (SIGGRAPH 2024) instead of the paper's quadrature.
///
///   Eigen::MatrixXd W, Psi;                                   // #V×9#C and #V×4#CF
///   Status s = somigliana_coordinates(V, cage, W, Psi);
///   V_posed = [W Psi] * somigliana_coefficients(cage, C_posed, {nu, gamma});
///
/// The Somigliana identity u(x) = ∫ U t − ∫ T u over the cage, with Kelvin's displacement
/// U = ((3−4ν) δ/r + r rᵀ/r³) / (16πμ(1−ν)) and its traction T, for the displacement u = the cage's
/// piecewise-linear positions (hat functions λ_v) and per-face tractions t_f. Integrating T by parts on
/// the closed cage (its tangential derivatives fall on the hat functions, constant per face) leaves,
/// per face, only S = ∫ 1/r, R = ∫ r rᵀ/r³ (r = y − x) and Green's φ_v = ∫ λ_v (r·n)/(4π r³):
///   −∫ T λ_v = φ_v I + (κ − 1) [q̂_v]× + κ P̂_v,     κ = 1 / (2(1 − ν)),
///   q̂_v = Σ_f ψ_f (n_f × ∇λ_v),   P̂_v = Σ_f sym(∇λ_v (R̂_f n_f)ᵀ − n_f (R̂_f ∇λ_v)ᵀ)
/// with ψ = S/(4π) and R̂ = R/(4π); P̂_v is symmetric and traceless (the antisymmetric parts cancel
/// around each vertex). The closed forms: with h the height of x below the face, d_k the in-plane
/// distance of its foot from edge k (positive inside), I_k = ∫_{edge k} 1/r, Ω the signed solid angle,
/// m_k / t_k the edges' in-plane outward normals / tangents and Δ_k the difference of the distances to
/// edge k's ends,
///   S = Σ d_k I_k − hΩ,   R = (hΩ − S) n nᵀ + S I − h (n aᵀ + a nᵀ) − Σ_k (d_k I_k m_k m_kᵀ + Δ_k sym(m_k t_kᵀ)),
///   a = Σ_k m_k I_k,   4π φ_k = (d_k Ω + h m_k·a) / H_k  (H_k the triangle's height over edge k).
///
/// Column layout (every column is independent of ν and γ, which enter only somigliana_coefficients):
///   W (#V × 9#C): column s·#C + v holds slot s of cage vertex v:
///     s = 0: φ_v (Green's φ), 1–3: q̂_v (x, y, z), 4–8: P̂_v as (xx, yy, xy, xz, yz), zz = −xx − yy;
///   Psi (#V × 4#CF): column s·#CF + f holds slot s of face f:
///     s = 0: ψ_f (Green's ψ), 1–3: τ_f = R̂_f n_f (x, y, z).
/// So W's first #C and Psi's first #CF columns are Green coordinates.
///
/// Deformation (the paper's global variant, the reference code's default): a similarity (R, s) fitted
/// to the posed cage vertices by SVD (Umeyama); every rest-frame quantity is rotated by R, the cage's
/// displacement is read in the rest frame (Rᵀ c'), and face f carries the traction R n_f times
///   σ_f = 2μ (h_f + ν/(1 − 2ν) (2s + h_f)),   h_f = s · exp(γ² V_f / (s³ V_0))
/// (the in-plane stretch s, the normal stretch h_f), V_f the signed volume the face sweeps from the fitted
/// rest face to the posed one and V_0 the rest cage's volume; σ is then projected (least change,
/// area-weighted) onto the tractions of zero net force. μ cancels (U carries 1/μ). So γ = 0 means no
/// bulging, and every similarity of the cage moves the character by the same similarity.
/// somigliana_deformation_terms gives these coefficients with the fitted similarity factored out
/// (deformation_terms.h): without bulging, moving a few cage vertices changes only their own rows, so a
/// drag reads only their columns; the bulging follows the whole pose (every face's σ_f).
///
/// Points outside the cage or on it: the principal value plus, on one face (the one whose outward prism
/// holds the point, else the nearest), the solid angle 4π(1 − w) that the point misses (w = winding
/// number); every closed-form term is linear in Ω, so this is the analytic continuation of the interior
/// formula through that face — for Green's columns exactly green.h's extension. Rest positions and
/// similarities are then reproduced everywhere. As in green.h, faces whose edge line passes within 1e-4
/// (relative) of the point are evaluated in long double.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <Eigen/SVD>
#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <string>
#include <type_traits>
#include <vector>

#include "../precompiled.h"
#include "../aligned_storage.h"
#include "../closest_point.h"
#include "../deformation_terms.h"
#include "../mesh.h"
#include "../progress.h"
#include "../status.h"
#include "green_like.h"
#include "parallel_blocks.h"
#include "point_lanes.h"
#include "simd_math.h"

namespace cagelab {

/// Material and bulging parameters of the Somigliana deformation. ν (Poisson ratio) is clamped to
/// [0, 0.49]: as ν → ½ the traction's ν/(1 − 2ν) grows without bound. γ (bulging) is used as γ², so
/// its sign does not matter; 0 means no bulging. Defaults as in the authors' code: ν = 0, γ = 0.
struct SomiglianaParams {
  double nu = 0.0;
  double gamma = 0.0;
};

/// Kw: columns of W, 9 per cage vertex.
inline long somigliana_vertex_columns(const Mesh& cage) { return 9 * static_cast<long>(cage.V.rows()); }
/// Kp: columns of Psi, 4 per cage triangle.
inline long somigliana_face_columns(const Mesh& cage) { return 4 * static_cast<long>(cage.F.rows()); }

namespace somigliana_detail {

constexpr int kVertexSlots = 9;
constexpr int kFaceSlots = 4;
constexpr double kInv4Pi = 1.0 / (4.0 * M_PI);

/// One cage triangle's geometry in the precision T (double for the vector lanes, long double for points
/// close to an edge's line). Edge k runs from corner k+1 to corner k+2 (opposite corner k).
template <class T>
struct TriangleFrame {
  T p[3][3] = {};     ///< corners
  T n[3] = {};        ///< unit outward normal
  T t[3][3] = {};     ///< unit tangent of edge k
  T m[3][3] = {};     ///< in-plane outward normal of edge k (t_k × n)
  T grad[3][3] = {};  ///< ∇λ_k = −m_k / H_k
  T tq[3][3] = {};    ///< n × ∇λ_k = −t_k / H_k
  T inv_h[3] = {};    ///< 1 / H_k (0 for a degenerate triangle)
  T H[3] = {};        ///< height of the triangle over edge k
  T tau[3] = {};      ///< t_k · (corner k − start of edge k)
  T nn[6] = {};       ///< n nᵀ as (xx, yy, zz, xy, xz, yz)
  T mm[3][6] = {};    ///< m_k m_kᵀ
  T mt[3][6] = {};    ///< m_k t_kᵀ + t_k m_kᵀ
  T two_area = 0, floor1 = 0, floor2 = 0;

  TriangleFrame() = default;
  explicit TriangleFrame(const T v[3][3]) {
    for (int k = 0; k < 3; ++k)
      for (int c = 0; c < 3; ++c) p[k][c] = v[k][c];
    const T e1[3] = {v[1][0] - v[0][0], v[1][1] - v[0][1], v[1][2] - v[0][2]};
    const T e2[3] = {v[2][0] - v[0][0], v[2][1] - v[0][1], v[2][2] - v[0][2]};
    const T N[3] = {e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2], e1[0] * e2[1] - e1[1] * e2[0]};
    const T A2 = std::sqrt(N[0] * N[0] + N[1] * N[1] + N[2] * N[2]);
    T lmax = 0;
    for (int k = 0; k < 3; ++k) {
      const int a = (k + 1) % 3, b = (k + 2) % 3;
      const T e[3] = {v[b][0] - v[a][0], v[b][1] - v[a][1], v[b][2] - v[a][2]};
      lmax = std::max(lmax, std::sqrt(e[0] * e[0] + e[1] * e[1] + e[2] * e[2]));
    }
    floor1 = T(1e-200) * lmax, floor2 = floor1 * lmax;
    if (!(A2 > 0)) return;  // no area: every term 0
    two_area = A2;
    for (int c = 0; c < 3; ++c) n[c] = N[c] / A2;
    for (int k = 0; k < 3; ++k) {
      const int a = (k + 1) % 3, b = (k + 2) % 3;
      T e[3] = {v[b][0] - v[a][0], v[b][1] - v[a][1], v[b][2] - v[a][2]};
      const T len = std::sqrt(e[0] * e[0] + e[1] * e[1] + e[2] * e[2]);
      for (int c = 0; c < 3; ++c) t[k][c] = e[c] / len;
      m[k][0] = t[k][1] * n[2] - t[k][2] * n[1];
      m[k][1] = t[k][2] * n[0] - t[k][0] * n[2];
      m[k][2] = t[k][0] * n[1] - t[k][1] * n[0];
      H[k] = A2 / len;
      inv_h[k] = len / A2;
      for (int c = 0; c < 3; ++c) grad[k][c] = -m[k][c] * inv_h[k], tq[k][c] = -t[k][c] * inv_h[k];
      tau[k] = t[k][0] * (v[k][0] - v[a][0]) + t[k][1] * (v[k][1] - v[a][1]) + t[k][2] * (v[k][2] - v[a][2]);
    }
    const int sym_i[6] = {0, 1, 2, 0, 0, 1}, sym_j[6] = {0, 1, 2, 1, 2, 2};
    for (int e = 0; e < 6; ++e) {
      const int i = sym_i[e], j = sym_j[e];
      nn[e] = n[i] * n[j];
      for (int k = 0; k < 3; ++k) mm[k][e] = m[k][i] * m[k][j], mt[k][e] = m[k][i] * t[k][j] + t[k][i] * m[k][j];
    }
  }
};

/// The elementary functions of the two precisions: the inline vectorisable ones for double, the
/// standard ones for long double.
struct LaneMath {
  static double log(double x) { return simd::log(x); }
  static double atan2(double y, double x) { return simd::atan2(y, x); }
};
struct PreciseMath {
  static long double log(long double x) { return std::log(x); }
  static long double atan2(long double y, long double x) { return std::atan2(y, x); }
};

/// Calls fn(std::integral_constant<int, 0>), then 1, then 2: loops over corners, edges and coordinates
/// whose indices are constants from the start, so that the local arrays of the vectorised kernel become
/// registers (a run-time loop index keeps them in memory and the lanes scalar).
template <class Fn>
__attribute__((always_inline)) inline void for3(Fn&& fn) {
  fn(std::integral_constant<int, 0>{});
  fn(std::integral_constant<int, 1>{});
  fn(std::integral_constant<int, 2>{});
}

/// The columns one triangle adds for the point (x0, x1, x2), with `omega_add` added to the face's solid
/// angle (the continuation through the face; 0 otherwise): face slot s (ψ, τ) goes to face[s·stride] and
/// slot s of corner k to corner_k[s·stride], added to it when Accumulate, else stored. Also returns the
/// solid angle and whether an edge line passes within 1e-4 (relative) of the point (near_edge 1, else 0).
template <class T, class M, bool Accumulate>
__attribute__((always_inline)) inline void triangle_terms(const TriangleFrame<T>& F, T x0, T x1, T x2, T omega_add,
                                                          T* face, T* corner0, T* corner1, T* corner2, long stride,
                                                          T& omega, T& near_edge) {
  T q[3][3], r[3];
  for3([&](auto K) {
    constexpr int k = decltype(K)::value;
    q[k][0] = F.p[k][0] - x0, q[k][1] = F.p[k][1] - x1, q[k][2] = F.p[k][2] - x2;
    r[k] = std::sqrt(q[k][0] * q[k][0] + q[k][1] * q[k][1] + q[k][2] * q[k][2]);
  });
  auto dot = [](const T* a, const T* b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; };
  // Heights and edge offsets from the nearest corner: equal in exact arithmetic, but only the nearest
  // keeps its relative accuracy close to a corner or an edge.
  const T h0 = dot(F.n, q[0]), h1 = dot(F.n, q[1]), h2 = dot(F.n, q[2]);
  const T h = ((r[0] <= r[1]) & (r[0] <= r[2])) ? h0 : (r[1] <= r[2] ? h1 : h2);  // > 0 below the face
  const T hh = h * h;
  T d[3], sa[3], sb[3], I[3], rho2[3];
  for3([&](auto K) {
    constexpr int k = decltype(K)::value, a = (k + 1) % 3, b = (k + 2) % 3;
    const T da = dot(F.m[k], q[a]), db = dot(F.m[k], q[b]);
    d[k] = r[a] <= r[b] ? da : db;
    sa[k] = dot(F.t[k], q[a]), sb[k] = dot(F.t[k], q[b]);
    rho2[k] = d[k] * d[k] + hh;
    // I = log((r_b + s_b) / (r_a + s_a)), in whichever equal form has no cancellation.
    const bool between = (sa[k] < 0) & (sb[k] > 0);
    const T num = sa[k] >= 0 ? r[b] + sb[k] : (sb[k] <= 0 ? r[a] - sa[k] : (r[b] + sb[k]) * (r[a] - sa[k]));
    const T den = sa[k] >= 0 ? r[a] + sa[k] : (sb[k] <= 0 ? r[b] - sb[k] : rho2[k]);
    const T fl = F.floor1 + (between ? T(1) : T(0)) * (F.floor2 - F.floor1);
    I[k] = M::log(std::max(num, fl) / std::max(den, fl));
  });
  // Signed solid angle (van Oosterom & Strackee) with its denominator written in the frame of the edge
  // line nearest to the point, which does not cancel as the point approaches that edge.
  // (Quiet comparisons: an ordinary one that the compiler sinks into a branch may trap, and the branch
  // then stays, keeping the lanes scalar.)
  const bool e0 =
      static_cast<int>(std::islessequal(rho2[0], rho2[1])) & static_cast<int>(std::islessequal(rho2[0], rho2[2]));
  const bool e1 =
      static_cast<int>(std::isless(rho2[1], rho2[0])) & static_cast<int>(std::islessequal(rho2[1], rho2[2]));
  const T rs = e0 ? r[1] : (e1 ? r[2] : r[0]), re = e0 ? r[2] : (e1 ? r[0] : r[1]), ro = e0 ? r[0] : (e1 ? r[1] : r[2]);
  const T ss = e0 ? sa[0] : (e1 ? sa[1] : sa[2]), se = e0 ? sb[0] : (e1 ? sb[1] : sb[2]);
  const T rr = e0 ? rho2[0] : (e1 ? rho2[1] : rho2[2]), dk = e0 ? d[0] : (e1 ? d[1] : d[2]);
  // (The face's values are blended, not selected: the compiler turns a selected load into a masked one,
  // which keeps the lanes scalar.)
  const T w0 = e0 ? T(1) : T(0), w1 = e1 ? T(1) : T(0), w2 = T(1) - w0 - w1;
  const T Hk = w0 * F.H[0] + w1 * F.H[1] + w2 * F.H[2], tk = w0 * F.tau[0] + w1 * F.tau[1] + w2 * F.tau[2];
  const T ps_far = rr / (rs - ss), me_far = rr / (re + se);
  const T Ps = ss >= 0 ? rs + ss : ps_far;  // r_s + s_s without cancellation
  const T Me = se <= 0 ? re - se : me_far;  // r_e − s_e
  const T x_between = T(0.5) * (Ps * (re + se) + (rs - ss) * Me) + rr, x_beyond = rs * re + ss * se + rr;
  const T X = ss * se < 0 ? x_between : x_beyond;
  const T den = ro * X + (ss + tk) * (re * Ps - rs * Me) + (rs + re) * (rr - dk * Hk);
  const T om = 2 * M::atan2(F.two_area * h + T(0), den);  // +0 in the plane: "on the face" means inside
  omega = om;
  near_edge = rr < T(1e-8) * rs * re ? T(1) : T(0);
  const T Om = om + omega_add;

  const T kk = T(kInv4Pi);
  const T S = d[0] * I[0] + d[1] * I[1] + d[2] * I[2] - h * Om;
  T av[3];
  for3([&](auto C) {
    constexpr int c = decltype(C)::value;
    av[c] = F.m[0][c] * I[0] + F.m[1][c] * I[1] + F.m[2][c] * I[2];
  });
  // R/(4π) as (xx, yy, zz, xy, xz, yz).
  const T cn = (h * Om - S) * kk, cs = S * kk, ch = h * kk;
  T dI[3], dl[3];
  for3([&](auto K) {
    constexpr int k = decltype(K)::value;
    dI[k] = d[k] * I[k] * kk, dl[k] = T(0.5) * (r[(k + 2) % 3] - r[(k + 1) % 3]) * kk;
  });
  // Entry e of the symmetric R/(4π) (e: xx, yy, zz, xy, xz, yz; i, j its row and column).
  auto entry = [&](auto E, int i, int j) {
    constexpr int e = decltype(E)::value;
    T v = cn * F.nn[e] - ch * (F.n[i] * av[j] + av[i] * F.n[j]);
    if constexpr (e < 3) v += cs;
    v -= dI[0] * F.mm[0][e] + dI[1] * F.mm[1][e] + dI[2] * F.mm[2][e];
    v -= dl[0] * F.mt[0][e] + dl[1] * F.mt[1][e] + dl[2] * F.mt[2][e];
    return v;
  };
  using std::integral_constant;
  const T Rxx = entry(integral_constant<int, 0>{}, 0, 0), Ryy = entry(integral_constant<int, 1>{}, 1, 1);
  const T Rzz = entry(integral_constant<int, 2>{}, 2, 2), Rxy = entry(integral_constant<int, 3>{}, 0, 1);
  const T Rxz = entry(integral_constant<int, 4>{}, 0, 2), Ryz = entry(integral_constant<int, 5>{}, 1, 2);
  auto apply_r = [&](const T* v, T* out) {
    out[0] = Rxx * v[0] + Rxy * v[1] + Rxz * v[2];
    out[1] = Rxy * v[0] + Ryy * v[1] + Ryz * v[2];
    out[2] = Rxz * v[0] + Ryz * v[1] + Rzz * v[2];
  };
  auto put = [stride](T* o, int s, T v) {
    if constexpr (Accumulate)
      o[s * stride] += v;
    else
      o[s * stride] = v;
  };
  T u[3];
  apply_r(F.n, u);
  const T psi = S * kk;
  face[0] = psi, face[stride] = u[0], face[2 * stride] = u[1], face[3 * stride] = u[2];
  const T ma = h * kk;
  // Slots 1–8 are linear in ∇λ_k, and ∇λ_0 + ∇λ_1 + ∇λ_2 = 0: corner 2 takes minus the sum of the others.
  T lin[2][8];
  for3([&](auto K) {
    constexpr int k = decltype(K)::value;
    if constexpr (k < 2) {
      const T* g = F.grad[k];
      T w[3];
      apply_r(g, w);
      auto sym = [&](int i, int j) { return T(0.5) * (g[i] * u[j] + u[i] * g[j] - F.n[i] * w[j] - w[i] * F.n[j]); };
      lin[k][0] = psi * F.tq[k][0], lin[k][1] = psi * F.tq[k][1], lin[k][2] = psi * F.tq[k][2];
      lin[k][3] = sym(0, 0), lin[k][4] = sym(1, 1), lin[k][5] = sym(0, 1), lin[k][6] = sym(0, 2), lin[k][7] = sym(1, 2);
    }
  });
  T* const corners[3] = {corner0, corner1, corner2};
  for3([&](auto K) {
    constexpr int k = decltype(K)::value;
    T* o = corners[k];
    put(o, 0, (d[k] * Om * kk + ma * dot(F.m[k], av)) * F.inv_h[k]);
    for3([&](auto S0) {
      constexpr int s0 = decltype(S0)::value;
      for3([&](auto S1) {
        constexpr int sl = 3 * s0 + decltype(S1)::value;
        if constexpr (sl < 8) put(o, 1 + sl, k < 2 ? lin[k < 2 ? k : 0][sl] : -(lin[0][sl] + lin[1][sl]));
      });
    });
  });
}

/// Whether an edge line of the triangle passes within ~1e-4 (relative) of x: there the rounding of the
/// stored frame is no longer small against the distance, and the face is redone in long double.
inline bool near_edge_line(const TriangleFrame<double>& F, const double* x, double& ratio) {
  double q[3][3], r[3];
  for (int k = 0; k < 3; ++k) {
    for (int c = 0; c < 3; ++c) q[k][c] = F.p[k][c] - x[c];
    r[k] = std::sqrt(q[k][0] * q[k][0] + q[k][1] * q[k][1] + q[k][2] * q[k][2]);
  }
  ratio = std::numeric_limits<double>::infinity();
  for (int k = 0; k < 3; ++k) {
    const double* qa = q[(k + 1) % 3];
    const double* qb = q[(k + 2) % 3];
    const double cr[3] = {qa[1] * qb[2] - qa[2] * qb[1], qa[2] * qb[0] - qa[0] * qb[2], qa[0] * qb[1] - qa[1] * qb[0]};
    double e2 = 0;
    for (int c = 0; c < 3; ++c) e2 += (qb[c] - qa[c]) * (qb[c] - qa[c]);
    if (!(e2 > 0)) continue;
    ratio = std::min(ratio, (cr[0] * cr[0] + cr[1] * cr[1] + cr[2] * cr[2]) / e2 / (r[(k + 1) % 3] * r[(k + 2) % 3]));
  }
  return ratio < 2e-8;
}

/// The triangle's terms at x in double or, when `precise`, in long double from its corners.
inline void one_triangle(const TriangleFrame<double>& F, const double* x, bool precise, double omega_add, double* face,
                         double* corner, double& omega) {
  double ne;
  if (!precise) {
    triangle_terms<double, LaneMath, false>(F, x[0], x[1], x[2], omega_add, face, corner, corner + kVertexSlots,
                                            corner + 2 * kVertexSlots, 1, omega, ne);
    return;
  }
  using R = long double;
  R v[3][3];
  for (int k = 0; k < 3; ++k)
    for (int c = 0; c < 3; ++c) v[k][c] = F.p[k][c];
  const TriangleFrame<R> P(v);
  R fo[kFaceSlots], co[3 * kVertexSlots], om, nel;
  triangle_terms<R, PreciseMath, false>(P, R(x[0]), R(x[1]), R(x[2]), R(omega_add), fo, co, co + kVertexSlots,
                                        co + 2 * kVertexSlots, 1, om, nel);
  for (int s = 0; s < kFaceSlots; ++s) face[s] = static_cast<double>(fo[s]);
  for (int s = 0; s < 3 * kVertexSlots; ++s) corner[s] = static_cast<double>(co[s]);
  omega = static_cast<double>(om);
}

}  // namespace somigliana_detail

/// A cage prepared for the Somigliana kernels.
struct SomiglianaCage {
  long nc = 0, nf = 0;
  double scale = 0;  ///< bounding-box diagonal
  std::vector<somigliana_detail::TriangleFrame<double>> faces;
  Eigen::MatrixXi F;

  SomiglianaCage() = default;
  SomiglianaCage(const Eigen::MatrixXd& C, const Eigen::MatrixXi& F_) : nc(C.rows()), nf(F_.rows()), F(F_) {
    scale = bbox_diagonal(C);
    faces.reserve(static_cast<size_t>(nf));
    for (long f = 0; f < nf; ++f) {
      double v[3][3];
      for (int k = 0; k < 3; ++k)
        for (int c = 0; c < 3; ++c) v[k][c] = C(F(f, k), c);
      faces.emplace_back(v);
    }
  }
};

/// Doubles of scratch space somigliana_point needs for a cage of `nf` faces.
inline long somigliana_scratch_size(long nf) { return (3 * somigliana_detail::kVertexSlots + 3) * nf; }

/// What somigliana_point found out about one point.
enum class SomiglianaPointKind { Inside, Boundary, Outside };

/// Somigliana columns of one point x (3 doubles): writes the 9·#C vertex values (slot s of vertex v at
/// w[s·#C + v]) and the 4·#CF face values (p[s·#CF + f]). `scratch` holds somigliana_scratch_size(#CF)
/// doubles. Points outside the cage or on it get the continuation described at the top of the file.
inline SomiglianaPointKind somigliana_point(const SomiglianaCage& cage, const double* x, double* w, double* p,
                                            double* scratch) {
  using namespace somigliana_detail;
  const long nf = cage.nf, nc = cage.nc;
  double* corner = scratch;                         // 27 per face
  double* omega = scratch + 3 * kVertexSlots * nf;  // per face
  double* precise = omega + nf;                     // per face: 1 when evaluated in long double
  double* ratio = precise + nf;                     // per face: closeness of the nearest edge line
  double fo[kFaceSlots];
  double omega_sum = 0;
  long closest = -1;
  for (long f = 0; f < nf; ++f) {
    const auto& T = cage.faces[static_cast<size_t>(f)];
    const bool pr = near_edge_line(T, x, ratio[f]);
    if (closest < 0 || ratio[f] < ratio[closest]) closest = f;
    precise[f] = pr ? 1.0 : 0.0;
    one_triangle(T, x, pr, 0.0, fo, corner + 3 * kVertexSlots * f, omega[f]);
    for (int s = 0; s < kFaceSlots; ++s) p[s * nf + f] = fo[s];
    omega_sum += omega[f];
  }
  const double wn = omega_sum * kInv4Pi;
  const bool inside = std::abs(wn - 1.0) <= 1e-9;
  long cont = -1;  // the face through which the point's missing solid angle is continued
  if (inside) {
    if (closest >= 0 && ratio[closest] < 2e-8) cont = closest;  // close to an edge: rounding of the frames
  } else {
    // The face whose outward prism holds x (the face that sees it), else the nearest.
    const Eigen::Vector3d X(x[0], x[1], x[2]);
    ExtensionFace ext;
    for (long f = 0; f < nf; ++f) {
      const auto& T = cage.faces[static_cast<size_t>(f)];
      ext.consider_triangle(
          f, X, Eigen::Vector3d(T.p[0][0], T.p[0][1], T.p[0][2]), Eigen::Vector3d(T.p[1][0], T.p[1][1], T.p[1][2]),
          Eigen::Vector3d(T.p[2][0], T.p[2][1], T.p[2][2]), Eigen::Vector3d(T.n[0], T.n[1], T.n[2]), cage.scale);
    }
    cont = ext.face;
  }
  if (cont >= 0) {
    double om;
    one_triangle(cage.faces[static_cast<size_t>(cont)], x, precise[cont] > 0, 4.0 * M_PI * (1.0 - wn), fo,
                 corner + 3 * kVertexSlots * cont, om);
    for (int s = 0; s < kFaceSlots; ++s) p[s * nf + cont] = fo[s];
  }
  std::fill(w, w + kVertexSlots * nc, 0.0);
  for (long f = 0; f < nf; ++f)
    for (int k = 0; k < 3; ++k) {
      const long v = cage.F(f, k);
      const double* o = corner + 3 * kVertexSlots * f + kVertexSlots * k;
      for (int s = 0; s < kVertexSlots; ++s) w[s * nc + v] += o[s];
    }
  if (inside) return SomiglianaPointKind::Inside;
  return wn < 0.5 ? SomiglianaPointKind::Outside : SomiglianaPointKind::Boundary;
}

/// Doubles of scratch space somigliana_points needs for a cage of `nc` vertices and `nf` faces.
inline long somigliana_points_scratch_size(long nc, long nf) {
  using namespace somigliana_detail;
  return kPointLanes * (kVertexSlots * nc + kFaceSlots * nf) + kVertexSlots * nc + kFaceSlots * nf +
         somigliana_scratch_size(nf);
}

/// Somigliana columns of m ≤ kPointLanes points at once, point i at (px[i], py[i], pz[i]): column j of
/// W (Psi) of point i goes to w[j·ld + i] (p[j·ld + i]), rows [0, m) of column-major matrices with
/// leading dimension ld. Faces are the outer loop, points the vector lanes. Points near an edge's line,
/// on the cage or outside it are redone by somigliana_point; `outside` and `boundary` count those it
/// classified so. `scratch` holds somigliana_points_scratch_size(#C, #CF) doubles.
inline void somigliana_points(const SomiglianaCage& cage, const double* px, const double* py, const double* pz, long m,
                              double* w, double* p, long ld, double* scratch, long& outside, long& boundary) {
  using namespace somigliana_detail;
  constexpr int L = kPointLanes;
  constexpr int VS = kVertexSlots;
  const long nf = cage.nf, nc = cage.nc;
  const PointLanes pts(px, py, pz, m);
  const double *xs = pts.x, *ys = pts.y, *zs = pts.z;
  double* __restrict acc = scratch;               // acc[L·(VS·j + s) + l]: slot s of cage vertex j, point l
  double* __restrict fc = scratch + L * VS * nc;  // fc[L·(4·f + s) + l]: slot s of face f, point l
  std::fill(acc, acc + L * VS * nc, 0.0);
  alignas(64) double omega_sum[L] = {}, near_edge[L] = {};
  for (long f = 0; f < nf; ++f) {
    const TriangleFrame<double>& T = cage.faces[static_cast<size_t>(f)];
    double* a0 = acc + L * VS * cage.F(f, 0);  // not restrict: a degenerate face may repeat a vertex
    double* a1 = acc + L * VS * cage.F(f, 1);
    double* a2 = acc + L * VS * cage.F(f, 2);
    double* __restrict pf = fc + L * kFaceSlots * f;
#pragma omp simd
    for (int l = 0; l < L; ++l) {
      double om, ne;
      triangle_terms<double, LaneMath, true>(T, xs[l], ys[l], zs[l], 0.0, pf + l, a0 + l, a1 + l, a2 + l, L, om, ne);
      omega_sum[l] += om;
      near_edge[l] = std::max(near_edge[l], ne);
    }
  }
  // Column after column: consecutive stores stay in neighbouring pages of the result.
  for (int s = 0; s < VS; ++s)
    for (long j = 0; j < nc; ++j) pts.store(acc + L * (VS * j + s), w + (s * nc + j) * ld);
  for (int s = 0; s < kFaceSlots; ++s)
    for (long f = 0; f < nf; ++f) pts.store(fc + L * (kFaceSlots * f + s), p + (s * nf + f) * ld);
  double* row_w = scratch + L * (VS * nc + kFaceSlots * nf);
  double* row_p = row_w + VS * nc;
  double* row_scratch = row_p + kFaceSlots * nf;
  for (long l = 0; l < m; ++l) {
    if (near_edge[l] == 0 && std::abs(omega_sum[l] * kInv4Pi - 1.0) <= 1e-9) continue;
    const double x[3] = {xs[l], ys[l], zs[l]};
    const SomiglianaPointKind k = somigliana_point(cage, x, row_w, row_p, row_scratch);
    outside += k == SomiglianaPointKind::Outside;
    boundary += k == SomiglianaPointKind::Boundary;
    for (long j = 0; j < VS * nc; ++j) w[j * ld + l] = row_w[j];
    for (long j = 0; j < kFaceSlots * nf; ++j) p[j * ld + l] = row_p[j];
  }
}

/// Somigliana coordinates W (#V × somigliana_vertex_columns) and Psi (#V × somigliana_face_columns) of
/// the points V (#V×3) with respect to the closed, outward triangle cage (cage.F; quads are used as
/// their two triangles), on `threads` threads (0 = all); layout at the top of the file. They do not
/// depend on ν or γ. Points outside the cage are reported as a warning (they use the continuation
/// through the face that sees them). Fails on empty input or when `progress` cancels; W and Psi are then
/// left untouched.
CAGELAB_INLINE Status somigliana_coordinates(const Eigen::MatrixXd& V, const Mesh& cage, Eigen::MatrixXd& W,
                                             Eigen::MatrixXd& Psi, const Progress& progress = {}, int threads = 0);

namespace somigliana_detail {

/// Signed volume of the tetrahedron (o, a, b, c).
inline double tet_volume(const Eigen::Vector3d& o, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                         const Eigen::Vector3d& c) {
  return (a - o).dot((b - o).cross(c - o)) / 6.0;
}

/// Signed volume swept by the triangle (r0, r1, r2) moving to (p0, p1, p2): the closed solid of the two
/// triangles and the three side quads (each the average of its two diagonal splits), outward when the
/// triangle moves along its normal.
inline double swept_volume(const Eigen::Vector3d r[3], const Eigen::Vector3d p[3]) {
  const Eigen::Vector3d o = (r[0] + r[1] + r[2] + p[0] + p[1] + p[2]) / 6.0;
  double v = tet_volume(o, p[0], p[1], p[2]) - tet_volume(o, r[0], r[1], r[2]);
  for (int k = 0; k < 3; ++k) {
    const int a = k, b = (k + 1) % 3;  // side quad (p_b, p_a, r_a, r_b), outward
    v += 0.5 * (tet_volume(o, p[b], p[a], r[a]) + tet_volume(o, p[b], r[a], r[b]) + tet_volume(o, p[b], p[a], r[b]) +
                tet_volume(o, p[a], r[a], r[b]));
  }
  return v;
}

}  // namespace somigliana_detail

/// The Somigliana deformation of a posed cage as deformation terms (deformation_terms.h): W's slot-s
/// columns of every vertex form term s, with K = C_posed and M = I (φ), (κ − 1)[R e_m]× (q̂) or κ R E Rᵀ
/// (P̂, E the slot's traceless basis matrix), and Psi's columns one term with M = s R and K the rest
/// normals and axes times σ_f / s. Only the fitted similarity (R, s) is global: with γ = 0, σ_f / s does
/// not depend on the pose, so a drag changes K only in the moved vertices' rows. C_posed is #C×3 (same
/// vertices as rest_cage); returns no terms when its shape does not match.
CAGELAB_INLINE std::vector<DeformationTerm> somigliana_deformation_terms(const Mesh& rest_cage,
                                                                         const Eigen::MatrixXd& C_posed,
                                                                         const SomiglianaParams& params);

/// The (Kw + Kp)×3 coefficients of a posed cage: deformed = [W Psi] · somigliana_coefficients(rest_cage,
/// C_posed, params), with W, Psi from somigliana_coordinates for rest_cage and C_posed #C×3 (same
/// vertices as rest_cage): the terms of somigliana_deformation_terms added up. Implements the global
/// variant described at the top of the file. Returns an empty (0×3) matrix when C_posed's shape does
/// not match the cage.
inline Eigen::MatrixXd somigliana_coefficients(const Mesh& rest_cage, const Eigen::MatrixXd& C_posed,
                                               const SomiglianaParams& params) {
  const std::vector<DeformationTerm> terms = somigliana_deformation_terms(rest_cage, C_posed, params);
  if (terms.empty()) return Eigen::MatrixXd(0, 3);
  return expand_coefficients(terms, somigliana_vertex_columns(rest_cage) + somigliana_face_columns(rest_cage));
}

// Definitions: here in the header-only core, compiled once by core/precompiled/ when
// CAGELAB_PRECOMPILED (precompiled.h).
#if !defined(CAGELAB_PRECOMPILED) || defined(CAGELAB_COMPILE_SOMIGLIANA)

CAGELAB_INLINE Status somigliana_coordinates(const Eigen::MatrixXd& V, const Mesh& cage, Eigen::MatrixXd& W,
                                             Eigen::MatrixXd& Psi, const Progress& progress, int threads) {
  if (V.rows() == 0 || V.cols() != 3) return Status::error("Somigliana coordinates: no character vertices");
  if (cage.V.rows() == 0 || cage.V.cols() != 3 || cage.F.rows() == 0 || cage.F.cols() != 3)
    return Status::error("Somigliana coordinates: empty cage");
  const SomiglianaCage sc(cage.V, cage.F);
  const long nv = V.rows();
  Eigen::MatrixXd w_out, p_out;
  resize_uninitialized_huge(w_out, nv, somigliana_vertex_columns(cage));
  resize_uninitialized_huge(p_out, nv, somigliana_face_columns(cage));
  long outside = 0;
  const bool done = for_green_like_points(
      V, threads, progress, somigliana_points_scratch_size(sc.nc, sc.nf), outside,
      [&](const double* x, const double* y, const double* z, long m, long row, double* buf, long& out, long& bnd) {
        somigliana_points(sc, x, y, z, m, w_out.data() + row, p_out.data() + row, nv, buf, out, bnd);
      });
  if (!done) return Status::error("cancelled");
  W.swap(w_out);
  Psi.swap(p_out);
  Status s = Status::success();
  if (outside > 0)
    s.warnings.push_back(
        outside_warning(outside, nv, "Somigliana coordinates use the continuation through the face that sees them"));
  return s;
}

CAGELAB_INLINE std::vector<DeformationTerm> somigliana_deformation_terms(const Mesh& rest_cage,
                                                                         const Eigen::MatrixXd& C_posed,
                                                                         const SomiglianaParams& params) {
  using namespace somigliana_detail;
  const long nc = rest_cage.V.rows(), nf = rest_cage.F.rows();
  if (C_posed.rows() != nc || C_posed.cols() != 3 || nc == 0) return {};
  const double nu = std::isfinite(params.nu) ? std::clamp(params.nu, 0.0, 0.49) : 0.0;
  const double gamma2 = std::isfinite(params.gamma) ? params.gamma * params.gamma : 0.0;
  const Eigen::MatrixXd& C0 = rest_cage.V;
  const Eigen::MatrixXi& F = rest_cage.F;

  // Similarity fit posed ≈ s R rest + t (Umeyama 1991).
  const Eigen::RowVector3d mu0 = C0.colwise().mean(), mu1 = C_posed.colwise().mean();
  const Eigen::MatrixXd D0 = C0.rowwise() - mu0, D1 = C_posed.rowwise() - mu1;
  const Eigen::Matrix3d cov = D1.transpose() * D0 / static_cast<double>(nc);
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(cov, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Vector3d sgn(1, 1, 1);
  if (svd.matrixU().determinant() * svd.matrixV().determinant() < 0) sgn(2) = -1;
  const Eigen::Matrix3d R = svd.matrixU() * sgn.asDiagonal() * svd.matrixV().transpose();
  const double var0 = D0.rowwise().squaredNorm().sum() / static_cast<double>(nc);
  const double s = var0 > 0 ? svd.singularValues().dot(sgn) / var0 : 1.0;
  const Eigen::RowVector3d t = mu1 - s * mu0 * R.transpose();

  // Rest volume (for the bulging) and per-face normals and double areas.
  double vol0 = 0;
  std::vector<Eigen::Vector3d> n0(static_cast<size_t>(nf), Eigen::Vector3d::Zero());
  std::vector<double> a0(static_cast<size_t>(nf), 0.0);
  for (long f = 0; f < nf; ++f) {
    const Eigen::Vector3d a = C0.row(F(f, 0)), b = C0.row(F(f, 1)), c = C0.row(F(f, 2));
    vol0 += tet_volume(mu0.transpose(), a, b, c);
    const Eigen::Vector3d N = (b - a).cross(c - a);
    a0[static_cast<size_t>(f)] = N.norm();
    if (N.norm() > 0) n0[static_cast<size_t>(f)] = N / N.norm();
  }
  // Traction magnitude over the scale, σ_f / s = 2 (e_f + ν/(1 − 2ν) (2 + e_f)) with the normal stretch
  // h_f = s e_f (μ = 1); without bulging e_f = 1 for every pose.
  const double lam_ratio = nu / (1.0 - 2.0 * nu);
  Eigen::VectorXd sigma(nf);
  const double vol_reg = s * s * s * vol0;
  for (long f = 0; f < nf; ++f) {
    double ef = 1.0;
    if (gamma2 > 0 && vol_reg > 0) {
      Eigen::Vector3d r[3], p[3];
      for (int k = 0; k < 3; ++k) {
        r[k] = s * R * C0.row(F(f, k)).transpose() + t.transpose();
        p[k] = C_posed.row(F(f, k)).transpose();
      }
      ef = std::exp(std::clamp(gamma2 * swept_volume(r, p) / vol_reg, -40.0, 40.0));
    }
    sigma(f) = 2.0 * (ef + lam_ratio * (2.0 + ef));
  }
  // Least change of σ (area-weighted) that balances the net force Σ a_f σ_f n_f (rest frame).
  Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
  Eigen::Vector3d b = Eigen::Vector3d::Zero();
  for (long f = 0; f < nf; ++f) {
    const Eigen::Vector3d& n = n0[static_cast<size_t>(f)];
    A += a0[static_cast<size_t>(f)] * n * n.transpose();
    b += a0[static_cast<size_t>(f)] * sigma(f) * n;
  }
  const Eigen::LDLT<Eigen::Matrix3d> ldlt(A);
  if (ldlt.info() == Eigen::Success && A.trace() > 0 && ldlt.rcond() > 1e-12) {
    const Eigen::Vector3d z = ldlt.solve(b);
    for (long f = 0; f < nf; ++f) sigma(f) -= n0[static_cast<size_t>(f)].dot(z);
  }

  const double kappa = 1.0 / (2.0 * (1.0 - nu));
  const double face_k = 1.0 / (4.0 * (1.0 - nu));  // 4π / (16π(1 − ν)): Kelvin's U with ψ = S/(4π), τ = R n/(4π)
  std::vector<DeformationTerm> terms(kVertexSlots + 1);
  for (int slot = 0; slot < kVertexSlots; ++slot) terms[slot].begin = slot * nc, terms[slot].K = C_posed;
  for (int m = 0; m < 3; ++m) {  // (κ − 1) (R e_m) × c
    const Eigen::Vector3d r = R.col(m);
    terms[1 + m].M << 0, -r(2), r(1), r(2), 0, -r(0), -r(1), r(0), 0;
    terms[1 + m].M *= kappa - 1.0;
  }
  // P̂'s slots (xx, yy, xy, xz, yz; zz = −xx − yy) as symmetric traceless matrices E: κ R E Rᵀ c.
  const int ei[5] = {0, 1, 0, 0, 1}, ej[5] = {0, 1, 1, 2, 2};
  for (int p = 0; p < 5; ++p) {
    Eigen::Matrix3d E = Eigen::Matrix3d::Zero();
    E(ei[p], ej[p]) = E(ej[p], ei[p]) = 1.0;
    if (p < 2) E(2, 2) = -1.0;
    terms[4 + p].M = kappa * R * E * R.transpose();
  }
  DeformationTerm& face = terms[kVertexSlots];
  face.begin = somigliana_vertex_columns(rest_cage);
  face.K = Eigen::MatrixXd::Zero(somigliana_face_columns(rest_cage), 3);
  face.M = s * R;
  for (long f = 0; f < nf; ++f) {
    const double beta = face_k * sigma(f);
    face.K.row(f) = beta * (3.0 - 4.0 * nu) * n0[static_cast<size_t>(f)].transpose();
    for (int m = 0; m < 3; ++m) face.K((1 + m) * nf + f, m) = beta;
  }
  return terms;
}

#endif  // CAGELAB_COMPILE_SOMIGLIANA

}  // namespace cagelab
