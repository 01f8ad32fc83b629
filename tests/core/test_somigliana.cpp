// Somigliana coordinates (Chen, de Goes, Desbrun 2023) with closed-form face integrals: rest
// reproduction and similarity invariance at three scales, the closed forms against brute-force
// quadrature in long double (the face integrals and the traction kernel against the hat functions),
// the effect of ν and γ, Green's columns, the lanes against the one-point path, and failures.
#include "cagelab/coords/somigliana.h"

#include <catch2/catch.hpp>

#include "cagelab/coords/green.h"
#include "core/cage_fixtures.h"

using namespace cagelab;

namespace {

using cagelab_test::cages;
using cagelab_test::max_row_distance;
using LD = long double;
using Vec3L = Eigen::Matrix<LD, 3, 1>;

struct SomigCoords {
  Eigen::MatrixXd WP;  // [W Psi]
  Status status;
};

SomigCoords somig(const Eigen::MatrixXd& V, const Mesh& cage) {
  Eigen::MatrixXd W, Psi;
  SomigCoords s;
  s.status = somigliana_coordinates(V, cage, W, Psi);
  REQUIRE(s.status.ok);
  REQUIRE(W.cols() == somigliana_vertex_columns(cage));
  REQUIRE(Psi.cols() == somigliana_face_columns(cage));
  s.WP.resize(V.rows(), W.cols() + Psi.cols());
  s.WP << W, Psi;
  return s;
}

Eigen::MatrixXd deform(const SomigCoords& s, const Mesh& cage, const Eigen::MatrixXd& C, SomiglianaParams p) {
  return s.WP * somigliana_coefficients(cage, C, p);
}

Eigen::Matrix3d rotation() {
  return (Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()) *
          Eigen::AngleAxisd(-1.9, Eigen::Vector3d::UnitZ()))
      .toRotationMatrix();
}

/// ∫_T f(y, λ(y)) over the triangle (a, b, c) in long double (f returns an N-vector, λ the triangle's
/// barycentric coordinates): Radon's 7-point degree-5 rule on a subdivision refined (into 4,
/// recursively) wherever a piece is larger than `ratio` times its distance to x.
template <int N>
using VecL = Eigen::Matrix<LD, N, 1>;

template <int N, class Fn>
VecL<N> quad_adaptive(const Vec3L (&p)[3], const Vec3L (&l)[3], const Vec3L& x, const Fn& f, LD ratio, int depth = 0) {
  const LD diam = std::max({(p[0] - p[1]).norm(), (p[1] - p[2]).norm(), (p[2] - p[0]).norm()});
  const LD dist = ((p[0] + p[1] + p[2]) / 3 - x).norm() - diam;
  if (depth < 24 && diam > ratio * std::max(dist, LD(0))) {
    const Vec3L m01 = (p[0] + p[1]) / 2, m12 = (p[1] + p[2]) / 2, m20 = (p[2] + p[0]) / 2;
    const Vec3L n01 = (l[0] + l[1]) / 2, n12 = (l[1] + l[2]) / 2, n20 = (l[2] + l[0]) / 2;
    const Vec3L P[4][3] = {{p[0], m01, m20}, {m01, p[1], m12}, {m20, m12, p[2]}, {m01, m12, m20}};
    const Vec3L Lb[4][3] = {{l[0], n01, n20}, {n01, l[1], n12}, {n20, n12, l[2]}, {n01, n12, n20}};
    VecL<N> sum = VecL<N>::Zero();
    for (int i = 0; i < 4; ++i) sum += quad_adaptive<N>(P[i], Lb[i], x, f, ratio, depth + 1);
    return sum;
  }
  const LD s15 = std::sqrt(LD(15));
  const LD p1 = (6 - s15) / 21, p2 = (6 + s15) / 21, w1 = (155 - s15) / 1200, w2 = (155 + s15) / 1200;
  const LD pts[7][3] = {{LD(1) / 3, LD(1) / 3, LD(1) / 3},
                        {p1, p1, 1 - 2 * p1},
                        {p1, 1 - 2 * p1, p1},
                        {1 - 2 * p1, p1, p1},
                        {p2, p2, 1 - 2 * p2},
                        {p2, 1 - 2 * p2, p2},
                        {1 - 2 * p2, p2, p2}};
  const LD wts[7] = {LD(9) / 40, w1, w1, w1, w2, w2, w2};
  const LD area = (p[1] - p[0]).cross(p[2] - p[0]).norm() / 2;
  VecL<N> sum = VecL<N>::Zero();
  for (int i = 0; i < 7; ++i)
    sum += wts[i] * f(Vec3L(pts[i][0] * p[0] + pts[i][1] * p[1] + pts[i][2] * p[2]),
                      Vec3L(pts[i][0] * l[0] + pts[i][1] * l[1] + pts[i][2] * l[2]));
  return sum * area;
}

template <int N, class Fn>
VecL<N> quad_face(const Mesh& cage, long f, const Vec3L& x, const Fn& fn, LD ratio) {
  const Vec3L p[3] = {cage.V.row(cage.F(f, 0)).transpose().template cast<LD>(),
                      cage.V.row(cage.F(f, 1)).transpose().template cast<LD>(),
                      cage.V.row(cage.F(f, 2)).transpose().template cast<LD>()};
  const Vec3L l[3] = {Vec3L(1, 0, 0), Vec3L(0, 1, 0), Vec3L(0, 0, 1)};
  return quad_adaptive<N>(p, l, x, fn, ratio);
}

/// −∫ t*(x, y) λ_v(y) over the closed cage by quadrature, for every cage vertex v (Kelvin's traction
/// kernel, r = y − x): t* = −((1 − 2ν) A + B) / (8π(1 − ν)) with A and B free of ν, returned as A and B.
void traction_quadrature(const Mesh& cage, const Vec3L& x, std::vector<Eigen::Matrix<LD, 3, 3>>& A,
                         std::vector<Eigen::Matrix<LD, 3, 3>>& B) {
  A.assign(static_cast<size_t>(cage.V.rows()), Eigen::Matrix<LD, 3, 3>::Zero());
  B = A;
  for (long f = 0; f < cage.F.rows(); ++f) {
    const Vec3L a = cage.V.row(cage.F(f, 0)).transpose().cast<LD>(),
                b = cage.V.row(cage.F(f, 1)).transpose().cast<LD>(),
                c = cage.V.row(cage.F(f, 2)).transpose().cast<LD>();
    const Vec3L n = (b - a).cross(c - a).normalized();
    // 3 corners × (A, B) × 9 entries.
    const VecL<54> I = quad_face<54>(
        cage, f, x,
        [&](const Vec3L& y, const Vec3L& lam) {
          const Vec3L r = y - x;
          const LD rl = r.norm();
          const Vec3L rh = r / rl;
          const LD drdn = rh.dot(n), k = 1 / (rl * rl);
          VecL<54> v;
          for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j) {
              const LD ea = k * (drdn * (i == j) - (rh(i) * n(j) - rh(j) * n(i))), eb = k * 3 * drdn * rh(i) * rh(j);
              for (int q = 0; q < 3; ++q) v(18 * q + 3 * i + j) = ea * lam(q), v(18 * q + 9 + 3 * i + j) = eb * lam(q);
            }
          return v;
        },
        LD(0.05));
    for (int q = 0; q < 3; ++q)
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) {
          A[static_cast<size_t>(cage.F(f, q))](i, j) += I(18 * q + 3 * i + j);
          B[static_cast<size_t>(cage.F(f, q))](i, j) += I(18 * q + 9 + 3 * i + j);
        }
  }
}

/// The 3×3 weight of cage vertex v at row `row` of [W Psi] for a Poisson ratio ν.
Eigen::Matrix3d vertex_matrix(const SomigCoords& s, long nc, long v, long row, double nu) {
  auto col = [&](int slot) { return s.WP(row, slot * nc + v); };
  const double kappa = 1.0 / (2.0 * (1.0 - nu));
  const Eigen::Vector3d q(col(1), col(2), col(3));
  Eigen::Matrix3d Q;
  Q << 0, -q(2), q(1), q(2), 0, -q(0), -q(1), q(0), 0;
  Eigen::Matrix3d P;
  P << col(4), col(6), col(7), col(6), col(5), col(8), col(7), col(8), -col(4) - col(5);
  return col(0) * Eigen::Matrix3d::Identity() + (kappa - 1.0) * Q + kappa * P;
}

}  // namespace

TEST_CASE("Somigliana coordinates reproduce the rest pose at every scale", "[coords]") {
  for (const double scale : {1e-3, 1.0, 1e3}) {
    for (const auto& c : cages()) {
      const Mesh cage = cagelab_test::scaled(c.cage, scale);
      const Eigen::MatrixXd X = cagelab_test::mixed_points(cage);  // inside, on the cage, outside
      const SomigCoords s = somig(X, cage);
      const double L = bbox_diagonal(cage.V);
      for (const double nu : {0.0, 0.3, 0.45})
        for (const double gamma : {0.0, 2.0}) {
          INFO(c.name << " scale " << scale << " nu " << nu << " gamma " << gamma);
          CHECK(max_row_distance(deform(s, cage, cage.V, {nu, gamma}), X) < 1e-12 * L);
        }
    }
  }
}

TEST_CASE("Somigliana deformation follows similarities of the cage", "[coords][deform]") {
  const Eigen::Matrix3d R = rotation();
  for (const double scale : {1e-3, 1.0, 1e3}) {
    for (const auto& c : cages()) {
      const Mesh cage = cagelab_test::scaled(c.cage, scale);
      const Eigen::MatrixXd X = cagelab_test::mixed_points(cage);
      const SomigCoords s = somig(X, cage);
      const double L = bbox_diagonal(cage.V);
      const Eigen::RowVector3d t = Eigen::RowVector3d(0.3, -1.2, 2.1) * scale;
      for (const double nu : {0.0, 0.4}) {
        const SomiglianaParams p{nu, 1.5};
        INFO(c.name << " scale " << scale << " nu " << nu);
        // Translation, rotation, and a rotation with a uniform scale.
        CHECK(max_row_distance(deform(s, cage, cage.V.rowwise() + t, p), X.rowwise() + t) < 1e-12 * L);
        const Eigen::MatrixXd CR = (cage.V * R.transpose()).rowwise() + t;
        CHECK(max_row_distance(deform(s, cage, CR, p), (X * R.transpose()).rowwise() + t) < 1e-12 * L);
        CHECK(max_row_distance(deform(s, cage, 1.7 * CR, p), 1.7 * ((X * R.transpose()).rowwise() + t)) < 1e-12 * L);
      }
    }
  }
}

TEST_CASE("Somigliana face integrals agree with quadrature in long double", "[coords]") {
  // One triangle (a face of the generic tetrahedron), points far, near its interior, near an edge and
  // in its plane outside it; ψ = ∫1/r / 4π and τ = ∫ r (r·n) / r³ / 4π.
  const Mesh cage = cagelab_test::tet_cage();
  const SomiglianaCage sc(cage.V, cage.F);
  const long f = 3;
  const Eigen::Vector3d a = cage.V.row(cage.F(f, 0)), b = cage.V.row(cage.F(f, 1)), c = cage.V.row(cage.F(f, 2));
  const Eigen::Vector3d n = (b - a).cross(c - a).normalized();
  const std::vector<Eigen::Vector3d> points = {
      (a + b + c) / 3 + 3.0 * n + Eigen::Vector3d(0.4, -0.2, 0.1),         // far
      0.2 * a + 0.5 * b + 0.3 * c - 1e-3 * n,                              // just inside, over the face
      0.5 * a + 0.5 * b + 1e-3 * n + 2e-3 * (a + b - 2 * c).normalized(),  // near an edge, outside
      1.4 * a - 0.2 * b - 0.2 * c,                                         // in the plane, outside the triangle
      (a + b + c) / 3 - 0.3 * n};
  for (const auto& x : points) {
    double face[4], corner[27], omega;
    somigliana_detail::one_triangle(sc.faces[f], x.data(), false, 0.0, face, corner, omega);
    const Vec3L xl = x.cast<LD>(), nl = n.cast<LD>();
    const VecL<4> I = quad_face<4>(
                          cage, f, xl,
                          [&](const Vec3L& y, const Vec3L&) {
                            const Vec3L r = y - xl;
                            const LD rl = r.norm();
                            VecL<4> v;
                            v << 1 / rl, r * (r.dot(nl) / (rl * rl * rl));
                            return v;
                          },
                          LD(0.03)) /
                      (4 * LD(M_PI));
    INFO("point " << x.transpose());
    CHECK(face[0] == Approx(static_cast<double>(I(0))).epsilon(1e-10));
    for (int d = 0; d < 3; ++d) CHECK(std::abs(face[1 + d] - static_cast<double>(I(1 + d))) < 1e-10 * face[0]);
  }
}

TEST_CASE("Somigliana vertex weights agree with the traction kernel integrated by quadrature", "[coords]") {
  // −∫ t* λ_v over the closed cage, straight from Kelvin's traction kernel, against the closed form
  // (which integrates the kernel by parts), for two Poisson ratios and points near and far from faces.
  const Mesh cage = cagelab_test::tet_cage();
  const Eigen::Vector3d a = cage.V.row(cage.F(3, 0)), b = cage.V.row(cage.F(3, 1)), c = cage.V.row(cage.F(3, 2));
  const Eigen::Vector3d n = (b - a).cross(c - a).normalized();
  Eigen::MatrixXd X(3, 3);
  X.row(0) = cage.V.colwise().mean();
  X.row(1) = (0.3 * a + 0.3 * b + 0.4 * c - 2e-2 * n).transpose();
  X.row(2) = (0.7 * cage.V.row(0) + 0.1 * cage.V.row(1) + 0.1 * cage.V.row(2) + 0.1 * cage.V.row(3));
  const SomigCoords s = somig(X, cage);
  for (long i = 0; i < X.rows(); ++i) {
    std::vector<Eigen::Matrix<LD, 3, 3>> A, B;
    traction_quadrature(cage, X.row(i).transpose().cast<LD>(), A, B);
    for (const double nu : {0.0, 0.35})
      for (long v = 0; v < cage.V.rows(); ++v) {
        const LD k = -1 / (8 * LD(M_PI) * (1 - LD(nu)));
        const Eigen::Matrix3d Kq =
            (-k * ((1 - 2 * LD(nu)) * A[static_cast<size_t>(v)] + B[static_cast<size_t>(v)])).cast<double>();
        INFO("nu " << nu << " point " << i << " vertex " << v);
        CHECK((vertex_matrix(s, cage.V.rows(), v, i, nu) - Kq).cwiseAbs().maxCoeff() < 1e-9);
      }
  }
}

TEST_CASE("Somigliana: ν and γ shape a non-rigid pose", "[coords][deform]") {
  const Mesh cage = cagelab_test::box();  // [0,2]×[0,1]×[0,1.5]
  const Eigen::MatrixXd X = cagelab_test::points_inside(cage, 40, 5);
  const SomigCoords s = somig(X, cage);
  const double L = bbox_diagonal(cage.V);
  // Push the top face (z = 1.5, vertices 4..7) up by 0.5.
  Eigen::MatrixXd C = cage.V;
  for (int v = 4; v < 8; ++v) C(v, 2) += 0.5;
  const Eigen::MatrixXd g0 = deform(s, cage, C, {0.0, 0.0}), g1 = deform(s, cage, C, {0.0, 1.5});
  const Eigen::MatrixXd n0 = deform(s, cage, C, {0.4, 0.0});
  // γ = 0 has no bulging term at all (equal to a tiny γ); γ enters as γ².
  CHECK(max_row_distance(g0, deform(s, cage, C, {0.0, 1e-9})) < 1e-12 * L);
  CHECK(max_row_distance(deform(s, cage, C, {0.0, -1.5}), g1) < 1e-12 * L);
  // γ > 0: the top face sweeps volume outward of the fitted similarity and the sides inward, so the
  // traction grows on top and shrinks on the sides: the points spread further in z and less in x, y.
  auto spread = [](const Eigen::MatrixXd& D) {
    return Eigen::RowVector3d(((D.rowwise() - D.colwise().mean()).array().square().colwise().mean()).sqrt());
  };
  CHECK(max_row_distance(g0, g1) > 1e-3 * L);
  CHECK(spread(g1)(2) > spread(g0)(2) + 1e-3 * L);
  CHECK(spread(g1)(0) < spread(g0)(0) - 1e-3 * L);
  // A larger Poisson ratio: the stretched box thins more.
  CHECK(max_row_distance(g0, n0) > 1e-3 * L);
  CHECK(spread(n0)(0) < spread(g0)(0));
  CHECK(spread(n0)(1) < spread(g0)(1));
  // Neither changes a rigid pose.
  const Eigen::MatrixXd CR = cage.V * rotation().transpose();
  CHECK(max_row_distance(deform(s, cage, CR, {0.0, 0.0}), deform(s, cage, CR, {0.45, 3.0})) < 1e-12 * L);
  // Out-of-range parameters are clamped, not propagated.
  const Eigen::MatrixXd big = deform(s, cage, C, {0.8, std::nan("")});
  CHECK(big.allFinite());
  CHECK(max_row_distance(big, deform(s, cage, C, {0.49, 0.0})) < 1e-12 * L);
}

TEST_CASE("Somigliana's first columns are Green coordinates", "[coords]") {
  for (const auto& c : cages()) {
    const Eigen::MatrixXd X = cagelab_test::mixed_points(c.cage);
    const SomigCoords s = somig(X, c.cage);
    Eigen::MatrixXd Phi, Psi;
    REQUIRE(green_coordinates(X, c.cage.V, c.cage.F, Phi, Psi).ok);
    const long nc = c.cage.V.rows(), nf = c.cage.F.rows();
    INFO(c.name);
    CHECK((s.WP.leftCols(nc) - Phi).cwiseAbs().maxCoeff() < 1e-12);
    CHECK((s.WP.middleCols(9 * nc, nf) - Psi).cwiseAbs().maxCoeff() < 1e-12);
  }
}

TEST_CASE("Somigliana lanes agree with the one-point path; outside points are reported", "[coords]") {
  for (const auto& c : cages()) {
    const Eigen::MatrixXd X = cagelab_test::mixed_points(c.cage);
    Eigen::MatrixXd W, Psi;
    const Status st = somigliana_coordinates(X, c.cage, W, Psi, {}, 2);
    REQUIRE(st.ok);
    CHECK(st.warnings.size() == 1);  // points outside
    const SomiglianaCage sc(c.cage.V, c.cage.F);
    std::vector<double> w(static_cast<size_t>(W.cols())), p(static_cast<size_t>(Psi.cols())),
        scratch(static_cast<size_t>(somigliana_scratch_size(sc.nf)));
    for (long i = 0; i < X.rows(); ++i) {
      const Eigen::Vector3d x = X.row(i).transpose();
      const SomiglianaPointKind kind = somigliana_point(sc, x.data(), w.data(), p.data(), scratch.data());
      INFO(c.name << " point " << i);
      // The point beyond a face and the far one are outside (mixed_points' rows 17 and 27).
      if (i == 17 || i == 27) CHECK(kind == SomiglianaPointKind::Outside);
      CHECK((W.row(i).transpose() - Eigen::Map<Eigen::VectorXd>(w.data(), W.cols())).cwiseAbs().maxCoeff() < 1e-12);
      CHECK((Psi.row(i).transpose() - Eigen::Map<Eigen::VectorXd>(p.data(), Psi.cols())).cwiseAbs().maxCoeff() < 1e-12);
    }
  }
}

TEST_CASE("Somigliana coordinates of degenerate faces, bad input and cancel", "[coords]") {
  const Mesh cage = cagelab_test::icosphere(1);
  const Eigen::MatrixXd X = cagelab_test::points_inside(cage, 50, 3);
  // Faces without area add nothing (their columns are zero) and rest reproduction holds.
  const Mesh extra = cagelab_test::with_repeated_vertex_faces(cage);
  const SomigCoords s = somig(X, extra);
  CHECK(max_row_distance(deform(s, extra, extra.V, {0.3, 1.0}), X) < 1e-12);
  CHECK(somigliana_coefficients(extra, extra.V.topRows(3), {}).rows() == 0);

  Eigen::MatrixXd W = Eigen::MatrixXd::Constant(2, 2, 7.0), Psi = Eigen::MatrixXd::Constant(3, 1, 5.0);
  const Eigen::MatrixXd W0 = W, P0 = Psi;
  CHECK_FALSE(somigliana_coordinates(Eigen::MatrixXd(0, 3), cage, W, Psi).ok);
  CHECK_FALSE(somigliana_coordinates(X, Mesh{}, W, Psi).ok);
  int calls = 0;
  const Status st = somigliana_coordinates(
      X, cage, W, Psi, [&](double) { return ++calls < 2; }, 1);
  CHECK_FALSE(st.ok);
  CHECK(st.message == "cancelled");
  CHECK(W == W0);
  CHECK(Psi == P0);
}

TEST_CASE("Somigliana deformation terms: without bulging a moved vertex changes only its own rows", "[deform]") {
  const Mesh cage = cagelab_test::icosphere(1);
  const Eigen::MatrixXd X = cagelab_test::points_inside(cage, 20, 4);
  const SomigCoords s = somig(X, cage);
  Eigen::MatrixXd C = cage.V * rotation().transpose() * 1.3;
  for (const double gamma : {0.0, 1.5}) {
    const SomiglianaParams p{0.3, gamma};
    const std::vector<DeformationTerm> a = somigliana_deformation_terms(cage, C, p);
    Eigen::MatrixXd D = C;
    D.row(5) += Eigen::RowVector3d(0.1, -0.05, 0.2);
    const std::vector<DeformationTerm> b = somigliana_deformation_terms(cage, D, p);
    REQUIRE(a.size() == b.size());
    long changed = 0, face_rows = 0;
    for (size_t t = 0; t < a.size(); ++t)
      for (long j = 0; j < a[t].K.rows(); ++j) {
        if (a[t].K.row(j) == b[t].K.row(j)) continue;
        ++changed;
        if (a[t].begin >= somigliana_vertex_columns(cage))
          ++face_rows;
        else
          CHECK(j == 5);  // a vertex slot's row is its vertex
      }
    INFO("gamma " << gamma);
    if (gamma == 0)
      CHECK(changed == somigliana_detail::kVertexSlots);
    else
      CHECK(face_rows > cage.F.rows());  // the bulging follows the whole pose
    // The terms add up to the coefficients, which deform as before.
    const Eigen::MatrixXd K = somigliana_coefficients(cage, D, p);
    CHECK((K - expand_coefficients(b, K.rows())).cwiseAbs().maxCoeff() == 0.0);
    Eigen::MatrixXd V = Eigen::MatrixXd::Zero(X.rows(), 3);
    for (const DeformationTerm& t : b) V += s.WP.middleCols(t.begin, t.K.rows()) * t.K * t.M.transpose();
    CHECK(max_row_distance(V, deform(s, cage, D, p)) < 1e-12 * bbox_diagonal(cage.V));
  }
}
