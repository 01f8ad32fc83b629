// Green coordinates (Lipman, Levin, Cohen-Or 2008): rest reproduction with ψ, partition of unity,
// agreement with numerical quadrature, invariance under similarities, points on, near and outside the
// cage, and the stretch factor.
#include "cagelab/coords/green.h"

#include <catch2/catch.hpp>
#include <random>

#include "core/cage_fixtures.h"

using namespace cagelab;

namespace {

using cagelab_test::cages;

struct GC {
  Eigen::MatrixXd Phi, Psi;
  Status status;
};

GC green(const Eigen::MatrixXd& V, const Mesh& cage) {
  GC g;
  g.status = green_coordinates(V, cage.V, cage.F, g.Phi, g.Psi);
  REQUIRE(g.status.ok);
  return g;
}

Eigen::MatrixXd rest_positions(const GC& g, const Mesh& cage) {
  return g.Phi * cage.V + g.Psi * green_face_terms(cage.V, cage.V, cage.F);
}

/// φ and ψ of one point by brute-force quadrature: every face split 4^5 times, 7-point Gauss rule.
void quadrature(const Eigen::Vector3d& x, const Mesh& cage, Eigen::VectorXd& phi, Eigen::VectorXd& psi) {
  static const double w7[7] = {0.225,
                               0.132394152788506,
                               0.132394152788506,
                               0.132394152788506,
                               0.125939180544827,
                               0.125939180544827,
                               0.125939180544827};
  static const double b7[7][3] = {{1.0 / 3, 1.0 / 3, 1.0 / 3},
                                  {0.059715871789770, 0.470142064105115, 0.470142064105115},
                                  {0.470142064105115, 0.059715871789770, 0.470142064105115},
                                  {0.470142064105115, 0.470142064105115, 0.059715871789770},
                                  {0.797426985353087, 0.101286507323456, 0.101286507323456},
                                  {0.101286507323456, 0.797426985353087, 0.101286507323456},
                                  {0.101286507323456, 0.101286507323456, 0.797426985353087}};
  phi = Eigen::VectorXd::Zero(cage.V.rows());
  psi = Eigen::VectorXd::Zero(cage.F.rows());
  const int n = 32;  // sub-triangles per edge
  for (Eigen::Index f = 0; f < cage.F.rows(); ++f) {
    const Eigen::Vector3d v[3] = {cage.V.row(cage.F(f, 0)), cage.V.row(cage.F(f, 1)), cage.V.row(cage.F(f, 2))};
    const Eigen::Vector3d N = (v[1] - v[0]).cross(v[2] - v[0]);
    const Eigen::Vector3d nn = N.normalized();
    const double sub_area = 0.5 * N.norm() / (n * n);
    for (int i = 0; i < n; ++i)
      for (int j = 0; i + j < n; ++j)
        for (int up = 0; up < 2; ++up) {
          if (up && i + j == n - 1) continue;
          // Sub-triangle corners in barycentric (β1, β2) of the face.
          double c[3][2];
          if (!up) {
            c[0][0] = i, c[0][1] = j, c[1][0] = i + 1, c[1][1] = j, c[2][0] = i, c[2][1] = j + 1;
          } else {
            c[0][0] = i + 1, c[0][1] = j, c[1][0] = i + 1, c[1][1] = j + 1, c[2][0] = i, c[2][1] = j + 1;
          }
          for (int q = 0; q < 7; ++q) {
            const double s1 = (b7[q][0] * c[0][0] + b7[q][1] * c[1][0] + b7[q][2] * c[2][0]) / n;
            const double s2 = (b7[q][0] * c[0][1] + b7[q][1] * c[1][1] + b7[q][2] * c[2][1]) / n;
            const double g[3] = {1.0 - s1 - s2, s1, s2};
            const Eigen::Vector3d xi = g[0] * v[0] + g[1] * v[1] + g[2] * v[2];
            const double r = (xi - x).norm();
            const double wq = w7[q] * sub_area;
            psi[f] += wq / (4 * M_PI * r);
            const double dG = nn.dot(xi - x) / (4 * M_PI * r * r * r);
            for (int k = 0; k < 3; ++k) phi[cage.F(f, k)] += wq * g[k] * dG;
          }
        }
  }
}

}  // namespace

TEST_CASE("Green: rest reproduction with psi and partition of unity at every scale", "[coords]") {
  for (const auto& c : cages()) {
    for (double scale : {1.0, 1e-3, 1e3}) {
      INFO(c.name << " scaled by " << scale);
      const Mesh cage = cagelab_test::scaled(c.cage, scale);
      const Eigen::MatrixXd V = cagelab_test::points_inside(cage, 300);
      const GC g = green(V, cage);
      CHECK(g.status.warnings.empty());
      CHECK(g.Phi.rows() == V.rows());
      CHECK(g.Phi.cols() == cage.V.rows());
      CHECK(g.Psi.cols() == cage.F.rows());
      CHECK((g.Phi.rowwise().sum().array() - 1.0).abs().maxCoeff() <= 1e-12);
      CHECK(g.Psi.minCoeff() > 0.0);  // ψ_j = ∫ 1/(4π r) over face j
      CHECK(cagelab_test::max_row_distance(rest_positions(g, cage), V) <= 1e-12 * bbox_diagonal(cage.V));
    }
  }
}

TEST_CASE("Green: the closed form agrees with numerical quadrature", "[coords]") {
  const Mesh cage = cagelab_test::bumpy_sphere(1);
  Eigen::MatrixXd X(3, 3);
  X << 0.1, -0.2, 0.05, -0.3, 0.2, 0.1, 0.0, 0.0, -0.35;
  const GC g = green(X, cage);
  for (Eigen::Index i = 0; i < X.rows(); ++i) {
    Eigen::VectorXd phi, psi;
    quadrature(X.row(i).transpose(), cage, phi, psi);
    CHECK((g.Phi.row(i).transpose() - phi).cwiseAbs().maxCoeff() <= 1e-7);
    CHECK((g.Psi.row(i).transpose() - psi).cwiseAbs().maxCoeff() <= 1e-7);
  }
}

TEST_CASE("Green: a similarity of the cage moves the character by the same map", "[coords][deform]") {
  for (const auto& c : cages()) {
    INFO(c.name);
    const Eigen::MatrixXd V = cagelab_test::points_inside(c.cage, 200);
    const GC g = green(V, c.cage);
    const Eigen::Matrix3d R = Eigen::AngleAxisd(1.1, Eigen::Vector3d(0.3, -1, 2).normalized()).toRotationMatrix();
    const double k = 0.37;
    const Eigen::RowVector3d t(5, -2, 0.5);
    const Eigen::MatrixXd C2 = (k * c.cage.V * R.transpose()).rowwise() + t;
    const Eigen::MatrixXd V2 = (k * V * R.transpose()).rowwise() + t;
    const Eigen::MatrixXd D = g.Phi * C2 + g.Psi * green_face_terms(c.cage.V, C2, c.cage.F);
    CHECK(cagelab_test::max_row_distance(D, V2) <= 1e-12 * bbox_diagonal(C2));
  }
}

TEST_CASE("Green: stretch factor of a similarity is its scale", "[coords]") {
  const Mesh cage = cagelab_test::bumpy_sphere(1);
  const Eigen::MatrixXd C2 = 3.0 * cage.V;
  const Eigen::MatrixXd S = green_face_terms(cage.V, C2, cage.F);
  for (Eigen::Index f = 0; f < cage.F.rows(); ++f) CHECK(S.row(f).norm() == Approx(3.0).epsilon(1e-13));
  // A stretch along one face edge: s = ‖(u', v')‖ / ‖(u, v)‖ with the rest area in the denominator.
  Mesh tri = cagelab_test::box();
  Eigen::MatrixXd P = tri.V;
  P.col(0) *= 2.0;
  const Eigen::MatrixXd S2 = green_face_terms(tri.V, P, tri.F);
  // Face 0 lies in z = 0 and is stretched by 2 along x: s = sqrt((4 + 1) / 2).
  CHECK(S2.row(0).norm() == Approx(std::sqrt(2.5)).epsilon(1e-13));
}

TEST_CASE("Green: reproduction very close to faces, their planes, edges and vertices", "[coords]") {
  const Mesh cage = cagelab_test::bumpy_sphere(2);
  for (double scale : {1.0, 1e-3, 1e3}) {
    const Mesh c = cagelab_test::scaled(cage, scale);
    const double L = bbox_diagonal(c.V);
    double worst = 0;
    // -n points into the cage; the in-plane offsets leave or enter it depending on the anchor.
    cagelab_test::for_each_near_face_point(c, {1e-4, 1e-7, 1e-9, 1e-12, 0.0}, false, [&](const Eigen::MatrixXd& X) {
      const GC g = green(X, c);
      worst = std::max(worst, (rest_positions(g, c) - X).norm() / L);
      CHECK(std::abs(g.Phi.sum() - 1.0) <= 1e-12);
    });
    INFO("scale " << scale);
    CHECK(worst <= 1e-12);
  }
}

TEST_CASE("Green: points outside the cage are reported and extended through a face", "[coords]") {
  const Mesh cage = cagelab_test::icosphere(2);
  Eigen::MatrixXd X(4, 3);
  X << 0, 0, 1.3,       // beyond a face, in its outward prism
      0.2, 0.1, -1.05,  //
      2.0, 2.0, 2.0,    // far away
      0.0, 0.0, 0.2;    // inside
  const GC g = green(X, cage);
  REQUIRE(g.status.warnings.size() == 1);
  CHECK(g.status.warnings[0].find("3 of 4") != std::string::npos);
  CHECK(cagelab_test::max_row_distance(rest_positions(g, cage), X) <= 1e-12 * bbox_diagonal(cage.V));
  // The extension is continuous across the face it goes through.
  const Eigen::RowVector3d a = cage.V.row(cage.F(0, 0)), b = cage.V.row(cage.F(0, 1)), c = cage.V.row(cage.F(0, 2));
  const Eigen::RowVector3d n = (b - a).cross(c - a).normalized();
  const Eigen::RowVector3d p = (a + b + c) / 3.0;
  Eigen::MatrixXd Y(2, 3);
  Y.row(0) = p - 1e-7 * n;
  Y.row(1) = p + 1e-7 * n;
  const GC h = green(Y, cage);
  CHECK((h.Phi.row(0) - h.Phi.row(1)).cwiseAbs().maxCoeff() <= 1e-5);
  CHECK((h.Psi.row(0) - h.Psi.row(1)).cwiseAbs().maxCoeff() <= 1e-5);
}

TEST_CASE("Green: points evaluated together get the coordinates each gets alone", "[coords]") {
  // Eight points at a time, one vector lane each; points near edges, on the cage or outside it are
  // redone one by one. No lane may see another's point, and the result must be the one-point kernel's.
  for (const auto& c : cages()) {
    INFO(c.name);
    const GreenCage gc(c.cage.V, c.cage.F);
    const Eigen::MatrixXd X = cagelab_test::mixed_points(c.cage);
    Eigen::MatrixXd Phi, Psi;
    const Status st = green_coordinates(X, c.cage.V, c.cage.F, Phi, Psi);
    REQUIRE(st.ok);
    REQUIRE(st.warnings.size() == 1);
    std::vector<double> scratch(static_cast<size_t>(green_scratch_size(gc.nf)));
    Eigen::RowVectorXd phi(c.cage.V.rows()), psi(c.cage.F.rows());
    int outside = 0;
    for (Eigen::Index i = 0; i < X.rows(); ++i) {
      INFO("point " << i);
      const GC one = green(X.row(i), c.cage);
      CHECK(one.Phi == Phi.row(i));  // alone in its group: the same bits
      CHECK(one.Psi == Psi.row(i));
      const double x[3] = {X(i, 0), X(i, 1), X(i, 2)};
      outside += green_point(gc, x, phi.data(), psi.data(), scratch.data()) == GreenPointKind::Outside;
      CHECK((phi - Phi.row(i)).cwiseAbs().maxCoeff() <= 1e-14 * std::max(1.0, phi.cwiseAbs().maxCoeff()));
      CHECK((psi - Psi.row(i)).cwiseAbs().maxCoeff() <= 1e-14 * std::max(1.0, psi.cwiseAbs().maxCoeff()));
    }
    // The two points put outside, and the cage vertex when its solid angle is under half a sphere.
    CHECK(outside >= 2);
    CHECK(st.warnings[0].find(std::to_string(outside) + " of 29") != std::string::npos);
  }
}

TEST_CASE("Green: a face that repeats a vertex changes no coordinate", "[coords]") {
  // Such a face has no area and contributes nothing; its corners' accumulators alias, which the
  // kernel allows. Its own psi column is 0.
  const Mesh cage = cagelab_test::icosphere(1);
  const Mesh extra = cagelab_test::with_repeated_vertex_faces(cage);
  const Eigen::MatrixXd X = cagelab_test::points_inside(cage, 21, 4);
  const GC a = green(X, cage), b = green(X, extra);
  CHECK((b.Phi - a.Phi).cwiseAbs().maxCoeff() <= 1e-14);
  CHECK((b.Psi.leftCols(cage.F.rows()) - a.Psi).cwiseAbs().maxCoeff() <= 1e-14);
  CHECK(b.Psi.rightCols(2).cwiseAbs().maxCoeff() == 0.0);
}
