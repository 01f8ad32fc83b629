#pragma once
/// Mean value coordinates for closed triangle cages (Ju, Schaefer, Warren: "Mean value coordinates for
/// closed triangular meshes", SIGGRAPH 2005).
///
///   Eigen::MatrixXd W;                                   // #V×#C, rows sum to 1
///   Status s = mean_value_coordinates(V, C, CF, W);     // then W * C == V at rest
///
/// Numerics. Ju's per-face formula is evaluated with half angles: for the unit vectors u_i from the
/// point to the triangle's corners, sin(θ_i/2) = |u_j − u_k|/2 and cos(θ_i/2) = |u_j + u_k|/2 are exact
/// to rounding at every angle and θ_i/2 = atan2 of the two (9 sqrt and 3 inlined atan2 per point and
/// face). The binding evaluates eight points at once, one per vector lane, face after face, adding each
/// face's weights straight into the cage vertices' columns (mean_value_points); mean_value_point is the
/// same formula for one point, vectorised over the faces, for the points that need a special case. The spherical
/// half-angle sums sin(s), sin(s − θ_i) follow from products of those sines and cosines, the smallest of the four is
/// recomputed from det[u1 u2 u3]² = 4 sin s Π sin(s − θ_i) (so faces seen almost edge-on, and points almost on a face,
/// keep full relative accuracy), and the numerators θ_i − c_{i+1}θ_{i−1} − c_{i−1}θ_{i+1} are assembled
/// from 1 ∓ c terms that never cancel. The rare faces whose edge line passes within 1e-4 (relative) of
/// the point are redone in long double. A point on a cage vertex gets that vertex's weight 1, a point
/// on a face or edge the barycentric coordinates of that triangle; a face whose plane holds the point
/// outside the triangle contributes 0, and faces seen from behind are never dropped (Ju's skip test
/// compares |s_i|, which the half-angle form does not even need). All tolerances are dimensionless or
/// relative to the cage's bounding-box diagonal; linear precision W·C = V holds to ~1e-15 of the
/// diagonal, ~1e-13 within 1e-9 of an edge.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "../precompiled.h"
#include "../aligned_storage.h"
#include "../mesh.h"
#include "../progress.h"
#include "../status.h"
#include "corner_gather.h"
#include "parallel_blocks.h"
#include "point_lanes.h"
#include "simd_math.h"

namespace cagelab {

/// Cage data laid out for the mean value kernel: one array per corner coordinate, indexed by face.
struct MeanValueCage {
  long nc = 0;                 ///< #C
  long nf = 0;                 ///< #CF
  double scale = 0;            ///< bounding-box diagonal of the cage
  std::vector<double> p[9];    ///< p[3k+d][f]: coordinate d of corner k of face f
  std::vector<double> n[3];    ///< (p2 − p1) × (p3 − p1), not normalised
  std::vector<int> corner[3];  ///< cage vertex of corner k of face f
  CornerGather corners;        ///< sums the per-corner weights into the cage vertices
  Eigen::MatrixXd C;           ///< #C×3
  Eigen::MatrixXi F;           ///< #CF×3

  MeanValueCage() = default;
  MeanValueCage(const Eigen::MatrixXd& C_, const Eigen::MatrixXi& F_) : nc(C_.rows()), nf(F_.rows()), C(C_), F(F_) {
    scale = bbox_diagonal(C);
    for (auto& a : p) a.resize(nf);
    for (auto& a : n) a.resize(nf);
    for (auto& a : corner) a.resize(nf);
    for (long f = 0; f < nf; ++f) {
      for (int k = 0; k < 3; ++k) {
        corner[k][f] = F(f, k);
        for (int d = 0; d < 3; ++d) p[3 * k + d][f] = C(F(f, k), d);
      }
      const Eigen::Vector3d a = C.row(F(f, 0)), b = C.row(F(f, 1)), c = C.row(F(f, 2));
      const Eigen::Vector3d N = (b - a).cross(c - a);
      for (int d = 0; d < 3; ++d) n[d][f] = N[d];
    }
    corners = CornerGather(F, nc);
  }
};

namespace mvc_detail {

/// asin(x) for 0 ≤ x ≤ 0.01 to full double precision (the first four terms of the series).
inline double asin_small(double x) {
  const double x2 = x * x;
  return x * (1.0 + x2 * (1.0 / 6.0 + x2 * (3.0 / 40.0 + x2 * (5.0 / 112.0))));
}

/// The smallest half-angle sine or cosine of face f seen from x (the kernel's closeness test).
inline double min_half_angle_trig(const MeanValueCage& cage, long f, const double x[3]) {
  Eigen::Vector3d u[3];
  for (int k = 0; k < 3; ++k) {
    for (int d = 0; d < 3; ++d) u[k][d] = cage.p[3 * k + d][static_cast<size_t>(f)] - x[d];
    u[k] /= u[k].norm();
  }
  double m = 1.0;
  for (int k = 0; k < 3; ++k) {
    const Eigen::Vector3d& a = u[(k + 1) % 3];
    const Eigen::Vector3d& b = u[(k + 2) % 3];
    m = std::min(m, 0.5 * std::min((a - b).norm(), (a + b).norm()));
  }
  return m;
}

/// Half the sum of the angles (at the point) of the three corners of face f: π exactly on the face.
inline double half_angle_sum(const MeanValueCage& cage, long f, const double x[3]) {
  Eigen::Vector3d u[3];
  for (int k = 0; k < 3; ++k) {
    for (int d = 0; d < 3; ++d) u[k][d] = cage.p[3 * k + d][f] - x[d];
    const double len = u[k].norm();
    if (len == 0) return M_PI;
    u[k] /= len;
  }
  double s = 0;
  for (int k = 0; k < 3; ++k) {
    const Eigen::Vector3d& a = u[(k + 1) % 3];
    const Eigen::Vector3d& b = u[(k + 2) % 3];
    s += std::atan2((a - b).norm(), (a + b).norm());
  }
  return s;
}

/// Ju's weights of face f (same scaling as the vector kernel, same formulas) evaluated in long
/// double, face normal included. Used for the rare faces whose edge line passes within 1e-4 (relative)
/// of the point, where the double kernel's rounding of |u_i ± u_j| and of the face normal would show.
inline void face_weights_long_double(const MeanValueCage& cage, long f, const double* x, double* w) {
  using R = long double;
  const size_t ff = static_cast<size_t>(f);
  R P[3][3], a[3][3], d[3], u[3][3];
  for (int k = 0; k < 3; ++k) {
    for (int c = 0; c < 3; ++c) P[k][c] = cage.p[3 * k + c][ff], a[k][c] = P[k][c] - R(x[c]);
    d[k] = std::sqrt(a[k][0] * a[k][0] + a[k][1] * a[k][1] + a[k][2] * a[k][2]);
    for (int c = 0; c < 3; ++c) u[k][c] = a[k][c] / d[k];
  }
  R sa[3], ca[3], al[3], st[3], th[3];
  for (int k = 0; k < 3; ++k) {
    const int i = (k + 1) % 3, j = (k + 2) % 3;
    R m2 = 0, p2 = 0;
    for (int c = 0; c < 3; ++c)
      m2 += (u[i][c] - u[j][c]) * (u[i][c] - u[j][c]), p2 += (u[i][c] + u[j][c]) * (u[i][c] + u[j][c]);
    sa[k] = std::sqrt(m2) / 2, ca[k] = std::sqrt(p2) / 2;
    al[k] = std::atan2(sa[k], ca[k]);
    st[k] = 2 * sa[k] * ca[k], th[k] = 2 * al[k];
  }
  R e1[3], e2[3];
  for (int c = 0; c < 3; ++c) e1[c] = P[1][c] - P[0][c], e2[c] = P[2][c] - P[0][c];
  const R N[3] = {e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2], e1[0] * e2[1] - e1[1] * e2[0]};
  const int near = (d[0] <= d[1] && d[0] <= d[2]) ? 0 : (d[1] <= d[2] ? 1 : 2);
  const R detr = N[0] * a[near][0] + N[1] * a[near][1] + N[2] * a[near][2];
  const R det = detr / (d[0] * d[1] * d[2]);
  const R q1 = sa[0] * ca[1] * ca[2], q2 = ca[0] * sa[1] * ca[2], q3 = ca[0] * ca[1] * sa[2],
          q0 = sa[0] * sa[1] * sa[2];
  R S[4] = {q1 + q2 + q3 - q0, -q1 + q2 + q3 + q0, q1 - q2 + q3 + q0, q1 + q2 - q3 + q0};
  int m = 0;
  for (int k = 1; k < 4; ++k)
    if (S[k] < S[m]) m = k;
  R others = 1;
  for (int k = 0; k < 4; ++k)
    if (k != m) others *= S[k];
  S[m] = det * det / (4 * others);
  const R s = al[0] + al[1] + al[2];
  R D[3];
  for (int k = 0; k < 3; ++k) {
    D[k] = s - 2 * al[k];
    if (m == k + 1 && D[k] < R(0.5)) D[k] = std::asin(S[k + 1]);
  }
  bool pos[3];
  R se[3];
  for (int k = 0; k < 3; ++k) {
    const int i = (k + 1) % 3, j = (k + 2) % 3;
    const R mk = S[i + 1] * S[j + 1], pk = S[0] * S[k + 1];  // ∝ 1 − c_k, 1 + c_k
    pos[k] = mk <= pk;
    const R e = 2 * (pos[k] ? mk : pk) / (st[i] * st[j]);
    se[k] = pos[k] ? e : -e;
  }
  const bool ok = detr != 0 && st[0] * st[1] * st[2] > 0 && others > 0;
  for (int k = 0; k < 3; ++k) {
    const int i = (k + 1) % 3, j = (k + 2) % 3;  // k+1 and k−1
    const R b = pos[i] ? (pos[j] ? -2 * D[k] : 2 * D[j]) : (pos[j] ? 2 * D[i] : 2 * s);
    const R num = b + se[i] * th[j] + se[j] * th[i];
    w[k] = ok ? 0.25 * static_cast<double>(st[k] * num * d[i] * d[j] / detr) : 0.0;
  }
}

/// Ju's weights of one face seen from one point, in the kernels' scaling (a positive factor common to
/// all faces of a point, which the normalisation cancels): (ax, ay, az), (bx, by, bz), (cx, cy, cz) are
/// the face's corners relative to the point and (nx, ny, nz) its unnormalised normal. Also gives what
/// the special cases test: the smallest corner distance `dmin`, the smallest half-angle sine or cosine
/// `amin`, and `splane`, the half-angle sum when the point is in the face's plane to rounding (else 0).
/// Inlined into the vectorised loops over faces (one point) and over points (one face).
__attribute__((always_inline)) inline void face_weights(double ax, double ay, double az, double bx, double by,
                                                        double bz, double cx, double cy, double cz, double nx,
                                                        double ny, double nz, double& w1, double& w2, double& w3,
                                                        double& dmin, double& amin, double& splane) {
  const double d1 = std::sqrt(ax * ax + ay * ay + az * az);
  const double d2 = std::sqrt(bx * bx + by * by + bz * bz);
  const double d3 = std::sqrt(cx * cx + cy * cy + cz * cz);
  const double d12 = d1 * d2;
  // Half the unit vectors u_k to the corners, so that |u_j ∓ u_k| / 2 needs no halving.
  const double hinv = 0.5 / (d12 * d3);
  const double i1 = d2 * d3 * hinv, i2 = d1 * d3 * hinv, i3 = d12 * hinv;
  const double u1x = ax * i1, u1y = ay * i1, u1z = az * i1;
  const double u2x = bx * i2, u2y = by * i2, u2z = bz * i2;
  const double u3x = cx * i3, u3y = cy * i3, u3z = cz * i3;
  // Side k is the arc opposite corner k: sin and cos of its half angle.
  const double sa1 = std::sqrt((u2x - u3x) * (u2x - u3x) + (u2y - u3y) * (u2y - u3y) + (u2z - u3z) * (u2z - u3z));
  const double ca1 = std::sqrt((u2x + u3x) * (u2x + u3x) + (u2y + u3y) * (u2y + u3y) + (u2z + u3z) * (u2z + u3z));
  const double sa2 = std::sqrt((u3x - u1x) * (u3x - u1x) + (u3y - u1y) * (u3y - u1y) + (u3z - u1z) * (u3z - u1z));
  const double ca2 = std::sqrt((u3x + u1x) * (u3x + u1x) + (u3y + u1y) * (u3y + u1y) + (u3z + u1z) * (u3z + u1z));
  const double sa3 = std::sqrt((u1x - u2x) * (u1x - u2x) + (u1y - u2y) * (u1y - u2y) + (u1z - u2z) * (u1z - u2z));
  const double ca3 = std::sqrt((u1x + u2x) * (u1x + u2x) + (u1y + u2y) * (u1y + u2y) + (u1z + u2z) * (u1z + u2z));
  amin = std::min(std::min(std::min(sa1, ca1), std::min(sa2, ca2)), std::min(sa3, ca3));
  // det[u1 u2 u3] from the unnormalised face normal and the nearest corner: accurate even for faces
  // seen edge-on and for points close to a corner (the three corners give the same value exactly).
  const double ea = nx * ax + ny * ay + nz * az, eb = nx * bx + ny * by + nz * bz;
  const double ec = nx * cx + ny * cy + nz * cz;
  const double detr = ((d1 <= d2) & (d1 <= d3)) ? ea : (d2 <= d3 ? eb : ec);
  const double hdet = detr * hinv;  // det[u1 u2 u3] / 2
  const double al1 = simd::atan2_first_quadrant(sa1, ca1), al2 = simd::atan2_first_quadrant(sa2, ca2);
  const double al3 = simd::atan2_first_quadrant(sa3, ca3);
  // Factors of two are folded away below (exact: the weights are normalised at the end).
  const double st1 = sa1 * ca1, st2 = sa2 * ca2, st3 = sa3 * ca3;  // sin θ_k / 2
  // sin(s), sin(s − θ_k) with s = al1 + al2 + al3, by the angle-sum formulas.
  const double q1 = sa1 * ca2 * ca3, q2 = ca1 * sa2 * ca3, q3 = ca1 * ca2 * sa3, q0 = sa1 * sa2 * sa3;
  double S0 = q1 + q2 + q3 - q0;
  double S1 = -q1 + q2 + q3 + q0;
  double S2 = q1 - q2 + q3 + q0;
  double S3 = q1 + q2 - q3 + q0;
  // The smallest of the four sines carries the cancellation: recompute it from det² = 4 S0 S1 S2 S3.
  const bool m01 = S0 <= S1, m23 = S2 <= S3;
  const double lo01 = m01 ? S0 : S1, hi01 = m01 ? S1 : S0;
  const double lo23 = m23 ? S2 : S3, hi23 = m23 ? S3 : S2;
  const bool mA = lo01 <= lo23;
  const double others = mA ? hi01 * S2 * S3 : hi23 * S0 * S1;
  // One division for the three reciprocals this face needs.
  const double st123 = st1 * st2 * st3;
  const double r = 1.0 / (others * st123 * detr);
  const double fixed = hdet * hdet * (st123 * detr) * r;  // det² / (4 others)
  const double T = 0.5 * others * detr * r;               // 4 / (sin θ1 sin θ2 sin θ3)
  const double id = others * st123 * r;                   // 1 / detr
  const bool f0 = mA & m01, f1 = mA & !m01, f2 = (!mA) & m23, f3 = (!mA) & (!m23);
  S0 = f0 ? fixed : S0;
  S1 = f1 ? fixed : S1;
  S2 = f2 ? fixed : S2;
  S3 = f3 ? fixed : S3;
  const double s = al1 + al2 + al3;
  double D1 = al2 + al3 - al1, D2 = al3 + al1 - al2, D3 = al1 + al2 - al3;  // s − θ_k
  const double dser = mvc_detail::asin_small(std::min(std::max(fixed, 0.0), 0.01));
  D1 = (f1 & (D1 < 0.01)) ? dser : D1;
  D2 = (f2 & (D2 < 0.01)) ? dser : D2;
  D3 = (f3 & (D3 < 0.01)) ? dser : D3;
  // 1 − |c_k| with c_k the cosine of the spherical angle at corner k, and the sign of c_k.
  const double mk1 = S2 * S3, pk1 = S0 * S1;  // ∝ 1 − c1, 1 + c1
  const double mk2 = S3 * S1, pk2 = S0 * S2;
  const double mk3 = S1 * S2, pk3 = S0 * S3;
  const bool pos1 = mk1 <= pk1, pos2 = mk2 <= pk2, pos3 = mk3 <= pk3;
  const double e1 = st1 * T * (pos1 ? mk1 : pk1);
  const double e2 = st2 * T * (pos2 ? mk2 : pk2);
  const double e3 = st3 * T * (pos3 ? mk3 : pk3);
  const double se1 = pos1 ? e1 : -e1, se2 = pos2 ? e2 : -e2, se3 = pos3 ? e3 : -e3;
  // Half of θ_i − σ_{i+1}θ_{i−1} − σ_{i−1}θ_{i+1} in its cancellation-free form (θ_k = 2 al_k).
  const double b1 = pos2 ? (pos3 ? -D1 : D3) : (pos3 ? D2 : s);
  const double b2 = pos3 ? (pos1 ? -D2 : D1) : (pos1 ? D3 : s);
  const double b3 = pos1 ? (pos2 ? -D3 : D2) : (pos2 ? D1 : s);
  const double n1 = b1 + se2 * al3 + se3 * al2;
  const double n2 = b2 + se3 * al1 + se1 * al3;
  const double n3 = b3 + se1 * al2 + se2 * al1;
  const bool ok = (detr != 0.0) & (st123 > 0.0) & (others > 0.0);
  w1 = ok ? st1 * n1 * d2 * d3 * id : 0.0;
  w2 = ok ? st2 * n2 * d3 * d1 * id : 0.0;
  w3 = ok ? st3 * n3 * d1 * d2 * id : 0.0;
  splane = std::abs(hdet) <= 0.5e-12 ? s : 0.0;
  dmin = std::min(d1, std::min(d2, d3));
}

/// mean_value_point's special cases, from its reductions over the faces: on a cage vertex (a corner
/// within 1e-12 of the cage's diagonal), in a face's plane on or inside the face (half-angle sum
/// within 1e-12 of π), near an edge's line (a half-angle sine or cosine below 1e-4).
inline bool on_cage_vertex(const MeanValueCage& cage, double dmin) { return dmin <= 1e-12 * cage.scale; }
inline bool on_cage_face(double smax) { return M_PI - smax <= 1e-12; }
inline bool near_edge_line(double amin) { return amin < 1e-4; }

}  // namespace mvc_detail

/// Doubles of scratch space mean_value_point needs for a cage of `nf` faces.
inline long mean_value_scratch_size(long nf) { return 3 * nf + 1; }

namespace mvc_detail {

/// mean_value_point's loop over the faces, vectorised over them: the weights of face f go to scratch[f],
/// scratch[nf + f] and scratch[2nf + f] (nf = #CF); dmin, amin and smax are the reductions that the
/// special cases test (see face_weights).
inline void point_face_weights(const MeanValueCage& cage, const double* x, double* scratch, double& dmin_out,
                               double& amin_out, double& smax_out) {
  const long nf = cage.nf;
  const double x0 = x[0], x1 = x[1], x2 = x[2];
  const double* __restrict P1x = cage.p[0].data();
  const double* __restrict P1y = cage.p[1].data();
  const double* __restrict P1z = cage.p[2].data();
  const double* __restrict P2x = cage.p[3].data();
  const double* __restrict P2y = cage.p[4].data();
  const double* __restrict P2z = cage.p[5].data();
  const double* __restrict P3x = cage.p[6].data();
  const double* __restrict P3y = cage.p[7].data();
  const double* __restrict P3z = cage.p[8].data();
  const double* __restrict Nx = cage.n[0].data();
  const double* __restrict Ny = cage.n[1].data();
  const double* __restrict Nz = cage.n[2].data();
  double* __restrict w1 = scratch;
  double* __restrict w2 = scratch + nf;
  double* __restrict w3 = scratch + 2 * nf;
  double dmin = std::numeric_limits<double>::infinity();
  double amin = 1.0;
  double smax = 0.0;

#pragma omp simd reduction(min : dmin, amin) reduction(max : smax)
  for (long f = 0; f < nf; ++f) {
    double dm, am, sp;
    mvc_detail::face_weights(P1x[f] - x0, P1y[f] - x1, P1z[f] - x2, P2x[f] - x0, P2y[f] - x1, P2z[f] - x2, P3x[f] - x0,
                             P3y[f] - x1, P3z[f] - x2, Nx[f], Ny[f], Nz[f], w1[f], w2[f], w3[f], dm, am, sp);
    dmin = std::min(dmin, dm);
    amin = std::min(amin, am);
    smax = std::max(smax, sp);
  }
  dmin_out = dmin, amin_out = amin, smax_out = smax;
}

/// The cage vertex nearest to x (the one x is on when on_cage_vertex holds).
inline long nearest_cage_vertex(const MeanValueCage& cage, const double* x) {
  long best = 0;
  double bd = std::numeric_limits<double>::infinity();
  for (long j = 0; j < cage.nc; ++j) {
    const double d = (cage.C.row(j) - Eigen::RowVector3d(x[0], x[1], x[2])).norm();
    if (d < bd) bd = d, best = j;
  }
  return best;
}

/// For x on a face (on_cage_face holds): adds to w (#C) the barycentric coordinates of x in the face whose
/// half-angle sum is largest, which are then correct to ~1e-12 of its size.
inline void add_on_face_barycentric(const MeanValueCage& cage, const double* x, double* w) {
  long best = 0;
  double bs = -1;
  for (long f = 0; f < cage.nf; ++f) {
    const double s = mvc_detail::half_angle_sum(cage, f, x);
    if (s > bs) bs = s, best = f;
  }
  const Eigen::Vector3d X(x[0], x[1], x[2]);
  const Eigen::Vector3d N(cage.n[0][best], cage.n[1][best], cage.n[2][best]);
  Eigen::Vector3d q[3];
  for (int k = 0; k < 3; ++k) q[k] = cage.C.row(cage.corner[k][best]).transpose() - X;
  double lam[3], sum = 0;
  for (int k = 0; k < 3; ++k) {
    lam[k] = std::max(0.0, N.dot(q[(k + 1) % 3].cross(q[(k + 2) % 3])));
    sum += lam[k];
  }
  for (int k = 0; k < 3; ++k) w[cage.corner[k][best]] += sum > 0 ? lam[k] / sum : 1.0 / 3.0;
}

/// Redoes in long double the faces whose edge line passes within 1e-4 (relative) of x, in the layout
/// of point_face_weights.
inline void redo_near_edge_faces(const MeanValueCage& cage, const double* x, double* scratch) {
  const long nf = cage.nf;
  for (long f = 0; f < nf; ++f) {
    if (mvc_detail::min_half_angle_trig(cage, f, x) >= 1e-4) continue;
    double wf[3];
    mvc_detail::face_weights_long_double(cage, f, x, wf);
    scratch[f] = wf[0], scratch[nf + f] = wf[1], scratch[2 * nf + f] = wf[2];
  }
}

}  // namespace mvc_detail

/// Mean value coordinates of one point x (3 doubles) with respect to the cage: writes #C weights
/// summing to 1 into `w`. `scratch` holds at least mean_value_scratch_size(#CF) doubles.
inline void mean_value_point(const MeanValueCage& cage, const double* x, double* w, double* scratch) {
  const long nc = cage.nc;
  double dmin, amin, smax;
  mvc_detail::point_face_weights(cage, x, scratch, dmin, amin, smax);

  std::fill(w, w + nc, 0.0);
  // On (or within rounding of) a cage vertex: that vertex's weight is 1.
  if (mvc_detail::on_cage_vertex(cage, dmin)) {
    w[mvc_detail::nearest_cage_vertex(cage, x)] = 1.0;
    return;
  }
  // In the plane of a face to rounding (det[u1 u2 u3] ≤ 1e-12) and inside it or on its edge (half-angle
  // sum within 1e-12 of π): that triangle's barycentric coordinates. Farther off the plane the face's
  // weights grow like 1/distance and dominate by themselves.
  if (mvc_detail::on_cage_face(smax)) {
    mvc_detail::add_on_face_barycentric(cage, x, w);
    return;
  }
  // Within 1e-4 (relative) of an edge's line, redo those few faces in long double.
  if (mvc_detail::near_edge_line(amin)) mvc_detail::redo_near_edge_faces(cage, x, scratch);
  const double is = 1.0 / cage.corners.gather(scratch, w);  // w1, w2, w3 are consecutive in scratch
  for (long j = 0; j < nc; ++j) w[j] *= is;
}

/// Doubles of scratch space mean_value_points needs for a cage of `nc` vertices and `nf` faces.
inline long mean_value_points_scratch_size(long nc, long nf) {
  return kPointLanes * nc + nc + mean_value_scratch_size(nf);
}

namespace mvc_detail {

/// mean_value_points' loop over the faces for the kPointLanes points (xs[l], ys[l], zs[l]): adds each
/// face's three weights into acc[kPointLanes·j + l] (cage vertex j, point l) and sets, per point, the
/// reductions dmin, amin and smax that the special cases test (see face_weights).
inline void lane_face_weights(const MeanValueCage& cage, const double* xs, const double* ys, const double* zs,
                              double* acc, double* dmin_out, double* amin_out, double* smax_out) {
  constexpr int L = kPointLanes;
  const long nf = cage.nf;
  // Local arrays, so that the compiler knows the lanes' min and max updates cannot alias acc.
  alignas(64) double dmin[L], amin[L], smax[L];
  std::fill(dmin, dmin + L, std::numeric_limits<double>::infinity());
  std::fill(amin, amin + L, 1.0);
  std::fill(smax, smax + L, 0.0);
  const int* c1 = cage.corner[0].data();
  const int* c2 = cage.corner[1].data();
  const int* c3 = cage.corner[2].data();
  for (long f = 0; f < nf; ++f) {
    const double p1x = cage.p[0][f], p1y = cage.p[1][f], p1z = cage.p[2][f];
    const double p2x = cage.p[3][f], p2y = cage.p[4][f], p2z = cage.p[5][f];
    const double p3x = cage.p[6][f], p3y = cage.p[7][f], p3z = cage.p[8][f];
    const double nx = cage.n[0][f], ny = cage.n[1][f], nz = cage.n[2][f];
    double* a1 = acc + L * c1[f];  // not restrict: a degenerate face may repeat a vertex
    double* a2 = acc + L * c2[f];
    double* a3 = acc + L * c3[f];
#pragma omp simd
    for (int l = 0; l < L; ++l) {
      double w1, w2, w3, dm, am, sp;
      mvc_detail::face_weights(p1x - xs[l], p1y - ys[l], p1z - zs[l], p2x - xs[l], p2y - ys[l], p2z - zs[l],
                               p3x - xs[l], p3y - ys[l], p3z - zs[l], nx, ny, nz, w1, w2, w3, dm, am, sp);
      a1[l] += w1;
      a2[l] += w2;
      a3[l] += w3;
      dmin[l] = std::min(dmin[l], dm);
      amin[l] = std::min(amin[l], am);
      smax[l] = std::max(smax[l], sp);
    }
  }
  std::copy(dmin, dmin + L, dmin_out);
  std::copy(amin, amin + L, amin_out);
  std::copy(smax, smax + L, smax_out);
}

}  // namespace mvc_detail

/// Mean value coordinates of m ≤ kPointLanes points at once, point i at (px[i], py[i], pz[i]):
/// writes the weight of cage vertex j for point i to out[j·ld + i], i.e. rows [0, m) of a column-major
/// matrix with leading dimension ld. The faces are the outer loop and the points the vector lanes, so
/// each face's three weights are added straight into per-vertex accumulators of kPointLanes lanes
/// and every column's rows are written together: no per-point corner sums, no transposition. Points
/// that need a special case (on a cage vertex, in a face's plane, near an edge's line) are redone by
/// mean_value_point. `scratch` holds mean_value_points_scratch_size(#C, #CF) doubles.
inline void mean_value_points(const MeanValueCage& cage, const double* px, const double* py, const double* pz, long m,
                              double* out, long ld, double* scratch) {
  constexpr int L = kPointLanes;
  const long nc = cage.nc;
  const PointLanes pts(px, py, pz, m);
  const double *xs = pts.x, *ys = pts.y, *zs = pts.z;
  double* __restrict acc = scratch;  // acc[L·j + l]: weight of cage vertex j for point l
  std::fill(acc, acc + L * nc, 0.0);
  alignas(64) double dmin[L], amin[L], smax[L];
  mvc_detail::lane_face_weights(cage, xs, ys, zs, acc, dmin, amin, smax);
  pts.store_normalised(acc, nc, out, ld);
  double* row = scratch + L * nc;
  for (long l = 0; l < m; ++l) {
    if (!mvc_detail::on_cage_vertex(cage, dmin[l]) && !mvc_detail::on_cage_face(smax[l]) &&
        !mvc_detail::near_edge_line(amin[l]))
      continue;
    const double x[3] = {xs[l], ys[l], zs[l]};
    mean_value_point(cage, x, row, row + nc);
    for (long j = 0; j < nc; ++j) out[j * ld + l] = row[j];
  }
}

/// Mean value coordinates W (#V×#C, column-major, rows sum to 1) of the points V (#V×3) with respect
/// to the closed, outward-oriented triangle cage C (#C×3), CF (#CF×3), on `threads` threads (0 = all).
/// Fails on empty input or when `progress` cancels; W is then left untouched.
CAGELAB_INLINE Status mean_value_coordinates(const Eigen::MatrixXd& V, const Eigen::MatrixXd& C,
                                             const Eigen::MatrixXi& CF, Eigen::MatrixXd& W,
                                             const Progress& progress = {}, int threads = 0);

// Definitions: here in the header-only core, compiled once by core/precompiled/ when
// CAGELAB_PRECOMPILED (precompiled.h).
#if !defined(CAGELAB_PRECOMPILED) || defined(CAGELAB_COMPILE_MEAN_VALUE)

CAGELAB_INLINE Status mean_value_coordinates(const Eigen::MatrixXd& V, const Eigen::MatrixXd& C,
                                             const Eigen::MatrixXi& CF, Eigen::MatrixXd& W, const Progress& progress,
                                             int threads) {
  if (V.rows() == 0 || V.cols() != 3) return Status::error("mean value coordinates: no character vertices");
  if (C.rows() == 0 || C.cols() != 3 || CF.rows() == 0 || CF.cols() != 3)
    return Status::error("mean value coordinates: empty cage");
  const MeanValueCage cage(C, CF);
  const long nv = V.rows(), nc = cage.nc;
  Eigen::MatrixXd out;
  resize_uninitialized_huge(out, nv, nc);
  constexpr long block = 32;
  const int nthreads = resolve_thread_count(threads);
  std::vector<std::vector<double>> scratch(static_cast<size_t>(nthreads));
  const double* X = V.data();  // column-major: x, y and z of consecutive points are consecutive
  const bool done = parallel_blocks(
      nv, block, nthreads, progress,
      [&](long b, long e, int t) {
        auto& buf = scratch[static_cast<size_t>(t)];
        buf.resize(static_cast<size_t>(mean_value_points_scratch_size(nc, cage.nf)));
        for (long v = b; v < e; v += kPointLanes)
          mean_value_points(cage, X + v, X + nv + v, X + 2 * nv + v, std::min<long>(kPointLanes, e - v), out.data() + v,
                            nv, buf.data());
      },
      kBlocksPerClaim);
  if (!done) return Status::error("cancelled");
  W.swap(out);
  return Status::success();
}

#endif  // CAGELAB_COMPILE_MEAN_VALUE

}  // namespace cagelab
