// Triquad Green coordinates (Thiery, Boubekeur 2022): Green's on triangle cages, rest reproduction and
// similarities on quad cages at every scale, agreement with brute-force quadrature of the bilinear
// patches, quads that change the deformation, a real quad cage, and failures that change nothing.
#include "cagelab/coords/triquad_green.h"

#include <Eigen/Geometry>
#include <catch2/catch.hpp>
#include <random>

#include "cagelab/io/read_obj.h"
#include "core/cage_fixtures.h"
#include "core/quad_fixtures.h"
#include "test_util.h"

using namespace cagelab;

namespace {

struct TriquadResult {
  Eigen::MatrixXd Phi, Psi;
  Status status;
};

TriquadResult triquad(const Eigen::MatrixXd& V, const Mesh& cage) {
  TriquadResult r;
  r.status = triquad_green_coordinates(V, cage, r.Phi, r.Psi);
  REQUIRE(r.status.ok);
  REQUIRE(r.Phi.rows() == V.rows());
  REQUIRE(r.Phi.cols() == cage.V.rows());
  REQUIRE(r.Psi.cols() == triquad_green_face_columns(cage));
  return r;
}

Eigen::MatrixXd deform(const TriquadResult& r, const Mesh& cage, const Eigen::MatrixXd& C_posed) {
  return r.Phi * C_posed + r.Psi * triquad_green_face_coefficients(cage, C_posed);
}

/// The quad cages of the tests: planar quads, non-planar quads on a bumpy sphere, and a twisted prism
/// of triangles and non-planar quads.
std::vector<cagelab_test::CageCase> quad_cages() {
  return {{"quad cube", cagelab_test::quad_cube(2)},
          {"bumpy quad sphere", cagelab_test::quad_sphere(2, 1.0, 0.25)},
          {"twisted prism", cagelab_test::quad_prism(0.6)}};
}

/// φ and ψ of one point by brute force, independently of the kernel: every quad cut into m×m cells in
/// (u, v), a 5-point Gauss rule per cell and direction, all in long double; triangles by green.h.
void brute_force(const Mesh& cage, const Eigen::Vector3d& xd, int m, Eigen::VectorXd& phi, Eigen::VectorXd& psi) {
  using R = long double;
  static const R gx[5] = {0.0469100770306680036L, 0.2307653449471584545L, 0.5L, 0.7692346550528415455L,
                          0.9530899229693319964L};
  static const R gw[5] = {0.1184634425280945438L, 0.2393143352496832340L, 0.2844444444444444444L,
                          0.2393143352496832340L, 0.1184634425280945438L};
  phi.setZero(cage.V.rows());
  psi.setZero(triquad_green_face_columns(cage));
  const R x[3] = {xd[0], xd[1], xd[2]};
  long col = 0;
  for (const PolygonFace& f : polygon_faces(cage)) {
    if (f.corners == 3) {
      // A triangle's terms from green.h's closed form for one face (long double).
      const GreenCage gc(cage.V, cage.F.row(f.first_triangle));
      double p3[3], om;
      green_detail::face_terms_long_double(gc, 0, xd.data(), psi[col], p3, om);
      for (int k = 0; k < 3; ++k) phi[f.v[k]] += p3[k];
      ++col;
      continue;
    }
    R P[4][3];
    for (int k = 0; k < 4; ++k)
      for (int d = 0; d < 3; ++d) P[k][d] = cage.V(f.v[k], d);
    R acc[8] = {};
    for (int i = 0; i < m; ++i)
      for (int j = 0; j < m; ++j)
        for (int a = 0; a < 5; ++a)
          for (int b = 0; b < 5; ++b) {
            const R u = (i + gx[a]) / m, v = (j + gx[b]) / m, w = gw[a] * gw[b] / (R(m) * m);
            const R B[4] = {(1 - u) * (1 - v), u * (1 - v), u * v, (1 - u) * v};
            R r[3], qu[3], qv[3];
            for (int d = 0; d < 3; ++d) {
              r[d] = B[0] * P[0][d] + B[1] * P[1][d] + B[2] * P[2][d] + B[3] * P[3][d] - x[d];
              qu[d] = (1 - v) * (P[1][d] - P[0][d]) + v * (P[2][d] - P[3][d]);
              qv[d] = (1 - u) * (P[3][d] - P[0][d]) + u * (P[2][d] - P[1][d]);
            }
            const R N[3] = {qu[1] * qv[2] - qu[2] * qv[1], qu[2] * qv[0] - qu[0] * qv[2],
                            qu[0] * qv[1] - qu[1] * qv[0]};
            const R ir = 1 / std::sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2]);
            const R fp = w * (r[0] * N[0] + r[1] * N[1] + r[2] * N[2]) * ir * ir * ir, fs = w * ir;
            for (int k = 0; k < 4; ++k) acc[k] += B[k] * fp, acc[4 + k] += B[k] * fs;
          }
    const R k4pi = 1 / (4 * R(M_PI));
    for (int k = 0; k < 4; ++k) {
      phi[f.v[k]] += static_cast<double>(acc[k] * k4pi);
      psi[col + k] = static_cast<double>(acc[4 + k] * k4pi);
    }
    col += 4;
  }
}

/// A random rotation.
Eigen::Matrix3d random_rotation(std::mt19937& rng) {
  std::normal_distribution<double> g;
  return Eigen::Quaterniond(g(rng), g(rng), g(rng), g(rng)).normalized().toRotationMatrix();
}

}  // namespace

TEST_CASE("Triquad Green: a cage of triangles gets Green coordinates exactly", "[coords]") {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> U(-0.15, 0.15);
  for (const auto& c : cagelab_test::cages()) {
    INFO(c.name);
    const Eigen::MatrixXd X = cagelab_test::mixed_points(c.cage);
    const TriquadResult t = triquad(X, c.cage);
    Eigen::MatrixXd Phi, Psi;
    REQUIRE(green_coordinates(X, c.cage.V, c.cage.F, Phi, Psi).ok);
    CHECK(cagelab_test::bit_equal(t.Phi, Phi));
    CHECK(cagelab_test::bit_equal(t.Psi, Psi));
    for (int pose = 0; pose < 3; ++pose) {
      Eigen::MatrixXd C = c.cage.V;
      for (Eigen::Index i = 0; i < C.size(); ++i) C.data()[i] += U(rng);
      const Eigen::MatrixXd g = Phi * C + Psi * green_face_terms(c.cage.V, C, c.cage.F);
      CHECK(cagelab_test::max_row_distance(deform(t, c.cage, C), g) <= 1e-14 * bbox_diagonal(C));
    }
  }
}

TEST_CASE("Triquad Green: rest reproduction, partition of unity and similarities on quad cages", "[coords][deform]") {
  std::mt19937 rng(11);
  for (const auto& c : quad_cages()) {
    for (const double s : {1e-3, 1.0, 1e3}) {
      INFO(c.name << " at scale " << s);
      const Mesh cage = cagelab_test::scaled(c.cage, s);
      const double diag = bbox_diagonal(cage.V);
      // Inside the fan split, shrunk towards the centre to be inside the bilinear patches too.
      const Eigen::MatrixXd X = 0.8 * cagelab_test::points_inside(cage, 40, 3);
      const TriquadResult t = triquad(X, cage);
      CHECK(t.status.warnings.empty());
      CHECK(cagelab_test::max_row_distance(deform(t, cage, cage.V), X) <= 1e-12 * diag);
      CHECK((t.Phi.rowwise().sum().array() - 1.0).abs().maxCoeff() <= 1e-12);
      // Rigid motion and uniform scale: the character follows (the stretch of the quads is exact here).
      const Eigen::Matrix3d Rm = random_rotation(rng);
      const double k = 1.7;
      const Eigen::RowVector3d shift(0.3 * s, -0.2 * s, 0.1 * s);
      const Eigen::MatrixXd C = (k * cage.V * Rm.transpose()).rowwise() + shift;
      const Eigen::MatrixXd expected = (k * X * Rm.transpose()).rowwise() + shift;
      CHECK(cagelab_test::max_row_distance(deform(t, cage, C), expected) <= 1e-12 * k * diag);
      const Eigen::MatrixXd moved = cage.V.rowwise() + shift;
      CHECK(cagelab_test::max_row_distance(deform(t, cage, moved), X.rowwise() + shift) <= 1e-12 * diag);
    }
  }
}

TEST_CASE("Triquad Green: the quad integrals agree with brute-force quadrature of the patches", "[coords]") {
  const Mesh cage = cagelab_test::quad_prism(0.6);  // two triangles and three non-planar quads
  Eigen::MatrixXd X(3, 3);
  X << 0.05, -0.1, 0.2, -0.3, 0.2, -0.4, 0.2, 0.25, 0.5;
  const TriquadResult t = triquad(X, cage);
  for (Eigen::Index i = 0; i < X.rows(); ++i) {
    INFO("point " << i);
    Eigen::VectorXd phi, psi;
    brute_force(cage, X.row(i).transpose(), 24, phi, psi);
    CHECK((t.Phi.row(i).transpose() - phi).cwiseAbs().maxCoeff() <= 1e-11);
    CHECK((t.Psi.row(i).transpose() - psi).cwiseAbs().maxCoeff() <= 1e-11);
  }
}

TEST_CASE("Triquad Green: quads change the deformation of a non-planar cage", "[coords][deform]") {
  const Mesh cage = cagelab_test::quad_sphere(2, 1.0, 0.25);
  Mesh split = cage;
  forget_quads(split);
  const Eigen::MatrixXd X = cagelab_test::points_inside(cage, 30, 9);
  const TriquadResult t = triquad(X, cage);
  Eigen::MatrixXd Phi, Psi;
  REQUIRE(green_coordinates(X, split.V, split.F, Phi, Psi).ok);
  Eigen::MatrixXd C = cage.V;
  for (Eigen::Index i = 0; i < C.rows(); ++i) C(i, 0) *= 1.0 + 0.4 * C(i, 1);  // a shear-like bend
  const Eigen::MatrixXd q = deform(t, cage, C), g = Phi * C + Psi * green_face_terms(split.V, C, split.F);
  const double diag = bbox_diagonal(C), diff = cagelab_test::max_row_distance(q, g);
  CHECK(diff >= 1e-3 * diag);  // the bilinear patches are honoured...
  CHECK(diff <= 0.1 * diag);   // ...and stay close to the fan split's deformation
}

TEST_CASE("Triquad Green: points on, near and outside a quad cage", "[coords]") {
  for (const auto& c : quad_cages()) {
    INFO(c.name);
    // A cage vertex, points on an edge and on or near a fan-split triangle, beyond a face, far away.
    const Eigen::MatrixXd X = cagelab_test::mixed_points(c.cage);
    TriquadResult t;
    t.status = triquad_green_coordinates(X, c.cage, t.Phi, t.Psi);
    REQUIRE(t.status.ok);
    REQUIRE(t.status.warnings.size() == 1);
    CHECK(t.status.warnings[0].find("of 29 character vertices lie outside") != std::string::npos);
    CHECK(cagelab_test::max_row_distance(deform(t, c.cage, c.cage.V), X) <= 1e-12 * bbox_diagonal(c.cage.V));
    CHECK((t.Phi.rowwise().sum().array() - 1.0).abs().maxCoeff() <= 1e-12);
    CHECK(t.Psi.allFinite());
  }
  // On the planar quad cube [-1, 1]³: exactly the points beyond a face and far away are outside, and
  // the extension is continuous through the face.
  const Mesh cube = cagelab_test::quad_cube(2);
  Eigen::MatrixXd X(5, 3);
  X << 0.3, 0.2, 1.2, 0.1, -1.5, 0.4, 4.0, 3.0, 5.0, 0.1, 0.2, 0.3, -0.5, 0.5, 0.9;
  const TriquadResult t = triquad(X, cube);
  REQUIRE(t.status.warnings.size() == 1);
  CHECK(t.status.warnings[0].rfind("3 of 5", 0) == 0);
  CHECK(cagelab_test::max_row_distance(deform(t, cube, cube.V), X) <= 1e-12 * bbox_diagonal(cube.V));
  Eigen::MatrixXd Y(2, 3);
  Y << 0.3, 0.2, 1.0 - 1e-7, 0.3, 0.2, 1.0 + 1e-7;
  const TriquadResult h = triquad(Y, cube);
  CHECK((h.Phi.row(0) - h.Phi.row(1)).cwiseAbs().maxCoeff() <= 1e-5);
  CHECK((h.Psi.row(0) - h.Psi.row(1)).cwiseAbs().maxCoeff() <= 1e-5);
}

TEST_CASE("Triquad Green: a real quad cage reproduces its character and follows its pose", "[coords][deform]") {
  CAGELAB_REQUIRE_SHARED_DATA();
  Mesh character, cage, posed;
  const std::string dir = cagelab_test::shared_data("manhead/");
  if (!read_obj(dir + "ManHead.obj", character).ok || !read_obj(dir + "ManHead_Cage.obj", cage).ok ||
      !read_obj(dir + "ManHead_Cage_Deformed.obj", posed).ok)
    CAGELAB_SKIP(dir << " lacks the ManHead files");
  REQUIRE(cage.has_quads());
  Eigen::MatrixXd X(character.V.rows() / 40, 3);  // every 40th vertex: enough to see the whole head
  for (Eigen::Index i = 0; i < X.rows(); ++i) X.row(i) = character.V.row(40 * i);
  const TriquadResult t = triquad(X, cage);
  const double diag = bbox_diagonal(cage.V);
  CHECK(cagelab_test::max_row_distance(deform(t, cage, cage.V), X) <= 1e-12 * diag);
  const Eigen::MatrixXd q = deform(t, cage, posed.V);
  CHECK(q.allFinite());
  Mesh split = cage;
  forget_quads(split);
  Eigen::MatrixXd Phi, Psi;
  REQUIRE(green_coordinates(X, split.V, split.F, Phi, Psi).ok);
  const Eigen::MatrixXd g = Phi * posed.V + Psi * green_face_terms(split.V, posed.V, split.F);
  CHECK(cagelab_test::max_row_distance(q, g) <= 0.05 * diag);
}

TEST_CASE("Triquad Green: a degenerate quad fails with its corners named and changes nothing", "[coords]") {
  Mesh cage = cagelab_test::quad_cube(1);
  cage.V.row(cage.Q(2, 1)) = cage.V.row(cage.Q(2, 0));  // a collapsed edge: the normal vanishes at a corner
  const Eigen::MatrixXd X = Eigen::MatrixXd::Zero(3, 3);
  Eigen::MatrixXd Phi = Eigen::MatrixXd::Constant(2, 2, 7.0), Psi = Phi;
  const Status s = triquad_green_coordinates(X, cage, Phi, Psi);
  CHECK_FALSE(s.ok);
  const std::string corners = std::to_string(cage.Q(2, 0)) + " " + std::to_string(cage.Q(2, 1)) + " " +
                              std::to_string(cage.Q(2, 2)) + " " + std::to_string(cage.Q(2, 3));
  CHECK(s.message.find("quad 2 (corners " + corners + ")") != std::string::npos);
  CHECK(s.message.find("degenerate") != std::string::npos);
  CHECK(cagelab_test::bit_equal(Phi, Eigen::MatrixXd::Constant(2, 2, 7.0)));
  CHECK(cagelab_test::bit_equal(Psi, Eigen::MatrixXd::Constant(2, 2, 7.0)));
}

TEST_CASE("Triquad Green: empty input and cancelling fail and change nothing", "[coords]") {
  const Mesh cage = cagelab_test::quad_sphere(2, 1.0, 0.2);
  const Eigen::MatrixXd X = cagelab_test::points_inside(cage, 300, 4);
  Eigen::MatrixXd Phi = Eigen::MatrixXd::Constant(2, 2, 7.0), Psi = Phi;
  const Eigen::MatrixXd keep = Phi;
  Status s = triquad_green_coordinates(X, cage, Phi, Psi, [](double f) { return f < 0.3; });
  CHECK_FALSE(s.ok);
  CHECK(s.message == "cancelled");
  s = triquad_green_coordinates(Eigen::MatrixXd(0, 3), cage, Phi, Psi);
  CHECK_FALSE(s.ok);
  s = triquad_green_coordinates(X, Mesh{}, Phi, Psi);
  CHECK_FALSE(s.ok);
  CHECK(cagelab_test::bit_equal(Phi, keep));
  CHECK(cagelab_test::bit_equal(Psi, keep));
}

TEST_CASE("Triquad Green: face columns follow polygon_faces", "[coords]") {
  const Mesh prism = cagelab_test::quad_prism(0.3);
  CHECK(triquad_green_face_columns(prism) == 2 + 3 * 4);
  // At rest the coefficients are the triangles' unit normals and the quads' corner normals.
  const Eigen::MatrixXd S = triquad_green_face_coefficients(prism, prism.V);
  long col = 0;
  for (const PolygonFace& f : polygon_faces(prism)) {
    if (f.corners == 3) {
      const Eigen::Vector3d a = prism.V.row(f.v[0]), b = prism.V.row(f.v[1]), c = prism.V.row(f.v[2]);
      CHECK((S.row(col).transpose() - (b - a).cross(c - a).normalized()).norm() <= 1e-15);
      ++col;
      continue;
    }
    for (int k = 0; k < 4; ++k) {
      const Eigen::Vector3d p = prism.V.row(f.v[k]), next = prism.V.row(f.v[(k + 1) % 4]),
                            prev = prism.V.row(f.v[(k + 3) % 4]);
      CHECK((S.row(col + k).transpose() - (next - p).cross(prev - p)).norm() <= 1e-14);
    }
    col += 4;
  }
  CHECK(col == S.rows());
}
