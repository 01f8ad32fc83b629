#pragma once
/// Green coordinates for cages of triangles and bilinear quads (Thiery, Boubekeur: "Green Coordinates for
/// Triquad Cages in 3D", SIGGRAPH Asia 2022).
///
///   Eigen::MatrixXd Phi, Psi;                                         // #V×#C and #V×K
///   Status s = triquad_green_coordinates(V, cage, Phi, Psi);          // K = triquad_green_face_columns(cage)
///   V_posed = Phi * C_posed + Psi * triquad_green_face_coefficients(cage, C_posed);
///
/// A quad (a, b, c, d) stands for the patch q(u, v) = (1−u)(1−v)a + u(1−v)b + uv c + (1−u)v d. Its area
/// normal N(u, v) = q_u × q_v is affine in (u, v), so it is the bilinear blend Σ_k B_k(u, v) N_k of the
/// corners' normals N_k = q_u × q_v at corner k. Green's third identity then reads
///   x = Σ_i φ_i v_i + Σ_triangles ψ_t n_t + Σ_quads Σ_k ψ_qk N_qk,
///   φ_i = Σ_faces ∫∫ B_i (q − x)·N / (4π|q − x|³) du dv,   ψ_qk = ∫∫ B_k / (4π|q − x|) du dv,
/// so a quad has four face columns, one per corner, in the order of Mesh::Q, as in the paper (a triangle
/// has one, with green.h's closed form; a cage of triangles only gets exactly green_coordinates). Posed,
/// column qk is multiplied by τ_qk N'_qk: the posed corner normal times the stretch over the area
/// change, τ_qk = ∫∫ B_k σ |N| / ∫∫ B_k |N'| (4² Gauss points) with σ the stretch of Lipman et al. (2008)
/// eq. (4) at (u, v), so the Neumann condition follows the posed patch's bilinear normal field; τ = 1 at
/// rest and 1/s under a similarity of scale s, which the deformation then follows exactly.
///
/// The quad integrals have no closed form (the patch is not planar); they are integrated adaptively in
/// (u, v): a cell is accepted when the point is far enough from it (distance to its centre over its
/// radius) for a tensor Gauss–Legendre rule of 4² to 12² points to be accurate to ~1e-10 of the cell's
/// solid angle, and split in four otherwise, so the work grows with the log of the distance near the
/// patch. The points are eight vector lanes for the faces that see them all from afar (as in green.h),
/// and the Gauss points are the lanes of the refined cells. Triangles of a mixed cage use green.h's
/// per-face closed form (without its long-double redo near edge lines, which the step below covers).
/// A last step makes the identity exact whatever the quadrature's residual: with k = 1 − Σφ and
/// e = x − (Σφ v + Σψ N), k × (x in the affine frame of one face) plus the residual in that frame's
/// directions is added to that face's coordinates. Inside the cage k and e are quadrature noise (the
/// nearest face by bounding sphere takes it); outside or on the cage k is 1 − (winding number), and the
/// face is the one whose outward prism holds x, else the nearest: green.h's exterior extension and
/// interior limit, through the bilinear patch's point and normal for a quad.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <Eigen/LU>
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
#include "green.h"
#include "green_like.h"
#include "parallel_blocks.h"
#include "point_lanes.h"

namespace cagelab {

/// Number of face columns of `cage`'s triquad Green coordinates: 1 per triangle, 4 per quad.
inline long triquad_green_face_columns(const Mesh& cage) {
  return static_cast<long>(cage.F.rows() + 2 * cage.Q.rows());
}

namespace triquad_detail {

/// A tensor Gauss–Legendre rule of n² points on [0, 1]², with each point's weight times the four
/// bilinear basis functions B_k there (corner order a, b, c, d).
struct TensorRule {
  int n = 0;
  std::vector<double> u, v, w, wb[4];
};

inline TensorRule tensor_rule(int n) {
  std::vector<double> x(static_cast<size_t>(n)), w(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) {  // Newton on the Legendre polynomial from Tricomi's guess
    double z = std::cos(M_PI * (i + 0.75) / (n + 0.5)), dp = 1;
    for (int it = 0; it < 100; ++it) {
      double p1 = 1, p2 = 0;
      for (int j = 0; j < n; ++j) {
        const double p3 = p2;
        p2 = p1;
        p1 = ((2 * j + 1) * z * p2 - j * p3) / (j + 1);
      }
      dp = n * (z * p1 - p2) / (z * z - 1);
      const double dz = p1 / dp;
      z -= dz;
      if (std::abs(dz) < 1e-16) break;
    }
    x[static_cast<size_t>(i)] = 0.5 * (1 - z);
    w[static_cast<size_t>(i)] = 1.0 / ((1 - z * z) * dp * dp);  // (2 / ((1 − z²) p'²)) / 2
  }
  TensorRule r;
  r.n = n;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const double u = x[static_cast<size_t>(i)], v = x[static_cast<size_t>(j)];
      const double wq = w[static_cast<size_t>(i)] * w[static_cast<size_t>(j)];
      r.u.push_back(u), r.v.push_back(v), r.w.push_back(wq);
      r.wb[0].push_back(wq * (1 - u) * (1 - v)), r.wb[1].push_back(wq * u * (1 - v));
      r.wb[2].push_back(wq * u * v), r.wb[3].push_back(wq * (1 - u) * v);
    }
  return r;
}

/// The rules and, for each, the smallest distance ratio (distance from the cell's centre over the
/// cell's radius) at which it integrates the kernels to ~1e-10 of the cell's solid angle (measured on
/// twisted and elongated patches in long double; typically far better). Below the last one a cell is
/// split.
inline constexpr int kRules = 7;
inline constexpr int kRuleOrder[kRules] = {4, 5, 6, 7, 8, 10, 12};
inline constexpr double kRuleMinRatio[kRules] = {16.0, 7.0, 4.0, 3.0, 2.3, 1.75, 1.5};
/// Cells are split at most this many times (2^-40 of the quad): below, a cell counts as flat.
inline constexpr int kMaxDepth = 40;

/// Index of the cheapest rule that is accurate at `ratio`, or -1 when the cell must be split.
inline int rule_for_ratio(double ratio) {
  for (int i = 0; i < kRules; ++i)
    if (ratio >= kRuleMinRatio[i]) return i;
  return -1;
}

/// The quads of a cage laid out for the kernels: q(u, v) = a + u e1 + v e2 + uv e3 and
/// N(u, v) = nA + u nB + v nC, per quad.
struct QuadPatches {
  long nq = 0;
  std::vector<double> a[3], e1[3], e2[3], e3[3], nA[3], nB[3], nC[3], c[3], R;
  std::vector<int> corner[4];
  std::vector<long> column;  ///< first of the quad's four face columns
};

/// One quad's geometry as plain vectors.
struct Patch {
  Eigen::Vector3d a, e1, e2, e3, nA, nB, nC;
  Patch(const QuadPatches& Q, long q) {
    for (int d = 0; d < 3; ++d) {
      const size_t s = static_cast<size_t>(q);
      a[d] = Q.a[d][s], e1[d] = Q.e1[d][s], e2[d] = Q.e2[d][s], e3[d] = Q.e3[d][s];
      nA[d] = Q.nA[d][s], nB[d] = Q.nB[d][s], nC[d] = Q.nC[d][s];
    }
  }
  Eigen::Vector3d at(double u, double v) const { return a + u * e1 + v * e2 + (u * v) * e3; }
  Eigen::Vector3d du(double v) const { return e1 + v * e3; }
  Eigen::Vector3d dv(double u) const { return e2 + u * e3; }
  Eigen::Vector3d normal(double u, double v) const { return nA + u * nB + v * nC; }
};

/// Adds to out[0..3] (φ of corners a, b, c, d) and out[4..7] (ψ of their columns) the cell
/// [u0, u0 + h] × [v0, v0 + h] of the patch integrated with `rule`, for the point at offset
/// (ax, ay, az) = a − x. Vectorised over the rule's points.
inline void cell_terms(const Patch& P, double ax, double ay, double az, double u0, double v0, double h,
                       const TensorRule& rule, double* out) {
  const long np = static_cast<long>(rule.u.size());
  const double* ru = rule.u.data();
  const double* rv = rule.v.data();
  const double* rw = rule.w.data();
  double f0 = 0, f1 = 0, f2 = 0, f3 = 0, s0 = 0, s1 = 0, s2 = 0, s3 = 0;
  const double e1x = P.e1[0], e1y = P.e1[1], e1z = P.e1[2], e2x = P.e2[0], e2y = P.e2[1], e2z = P.e2[2];
  const double e3x = P.e3[0], e3y = P.e3[1], e3z = P.e3[2];
  const double Ax = P.nA[0], Ay = P.nA[1], Az = P.nA[2], Bx = P.nB[0], By = P.nB[1], Bz = P.nB[2];
  const double Cx = P.nC[0], Cy = P.nC[1], Cz = P.nC[2];
#pragma omp simd reduction(+ : f0, f1, f2, f3, s0, s1, s2, s3)
  for (long g = 0; g < np; ++g) {
    const double u = u0 + h * ru[g], v = v0 + h * rv[g], uv = u * v;
    const double rx = ax + u * e1x + v * e2x + uv * e3x;
    const double ry = ay + u * e1y + v * e2y + uv * e3y;
    const double rz = az + u * e1z + v * e2z + uv * e3z;
    const double nx = Ax + u * Bx + v * Cx, ny = Ay + u * By + v * Cy, nz = Az + u * Bz + v * Cz;
    const double r2 = rx * rx + ry * ry + rz * rz;
    const double ir = 1.0 / std::sqrt(r2);
    const double wq = rw[g];
    const double fs = wq * ir, fp = fs * ir * ir * (rx * nx + ry * ny + rz * nz);
    const double b0 = (1 - u) * (1 - v), b1 = u * (1 - v), b3 = (1 - u) * v;
    f0 += b0 * fp, f1 += b1 * fp, f2 += uv * fp, f3 += b3 * fp;
    s0 += b0 * fs, s1 += b1 * fs, s2 += uv * fs, s3 += b3 * fs;
  }
  const double k = h * h * (1.0 / (4.0 * M_PI));
  out[0] += k * f0, out[1] += k * f1, out[2] += k * f2, out[3] += k * f3;
  out[4] += k * s0, out[5] += k * s1, out[6] += k * s2, out[7] += k * s3;
}

/// Signed solid angle of the triangle (a, b, c) seen from the origin (van Oosterom & Strackee).
inline double solid_angle(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  const double la = a.norm(), lb = b.norm(), lc = c.norm();
  return 2.0 * std::atan2(a.dot(b.cross(c)), la * lb * lc + a.dot(b) * lc + a.dot(c) * lb + b.dot(c) * la);
}

/// The terms of one quad for one point x (offset ax = a − x), integrated adaptively: out[0..3] φ of
/// the corners, out[4..7] ψ of the columns. `stack` is scratch space of 4·(3·kMaxDepth + 4) doubles.
inline void quad_terms_adaptive(const Patch& P, const Eigen::Vector3d& x, const std::vector<TensorRule>& rules,
                                double* out, double* stack) {
  const double ax = P.a[0] - x[0], ay = P.a[1] - x[1], az = P.a[2] - x[2];
  for (int k = 0; k < 8; ++k) out[k] = 0;
  long top = 0;
  auto push = [&](double u0, double v0, double h, double depth) {
    stack[4 * top] = u0, stack[4 * top + 1] = v0, stack[4 * top + 2] = h, stack[4 * top + 3] = depth;
    ++top;
  };
  push(0, 0, 1, 0);
  while (top > 0) {
    --top;
    const double u0 = stack[4 * top], v0 = stack[4 * top + 1], h = stack[4 * top + 2];
    const int depth = static_cast<int>(stack[4 * top + 3]);
    const Eigen::Vector3d c = P.at(u0 + 0.5 * h, v0 + 0.5 * h);
    double R = 0;
    Eigen::Vector3d q[4];
    for (int k = 0; k < 4; ++k) {
      q[k] = P.at(u0 + h * ((k == 1 || k == 2) ? 1 : 0), v0 + h * (k >= 2 ? 1 : 0));
      R = std::max(R, (q[k] - c).squaredNorm());
    }
    R = std::sqrt(R);
    const double dist = (c - x).norm();
    const int r = R > 0 ? rule_for_ratio(dist / R) : 0;
    if (r >= 0) {
      cell_terms(P, ax, ay, az, u0, v0, h, rules[static_cast<size_t>(r)], out);
    } else if (depth < kMaxDepth) {
      const double hh = 0.5 * h;
      push(u0, v0, hh, depth + 1), push(u0 + hh, v0, hh, depth + 1);
      push(u0, v0 + hh, hh, depth + 1), push(u0 + hh, v0 + hh, hh, depth + 1);
    } else {
      // A cell 2^-40 of the quad is flat to rounding: its solid angle times the basis at its centre
      // (its ψ is of the order of its size and is left out).
      const double om =
          (solid_angle(q[0] - x, q[1] - x, q[2] - x) + solid_angle(q[0] - x, q[2] - x, q[3] - x)) / (4.0 * M_PI);
      const double u = u0 + 0.5 * h, v = v0 + 0.5 * h;
      out[0] += om * (1 - u) * (1 - v), out[1] += om * u * (1 - v), out[2] += om * u * v, out[3] += om * (1 - u) * v;
    }
  }
}

/// Closest point of the patch to x: returns the squared distance and sets (u, v) in [0, 1]²;
/// `interior` tells whether it is a stationary point inside the square (x then lies on the normal
/// line through q(u, v)), not on the quad's border.
inline double closest_on_patch(const Patch& P, const Eigen::Vector3d& x, double& u, double& v, bool& interior) {
  double best = std::numeric_limits<double>::infinity();
  interior = false;
  // The border: four segments.
  const Eigen::Vector3d corners[4] = {P.at(0, 0), P.at(1, 0), P.at(1, 1), P.at(0, 1)};
  const double cu[4] = {0, 1, 1, 0}, cv[4] = {0, 0, 1, 1};
  for (int k = 0; k < 4; ++k) {
    double t = 0;
    const double d2 = closest_on_segment(x, corners[k], corners[(k + 1) % 4], t);
    if (d2 < best) {
      best = d2;
      u = cu[k] + t * (cu[(k + 1) % 4] - cu[k]);
      v = cv[k] + t * (cv[(k + 1) % 4] - cv[k]);
    }
  }
  // The interior: Newton on the gradient of |q − x|² / 2 from the best of a 4×4 grid of starts.
  double su = 0.5, sv = 0.5, sbest = std::numeric_limits<double>::infinity();
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) {
      const double uu = (i + 0.5) / 4, vv = (j + 0.5) / 4, d2 = (P.at(uu, vv) - x).squaredNorm();
      if (d2 < sbest) sbest = d2, su = uu, sv = vv;
    }
  for (int it = 0; it < 30; ++it) {
    const Eigen::Vector3d r = P.at(su, sv) - x, qu = P.du(sv), qv = P.dv(su);
    const double g0 = r.dot(qu), g1 = r.dot(qv);
    const double h00 = qu.squaredNorm(), h11 = qv.squaredNorm(), h01 = qu.dot(qv) + r.dot(P.e3);
    const double det = h00 * h11 - h01 * h01;
    if (!(det > 0)) break;
    const double du = (h11 * g0 - h01 * g1) / det, dv = (h00 * g1 - h01 * g0) / det;
    su -= du, sv -= dv;
    if (!(su > -0.25 && su < 1.25 && sv > -0.25 && sv < 1.25)) break;
    if (std::abs(du) + std::abs(dv) < 1e-15) break;
  }
  if (su > 0 && su < 1 && sv > 0 && sv < 1) {
    const double d2 = (P.at(su, sv) - x).squaredNorm();
    if (d2 <= best) best = d2, u = su, v = sv, interior = true;
  }
  return best;
}

}  // namespace triquad_detail

/// A cage of triangles and quads laid out for the triquad Green kernel.
struct TriquadGreenCage {
  long nc = 0, nt = 0, nq = 0, ncols = 0;
  double scale = 0;                     ///< bounding-box diagonal of the cage
  GreenCage tris;                       ///< the triangles, for green.h's closed form
  std::vector<long> tri_column;         ///< face column of each triangle
  std::vector<double> tri_c[3], tri_R;  ///< bounding sphere of each triangle
  triquad_detail::QuadPatches quads;
  std::vector<triquad_detail::TensorRule> rules;
  Eigen::MatrixXd C;  ///< #C×3 rest positions
  Eigen::MatrixXd N;  ///< ncols×3 rest face coefficients (unit normals, corner normals)
};

namespace triquad_detail {

/// Checks the quads of `cage` and builds the kernel's layout; fails on a quad with a repeated corner,
/// out-of-range indices or a normal field that vanishes or flips on it.
inline Status build_triquad_cage(const Mesh& cage, TriquadGreenCage& out) {
  const long nc = cage.V.rows();
  for (Eigen::Index q = 0; q < cage.Q.rows(); ++q) {
    const int f = cage.QF(q);
    bool ok = f >= 0 && f + 1 < cage.F.rows();
    for (int k = 0; k < 4; ++k) ok = ok && cage.Q(q, k) >= 0 && cage.Q(q, k) < nc;
    if (!ok)
      return Status::error("triquad Green coordinates: quad " + std::to_string(q) +
                           " has a corner or triangle out of range");
  }
  for (Eigen::Index f = 0; f < cage.F.rows(); ++f)
    for (int k = 0; k < 3; ++k)
      if (cage.F(f, k) < 0 || cage.F(f, k) >= nc)
        return Status::error("triquad Green coordinates: face " + std::to_string(f) + " has a corner out of range");
  const std::vector<PolygonFace> faces = polygon_faces(cage);
  TriquadGreenCage c;
  c.nc = nc;
  c.C = cage.V;
  c.scale = bbox_diagonal(cage.V);
  std::vector<int> tri_rows;
  long col = 0;
  QuadPatches& Q = c.quads;
  auto add = [](std::vector<double>* a, const Eigen::Vector3d& p) {
    for (int d = 0; d < 3; ++d) a[d].push_back(p[d]);
  };
  for (const PolygonFace& p : faces) {
    if (p.corners == 3) {
      tri_rows.push_back(p.first_triangle);
      c.tri_column.push_back(col++);
      continue;
    }
    Eigen::Vector3d v[4];
    for (int k = 0; k < 4; ++k) v[k] = cage.V.row(p.v[k]).transpose();
    const Eigen::Vector3d e1 = v[1] - v[0], e2 = v[3] - v[0], e3 = v[2] - v[1] - v[3] + v[0];
    const Eigen::Vector3d nA = e1.cross(e2), nB = e1.cross(e3), nC = e3.cross(e2);
    const Eigen::Vector3d mid = nA + 0.5 * nB + 0.5 * nC;
    const Eigen::Vector3d nk[4] = {nA, nA + nB, nA + nB + nC, nA + nC};
    bool degenerate = !(mid.squaredNorm() > 0);
    for (int k = 0; k < 4; ++k)
      for (int j = k + 1; j < 4; ++j) degenerate = degenerate || p.v[k] == p.v[j];
    // N is affine in (u, v): it keeps its direction over the quad iff it does at the four corners.
    for (int k = 0; k < 4; ++k) degenerate = degenerate || !(nk[k].dot(mid) > 1e-8 * mid.squaredNorm());
    if (degenerate)
      return Status::error("triquad Green coordinates: quad " + std::to_string(p.quad) + " (corners " +
                           std::to_string(p.v[0]) + " " + std::to_string(p.v[1]) + " " + std::to_string(p.v[2]) + " " +
                           std::to_string(p.v[3]) +
                           ") is degenerate: its normal vanishes or flips on it (a repeated or collapsed corner, or "
                           "a folded quad)");
    add(Q.a, v[0]), add(Q.e1, e1), add(Q.e2, e2), add(Q.e3, e3), add(Q.nA, nA), add(Q.nB, nB), add(Q.nC, nC);
    const Eigen::Vector3d centre = 0.25 * (v[0] + v[1] + v[2] + v[3]);
    add(Q.c, centre);
    double R = 0;
    for (int k = 0; k < 4; ++k) R = std::max(R, (v[k] - centre).norm());
    Q.R.push_back(R);
    for (int k = 0; k < 4; ++k) Q.corner[k].push_back(p.v[k]);
    Q.column.push_back(col);
    col += 4;
  }
  Q.nq = static_cast<long>(Q.R.size());
  c.nq = Q.nq;
  c.nt = static_cast<long>(tri_rows.size());
  c.ncols = col;
  Eigen::MatrixXi FT(c.nt, 3);
  for (long t = 0; t < c.nt; ++t) FT.row(t) = cage.F.row(tri_rows[static_cast<size_t>(t)]);
  c.tris = GreenCage(cage.V, FT);
  for (long t = 0; t < c.nt; ++t) {
    Eigen::Vector3d v[3];
    for (int k = 0; k < 3; ++k) v[k] = cage.V.row(FT(t, k)).transpose();
    const Eigen::Vector3d centre = (v[0] + v[1] + v[2]) / 3.0;
    add(c.tri_c, centre);
    c.tri_R.push_back(std::max({(v[0] - centre).norm(), (v[1] - centre).norm(), (v[2] - centre).norm()}));
  }
  c.N.setZero(c.ncols, 3);
  for (long t = 0; t < c.nt; ++t)
    for (int d = 0; d < 3; ++d) c.N(c.tri_column[static_cast<size_t>(t)], d) = c.tris.n[d][static_cast<size_t>(t)];
  for (long q = 0; q < Q.nq; ++q) {
    const Patch P(Q, q);
    const Eigen::Vector3d nk[4] = {P.normal(0, 0), P.normal(1, 0), P.normal(1, 1), P.normal(0, 1)};
    for (int k = 0; k < 4; ++k) c.N.row(Q.column[static_cast<size_t>(q)] + k) = nk[k].transpose();
  }
  for (int i = 0; i < kRules; ++i) c.rules.push_back(tensor_rule(kRuleOrder[i]));
  out = std::move(c);
  return Status::success();
}

/// Adds to the row (phi with stride `ld` over #C, psi over the columns) the coordinates that make
/// Σφ = Σφ + k and Σφ v + Σψ N = that + e, in the affine frame of face `face` (a triangle index
/// below nt, else nt + quad index) at the point x.
inline void add_frame(const TriquadGreenCage& cage, long face, const Eigen::Vector3d& x, double k,
                      const Eigen::Vector3d& e, double* phi, double* psi, long ld) {
  if (face < cage.nt) {
    const green_detail::FaceArrays A(cage.tris);
    const Eigen::Vector3d a = A.corner(0, face), b = A.corner(1, face), c = A.corner(2, face), n = A.normal(face);
    const Eigen::Vector3d N = (b - a).cross(c - a);
    if (!(N.squaredNorm() > 0)) return;
    const Eigen::Vector3d& near = (x - a).squaredNorm() <= (x - b).squaredNorm()
                                      ? ((x - a).squaredNorm() <= (x - c).squaredNorm() ? a : c)
                                      : ((x - b).squaredNorm() <= (x - c).squaredNorm() ? b : c);
    const Eigen::Vector3d foot = x - n.dot(x - near) * n;
    const double iN = 1.0 / N.squaredNorm();
    const double l[3] = {N.dot((b - foot).cross(c - foot)) * iN, N.dot((c - foot).cross(a - foot)) * iN,
                         N.dot((a - foot).cross(b - foot)) * iN};
    Eigen::Matrix3d M;
    M << b - a, c - a, n;
    const Eigen::Vector3d s = M.inverse() * (e - k * foot);  // e − k·foot in the directions b − a, c − a, n
    const double dl[3] = {k * l[0] - s[0] - s[1], k * l[1] + s[0], k * l[2] + s[1]};
    for (int j = 0; j < 3; ++j) phi[static_cast<long>(cage.tris.corner[j][static_cast<size_t>(face)]) * ld] += dl[j];
    psi[cage.tri_column[static_cast<size_t>(face)] * ld] += s[2];
    return;
  }
  const long q = face - cage.nt;
  const Patch P(cage.quads, q);
  double u = 0.5, v = 0.5;
  bool interior = false;
  closest_on_patch(P, x, u, v, interior);
  const Eigen::Vector3d foot = P.at(u, v), n = P.normal(u, v);
  Eigen::Matrix3d M;
  M << P.du(v), P.dv(u), n;
  if (!(std::abs(M.determinant()) > 0)) return;
  const Eigen::Vector3d s = M.inverse() * (e - k * foot);
  const double B[4] = {(1 - u) * (1 - v), u * (1 - v), u * v, (1 - u) * v};
  const double Bu[4] = {-(1 - v), 1 - v, v, -v}, Bv[4] = {-(1 - u), -u, u, 1 - u};
  const long col = cage.quads.column[static_cast<size_t>(q)];
  for (int j = 0; j < 4; ++j) {
    phi[static_cast<long>(cage.quads.corner[j][static_cast<size_t>(q)]) * ld] += k * B[j] + s[0] * Bu[j] + s[1] * Bv[j];
    psi[(col + j) * ld] += s[2] * B[j];
  }
}

/// The face for the exterior extension and the interior limit (green.h's choice): one whose outward
/// prism holds x, else the nearest; triangles below nt, quads from nt on.
inline long extension_face(const TriquadGreenCage& cage, const Eigen::Vector3d& x) {
  ExtensionFace ext;
  const green_detail::FaceArrays A(cage.tris);
  for (long f = 0; f < cage.nt; ++f)
    ext.consider_triangle(f, x, A.corner(0, f), A.corner(1, f), A.corner(2, f), A.normal(f), cage.scale);
  for (long q = 0; q < cage.nq; ++q) {
    const Patch P(cage.quads, q);
    double u, v;
    bool interior;
    const double d = std::sqrt(closest_on_patch(P, x, u, v, interior));
    const Eigen::Vector3d n = P.normal(u, v);
    const bool prism = interior && n.dot(x - P.at(u, v)) >= -1e-12 * cage.scale * n.norm();
    ext.consider(cage.nt + q, prism, d);
  }
  return ext.face;
}

/// Doubles of scratch space triquad_points needs.
inline long points_scratch_size(const TriquadGreenCage& c) {
  return kPointLanes * (c.nc + c.ncols) + 4 * (3 * kMaxDepth + 4) + 8 * (kPointLanes + 1);
}

/// Triquad Green coordinates of m ≤ kPointLanes points at once, point i at (px[i], py[i], pz[i]):
/// writes φ_j of point i to phi[j·ld + i] and the face column f's ψ to psi[f·ld + i]. Counts the
/// points outside the cage (winding number below ½) and on it.
inline void triquad_points(const TriquadGreenCage& cage, const double* px, const double* py, const double* pz, long m,
                           double* phi, double* psi, long ld, double* scratch, long& outside, long& boundary) {
  constexpr int L = kPointLanes;
  const long nc = cage.nc, ncols = cage.ncols;
  const PointLanes pts(px, py, pz, m);
  const double *xs = pts.x, *ys = pts.y, *zs = pts.z;
  double* __restrict acc = scratch;          // acc[L·j + l]: φ of cage vertex j for point l
  double* __restrict ps = scratch + L * nc;  // ps[L·col + l]: ψ of face column col for point l
  double* stack = ps + L * ncols;
  std::fill(acc, acc + L * nc, 0.0);
  alignas(64) double near_face[L], near_dist[L];
  for (int l = 0; l < L; ++l) near_face[l] = -1, near_dist[l] = std::numeric_limits<double>::infinity();

  // Triangles: green.h's closed form, eight points at once.
  const green_detail::FaceArrays A(cage.tris);
  for (long f = 0; f < cage.nt; ++f) {
    const size_t s = static_cast<size_t>(f);
    const double cx = cage.tri_c[0][s], cy = cage.tri_c[1][s], cz = cage.tri_c[2][s], R = cage.tri_R[s];
    green_detail::face_lanes(A, f, xs, ys, zs, acc + L * cage.tris.corner[0][s], acc + L * cage.tris.corner[1][s],
                             acc + L * cage.tris.corner[2][s], ps + L * cage.tri_column[s], [&](int l, double, double) {
                               const double dx = xs[l] - cx, dy = ys[l] - cy, dz = zs[l] - cz;
                               const double d = std::sqrt(dx * dx + dy * dy + dz * dz) - R;
                               const bool closer = d < near_dist[l];
                               near_dist[l] = closer ? d : near_dist[l];
                               near_face[l] = closer ? static_cast<double>(f) : near_face[l];
                             });
  }

  // Quads: one Gauss rule for the lanes that see the quad from afar, the adaptive rule for the others.
  const QuadPatches& Q = cage.quads;
  for (long q = 0; q < Q.nq; ++q) {
    const size_t s = static_cast<size_t>(q);
    const double cx = Q.c[0][s], cy = Q.c[1][s], cz = Q.c[2][s], R = Q.R[s];
    alignas(64) double ratio[L];
    double far_ratio = std::numeric_limits<double>::infinity();
    bool any_near = false;
    for (int l = 0; l < L; ++l) {
      const double dx = xs[l] - cx, dy = ys[l] - cy, dz = zs[l] - cz;
      const double d = std::sqrt(dx * dx + dy * dy + dz * dz);
      ratio[l] = d / R;
      if (d - R < near_dist[l]) near_dist[l] = d - R, near_face[l] = static_cast<double>(cage.nt + q);
      if (ratio[l] >= kRuleMinRatio[kRules - 1])
        far_ratio = std::min(far_ratio, ratio[l]);
      else
        any_near = true;
    }
    alignas(64) double f0[L] = {}, f1[L] = {}, f2[L] = {}, f3[L] = {}, s0[L] = {}, s1[L] = {}, s2[L] = {}, s3[L] = {};
    const Patch P(Q, q);
    if (far_ratio < std::numeric_limits<double>::infinity()) {
      const TensorRule& rule = cage.rules[static_cast<size_t>(rule_for_ratio(far_ratio))];
      alignas(64) double ax[L], ay[L], az[L];
      for (int l = 0; l < L; ++l) ax[l] = P.a[0] - xs[l], ay[l] = P.a[1] - ys[l], az[l] = P.a[2] - zs[l];
      const long np = static_cast<long>(rule.u.size());
      for (long g = 0; g < np; ++g) {
        const double u = rule.u[static_cast<size_t>(g)], v = rule.v[static_cast<size_t>(g)];
        const Eigen::Vector3d off = u * P.e1 + v * P.e2 + (u * v) * P.e3, n = P.normal(u, v);
        const double ox = off[0], oy = off[1], oz = off[2], nx = n[0], ny = n[1], nz = n[2];
        const double w0 = rule.wb[0][static_cast<size_t>(g)], w1 = rule.wb[1][static_cast<size_t>(g)];
        const double w2 = rule.wb[2][static_cast<size_t>(g)], w3 = rule.wb[3][static_cast<size_t>(g)];
#pragma omp simd
        for (int l = 0; l < L; ++l) {
          const double rx = ax[l] + ox, ry = ay[l] + oy, rz = az[l] + oz;
          const double ir = 1.0 / std::sqrt(rx * rx + ry * ry + rz * rz);
          const double fp = ir * ir * ir * (rx * nx + ry * ny + rz * nz);
          f0[l] += w0 * fp, f1[l] += w1 * fp, f2[l] += w2 * fp, f3[l] += w3 * fp;
          s0[l] += w0 * ir, s1[l] += w1 * ir, s2[l] += w2 * ir, s3[l] += w3 * ir;
        }
      }
      constexpr double k4pi = 1.0 / (4.0 * M_PI);
#pragma omp simd
      for (int l = 0; l < L; ++l) {
        f0[l] *= k4pi, f1[l] *= k4pi, f2[l] *= k4pi, f3[l] *= k4pi;
        s0[l] *= k4pi, s1[l] *= k4pi, s2[l] *= k4pi, s3[l] *= k4pi;
      }
    }
    if (any_near)
      for (long l = 0; l < m; ++l) {
        if (ratio[l] >= kRuleMinRatio[kRules - 1]) continue;
        double o[8];
        quad_terms_adaptive(P, Eigen::Vector3d(xs[l], ys[l], zs[l]), cage.rules, o, stack);
        f0[l] = o[0], f1[l] = o[1], f2[l] = o[2], f3[l] = o[3], s0[l] = o[4], s1[l] = o[5], s2[l] = o[6], s3[l] = o[7];
      }
    double* a0 = acc + L * Q.corner[0][s];
    double* a1 = acc + L * Q.corner[1][s];
    double* a2 = acc + L * Q.corner[2][s];
    double* a3 = acc + L * Q.corner[3][s];
    double* p0 = ps + L * Q.column[s];
    for (int l = 0; l < L; ++l) {
      a0[l] += f0[l], a1[l] += f1[l], a2[l] += f2[l], a3[l] += f3[l];
      p0[l] = s0[l], p0[L + l] = s1[l], p0[2 * L + l] = s2[l], p0[3 * L + l] = s3[l];
    }
  }
  // Make the identity exact (see the top of this file), on the lanes before they are stored.
  alignas(64) double w[L] = {}, yx[L] = {}, yy[L] = {}, yz[L] = {};
  const double* C = cage.C.data();  // #C×3 and ncols×3, column-major
  const double* N = cage.N.data();
  for (long j = 0; j < nc; ++j) {
    const double cx = C[j], cy = C[nc + j], cz = C[2 * nc + j], *a = acc + L * j;
#pragma omp simd
    for (int l = 0; l < L; ++l) w[l] += a[l], yx[l] += a[l] * cx, yy[l] += a[l] * cy, yz[l] += a[l] * cz;
  }
  for (long f = 0; f < ncols; ++f) {
    const double nx = N[f], ny = N[ncols + f], nz = N[2 * ncols + f], *p = ps + L * f;
#pragma omp simd
    for (int l = 0; l < L; ++l) yx[l] += p[l] * nx, yy[l] += p[l] * ny, yz[l] += p[l] * nz;
  }
  for (long l = 0; l < m; ++l) {
    const Eigen::Vector3d x(xs[l], ys[l], zs[l]), y(yx[l], yy[l], yz[l]);
    // Inside, Σφ is 1 to the quadrature's accuracy; on or outside the cage it is the winding number.
    const bool inside = std::abs(w[l] - 1.0) <= 1e-6;
    long face = static_cast<long>(near_face[l]);
    if (!inside) {
      face = extension_face(cage, x);
      outside += w[l] < 0.5;
      boundary += w[l] >= 0.5;
    }
    if (face >= 0) add_frame(cage, face, x, 1.0 - w[l], x - y, acc + l, ps + l, L);
  }
  for (long j = 0; j < nc; ++j) pts.store(acc + L * j, phi + j * ld);
  for (long f = 0; f < ncols; ++f) pts.store(ps + L * f, psi + f * ld);
}

}  // namespace triquad_detail

/// Triquad Green coordinates Phi (#V×#C) and Psi (#V×K, K = triquad_green_face_columns(cage), the face
/// columns in polygon_faces(cage) order: a triangle's one, then a quad's four for its corners in Mesh::Q
/// order) of the points V (#V×3) with respect to the closed, outward-oriented cage of triangles and
/// quads `cage`, on `threads` threads (0 = all). A cage without quads gets green_coordinates(V, cage.V,
/// cage.F) exactly. Points outside the cage are reported as a warning (they use the exterior extension).
/// Fails on empty input, a degenerate quad, or when `progress` cancels; Phi and Psi are then untouched.
CAGELAB_INLINE Status triquad_green_coordinates(const Eigen::MatrixXd& V, const Mesh& cage, Eigen::MatrixXd& Phi,
                                                Eigen::MatrixXd& Psi, const Progress& progress = {}, int threads = 0);

/// K×3 coefficients of the face columns for the posed cage C_posed (#C×3, same faces as rest_cage):
/// deformed = Phi · C_posed + Psi · triquad_green_face_coefficients(rest_cage, C_posed). A triangle's row
/// is green_face_terms' (posed unit normal × stretch); quad corner k's row is τ_k N'_k (see the top of
/// this file). At rest: the triangles' unit normals and the quads' corner normals.
CAGELAB_INLINE Eigen::MatrixXd triquad_green_face_coefficients(const Mesh& rest_cage, const Eigen::MatrixXd& C_posed);

// Definitions: here in the header-only core, compiled once by core/precompiled/ when
// CAGELAB_PRECOMPILED (precompiled.h).
#if !defined(CAGELAB_PRECOMPILED) || defined(CAGELAB_COMPILE_TRIQUAD_GREEN)

CAGELAB_INLINE Status triquad_green_coordinates(const Eigen::MatrixXd& V, const Mesh& cage, Eigen::MatrixXd& Phi,
                                                Eigen::MatrixXd& Psi, const Progress& progress, int threads) {
  if (V.rows() == 0 || V.cols() != 3) return Status::error("triquad Green coordinates: no character vertices");
  if (cage.V.rows() == 0 || cage.V.cols() != 3 || cage.F.rows() == 0 || cage.F.cols() != 3)
    return Status::error("triquad Green coordinates: empty cage");
  if (!cage.has_quads()) return green_coordinates(V, cage.V, cage.F, Phi, Psi, progress, threads);
  TriquadGreenCage tc;
  Status built = triquad_detail::build_triquad_cage(cage, tc);
  if (!built.ok) return built;
  const long nv = V.rows(), nc = tc.nc, ncols = tc.ncols;
  Eigen::MatrixXd phi_out, psi_out;
  resize_uninitialized_huge(phi_out, nv, nc);
  resize_uninitialized_huge(psi_out, nv, ncols);
  long outside = 0;
  const bool done = for_green_like_points(
      V, threads, progress, triquad_detail::points_scratch_size(tc), outside,
      [&](const double* x, const double* y, const double* z, long m, long row, double* buf, long& out, long& bnd) {
        triquad_detail::triquad_points(tc, x, y, z, m, phi_out.data() + row, psi_out.data() + row, nv, buf, out, bnd);
      });
  if (!done) return Status::error("cancelled");
  Phi.swap(phi_out);
  Psi.swap(psi_out);
  Status s = Status::success();
  if (outside > 0)
    s.warnings.push_back(
        outside_warning(outside, nv, "triquad Green coordinates use the exterior extension through the nearest face"));
  return s;
}

CAGELAB_INLINE Eigen::MatrixXd triquad_green_face_coefficients(const Mesh& rest_cage, const Eigen::MatrixXd& C_posed) {
  const std::vector<PolygonFace> faces = polygon_faces(rest_cage);
  Eigen::MatrixXd S(triquad_green_face_columns(rest_cage), 3);
  Eigen::MatrixXi FT(rest_cage.F.rows() - rest_cage.Q.rows() * 2, 3);
  std::vector<long> tri_col;
  long col = 0, nt = 0;
  const triquad_detail::TensorRule rule = triquad_detail::tensor_rule(4);
  for (const PolygonFace& p : faces) {
    if (p.corners == 3) {
      FT.row(nt++) = rest_cage.F.row(p.first_triangle);
      tri_col.push_back(col++);
      continue;
    }
    Eigen::Vector3d r[4], d[4];
    for (int k = 0; k < 4; ++k) r[k] = rest_cage.V.row(p.v[k]).transpose(), d[k] = C_posed.row(p.v[k]).transpose();
    double num[4] = {}, den[4] = {};
    for (size_t g = 0; g < rule.u.size(); ++g) {
      const double u = rule.u[g], v = rule.v[g];
      const Eigen::Vector3d ru = (1 - v) * (r[1] - r[0]) + v * (r[2] - r[3]),
                            rv = (1 - u) * (r[3] - r[0]) + u * (r[2] - r[1]);
      const Eigen::Vector3d du = (1 - v) * (d[1] - d[0]) + v * (d[2] - d[3]),
                            dv = (1 - u) * (d[3] - d[0]) + u * (d[2] - d[1]);
      // σ |N| of Lipman et al. (2008) eq. (4) with the patch's tangents as the triangle's edges.
      const double sN =
          std::sqrt(std::max(0.0, 0.5 * (du.squaredNorm() * rv.squaredNorm() - 2.0 * du.dot(dv) * ru.dot(rv) +
                                         dv.squaredNorm() * ru.squaredNorm())));
      const double dN = du.cross(dv).norm();
      for (int k = 0; k < 4; ++k) num[k] += rule.wb[k][g] * sN, den[k] += rule.wb[k][g] * dN;
    }
    const Eigen::Vector3d nk[4] = {(d[1] - d[0]).cross(d[3] - d[0]), (d[1] - d[0]).cross(d[2] - d[1]),
                                   (d[2] - d[3]).cross(d[2] - d[1]), (d[2] - d[3]).cross(d[3] - d[0])};
    for (int k = 0; k < 4; ++k) S.row(col + k) = (den[k] > 0 ? num[k] / den[k] : 0.0) * nk[k].transpose();
    col += 4;
  }
  if (nt > 0) {
    const Eigen::MatrixXd T = green_face_terms(rest_cage.V, C_posed, FT);
    for (long t = 0; t < nt; ++t) S.row(tri_col[static_cast<size_t>(t)]) = T.row(t);
  }
  return S;
}

#endif  // CAGELAB_COMPILE_TRIQUAD_GREEN

}  // namespace cagelab
