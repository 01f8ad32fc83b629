#pragma once
/// A triangle mesh as libigl stores it: V (#V×3 double) vertex positions, F (#F×3 int) triangles,
/// zero-based, counter-clockwise seen from outside; optionally with the quads it was written with.
///
/// Quads (a cage's faces as a file wrote them): Q (#Q×4) holds each quad's corners in order, and F
/// holds every quad as the two triangles (a, b, c), (a, c, d) at rows QF(q) and QF(q) + 1. So F is
/// always the one consistent triangulation that every triangle-only algorithm uses, while quad-aware
/// ones (quad mean value, triquad Green) and the writers see the quads. A quad may be non-planar: it
/// stands for the bilinear patch (1−u)(1−v)a + u(1−v)b + uv c + (1−u)v d.
#include <Eigen/Core>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

namespace cagelab {

struct Mesh {
  Eigen::MatrixXd V;  ///< #V×3 positions
  Eigen::MatrixXi F;  ///< #F×3 triangle vertex indices
  /// True when the file held polygons with more than three corners that were split into triangles
  /// at load (fan split from each polygon's first corner, in file order).
  bool triangulated = false;
  /// Number of polygons in the file before splitting (== F.rows() when nothing was split).
  long polygon_count = 0;
  /// Polygons of more than four corners that were fan-split (quads are kept, see above).
  long large_polygons = 0;
  Eigen::MatrixXi Q = Eigen::MatrixXi(0, 4);  ///< #Q×4 quads as written (see above)
  Eigen::VectorXi QF = Eigen::VectorXi(0);    ///< #Q first row in F of each quad's two triangles

  long vertex_count() const { return static_cast<long>(V.rows()); }
  long face_count() const { return static_cast<long>(F.rows()); }
  long quad_count() const { return static_cast<long>(Q.rows()); }
  bool has_quads() const { return Q.rows() > 0; }
  bool empty() const { return V.rows() == 0 || F.rows() == 0; }
};

/// Empty when Q and QF describe quads of F as mesh.h says (each quad's triangles (a, b, c), (a, c, d)
/// at rows QF(q), QF(q) + 1, no row in two quads); otherwise what is wrong, naming the quad.
inline std::string quad_layout_error(const Mesh& m) {
  if (m.Q.rows() == 0) return {};
  if (m.Q.cols() != 4 || m.QF.size() != m.Q.rows()) return "quad matrices have the wrong shape";
  std::vector<char> used(static_cast<size_t>(m.F.rows()), 0);
  for (Eigen::Index q = 0; q < m.Q.rows(); ++q) {
    const int f = m.QF(q);
    const auto quad = [&] { return "quad " + std::to_string(q) + " "; };
    if (f < 0 || f + 1 >= m.F.rows()) return quad() + "points past the triangles";
    if (used[static_cast<size_t>(f)] || used[static_cast<size_t>(f + 1)]) return quad() + "shares a triangle";
    used[static_cast<size_t>(f)] = used[static_cast<size_t>(f + 1)] = 1;
    const int a = m.Q(q, 0), b = m.Q(q, 1), c = m.Q(q, 2), d = m.Q(q, 3);
    if (m.F(f, 0) != a || m.F(f, 1) != b || m.F(f, 2) != c || m.F(f + 1, 0) != a || m.F(f + 1, 1) != c ||
        m.F(f + 1, 2) != d)
      return quad() + "differs from its triangles";
  }
  return {};
}

/// For each row of F (#F), the quad it is half of, or -1.
inline Eigen::VectorXi face_quads(const Mesh& m) {
  Eigen::VectorXi q = Eigen::VectorXi::Constant(m.F.rows(), -1);
  for (Eigen::Index i = 0; i < m.Q.rows(); ++i) {
    const int f = m.QF(i);
    if (f >= 0 && f + 1 < m.F.rows()) q(f) = q(f + 1) = static_cast<int>(i);
  }
  return q;
}

/// One face of a polygonal (triangle and quad) cage: 3 or 4 corners, counter-clockwise from outside.
struct PolygonFace {
  int corners = 3;
  int v[4] = {0, 0, 0, 0};
  int quad = -1;           ///< row of Mesh::Q, or -1 for a triangle
  int first_triangle = 0;  ///< row of Mesh::F of the face (its first of two for a quad)
};

/// The faces of `m` as triangles and quads, in the order of F (a quad at its first triangle): the
/// faces that quad-aware coordinates integrate over, one face term each.
inline std::vector<PolygonFace> polygon_faces(const Mesh& m) {
  const Eigen::VectorXi fq = face_quads(m);
  std::vector<PolygonFace> out;
  out.reserve(static_cast<size_t>(m.F.rows() - m.Q.rows()));
  for (Eigen::Index f = 0; f < m.F.rows(); ++f) {
    PolygonFace p;
    p.first_triangle = static_cast<int>(f);
    if (fq(f) >= 0) {
      if (m.QF(fq(f)) != f) continue;  // the second half of a quad
      p.corners = 4;
      p.quad = fq(f);
      for (int k = 0; k < 4; ++k) p.v[k] = m.Q(fq(f), k);
    } else {
      for (int k = 0; k < 3; ++k) p.v[k] = m.F(f, k);
    }
    out.push_back(p);
  }
  return out;
}

/// The mesh of V (#V×3) and polygons of 3 or more corners (zero-based, not checked here): triangles as
/// they are, quads kept (Q, QF), larger polygons fan-split from their first corner.
inline Mesh polygon_mesh(Eigen::MatrixXd V, const std::vector<std::vector<int>>& polygons) {
  std::vector<int> tri, quad;
  bool split = false;
  long large = 0;
  for (const auto& p : polygons) {
    if (p.size() > 3) split = true;
    large += p.size() > 4;
    if (p.size() == 4) {
      quad.insert(quad.end(), p.begin(), p.end());
      quad.push_back(static_cast<int>(tri.size() / 3));
    }
    for (size_t k = 1; k + 1 < p.size(); ++k) tri.insert(tri.end(), {p[0], p[k], p[k + 1]});
  }
  Mesh m;
  m.V = std::move(V);
  m.F.resize(static_cast<Eigen::Index>(tri.size() / 3), 3);
  for (Eigen::Index f = 0; f < m.F.rows(); ++f)
    for (int c = 0; c < 3; ++c) m.F(f, c) = tri[static_cast<size_t>(3 * f + c)];
  m.Q.resize(static_cast<Eigen::Index>(quad.size() / 5), 4);
  m.QF.resize(m.Q.rows());
  for (Eigen::Index q = 0; q < m.Q.rows(); ++q) {
    for (int c = 0; c < 4; ++c) m.Q(q, c) = quad[static_cast<size_t>(5 * q + c)];
    m.QF(q) = quad[static_cast<size_t>(5 * q + 4)];
  }
  m.triangulated = split;
  m.polygon_count = static_cast<long>(polygons.size());
  m.large_polygons = large;
  return m;
}

/// The faces of `from` (F, Q, QF) on the positions V (#V×3, as many rows as `from` has vertices): a
/// pose of a mesh, to save or export.
inline Mesh with_positions(const Mesh& from, Eigen::MatrixXd V) {
  Mesh m;
  m.V = std::move(V);
  m.F = from.F;
  m.Q = from.Q;
  m.QF = from.QF;
  m.triangulated = from.triangulated;
  m.polygon_count = from.polygon_count;
  m.large_polygons = from.large_polygons;
  return m;
}

/// Drops the quads of `m`, keeping its triangles (F): what a consumer that only knows triangles sees.
inline void forget_quads(Mesh& m) {
  m.Q.resize(0, 4);
  m.QF.resize(0);
}

/// Axis-aligned bounding box of point sets (#V×3 each), by its corners. Empty (min above max) until
/// it holds a point.
struct BoundingBox {
  Eigen::RowVector3d min = Eigen::RowVector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::RowVector3d max = Eigen::RowVector3d::Constant(-std::numeric_limits<double>::infinity());

  bool empty() const { return !(min.array() <= max.array()).all(); }
  /// Grows the box to hold the rows of P (#P×3); an empty P changes nothing.
  void extend(const Eigen::MatrixXd& P) {
    if (P.rows() == 0) return;
    min = min.cwiseMin(P.colwise().minCoeff());
    max = max.cwiseMax(P.colwise().maxCoeff());
  }
  Eigen::RowVector3d centre() const { return 0.5 * (min + max); }
  /// Length of the diagonal; 0 when empty.
  double diagonal() const { return empty() ? 0.0 : (max - min).norm(); }
};

/// The bounding box of V (#V×3).
inline BoundingBox bounding_box(const Eigen::MatrixXd& V) {
  BoundingBox b;
  b.extend(V);
  return b;
}

/// The bounding box of A and B together (#A×3, #B×3), e.g. a character and its cage's pose.
inline BoundingBox bounding_box(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B) {
  BoundingBox b = bounding_box(A);
  b.extend(B);
  return b;
}

/// Axis-aligned bounding box diagonal length of a point set (#V×3); 0 for an empty set.
inline double bbox_diagonal(const Eigen::MatrixXd& V) {
  if (V.rows() == 0) return 0.0;
  return (V.colwise().maxCoeff() - V.colwise().minCoeff()).norm();
}

/// A closed UV sphere of radius 1 centred at the origin (generated scenes and tests): `rings` rings of
/// latitude from pole to pole, `segments` around, outward triangles, 2 + (rings − 1)·segments vertices;
/// each pole is a vertex of valence `segments`.
inline Mesh uv_sphere(int rings, int segments) {
  Mesh M;
  M.V.resize(2 + static_cast<Eigen::Index>(rings - 1) * segments, 3);
  M.V.row(0) << 0, 0, 1;
  for (int i = 1; i < rings; ++i)
    for (int j = 0; j < segments; ++j) {
      const double th = M_PI * i / rings, ph = 2 * M_PI * j / segments;
      M.V.row(1 + (i - 1) * segments + j) << std::sin(th) * std::cos(ph), std::sin(th) * std::sin(ph), std::cos(th);
    }
  const int south = static_cast<int>(M.V.rows()) - 1;
  M.V.row(south) << 0, 0, -1;
  const auto id = [&](int i, int j) { return 1 + (i - 1) * segments + j % segments; };
  std::vector<Eigen::Vector3i> T;
  for (int j = 0; j < segments; ++j) T.emplace_back(0, id(1, j), id(1, j + 1));
  for (int i = 1; i < rings - 1; ++i)
    for (int j = 0; j < segments; ++j) {
      T.emplace_back(id(i, j), id(i + 1, j), id(i + 1, j + 1));
      T.emplace_back(id(i, j), id(i + 1, j + 1), id(i, j + 1));
    }
  for (int j = 0; j < segments; ++j) T.emplace_back(south, id(rings - 1, j + 1), id(rings - 1, j));
  M.F.resize(static_cast<Eigen::Index>(T.size()), 3);
  for (size_t i = 0; i < T.size(); ++i) M.F.row(static_cast<Eigen::Index>(i)) = T[i].transpose();
  M.polygon_count = M.F.rows();
  return M;
}

}  // namespace cagelab
