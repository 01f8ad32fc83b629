#pragma once
/// Robust geometric predicates for the cage generator: orient2d / orient3d with a floating-point
/// filter and an exact fallback in expansion arithmetic (Shewchuk, "Adaptive Precision
/// Floating-Point Arithmetic and Fast Robust Geometric Predicates", 1997), and the triangle tests
/// built on them that decide whether two cage faces, or a cage face and a character face, meet.
#include <Eigen/Core>
#include <algorithm>
#include <cmath>

namespace cagelab::cage_gen {

namespace predicates_detail {

constexpr double kEpsilon = 1.1102230246251565e-16;  // 2^-53
constexpr double kSplitter = 134217729.0;            // 2^27 + 1

inline void two_sum(double a, double b, double& x, double& y) {
  x = a + b;
  const double bv = x - a, av = x - bv;
  y = (a - av) + (b - bv);
}
inline void two_diff(double a, double b, double& x, double& y) {
  x = a - b;
  const double bv = a - x, av = x + bv;
  y = (a - av) + (bv - b);
}
inline void split(double a, double& hi, double& lo) {
  const double c = kSplitter * a, big = c - a;
  hi = c - big;
  lo = a - hi;
}
inline void two_product(double a, double b, double& x, double& y) {
  x = a * b;
  double ahi, alo, bhi, blo;
  split(a, ahi, alo);
  split(b, bhi, blo);
  y = alo * blo - (((x - ahi * bhi) - alo * bhi) - ahi * blo);
}

/// h = e + f (expansions of elen and flen components, increasing magnitude); returns h's length.
inline int expansion_sum(int elen, const double* e, int flen, const double* f, double* h) {
  int n = 0, i = 0, j = 0;
  double q = 0, hh;
  bool have = false;
  // Merge by magnitude, then accumulate with two_sum (a simple, always exact variant).
  while (i < elen || j < flen) {
    double next;
    if (j >= flen || (i < elen && std::abs(e[i]) < std::abs(f[j])))
      next = e[i++];
    else
      next = f[j++];
    if (!have) {
      q = next;
      have = true;
      continue;
    }
    double qn;
    two_sum(q, next, qn, hh);
    q = qn;
    if (hh != 0) h[n++] = hh;
  }
  if (have && (q != 0 || n == 0)) h[n++] = q;
  return n;
}

/// h = e * b; returns h's length.
inline int scale_expansion(int elen, const double* e, double b, double* h) {
  if (elen == 0) return 0;
  double q, hh, p1, p0, s;
  int n = 0;
  two_product(e[0], b, q, hh);
  if (hh != 0) h[n++] = hh;
  for (int i = 1; i < elen; ++i) {
    two_product(e[i], b, p1, p0);
    two_sum(q, p0, s, hh);
    if (hh != 0) h[n++] = hh;
    two_sum(p1, s, q, hh);
    if (hh != 0) h[n++] = hh;
  }
  if (q != 0 || n == 0) h[n++] = q;
  return n;
}

/// h = e * f (at most 2 * elen * flen components); returns h's length.
inline int expansion_product(int elen, const double* e, int flen, const double* f, double* h) {
  double acc[512], part[64], tmp[512];
  int n = 0;
  for (int j = 0; j < flen; ++j) {
    const int m = scale_expansion(elen, e, f[j], part);
    n = expansion_sum(n, acc, m, part, tmp);
    std::copy(tmp, tmp + n, acc);
  }
  std::copy(acc, acc + n, h);
  return n;
}

inline double sign_of(int n, const double* e) { return n == 0 ? 0.0 : e[n - 1]; }

/// Whether x lies on the lattice of sixteenths below 2^30: voxel corners and the midpoints that
/// edge collapses on them produce.
inline bool on_lattice(double x) {
  const double s = 16.0 * x;
  return std::abs(x) < 1073741824.0 && s == std::rint(s);
}

/// Whether the differences (each < 2^12) of lattice points keep every product of the determinant
/// formulas exact in doubles, so that their floating-point value is the exact one.
inline bool exact_on_lattice(const double* const* p, int count, int dims) {
  for (int i = 0; i < count; ++i)
    for (int d = 0; d < dims; ++d)
      if (!on_lattice(p[i][d]) || std::abs(p[i][d] - p[0][d]) >= 2048.0) return false;
  return true;
}

/// Exact sign of det[[b-a], [c-a]] in 2D (as a value of that sign).
inline double orient2d_exact(const double* a, const double* b, const double* c) {
  double bx[2], by[2], cx[2], cy[2];
  two_diff(b[0], a[0], bx[1], bx[0]);
  two_diff(b[1], a[1], by[1], by[0]);
  two_diff(c[0], a[0], cx[1], cx[0]);
  two_diff(c[1], a[1], cy[1], cy[0]);
  double p[8], q[8], nq[8], r[16];
  const int np = expansion_product(2, bx, 2, cy, p);
  const int nqq = expansion_product(2, by, 2, cx, q);
  for (int i = 0; i < nqq; ++i) nq[i] = -q[i];
  const int nr = expansion_sum(np, p, nqq, nq, r);
  return sign_of(nr, r);
}

/// Exact sign of det[[a-d], [b-d], [c-d]] (as a value of that sign).
inline double orient3d_exact(const double* a, const double* b, const double* c, const double* d) {
  double u[3][2], v[3][2], w[3][2];
  for (int k = 0; k < 3; ++k) {
    two_diff(a[k], d[k], u[k][1], u[k][0]);
    two_diff(b[k], d[k], v[k][1], v[k][0]);
    two_diff(c[k], d[k], w[k][1], w[k][0]);
  }
  // det = u·(v × w)
  double total[256];
  int nt = 0;
  for (int k = 0; k < 3; ++k) {
    const int k1 = (k + 1) % 3, k2 = (k + 2) % 3;
    double p[8], q[8], m[16], t[64], s[256];
    const int np = expansion_product(2, v[k1], 2, w[k2], p);
    int nq = expansion_product(2, v[k2], 2, w[k1], q);
    for (int i = 0; i < nq; ++i) q[i] = -q[i];
    const int nm = expansion_sum(np, p, nq, q, m);
    const int ntt = expansion_product(nm, m, 2, u[k], t);
    nt = expansion_sum(nt, total, ntt, t, s);
    std::copy(s, s + nt, total);
  }
  return sign_of(nt, total);
}

}  // namespace predicates_detail

/// Sign (+1, 0, -1) of the orientation of the 2D points: +1 when a, b, c turn counter-clockwise.
inline int orient2d(const double* a, const double* b, const double* c) {
  const double l = (b[0] - a[0]) * (c[1] - a[1]), r = (b[1] - a[1]) * (c[0] - a[0]);
  const double det = l - r;
  const double bound =
      (3.0 + 16.0 * predicates_detail::kEpsilon) * predicates_detail::kEpsilon * (std::abs(l) + std::abs(r));
  if (det > bound) return 1;
  if (-det > bound) return -1;
  const double* pts[3] = {a, b, c};
  if (predicates_detail::exact_on_lattice(pts, 3, 2)) return det > 0 ? 1 : det < 0 ? -1 : 0;
  const double e = predicates_detail::orient2d_exact(a, b, c);
  return e > 0 ? 1 : e < 0 ? -1 : 0;
}

/// Sign (+1, 0, -1) of det[[a-d], [b-d], [c-d]]: +1 when d lies below the plane of a, b, c, which
/// turn counter-clockwise seen from above (Shewchuk's convention negated: positive when d is on the
/// side opposite the right-handed normal (b-a)×(c-a)).
inline int orient3d(const double* a, const double* b, const double* c, const double* d) {
  const double adx = a[0] - d[0], bdx = b[0] - d[0], cdx = c[0] - d[0];
  const double ady = a[1] - d[1], bdy = b[1] - d[1], cdy = c[1] - d[1];
  const double adz = a[2] - d[2], bdz = b[2] - d[2], cdz = c[2] - d[2];
  const double bc = bdy * cdz - bdz * cdy, ca = cdy * adz - cdz * ady, ab = ady * bdz - adz * bdy;
  const double det = adx * bc + bdx * ca + cdx * ab;
  const double perm = (std::abs(bdy * cdz) + std::abs(bdz * cdy)) * std::abs(adx) +
                      (std::abs(cdy * adz) + std::abs(cdz * ady)) * std::abs(bdx) +
                      (std::abs(ady * bdz) + std::abs(adz * bdy)) * std::abs(cdx);
  const double bound = (7.0 + 56.0 * predicates_detail::kEpsilon) * predicates_detail::kEpsilon * perm;
  if (det > bound) return 1;
  if (-det > bound) return -1;
  const double* pts[4] = {a, b, c, d};
  if (predicates_detail::exact_on_lattice(pts, 4, 3)) return det > 0 ? 1 : det < 0 ? -1 : 0;
  const double e = predicates_detail::orient3d_exact(a, b, c, d);
  return e > 0 ? 1 : e < 0 ? -1 : 0;
}

namespace predicates_detail {

/// The two coordinates kept when projecting coplanar points along the normal's largest axis.
inline void drop_axis(const double* n, int& i, int& j) {
  const double ax = std::abs(n[0]), ay = std::abs(n[1]), az = std::abs(n[2]);
  if (ax >= ay && ax >= az)
    i = 1, j = 2;
  else if (ay >= az)
    i = 2, j = 0;
  else
    i = 0, j = 1;
}

struct P2 {
  double v[2];
};
inline P2 project(const double* p, int i, int j) { return {{p[i], p[j]}}; }

/// Closed 2D segments [a, b] and [c, d] meet.
inline bool segments_meet_2d(const P2& a, const P2& b, const P2& c, const P2& d) {
  const int o1 = orient2d(a.v, b.v, c.v), o2 = orient2d(a.v, b.v, d.v);
  const int o3 = orient2d(c.v, d.v, a.v), o4 = orient2d(c.v, d.v, b.v);
  if (o1 * o2 < 0 && o3 * o4 < 0) return true;
  auto on = [](const P2& p, const P2& q, const P2& r) {  // r on [p, q], given collinear
    return std::min(p.v[0], q.v[0]) <= r.v[0] && r.v[0] <= std::max(p.v[0], q.v[0]) &&
           std::min(p.v[1], q.v[1]) <= r.v[1] && r.v[1] <= std::max(p.v[1], q.v[1]);
  };
  return (o1 == 0 && on(a, b, c)) || (o2 == 0 && on(a, b, d)) || (o3 == 0 && on(c, d, a)) || (o4 == 0 && on(c, d, b));
}

/// Closed 2D point-in-triangle.
inline bool point_in_triangle_2d(const P2& p, const P2& a, const P2& b, const P2& c) {
  const int o1 = orient2d(a.v, b.v, p.v), o2 = orient2d(b.v, c.v, p.v), o3 = orient2d(c.v, a.v, p.v);
  return !((o1 < 0 || o2 < 0 || o3 < 0) && (o1 > 0 || o2 > 0 || o3 > 0));
}

/// Closed coplanar triangles (projected) meet.
inline bool triangles_meet_2d(const P2 t[3], const P2 s[3]) {
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      if (segments_meet_2d(t[i], t[(i + 1) % 3], s[j], s[(j + 1) % 3])) return true;
  return point_in_triangle_2d(t[0], s[0], s[1], s[2]) || point_in_triangle_2d(s[0], t[0], t[1], t[2]);
}

/// The closed segment [p, q] meets the closed triangle (a, b, c), not all four coplanar.
inline bool segment_meets_triangle(const double* p, const double* q, const double* a, const double* b,
                                   const double* c) {
  const int s1 = orient3d(a, b, c, p), s2 = orient3d(a, b, c, q);
  if (s1 * s2 > 0) return false;
  if (s1 == 0 && s2 == 0) {
    double n[3];
    const double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]}, v[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
    n[0] = u[1] * v[2] - u[2] * v[1], n[1] = u[2] * v[0] - u[0] * v[2], n[2] = u[0] * v[1] - u[1] * v[0];
    int i, j;
    drop_axis(n, i, j);
    const P2 pa = project(a, i, j), pb = project(b, i, j), pc = project(c, i, j);
    const P2 pp = project(p, i, j), pq = project(q, i, j);
    return segments_meet_2d(pp, pq, pa, pb) || segments_meet_2d(pp, pq, pb, pc) || segments_meet_2d(pp, pq, pc, pa) ||
           point_in_triangle_2d(pp, pa, pb, pc);
  }
  const int t1 = orient3d(p, q, a, b), t2 = orient3d(p, q, b, c), t3 = orient3d(p, q, c, a);
  return (t1 >= 0 && t2 >= 0 && t3 >= 0) || (t1 <= 0 && t2 <= 0 && t3 <= 0);
}

inline void normal_of(const double* a, const double* b, const double* c, double* n) {
  const double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]}, v[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
  n[0] = u[1] * v[2] - u[2] * v[1], n[1] = u[2] * v[0] - u[0] * v[2], n[2] = u[0] * v[1] - u[1] * v[0];
}

}  // namespace predicates_detail

/// Whether the closed triangles t = (t0, t1, t2) and s = (s0, s1, s2) share a point (exact).
inline bool triangles_intersect(const double* const t[3], const double* const s[3]) {
  using namespace predicates_detail;
  const int o[3] = {orient3d(s[0], s[1], s[2], t[0]), orient3d(s[0], s[1], s[2], t[1]),
                    orient3d(s[0], s[1], s[2], t[2])};
  if ((o[0] > 0 && o[1] > 0 && o[2] > 0) || (o[0] < 0 && o[1] < 0 && o[2] < 0)) return false;
  const int r[3] = {orient3d(t[0], t[1], t[2], s[0]), orient3d(t[0], t[1], t[2], s[1]),
                    orient3d(t[0], t[1], t[2], s[2])};
  if ((r[0] > 0 && r[1] > 0 && r[2] > 0) || (r[0] < 0 && r[1] < 0 && r[2] < 0)) return false;
  if (o[0] == 0 && o[1] == 0 && o[2] == 0) {
    double n[3];
    normal_of(s[0], s[1], s[2], n);
    int i, j;
    drop_axis(n, i, j);
    const P2 pt[3] = {project(t[0], i, j), project(t[1], i, j), project(t[2], i, j)};
    const P2 ps[3] = {project(s[0], i, j), project(s[1], i, j), project(s[2], i, j)};
    return triangles_meet_2d(pt, ps);
  }
  for (int k = 0; k < 3; ++k) {
    if (segment_meets_triangle(t[k], t[(k + 1) % 3], s[0], s[1], s[2])) return true;
    if (segment_meets_triangle(s[k], s[(k + 1) % 3], t[0], t[1], t[2])) return true;
  }
  return false;
}

/// Whether two faces of one surface that share `shared` (1 or 2) corners meet anywhere else: t and s
/// list their corners with the shared ones first, in the same order (t[0] == s[0], and t[1] == s[1]
/// when two are shared). Touching along a shared edge, or at a shared corner, is allowed.
inline bool adjacent_triangles_overlap(const double* const t[3], const double* const s[3], int shared) {
  using namespace predicates_detail;
  if (shared == 2) {
    // Only coplanar faces folded onto the same side of the shared edge overlap.
    if (orient3d(t[0], t[1], t[2], s[2]) != 0) return false;
    double n[3];
    normal_of(t[0], t[1], t[2], n);
    int i, j;
    drop_axis(n, i, j);
    const P2 a = project(t[0], i, j), b = project(t[1], i, j), c = project(t[2], i, j), d = project(s[2], i, j);
    const int oc = orient2d(a.v, b.v, c.v), od = orient2d(a.v, b.v, d.v);
    return oc * od >= 0;  // same side (or degenerate): overlap
  }
  // One shared corner t[0] == s[0]: they overlap elsewhere iff an opposite edge crosses the other face,
  // or an edge from the shared corner lies in the other's plane and enters it.
  if (segment_meets_triangle(t[1], t[2], s[0], s[1], s[2])) return true;
  if (segment_meets_triangle(s[1], s[2], t[0], t[1], t[2])) return true;
  auto enters = [](const double* const a[3], const double* const b[3], int k) {
    // Edge a[0] -> a[k] against face b (sharing a[0] == b[0]).
    if (orient3d(b[0], b[1], b[2], a[k]) != 0) return false;
    double n[3];
    normal_of(b[0], b[1], b[2], n);
    int i, j;
    drop_axis(n, i, j);
    const P2 o = project(b[0], i, j), p = project(b[1], i, j), q = project(b[2], i, j), x = project(a[k], i, j);
    const int s = orient2d(o.v, p.v, q.v);
    const int s1 = orient2d(o.v, p.v, x.v), s2 = orient2d(o.v, x.v, q.v);
    return s != 0 && s1 * s >= 0 && s2 * s >= 0;
  };
  return enters(t, s, 1) || enters(t, s, 2) || enters(s, t, 1) || enters(s, t, 2);
}

/// Whether two faces of one surface, given by their vertex ids (a, b) and corner positions (A, B),
/// meet anywhere but at the corners they share. The same face twice counts as meeting.
template <class Ids>
bool faces_meet(const Ids& a, const Eigen::Vector3d* A, const Ids& b, const Eigen::Vector3d* B) {
  int shared = 0, ia[3], ib[3];
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      if (a[i] == b[j]) ia[shared] = i, ib[shared] = j, ++shared;
  if (shared == 3) return true;
  const double* pa[3];
  const double* pb[3];
  if (shared == 0) {
    for (int k = 0; k < 3; ++k) pa[k] = A[k].data(), pb[k] = B[k].data();
    return triangles_intersect(pa, pb);
  }
  // Shared corners first, in the same order, then the others.
  int oa[3], ob[3];
  for (int s = 0; s < shared; ++s) oa[s] = ia[s], ob[s] = ib[s];
  for (int k = 0, m = shared; k < 3; ++k)
    if (std::find(ia, ia + shared, k) == ia + shared) oa[m++] = k;
  for (int k = 0, m = shared; k < 3; ++k)
    if (std::find(ib, ib + shared, k) == ib + shared) ob[m++] = k;
  for (int k = 0; k < 3; ++k) pa[k] = A[oa[k]].data(), pb[k] = B[ob[k]].data();
  return adjacent_triangles_overlap(pa, pb, shared);
}

}  // namespace cagelab::cage_gen
