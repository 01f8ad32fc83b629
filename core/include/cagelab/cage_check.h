#pragma once
/// Checks a cage before binding: closed, manifold, consistently and outward oriented, degenerate
/// faces; and how many character vertices lie outside it (generalized winding number,
/// Jacobson, Kavan, Sorkine-Hornung 2013, with the solid angle of van Oosterom and Strackee 1983).
///
///   CageReport r = check_cage(cage);
///   if (r.orientation == CageOrientation::Inward) flip_orientation(cage);
///   long outside = count_outside(character.V, cage);
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>
#include <thread>
#include <vector>

#include "precompiled.h"
#include "closest_point.h"
#include "coords/parallel_blocks.h"
#include "mesh.h"

namespace cagelab {

enum class CageOrientation { Outward, Inward, Unknown };

struct CageReport {
  long vertices = 0;
  long faces = 0;                  ///< polygons: triangles and quads (mesh.h), a quad counted once
  long quads = 0;                  ///< of which quads
  long edges = 0;                  ///< distinct undirected edges (a quad's diagonal is not one)
  long boundary_edges = 0;         ///< edges with exactly one face
  long non_manifold_edges = 0;     ///< edges with more than two faces
  long non_manifold_vertices = 0;  ///< vertices whose faces form more than one fan
  long inconsistent_edges = 0;     ///< two-face edges traversed in the same direction by both faces
  long degenerate_faces = 0;       ///< (near) zero area relative to the bbox diagonal², or repeated corners
                                   ///< (a quad when either of its triangles is)
  long unreferenced_vertices = 0;  ///< vertices used by no face
  bool closed = false;             ///< every edge shared by exactly two faces
  bool manifold = false;           ///< no non-manifold edge or vertex
  bool consistently_oriented = false;
  double signed_volume = 0;  ///< > 0 when the faces are counter-clockwise seen from outside
  CageOrientation orientation = CageOrientation::Unknown;

  /// Good enough to bind against: closed, manifold, consistent, outward, no degenerate face.
  bool ok() const {
    return vertices > 0 && faces > 0 && closed && manifold && consistently_oriented &&
           orientation == CageOrientation::Outward && degenerate_faces == 0;
  }
};

/// Face area below this fraction of the squared bbox diagonal counts as degenerate.
constexpr double kDegenerateAreaRatio = 1e-14;

namespace cage_detail {

/// Axis-aligned bounds and centroid of a point set (#V×3, not empty). Plain loops: GCC 12 warns
/// spuriously about Eigen's vectorised column-wise reductions with AVX-512.
inline void bounds(const Eigen::MatrixXd& V, Eigen::RowVector3d& lo, Eigen::RowVector3d& hi,
                   Eigen::RowVector3d* mean = nullptr) {
  lo = hi = V.row(0);
  Eigen::RowVector3d sum = Eigen::RowVector3d::Zero();
  for (long i = 0; i < V.rows(); ++i)
    for (int d = 0; d < 3; ++d) {
      lo(d) = std::min(lo(d), V(i, d));
      hi(d) = std::max(hi(d), V(i, d));
      sum(d) += V(i, d);
    }
  if (mean) *mean = sum / static_cast<double>(V.rows());
}

}  // namespace cage_detail

namespace cage_detail {

/// Edge and vertex counts of the triangles F (#F×3, indices in [0, nv)), the topology part of a
/// CageReport (edges, boundary, non-manifold and inconsistent edges, non-manifold and unreferenced
/// vertices), counted on `threads` threads (0 = all).
///
/// Each vertex v is handled alone, from the faces around it (a vertex-to-corner table built by one
/// counting sort): its half-edges grouped by their other end x give the edges (v, x), counted at
/// v < x; an edge of exactly two faces joins the two corners at v, and a vertex whose corners form
/// more than one group is non-manifold. A half-edge of a repeated corner (u == w) is no edge, and a
/// corner that no edge joins is a fan of its own.
inline void count_topology(const Eigen::MatrixXi& F, long nv, int threads, CageReport& r) {
  const long nf = F.rows();
  // Corners (3f + k) of each vertex, in increasing order: offsets into `corners`.
  std::vector<long> first(static_cast<size_t>(nv + 1), 0);
  for (long f = 0; f < nf; ++f)
    for (int k = 0; k < 3; ++k) ++first[static_cast<size_t>(F(f, k)) + 1];
  for (long v = 0; v < nv; ++v) first[static_cast<size_t>(v + 1)] += first[static_cast<size_t>(v)];
  std::vector<int> corners(static_cast<size_t>(3 * nf));
  {
    std::vector<long> fill(first.begin(), first.end() - 1);
    for (long f = 0; f < nf; ++f)
      for (int k = 0; k < 3; ++k)
        corners[static_cast<size_t>(fill[static_cast<size_t>(F(f, k))]++)] = static_cast<int>(3 * f + k);
  }

  struct Counts {
    long edges = 0, boundary = 0, non_manifold = 0, inconsistent = 0, bow_ties = 0, unused = 0;
  };
  struct Side {
    int x;       // the edge's other end
    int corner;  // local index (in v's corner list) of v's first corner in the face
    bool out;    // the face traverses v -> x
  };
  const int nt = std::max(1, resolve_thread_count(threads));
  std::vector<Counts> counts(static_cast<size_t>(nt));
  parallel_blocks(nv, 4096, nt, {}, [&](long v0, long v1, int worker) {
    Counts& c = counts[static_cast<size_t>(worker)];
    std::vector<Side> sides;
    std::vector<int> parent;
    for (long v = v0; v < v1; ++v) {
      const long b = first[static_cast<size_t>(v)], m = first[static_cast<size_t>(v + 1)] - b;
      if (m == 0) {
        ++c.unused;
        continue;
      }
      sides.clear();
      parent.resize(static_cast<size_t>(m));
      for (long i = 0; i < m; ++i) parent[static_cast<size_t>(i)] = static_cast<int>(i);
      for (long i = 0; i < m; ++i) {
        const int corner = corners[static_cast<size_t>(b + i)];
        const long f = corner / 3;
        if (i > 0 && corners[static_cast<size_t>(b + i - 1)] / 3 == f) continue;  // the face again (repeated corner)
        for (int k = 0; k < 3; ++k) {                                             // the face's half-edges at v
          const int u = F(f, k), w = F(f, (k + 1) % 3);
          if (u == w || (u != v && w != v)) continue;
          sides.push_back({u == v ? w : u, static_cast<int>(i), u == v});
        }
      }
      std::sort(sides.begin(), sides.end(), [](const Side& p, const Side& q) { return p.x < q.x; });
      const auto find = [&](int x) {
        while (parent[static_cast<size_t>(x)] != x)
          x = parent[static_cast<size_t>(x)] = parent[static_cast<size_t>(parent[static_cast<size_t>(x)])];
        return x;
      };
      for (size_t i = 0; i < sides.size();) {
        size_t j = i;
        while (j < sides.size() && sides[j].x == sides[i].x) ++j;
        const size_t n = j - i;
        if (sides[i].x > v) {
          ++c.edges;
          if (n == 1)
            ++c.boundary;
          else if (n > 2)
            ++c.non_manifold;
          else if (sides[i].out == sides[i + 1].out)
            ++c.inconsistent;
        }
        if (n == 2) {
          const int p = find(sides[i].corner), q = find(sides[i + 1].corner);
          if (p != q) parent[static_cast<size_t>(std::max(p, q))] = std::min(p, q);
        }
        i = j;
      }
      int fans = 0;
      for (long i = 0; i < m; ++i) fans += find(static_cast<int>(i)) == i;
      c.bow_ties += fans > 1;
    }
  });
  for (const Counts& c : counts) {
    r.edges += c.edges;
    r.boundary_edges += c.boundary;
    r.non_manifold_edges += c.non_manifold;
    r.inconsistent_edges += c.inconsistent;
    r.non_manifold_vertices += c.bow_ties;
    r.unreferenced_vertices += c.unused;
  }
}

}  // namespace cage_detail

/// Checks the topology and orientation of a cage (cage.V #C×3, cage.F #CF×3, its quads as mesh.h
/// keeps them) on `threads` threads (0 = all): the report that `cagelab info`, the viewer, the
/// Python module and every binding read.
CAGELAB_INLINE CageReport check_cage(const Mesh& cage, int threads = 0);

/// One line for logs and panels, e.g.
/// "118 vertices, 232 faces: closed, manifold, consistently oriented, outward".
inline std::string cage_report_summary(const CageReport& r) {
  std::string s = std::to_string(r.vertices) + " vertices, " + std::to_string(r.faces) + " faces";
  if (r.quads) s += " (" + std::to_string(r.quads) + " quads, " + std::to_string(r.faces - r.quads) + " triangles)";
  s += ": ";
  if (r.vertices == 0 || r.faces == 0) return s + "empty";
  s += r.closed ? "closed" : "open (" + std::to_string(r.boundary_edges) + " boundary edges)";
  if (r.manifold)
    s += ", manifold";
  else
    s += ", non-manifold (" + std::to_string(r.non_manifold_edges) + " edges, " +
         std::to_string(r.non_manifold_vertices) + " vertices)";
  s += r.consistently_oriented ? ", consistently oriented"
                               : ", inconsistently oriented (" + std::to_string(r.inconsistent_edges) + " edges)";
  switch (r.orientation) {
    case CageOrientation::Outward:
      s += ", outward";
      break;
    case CageOrientation::Inward:
      s += ", inward (flip it)";
      break;
    default:
      s += ", orientation unknown";
      break;
  }
  if (r.degenerate_faces) s += ", " + std::to_string(r.degenerate_faces) + " degenerate faces";
  if (r.unreferenced_vertices) s += ", " + std::to_string(r.unreferenced_vertices) + " unused vertices";
  return s;
}

/// Reverses every face (swaps the last two corners of a triangle; a quad (a, b, c, d) becomes
/// (a, d, c, b), its two triangles swapping rows): inward becomes outward.
inline void flip_orientation(Mesh& m) {
  if (!quad_layout_error(m).empty()) forget_quads(m);  // quads that do not match F: keep only F
  if (m.F.cols() == 3) m.F.col(1).swap(m.F.col(2));
  for (Eigen::Index q = 0; q < m.Q.rows(); ++q) {
    std::swap(m.Q(q, 1), m.Q(q, 3));
    m.F.row(m.QF(q)).swap(m.F.row(m.QF(q) + 1));
  }
}

namespace cage_detail {

/// Half the solid angle of triangle (a, b, c) seen from the origin, as the two arguments of atan2
/// (van Oosterom & Strackee): tan(Ω/2) = a·(b×c) / (|a||b||c| + (a·b)|c| + (a·c)|b| + (b·c)|a|).
inline void solid_angle_terms(double ax, double ay, double az, double bx, double by, double bz, double cx, double cy,
                              double cz, double& num, double& den) {
  const double la = std::sqrt(ax * ax + ay * ay + az * az);
  const double lb = std::sqrt(bx * bx + by * by + bz * bz);
  const double lc = std::sqrt(cx * cx + cy * cy + cz * cz);
  num = ax * (by * cz - bz * cy) + ay * (bz * cx - bx * cz) + az * (bx * cy - by * cx);
  den = la * lb * lc + (ax * bx + ay * by + az * bz) * lc + (ax * cx + ay * cy + az * cz) * lb +
        (bx * cx + by * cy + bz * cz) * la;
}

/// atan2 to about 1e-6 rad, branch-free so the face loop vectorises; used for the fast pass only.
inline double fast_atan2(double y, double x) {
  const double ax = std::abs(x), ay = std::abs(y);
  const double mx = std::max(ax, ay), mn = std::min(ax, ay);
  const double t = mx > 0 ? mn / mx : 0.0;
  const double s = t * t;
  // Minimax polynomial for atan on [0, 1].
  double p = -0.0040540580;
  p = p * s + 0.0218612288;
  p = p * s - 0.0559098861;
  p = p * s + 0.0964200441;
  p = p * s - 0.1390853351;
  p = p * s + 0.1994653599;
  p = p * s - 0.3332985605;
  p = p * s + 0.9999993329;
  double r = p * t;
  r = ay > ax ? 1.5707963267948966 - r : r;
  r = x < 0 ? 3.141592653589793 - r : r;
  return y < 0 ? -r : r;
}

}  // namespace cage_detail

namespace cage_detail {

/// Squared distance from p to triangle (a, b, c).
inline double point_triangle_distance2(const Eigen::RowVector3d& p, const Eigen::RowVector3d& a,
                                       const Eigen::RowVector3d& b, const Eigen::RowVector3d& c) {
  double bary[3];
  return closest_point_on_triangle(p.transpose(), a.transpose(), b.transpose(), c.transpose(), bary);
}

}  // namespace cage_detail

/// Generalized winding number of the triangle soup (C #C×3, CF #CF×3) at p: 1 inside a closed
/// outward surface, 0 outside, fractional for open surfaces. Sum of signed solid angles / 4π.
inline double winding_number(const Eigen::MatrixXd& C, const Eigen::MatrixXi& CF, const Eigen::RowVector3d& p) {
  double sum = 0;
  for (long f = 0; f < CF.rows(); ++f) {
    const Eigen::RowVector3d a = C.row(CF(f, 0)) - p, b = C.row(CF(f, 1)) - p, c = C.row(CF(f, 2)) - p;
    double num, den;
    cage_detail::solid_angle_terms(a.x(), a.y(), a.z(), b.x(), b.y(), b.z(), c.x(), c.y(), c.z(), num, den);
    // A point in the triangle's plane: 0 outside the triangle; on it, the face itself contributes
    // nothing (atan2(±0, den < 0) would pick ±2π by the sign of a zero), so a point on a closed
    // surface's face gets 1/2.
    if (num != 0) sum += 2.0 * std::atan2(num, den);
  }
  return sum / (4.0 * 3.141592653589793);
}

/// Counts the points of V (#V×3) with winding number < 0.5 with respect to `cage`, i.e. outside it,
/// on `threads` threads (0 = all hardware threads). The indices of those points go to `outside` (in
/// increasing order) when given. Points on the cage surface (to 1e-10 of its diagonal) count as
/// inside. A cage with invalid face indices counts every point as outside.
///
/// For a closed, consistently oriented cage the winding number is an integer away from the surface
/// and is computed as the signed count of crossings of a ray (in a generic direction) with the cage:
/// no square roots or trigonometry, so the face loop vectorises. Points whose ray passes near an edge
/// or that lie near the surface, and every point of an open cage, use the solid-angle sum instead.
CAGELAB_INLINE long count_outside(const Eigen::MatrixXd& V, const Mesh& cage, std::vector<int>* outside = nullptr,
                                  int threads = 0);

// Definitions: here in the header-only core, compiled once by core/precompiled/ when
// CAGELAB_PRECOMPILED (precompiled.h).
#if !defined(CAGELAB_PRECOMPILED) || defined(CAGELAB_COMPILE_CAGE_CHECK)

CAGELAB_INLINE CageReport check_cage(const Mesh& cage, int threads) {
  CageReport r;
  const Eigen::MatrixXd& V = cage.V;
  const Eigen::MatrixXi& F = cage.F;
  r.vertices = V.rows();
  r.faces = F.rows();
  if (V.rows() == 0 || F.rows() == 0 || V.cols() != 3 || F.cols() != 3) return r;
  const long nf = F.rows();
  const long nv = V.rows();
  if ((F.array() < 0).any() || (F.array() >= nv).any()) return r;  // invalid mesh: nothing else is meaningful
  cage_detail::count_topology(F, nv, threads, r);

  // Degenerate faces and signed volume (about the centroid, for accuracy far from the origin).
  Eigen::RowVector3d lo, hi, o;
  cage_detail::bounds(V, lo, hi, &o);
  const double diag = (hi - lo).norm();
  double vol6 = 0;
  // The checks run on the polygons: a quad's two triangles count as one face, its diagonal as no edge.
  const Eigen::VectorXi quad_of =
      quad_layout_error(cage).empty() ? face_quads(cage) : Eigen::VectorXi::Constant(nf, -1);
  std::vector<char> quad_degenerate(static_cast<size_t>(cage.Q.rows()), 0);
  for (long f = 0; f < nf; ++f) {
    const Eigen::RowVector3d a = V.row(F(f, 0)) - o, b = V.row(F(f, 1)) - o, c = V.row(F(f, 2)) - o;
    const double area2 = (b - a).cross(c - a).norm();
    const bool degenerate = F(f, 0) == F(f, 1) || F(f, 1) == F(f, 2) || F(f, 0) == F(f, 2) ||
                            !(0.5 * area2 > kDegenerateAreaRatio * diag * diag);
    if (quad_of(f) >= 0)
      quad_degenerate[static_cast<size_t>(quad_of(f))] |= degenerate;
    else
      r.degenerate_faces += degenerate;
    vol6 += a.dot(b.cross(c));
  }
  for (char d : quad_degenerate) r.degenerate_faces += d;
  if (quad_of.size() > 0 && (quad_of.array() >= 0).any()) {
    r.quads = cage.Q.rows();
    r.faces -= r.quads;
    r.edges -= r.quads;
  }
  r.signed_volume = vol6 / 6.0;
  r.closed = r.boundary_edges == 0 && r.non_manifold_edges == 0;
  r.manifold = r.non_manifold_edges == 0 && r.non_manifold_vertices == 0;
  r.consistently_oriented = r.inconsistent_edges == 0 && r.non_manifold_edges == 0;
  // The sign of the volume is meaningful only for a consistently oriented surface.
  const double vol_tol = 1e-12 * diag * diag * diag;
  if (r.consistently_oriented && std::abs(r.signed_volume) > vol_tol)
    r.orientation = r.signed_volume > 0 ? CageOrientation::Outward : CageOrientation::Inward;
  return r;
}

CAGELAB_INLINE long count_outside(const Eigen::MatrixXd& V, const Mesh& cage, std::vector<int>* outside, int threads) {
  const long n = V.rows();
  if (outside) outside->clear();
  if (n == 0) return 0;
  const Eigen::MatrixXd& C = cage.V;
  const Eigen::MatrixXi& CF = cage.F;
  const long nf = CF.rows();
  bool valid = nf > 0 && C.rows() > 0 && C.cols() == 3 && CF.cols() == 3 && V.cols() == 3;
  for (long f = 0; valid && f < nf; ++f)
    for (int k = 0; k < 3; ++k)
      if (CF(f, k) < 0 || CF(f, k) >= C.rows()) valid = false;
  std::vector<char> out_flag(static_cast<size_t>(n), 1);
  if (valid) {
    const CageReport report = check_cage(cage);
    const bool use_rays = report.closed && report.consistently_oriented;
    // A fixed, generic rotation so that the +x ray is not aligned with the axis-parallel edges that
    // hand-made cages are full of. Coordinates are taken about the cage's centre for precision.
    Eigen::RowVector3d lo, hi;
    cage_detail::bounds(C, lo, hi);
    const Eigen::RowVector3d centre = 0.5 * (lo + hi);
    const double diag = (hi - lo).norm();
    const Eigen::Matrix3d R =
        Eigen::AngleAxisd(0.9273, Eigen::Vector3d(0.2672612419124244, 0.5345224838248488, 0.8017837257372732))
            .toRotationMatrix();
    // Structure of arrays of the (rotated) cage triangles: T[(3k + d) * nf + f] = corner k, coordinate d.
    std::vector<double> T(static_cast<size_t>(9 * nf));
    for (long f = 0; f < nf; ++f)
      for (int k = 0; k < 3; ++k) {
        const Eigen::Vector3d q = R * (C.row(CF(f, k)) - centre).transpose();
        for (int d = 0; d < 3; ++d) T[static_cast<size_t>((3 * k + d) * nf + f)] = use_rays ? q(d) : C(CF(f, k), d);
      }
    const double pad = 1e-9 * diag;
    const double eps2 = 1e-10 * diag * diag;         // edge functions are areas
    const double eps3 = 1e-10 * diag * diag * diag;  // the hit test is a volume
    // The slow path for unclear points: a point on the cage surface (to 1e-10 of the diagonal) is
    // inside, whatever the winding number there (1/2 on a face, less on an edge or a corner).
    const double on_surface2 = (1e-10 * diag) * (1e-10 * diag);
    auto exact_outside = [&](long i) {
      const Eigen::RowVector3d p = V.row(i);
      for (long f = 0; f < nf; ++f)
        if (cage_detail::point_triangle_distance2(p, C.row(CF(f, 0)), C.row(CF(f, 1)), C.row(CF(f, 2))) <= on_surface2)
          return false;
      return winding_number(C, CF, p) < 0.5;
    };
    auto classify = [&](long i) -> bool {
      const Eigen::RowVector3d p = V.row(i);
      if ((p.array() < lo.array() - pad).any() || (p.array() > hi.array() + pad).any()) return true;
      const double* t = T.data();
      if (!use_rays) {
        const double px = p.x(), py = p.y(), pz = p.z();
        double sum = 0;
#pragma omp simd reduction(+ : sum)
        for (long f = 0; f < nf; ++f) {
          double num, den;
          cage_detail::solid_angle_terms(t[f] - px, t[nf + f] - py, t[2 * nf + f] - pz, t[3 * nf + f] - px,
                                         t[4 * nf + f] - py, t[5 * nf + f] - pz, t[6 * nf + f] - px, t[7 * nf + f] - py,
                                         t[8 * nf + f] - pz, num, den);
          sum += num != 0 ? cage_detail::fast_atan2(num, den) : 0.0;
        }
        const double w = sum / (2.0 * 3.141592653589793);
        if (w > 0.51 + 1e-6 * static_cast<double>(nf)) return false;
        return exact_outside(i);  // also keeps points on an open cage's surface inside
      }
      const Eigen::Vector3d q = R * (p - centre).transpose();
      const double px = q.x(), py = q.y(), pz = q.z();
      double crossings = 0, unsure = 0;
#pragma omp simd reduction(+ : crossings, unsure)
      for (long f = 0; f < nf; ++f) {
        const double ax = t[f] - px, ay = t[nf + f] - py, az = t[2 * nf + f] - pz;
        const double bx = t[3 * nf + f] - px, by = t[4 * nf + f] - py, bz = t[5 * nf + f] - pz;
        const double cx = t[6 * nf + f] - px, cy = t[7 * nf + f] - py, cz = t[8 * nf + f] - pz;
        // Edge functions of the projection on the yz plane (twice the signed areas of the
        // sub-triangles opposite a, b, c): the ray hits the triangle when all three share a sign.
        const double ea = by * cz - bz * cy, eb = cy * az - cz * ay, ec = ay * bz - az * by;
        const double s = ea + eb + ec;
        const double emax = std::max(ea, std::max(eb, ec)), emin = std::min(ea, std::min(eb, ec));
        const bool inside = (emin > 0) | (emax < 0);
        // Hit point x (times s): positive when the crossing lies ahead of the point on the ray.
        const double h = ea * ax + eb * bx + ec * cx;
        const bool ahead = (h > 0) == (s > 0);
        crossings += (inside & ahead) ? (s > 0 ? 1.0 : -1.0) : 0.0;
        const double amin = std::min(std::abs(ea), std::min(std::abs(eb), std::abs(ec)));
        const bool near_edge = (amin < eps2) & !((emax > eps2) & (emin < -eps2));
        const bool near_face = inside & (std::abs(h) < eps3);
        unsure += (near_edge | near_face) ? 1.0 : 0.0;
      }
      if (unsure > 0) return exact_outside(i);
      return crossings < 0.5;
    };
    const int nt = std::max(1, threads > 0 ? threads : static_cast<int>(std::thread::hardware_concurrency()));
    const int used = static_cast<int>(std::min<long>(nt, std::max<long>(1, n * nf / 100000)));
    auto work = [&](int t) {
      const long i0 = n * t / used, i1 = n * (t + 1) / used;
      for (long i = i0; i < i1; ++i) out_flag[static_cast<size_t>(i)] = classify(i) ? 1 : 0;
    };
    if (used == 1) {
      work(0);
    } else {
      std::vector<std::thread> pool;
      for (int t = 0; t < used; ++t) pool.emplace_back(work, t);
      for (auto& th : pool) th.join();
    }
  }
  long count = 0;
  for (long i = 0; i < n; ++i) {
    if (out_flag[static_cast<size_t>(i)]) {
      ++count;
      if (outside) outside->push_back(static_cast<int>(i));
    }
  }
  return count;
}

#endif  // CAGELAB_COMPILE_CAGE_CHECK

}  // namespace cagelab
