#pragma once
// Generated cages and characters shared by the coordinate tests: closed, outward-oriented triangle
// cages (a box, an icosphere, a bumpy non-convex sphere) and points inside them.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <initializer_list>
#include <map>
#include <random>
#include <utility>
#include <vector>

#include "cagelab/mesh.h"

namespace cagelab_test {

/// Unit icosahedron subdivided `levels` times, vertices on the unit sphere (10·4^k + 2 vertices).
inline cagelab::Mesh icosphere(int levels) {
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  std::vector<Eigen::Vector3d> P = {{-1, t, 0},  {1, t, 0},  {-1, -t, 0}, {1, -t, 0}, {0, -1, t},  {0, 1, t},
                                    {0, -1, -t}, {0, 1, -t}, {t, 0, -1},  {t, 0, 1},  {-t, 0, -1}, {-t, 0, 1}};
  std::vector<Eigen::Vector3i> T = {{0, 11, 5},  {0, 5, 1},  {0, 1, 7},  {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
                                    {11, 10, 2}, {10, 7, 6}, {7, 1, 8},  {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
                                    {3, 8, 9},   {4, 9, 5},  {2, 4, 11}, {6, 2, 10}, {8, 6, 7},   {9, 8, 1}};
  for (auto& p : P) p.normalize();
  for (int s = 0; s < levels; ++s) {
    std::map<std::pair<int, int>, int> mid;
    std::vector<Eigen::Vector3i> T2;
    auto m = [&](int a, int b) {
      const auto key = std::minmax(a, b);
      const auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      P.push_back((P[static_cast<size_t>(a)] + P[static_cast<size_t>(b)]).normalized());
      return mid[key] = static_cast<int>(P.size()) - 1;
    };
    for (const auto& f : T) {
      const int a = m(f[0], f[1]), b = m(f[1], f[2]), c = m(f[2], f[0]);
      T2.push_back({f[0], a, c});
      T2.push_back({f[1], b, a});
      T2.push_back({f[2], c, b});
      T2.push_back({a, b, c});
    }
    T = T2;
  }
  cagelab::Mesh M;
  M.V.resize(static_cast<Eigen::Index>(P.size()), 3);
  M.F.resize(static_cast<Eigen::Index>(T.size()), 3);
  for (size_t i = 0; i < P.size(); ++i) M.V.row(static_cast<Eigen::Index>(i)) = P[i].transpose();
  for (size_t i = 0; i < T.size(); ++i) M.F.row(static_cast<Eigen::Index>(i)) = T[i].transpose();
  M.polygon_count = M.F.rows();
  return M;
}

/// A non-convex cage: an icosphere whose radius varies by ±amp (faces seen from behind from inside).
inline cagelab::Mesh bumpy_sphere(int levels, double amp = 0.3) {
  cagelab::Mesh M = icosphere(levels);
  for (Eigen::Index i = 0; i < M.V.rows(); ++i)
    M.V.row(i) *= 1.0 + amp * std::sin(5.0 * M.V(i, 0)) * std::cos(3.0 * M.V(i, 1));
  return M;
}

/// The box [0,2]×[0,1]×[0,1.5] as 12 outward triangles.
inline cagelab::Mesh box() {
  cagelab::Mesh M;
  M.V.resize(8, 3);
  M.V << 0, 0, 0, 2, 0, 0, 2, 1, 0, 0, 1, 0, 0, 0, 1.5, 2, 0, 1.5, 2, 1, 1.5, 0, 1, 1.5;
  M.F.resize(12, 3);
  M.F << 0, 2, 1, 0, 3, 2, 4, 5, 6, 4, 6, 7, 0, 1, 5, 0, 5, 4, 1, 2, 6, 1, 6, 5, 2, 3, 7, 2, 7, 6, 3, 0, 4, 3, 4, 7;
  M.polygon_count = 12;
  return M;
}

/// The unit box [0,1]³, 8 corners (bit 0 = x, bit 1 = y, bit 2 = z), 12 outward triangles.
inline cagelab::Mesh unit_box() {
  cagelab::Mesh m;
  m.V.resize(8, 3);
  for (int i = 0; i < 8; ++i) m.V.row(i) << (i & 1), (i >> 1) & 1, (i >> 2) & 1;
  m.F.resize(12, 3);
  m.F << 0, 2, 3, 0, 3, 1,  // z = 0
      4, 5, 7, 4, 7, 6,     // z = 1
      0, 1, 5, 0, 5, 4,     // y = 0
      2, 6, 7, 2, 7, 3,     // y = 1
      0, 4, 6, 0, 6, 2,     // x = 0
      1, 3, 7, 1, 7, 5;     // x = 1
  return m;
}

/// A generic tetrahedron near the corner one (origin and the unit axes) with no face aligned with a grid:
/// outward counter-clockwise faces (0 2 1), (0 1 3), (0 3 2), (1 2 3).
inline cagelab::Mesh tet_cage() {
  cagelab::Mesh m;
  m.V.resize(4, 3);
  m.V << 0.03, -0.07, 0.01,  //
      1.1, 0.13, -0.05,      //
      0.17, 0.93, 0.09,      //
      -0.06, 0.21, 1.07;
  m.F.resize(4, 3);
  m.F << 0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3;
  return m;
}

/// A named cage of the suite the coordinate tests run over.
struct CageCase {
  const char* name;
  cagelab::Mesh cage;
};

/// The suite: the box (convex, long thin faces), an icosphere and a bumpy sphere (non-convex).
inline std::vector<CageCase> cages() {
  return {{"box", box()}, {"icosphere", icosphere(2)}, {"bumpy sphere", bumpy_sphere(2)}};
}

/// Generalized winding number of p (1 inside a closed outward cage, 0 outside).
inline double winding(const cagelab::Mesh& cage, const Eigen::Vector3d& p) {
  double w = 0;
  for (Eigen::Index f = 0; f < cage.F.rows(); ++f) {
    const Eigen::Vector3d a = cage.V.row(cage.F(f, 0)).transpose() - p;
    const Eigen::Vector3d b = cage.V.row(cage.F(f, 1)).transpose() - p;
    const Eigen::Vector3d c = cage.V.row(cage.F(f, 2)).transpose() - p;
    const double la = a.norm(), lb = b.norm(), lc = c.norm();
    w += 2.0 * std::atan2(a.dot(b.cross(c)), la * lb * lc + a.dot(b) * lc + a.dot(c) * lb + b.dot(c) * la);
  }
  return w / (4.0 * M_PI);
}

/// n random points strictly inside the cage (rejection sampling in its bounding box, away from it by
/// `margin` of the diagonal is not enforced: points may come arbitrarily close to the surface).
inline Eigen::MatrixXd points_inside(const cagelab::Mesh& cage, int n, unsigned seed = 7) {
  std::mt19937 rng(seed);
  const Eigen::RowVector3d lo = cage.V.colwise().minCoeff(), hi = cage.V.colwise().maxCoeff();
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Eigen::MatrixXd V(n, 3);
  for (int i = 0; i < n;) {
    const Eigen::Vector3d p(lo[0] + u(rng) * (hi[0] - lo[0]), lo[1] + u(rng) * (hi[1] - lo[1]),
                            lo[2] + u(rng) * (hi[2] - lo[2]));
    if (winding(cage, p) > 0.5) V.row(i++) = p.transpose();
  }
  return V;
}

/// 29 points (three full groups of eight and a partial one, for kernels that take several points at
/// once) in which every kind of point the kernels treat specially sits among ordinary interior ones: a
/// cage vertex, a point on an edge, one on a face, one 1e-7 (of the diagonal) inside an edge, one
/// outside the cage beyond a face, and one far away.
inline Eigen::MatrixXd mixed_points(const cagelab::Mesh& cage) {
  Eigen::MatrixXd X = points_inside(cage, 29, 11);
  const Eigen::RowVector3d a = cage.V.row(cage.F(0, 0)), b = cage.V.row(cage.F(0, 1)), c = cage.V.row(cage.F(0, 2));
  const Eigen::RowVector3d n = (b - a).cross(c - a).normalized();  // outward
  const double L = cagelab::bbox_diagonal(cage.V);
  X.row(2) = a;
  X.row(5) = 0.6 * a + 0.4 * b;
  X.row(9) = 0.2 * a + 0.3 * b + 0.5 * c;
  X.row(14) = 0.3 * a + 0.7 * c - 1e-7 * L * n;
  X.row(17) = (a + b + c) / 3.0 + 0.05 * L * n;
  X.row(27) = 3.0 * L * n;
  return X;
}

/// The cage with two more faces that repeat a vertex ((0, 0, 1) and (2, 3, 3)): no area, no weight.
inline cagelab::Mesh with_repeated_vertex_faces(const cagelab::Mesh& cage) {
  cagelab::Mesh m = cage;
  m.F.conservativeResize(cage.F.rows() + 2, 3);
  m.F.row(cage.F.rows()) << 0, 0, 1;
  m.F.row(cage.F.rows() + 1) << 2, 3, 3;
  return m;
}

/// The cage's vertices and the character scaled about the origin by `s`.
inline cagelab::Mesh scaled(cagelab::Mesh m, double s) {
  m.V *= s;
  return m;
}

/// Largest row distance between two #V×3 matrices.
/// Calls fn(X) (1×3) at points very close to every fifth face of `c`: four anchors (inside the face,
/// in its plane outside it, on an edge, on a vertex), each offset by h × the bbox diagonal for every h
/// of `offsets`, into the cage (-n), along the face's plane both ways, and also outward (+n) when
/// `outward` is set.
template <class Fn>
void for_each_near_face_point(const cagelab::Mesh& c, std::initializer_list<double> offsets, bool outward, Fn fn) {
  const double L = (c.V.colwise().maxCoeff() - c.V.colwise().minCoeff()).norm();
  for (Eigen::Index f = 0; f < c.F.rows(); f += 5) {
    const Eigen::RowVector3d a = c.V.row(c.F(f, 0)), b = c.V.row(c.F(f, 1)), cc = c.V.row(c.F(f, 2));
    const Eigen::RowVector3d n = (b - a).cross(cc - a).normalized();
    const Eigen::RowVector3d inplane = n.cross(b - a).normalized();
    const Eigen::RowVector3d anchors[4] = {0.2 * a + 0.3 * b + 0.5 * cc,  // on the face
                                           1.3 * a - 0.1 * b - 0.2 * cc,  // in its plane, outside
                                           0.6 * a + 0.4 * b,             // on an edge
                                           a};                            // on a vertex
    std::vector<Eigen::RowVector3d> dirs = {-n, inplane, -inplane};
    if (outward) dirs.push_back(n);
    for (const auto& p : anchors)
      for (double h : offsets)
        for (const Eigen::RowVector3d& dir : dirs) fn(Eigen::MatrixXd(p + h * L * dir));
  }
}

inline double max_row_distance(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B) {
  return (A - B).rowwise().norm().maxCoeff();
}

}  // namespace cagelab_test
