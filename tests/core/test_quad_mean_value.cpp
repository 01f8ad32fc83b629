// Quad mean value coordinates (Thiery, Memari, Boubekeur 2018): MVC exactly on triangle cages;
// partition of unity, linear precision and the values on the cage at three scales; positivity in a
// convex cage; agreement with an independent long-double quadrature; a real quad cage; bad input.
#include "cagelab/coords/quad_mean_value.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <catch2/catch.hpp>
#include <string>
#include <vector>

#include "cagelab/io/read_mesh.h"
#include "core/cage_fixtures.h"
#include "core/quad_fixtures.h"
#include "test_skip.h"
#include "test_util.h"

using namespace cagelab;

namespace {

Eigen::MatrixXd qmvc_weights(const Eigen::MatrixXd& V, const Mesh& cage) {
  Eigen::MatrixXd W;
  const Status s = quad_mean_value_coordinates(V, cage, W);
  INFO(s.message);
  REQUIRE(s.ok);
  REQUIRE(W.rows() == V.rows());
  REQUIRE(W.cols() == cage.V.rows());
  return W;
}

/// The quad cages of the suite: planar quads (a cube), non-planar ones (a bumpy sphere), and a prism of
/// triangles and twisted quads.
struct QmvcCase {
  const char* name;
  Mesh cage;
};
std::vector<QmvcCase> qmvc_cages() {
  Mesh turned = cagelab_test::quad_cube(3);  // planar quads in no coordinate plane, off the origin
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  turned.V = (turned.V * R.transpose()).rowwise() + Eigen::RowVector3d(3.1, -2.2, 5.3);
  return {{"cube", cagelab_test::quad_cube(3)},
          {"turned cube", turned},
          {"bumpy sphere", cagelab_test::quad_sphere(3, 1.0, 0.2)},
          {"twisted prism", cagelab_test::quad_prism(0.5)}};
}

/// The patch of quad q at (u, v).
Eigen::RowVector3d qmvc_patch(const Mesh& cage, long q, double u, double v) {
  const auto p = [&](int k) { return Eigen::RowVector3d(cage.V.row(cage.Q(q, k))); };
  return (1 - u) * (1 - v) * p(0) + u * (1 - v) * p(1) + u * v * p(2) + (1 - u) * v * p(3);
}

/// The bilinear basis of quad q at (u, v) as a row of #C weights.
Eigen::RowVectorXd qmvc_bilinear(const Mesh& cage, long q, double u, double v) {
  Eigen::RowVectorXd w = Eigen::RowVectorXd::Zero(cage.V.rows());
  const double phi[4] = {(1 - u) * (1 - v), u * (1 - v), u * v, (1 - u) * v};
  for (int k = 0; k < 4; ++k) w[cage.Q(q, k)] += phi[k];
  return w;
}

/// Inside points, with special ones among them: a cage vertex, points on quad edges and inside quads, a
/// point 1e-7 of the diagonal inside a quad, on a triangle when the cage has one.
Eigen::MatrixXd qmvc_mixed_points(const Mesh& cage) {
  Eigen::MatrixXd X = cagelab_test::points_inside(cage, 29, 5);
  const double L = bbox_diagonal(cage.V);
  X.row(2) = cage.V.row(cage.Q(0, 2));
  X.row(5) = qmvc_patch(cage, 0, 0.3, 0.0);
  X.row(9) = qmvc_patch(cage, 1, 0.35, 0.6);
  X.row(13) = qmvc_patch(cage, 2, 1.0, 0.7);
  const Eigen::RowVector3d y = qmvc_patch(cage, 1, 0.7, 0.2), c = cage.V.colwise().mean();
  X.row(17) = y + 1e-7 * L * (c - y).normalized();
  return X;
}

/// ∫ φ_i / |y − x| dσ for every face, independently of the kernel: each face as a bilinear patch (a
/// triangle (a, b, c) as (a, b, c, c), whose basis is then barycentric), integrated in long double by a
/// composite 8-point Gauss rule on n×n equal cells of (u, v), with the Jacobian y_u × y_v; normalised.
/// n is `fine` for the faces within twice their size of x, 8 for the others.
Eigen::RowVectorXd qmvc_brute_force(const Mesh& cage, const Eigen::RowVector3d& x, int fine) {
  using R = long double;
  const R gx[8] = {0.0198550717512318841582195657152635L, 0.1016667612931866302042230317620848L,
                   0.2372337950418355070911304754053768L, 0.4082826787521750975302619288199080L,
                   0.5917173212478249024697380711800920L, 0.7627662049581644929088695245946232L,
                   0.8983332387068133697957769682379152L, 0.9801449282487681158417804342847365L};
  const R gw[8] = {0.0506142681451881295762656771549811L, 0.1111905172266872352721779972131204L,
                   0.1568533229389436436689811009933007L, 0.1813418916891809914825752246385978L,
                   0.1813418916891809914825752246385978L, 0.1568533229389436436689811009933007L,
                   0.1111905172266872352721779972131204L, 0.0506142681451881295762656771549811L};
  std::vector<R> w(static_cast<size_t>(cage.V.rows()), 0);
  for (const PolygonFace& f : polygon_faces(cage)) {
    const int v[4] = {f.v[0], f.v[1], f.v[2], f.corners == 4 ? f.v[3] : f.v[2]};
    R p[4][3];
    for (int k = 0; k < 4; ++k)
      for (int d = 0; d < 3; ++d) p[k][d] = R(cage.V(v[k], d)) - R(x[d]);
    Eigen::RowVector3d mid = Eigen::RowVector3d::Zero();
    double size = 0;
    for (int k = 0; k < 4; ++k) mid += 0.25 * cage.V.row(v[k]);
    for (int k = 0; k < 4; ++k) size = std::max(size, (cage.V.row(v[k]) - mid).norm());
    const int n = (x - mid).norm() < 2 * size ? fine : 8;
    R I[4] = {0, 0, 0, 0};
    for (int ci = 0; ci < n; ++ci)
      for (int cj = 0; cj < n; ++cj)
        for (int s = 0; s < 8; ++s)
          for (int t = 0; t < 8; ++t) {
            const R u = (ci + gx[s]) / n, vv = (cj + gx[t]) / n, wt = gw[s] * gw[t] / (R(n) * n);
            R e[3], yu[3], yv[3];
            for (int d = 0; d < 3; ++d) {
              e[d] = (1 - u) * (1 - vv) * p[0][d] + u * (1 - vv) * p[1][d] + u * vv * p[2][d] + (1 - u) * vv * p[3][d];
              yu[d] = (1 - vv) * (p[1][d] - p[0][d]) + vv * (p[2][d] - p[3][d]);
              yv[d] = (1 - u) * (p[3][d] - p[0][d]) + u * (p[2][d] - p[1][d]);
            }
            const R nx = yu[1] * yv[2] - yu[2] * yv[1], ny = yu[2] * yv[0] - yu[0] * yv[2];
            const R nz = yu[0] * yv[1] - yu[1] * yv[0];
            const R r2 = e[0] * e[0] + e[1] * e[1] + e[2] * e[2];
            const R g = wt * (nx * e[0] + ny * e[1] + nz * e[2]) / (r2 * r2);
            I[0] += (1 - u) * (1 - vv) * g, I[1] += u * (1 - vv) * g, I[2] += u * vv * g, I[3] += (1 - u) * vv * g;
          }
    for (int k = 0; k < 4; ++k) w[static_cast<size_t>(v[k])] += I[k];
  }
  R sum = 0;
  for (R a : w) sum += a;
  Eigen::RowVectorXd out(cage.V.rows());
  for (Eigen::Index j = 0; j < out.size(); ++j) out[j] = static_cast<double>(w[static_cast<size_t>(j)] / sum);
  return out;
}

}  // namespace

TEST_CASE("quad mean value: a cage without quads gives mean value coordinates bit for bit", "[coords]") {
  for (const auto& c : cagelab_test::cages()) {
    INFO(c.name);
    const Eigen::MatrixXd X = cagelab_test::mixed_points(c.cage);
    Eigen::MatrixXd Wm;
    REQUIRE(mean_value_coordinates(X, c.cage.V, c.cage.F, Wm).ok);
    CHECK((qmvc_weights(X, c.cage).array() == Wm.array()).all());
  }
}

TEST_CASE("quad mean value: partition of unity, linear precision and values on the cage at every scale", "[coords]") {
  for (const auto& c : qmvc_cages())
    for (double s : {1e-3, 1.0, 1e3}) {
      INFO(c.name << " at scale " << s);
      const Mesh cage = cagelab_test::scaled(c.cage, s);
      const Eigen::MatrixXd X = qmvc_mixed_points(cage);
      const Eigen::MatrixXd W = qmvc_weights(X, cage);
      const double L = bbox_diagonal(cage.V);
      CHECK((W.rowwise().sum().array() - 1.0).abs().maxCoeff() < 1e-13);
      CHECK(cagelab_test::max_row_distance(W * cage.V, X) < 1e-13 * L);
      // A cage vertex gets its hat exactly; points on a quad (its edges included) its bilinear basis.
      Eigen::RowVectorXd hat = Eigen::RowVectorXd::Zero(cage.V.rows());
      hat[cage.Q(0, 2)] = 1.0;
      CHECK((W.row(2).array() == hat.array()).all());
      CHECK((W.row(5) - qmvc_bilinear(cage, 0, 0.3, 0.0)).cwiseAbs().maxCoeff() < 1e-12);
      CHECK((W.row(9) - qmvc_bilinear(cage, 1, 0.35, 0.6)).cwiseAbs().maxCoeff() < 1e-12);
      CHECK((W.row(13) - qmvc_bilinear(cage, 2, 1.0, 0.7)).cwiseAbs().maxCoeff() < 1e-12);
      // Just inside a quad the weights approach its basis (continuity across the cage).
      CHECK((W.row(17) - qmvc_bilinear(cage, 1, 0.7, 0.2)).cwiseAbs().maxCoeff() < 1e-5);
    }
}

TEST_CASE("quad mean value: barycentric on a triangle of a mixed cage", "[coords]") {
  const Mesh cage = cagelab_test::quad_prism(0.5);
  const std::vector<PolygonFace> faces = polygon_faces(cage);
  REQUIRE(faces[0].corners == 3);
  const Eigen::RowVector3d a = cage.V.row(faces[0].v[0]), b = cage.V.row(faces[0].v[1]), c = cage.V.row(faces[0].v[2]);
  Eigen::MatrixXd X(1, 3);
  X.row(0) = 0.2 * a + 0.3 * b + 0.5 * c;
  const Eigen::MatrixXd W = qmvc_weights(X, cage);
  CHECK(W(0, faces[0].v[0]) == Approx(0.2).margin(1e-12));
  CHECK(W(0, faces[0].v[1]) == Approx(0.3).margin(1e-12));
  CHECK(W(0, faces[0].v[2]) == Approx(0.5).margin(1e-12));
}

TEST_CASE("quad mean value: non-negative inside a convex cage of planar quads", "[coords]") {
  const Mesh cage = cagelab_test::quad_cube(4);
  const Eigen::MatrixXd W = qmvc_weights(cagelab_test::points_inside(cage, 400, 3), cage);
  CHECK(W.minCoeff() >= -1e-15);
}

TEST_CASE("quad mean value: quads are honoured, not triangulated", "[coords]") {
  const Mesh cage = cagelab_test::quad_sphere(3, 1.0, 0.2);
  const Eigen::MatrixXd X = cagelab_test::points_inside(cage, 40, 9);
  Eigen::MatrixXd Wm;
  REQUIRE(mean_value_coordinates(X, cage.V, cage.F, Wm).ok);
  CHECK((qmvc_weights(X, cage) - Wm).cwiseAbs().maxCoeff() > 1e-3);
}

TEST_CASE("quad mean value: agrees with a long-double quadrature of the mean value integrals", "[coords]") {
  // Points deep inside (8×8 cells suffice) and one near a quad (the kernel's quadtree; 48×48 cells on
  // the faces near it).
  for (const auto& c : {QmvcCase{"bumpy sphere", cagelab_test::quad_sphere(3, 1.0, 0.2)},
                        QmvcCase{"twisted prism", cagelab_test::quad_prism(0.5)}}) {
    INFO(c.name);
    const Eigen::RowVector3d centre = c.cage.V.colwise().mean();
    const Eigen::RowVector3d y = qmvc_patch(c.cage, 1, 0.4, 0.3);
    Eigen::MatrixXd X(4, 3);
    X << centre, centre + 0.3 * (c.cage.V.row(0) - centre), centre + 0.25 * (c.cage.V.row(3) - centre),
        y + 0.05 * (centre - y).normalized();
    const Eigen::MatrixXd W = qmvc_weights(X, c.cage);
    for (Eigen::Index i = 0; i < X.rows(); ++i) {
      INFO("point " << i);
      const Eigen::RowVectorXd ref = qmvc_brute_force(c.cage, X.row(i), i == 3 ? 48 : 8);
      CHECK((W.row(i) - ref).cwiseAbs().maxCoeff() < 1e-10);
    }
  }
}

TEST_CASE("quad mean value: a point's weights do not depend on the points bound with it", "[coords]") {
  const Mesh cage = cagelab_test::quad_prism(0.5);
  const Eigen::MatrixXd X = qmvc_mixed_points(cage);
  const Eigen::MatrixXd W = qmvc_weights(X, cage);
  for (Eigen::Index i = 0; i < X.rows(); ++i) CHECK((qmvc_weights(X.row(i), cage).array() == W.row(i).array()).all());
}

TEST_CASE("quad mean value: linear precision on a real quad cage", "[coords][slow]") {
  CAGELAB_REQUIRE_SHARED_DATA();
  Mesh cage, character;
  const Status a = read_mesh(cagelab_test::shared_data("manhead/ManHead_Cage.obj"), cage);
  const Status b = read_mesh(cagelab_test::shared_data("manhead/ManHead.obj"), character);
  INFO(a.message << b.message);
  REQUIRE(a.ok);
  REQUIRE(b.ok);
  REQUIRE(cage.has_quads());
  Eigen::MatrixXd V((character.V.rows() + 7) / 8, 3);
  for (Eigen::Index i = 0; i < V.rows(); ++i) V.row(i) = character.V.row(8 * i);
  const Eigen::MatrixXd W = qmvc_weights(V, cage);
  CHECK((W.rowwise().sum().array() - 1.0).abs().maxCoeff() < 1e-13);
  CHECK(cagelab_test::max_row_distance(W * cage.V, V) < 1e-13 * bbox_diagonal(cage.V));
}

TEST_CASE("quad mean value: a degenerate quad is refused by name, W untouched", "[coords]") {
  const Eigen::MatrixXd X = Eigen::MatrixXd::Constant(3, 3, 0.1);
  const auto refused = [&](const Mesh& cage, const std::string& what) {
    Eigen::MatrixXd W = Eigen::MatrixXd::Constant(2, 2, 7.0);
    const Status s = quad_mean_value_coordinates(X, cage, W);
    INFO(s.message);
    CHECK(!s.ok);
    CHECK(s.message.find(what) != std::string::npos);
    CHECK(W == Eigen::MatrixXd::Constant(2, 2, 7.0));
  };
  // Quad 2 of a cube moved onto four vertices of its own, so that only its shape changes.
  const Mesh cube = cagelab_test::quad_cube(1);
  const auto with_quad = [&](const Eigen::Matrix<double, 4, 3>& P, const int(&k)[4]) {
    Mesh m = cube;
    const int n = static_cast<int>(m.V.rows());
    m.V.conservativeResize(n + 4, 3);
    m.V.bottomRows(4) = P;
    m.Q.row(2) << n + k[0], n + k[1], n + k[2], n + k[3];
    const int f = m.QF(2);
    m.F.row(f) << m.Q(2, 0), m.Q(2, 1), m.Q(2, 2);
    m.F.row(f + 1) << m.Q(2, 0), m.Q(2, 2), m.Q(2, 3);
    return m;
  };
  const int n = static_cast<int>(cube.V.rows());
  Eigen::Matrix<double, 4, 3> square, line, dart;
  square << 0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0;
  line << 0, 0, 0, 0.1, 0.2, 0.3, 0.2, 0.4, 0.6, 0.3, 0.6, 0.9;
  dart << 0, 0, 0, 1, 0, 0, 0.2, 0.2, 0, 0, 1, 0;  // reflex at its third corner: the bilinear map folds
  refused(with_quad(square, {0, 1, 1, 3}), "quad 2 (corners " + std::to_string(n) + " " + std::to_string(n + 1) + " " +
                                               std::to_string(n + 1) + " " + std::to_string(n + 3) +
                                               ") repeats a corner");
  refused(with_quad(line, {0, 1, 2, 3}), "quad 2 (corners " + std::to_string(n) + " " + std::to_string(n + 1) + " " +
                                             std::to_string(n + 2) + " " + std::to_string(n + 3) + ") has no area");
  const Mesh folded = with_quad(dart, {0, 1, 2, 3});
  refused(folded, "quad 2 (corners");
  refused(folded, "normal of its bilinear patch vanishes");
  CHECK(qmvc_weights(X, with_quad(square, {0, 1, 2, 3})).rows() == 3);  // the same quad, well shaped, binds
  Mesh bad_index = cube;
  bad_index.Q(0, 1) = 99;
  refused(bad_index, "quad 0");
  refused(Mesh(), "empty cage");
  Eigen::MatrixXd W = Eigen::MatrixXd::Constant(2, 2, 7.0);
  CHECK(!quad_mean_value_coordinates(Eigen::MatrixXd(0, 3), cube, W).ok);
  CHECK(W == Eigen::MatrixXd::Constant(2, 2, 7.0));
}

TEST_CASE("quad mean value: cancelling leaves W untouched", "[coords]") {
  const Mesh cage = cagelab_test::quad_sphere(3, 1.0, 0.2);
  const Eigen::MatrixXd X = cagelab_test::points_inside(cage, 200, 4);
  Eigen::MatrixXd W = Eigen::MatrixXd::Constant(2, 2, 7.0);
  const Status s = quad_mean_value_coordinates(
      X, cage, W, [](double f) { return f < 0.5; }, 1);
  CHECK(!s.ok);
  CHECK(s.message == "cancelled");
  CHECK(W == Eigen::MatrixXd::Constant(2, 2, 7.0));
  const Status t = quad_mean_value_coordinates(X, cage, W, [](double) { return false; });
  CHECK(t.message == "cancelled");
  CHECK(W == Eigen::MatrixXd::Constant(2, 2, 7.0));
}
