// Mean value coordinates (Ju, Schaefer, Warren 2005): partition of unity, linear precision, affine
// invariance, agreement with an independent evaluation, exact values on the cage, stability near it.
#include "cagelab/coords/mean_value.h"

#include <catch2/catch.hpp>
#include <random>

#include "core/cage_fixtures.h"

using namespace cagelab;

namespace {

using cagelab_test::cages;

Eigen::MatrixXd mvc(const Eigen::MatrixXd& V, const Mesh& cage) {
  Eigen::MatrixXd W;
  REQUIRE(mean_value_coordinates(V, cage.V, cage.F, W).ok);
  return W;
}

/// Ju's vector form, independently, in long double: m = ½ Σ_e θ_e n_e (unit normals of the planes
/// through x and each edge), w_i = (n_i · m) / (n_i · (p_i − x)) with n_i the normal opposite corner i.
Eigen::VectorXd reference_mvc(const Eigen::RowVector3d& x, const Mesh& cage) {
  using R = long double;
  std::vector<R> w(static_cast<size_t>(cage.V.rows()), 0);
  for (Eigen::Index f = 0; f < cage.F.rows(); ++f) {
    R p[3][3], u[3][3];
    for (int k = 0; k < 3; ++k) {
      R len = 0;
      for (int c = 0; c < 3; ++c) p[k][c] = R(cage.V(cage.F(f, k), c)) - R(x[c]), len += p[k][c] * p[k][c];
      len = std::sqrt(len);
      for (int c = 0; c < 3; ++c) u[k][c] = p[k][c] / len;
    }
    R n[3][3], m[3] = {0, 0, 0};
    for (int e = 0; e < 3; ++e) {
      const R* a = u[(e + 1) % 3];
      const R* b = u[(e + 2) % 3];
      const R c[3] = {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
      const R s = std::sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]);
      const R theta = std::atan2(s, a[0] * b[0] + a[1] * b[1] + a[2] * b[2]);
      for (int k = 0; k < 3; ++k) n[e][k] = c[k] / s, m[k] += theta / 2 * n[e][k];
    }
    for (int i = 0; i < 3; ++i) {
      const R num = n[i][0] * m[0] + n[i][1] * m[1] + n[i][2] * m[2];
      const R den = n[i][0] * p[i][0] + n[i][1] * p[i][1] + n[i][2] * p[i][2];
      w[static_cast<size_t>(cage.F(f, i))] += num / den;
    }
  }
  R sum = 0;
  for (R v : w) sum += v;
  Eigen::VectorXd out(cage.V.rows());
  for (Eigen::Index j = 0; j < cage.V.rows(); ++j) out[j] = static_cast<double>(w[static_cast<size_t>(j)] / sum);
  return out;
}

}  // namespace

TEST_CASE("mean value: partition of unity and linear precision at every scale", "[coords]") {
  for (const auto& c : cages()) {
    for (double scale : {1.0, 1e-3, 1e3}) {
      INFO(c.name << " scaled by " << scale);
      const Mesh cage = cagelab_test::scaled(c.cage, scale);
      const Eigen::MatrixXd V = cagelab_test::points_inside(cage, 300);
      const Eigen::MatrixXd W = mvc(V, cage);
      const double L = bbox_diagonal(cage.V);
      CHECK((W.rowwise().sum().array() - 1.0).abs().maxCoeff() <= 1e-13);
      CHECK(cagelab_test::max_row_distance(W * cage.V, V) <= 1e-12 * L);
    }
  }
}

TEST_CASE("mean value: agrees with an independent long-double evaluation", "[coords]") {
  // The bumpy sphere is non-convex: many faces are seen from behind and must not be dropped.
  for (const auto& c : cages()) {
    INFO(c.name);
    const Eigen::MatrixXd V = cagelab_test::points_inside(c.cage, 40, 5);
    const Eigen::MatrixXd W = mvc(V, c.cage);
    for (Eigen::Index i = 0; i < V.rows(); ++i) {
      const Eigen::VectorXd ref = reference_mvc(V.row(i), c.cage);
      CHECK((W.row(i).transpose() - ref).cwiseAbs().maxCoeff() <= 1e-12 * ref.cwiseAbs().maxCoeff());
    }
  }
}

TEST_CASE("mean value: positive inside a convex cage", "[coords]") {
  const Mesh cage = cagelab_test::icosphere(2);
  const Eigen::MatrixXd W = mvc(cagelab_test::points_inside(cage, 200), cage);
  CHECK(W.minCoeff() > 0.0);
}

TEST_CASE("mean value: an affine map of the cage moves the character by the same map", "[coords][deform]") {
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (const auto& c : cages()) {
    INFO(c.name);
    const Eigen::MatrixXd V = cagelab_test::points_inside(c.cage, 200);
    const Eigen::MatrixXd W = mvc(V, c.cage);
    Eigen::Matrix3d A;
    for (int i = 0; i < 9; ++i) A(i / 3, i % 3) = u(rng);
    A += 2.0 * Eigen::Matrix3d::Identity();
    const Eigen::RowVector3d t(u(rng), u(rng), u(rng));
    const Eigen::MatrixXd C2 = (c.cage.V * A.transpose()).rowwise() + t;
    const Eigen::MatrixXd V2 = (V * A.transpose()).rowwise() + t;
    CHECK(cagelab_test::max_row_distance(W * C2, V2) <= 1e-12 * bbox_diagonal(C2));
  }
}

TEST_CASE("mean value: exact on cage vertices, edges and faces", "[coords]") {
  for (const auto& c : cages()) {
    for (double scale : {1.0, 1e-3, 1e3}) {
      INFO(c.name << " scaled by " << scale);
      const Mesh cage = cagelab_test::scaled(c.cage, scale);
      // Vertices: weight exactly 1.
      const Eigen::MatrixXd Wv = mvc(cage.V, cage);
      CHECK(Wv == Eigen::MatrixXd::Identity(cage.V.rows(), cage.V.rows()));
      // Edges and faces: the segment's linear / the triangle's barycentric coordinates.
      for (Eigen::Index f = 0; f < cage.F.rows(); f += 3) {
        const int i = cage.F(f, 0), j = cage.F(f, 1), k = cage.F(f, 2);
        const Eigen::RowVector3d a = cage.V.row(i), b = cage.V.row(j), cc = cage.V.row(k);
        Eigen::MatrixXd X(2, 3);
        X.row(0) = 0.7 * a + 0.3 * b;
        X.row(1) = 0.2 * a + 0.3 * b + 0.5 * cc;
        const Eigen::MatrixXd W = mvc(X, cage);
        Eigen::RowVectorXd e = Eigen::RowVectorXd::Zero(cage.V.rows()), t = e;
        e[i] = 0.7, e[j] = 0.3;
        t[i] = 0.2, t[j] = 0.3, t[k] = 0.5;
        CHECK((W.row(0) - e).cwiseAbs().maxCoeff() <= 1e-12);
        CHECK((W.row(1) - t).cwiseAbs().maxCoeff() <= 1e-12);
      }
    }
  }
}

TEST_CASE("mean value: stable very close to vertices, edges, faces and face planes", "[coords]") {
  const Mesh cage = cagelab_test::bumpy_sphere(2);
  for (double scale : {1.0, 1e-3, 1e3}) {
    const Mesh c = cagelab_test::scaled(cage, scale);
    const double L = bbox_diagonal(c.V);
    double worst = 0;
    cagelab_test::for_each_near_face_point(c, {1e-4, 1e-7, 1e-9, 1e-11, 1e-13}, true, [&](const Eigen::MatrixXd& X) {
      const Eigen::MatrixXd W = mvc(X, c);
      worst = std::max(worst, (W * c.V - X).norm() / L);
      CHECK(std::abs(W.sum() - 1.0) <= 1e-12);
    });
    INFO("scale " << scale);
    CHECK(worst <= 1e-12);
  }
}

TEST_CASE("mean value: points evaluated together get the weights each gets alone", "[coords]") {
  // The kernel evaluates eight points at a time (one vector lane each) and redoes the special ones
  // one by one: no lane may see another's point, and the groups' result must be the one-point kernel's.
  for (const auto& c : cages()) {
    INFO(c.name);
    const MeanValueCage mc(c.cage.V, c.cage.F);
    const Eigen::MatrixXd X = cagelab_test::mixed_points(c.cage);
    const Eigen::MatrixXd W = mvc(X, c.cage);
    std::vector<double> scratch(static_cast<size_t>(mean_value_scratch_size(mc.nf)));
    Eigen::RowVectorXd w(c.cage.V.rows());
    for (Eigen::Index i = 0; i < X.rows(); ++i) {
      INFO("point " << i);
      CHECK(mvc(X.row(i), c.cage) == W.row(i));  // alone in its group: the same bits
      const double x[3] = {X(i, 0), X(i, 1), X(i, 2)};
      mean_value_point(mc, x, w.data(), scratch.data());
      CHECK((w - W.row(i)).cwiseAbs().maxCoeff() <= 1e-14 * std::max(1.0, w.cwiseAbs().maxCoeff()));
    }
  }
}

TEST_CASE("mean value: a face that repeats a vertex changes no weight", "[coords]") {
  // Such a face has no area and weight 0; its corners' accumulators alias, which the kernel allows.
  const Mesh cage = cagelab_test::icosphere(1);
  const Mesh extra = cagelab_test::with_repeated_vertex_faces(cage);
  const Eigen::MatrixXd X = cagelab_test::points_inside(cage, 21, 4);
  CHECK((mvc(X, extra) - mvc(X, cage)).cwiseAbs().maxCoeff() <= 1e-14);
}

TEST_CASE("corner gather: each cage vertex gets the sum of its corners' values", "[coords]") {
  // A fan around vertex 0 (valence 11, far above its neighbours'), plus icosphere faces: groups of
  // eight vertices with very different valences, and a vertex count that is not a multiple of eight.
  Mesh ico = cagelab_test::icosphere(1);
  const long n0 = ico.V.rows();
  Eigen::MatrixXi F(ico.F.rows() + 11, 3);
  F.topRows(ico.F.rows()) = ico.F;
  for (int i = 0; i < 11; ++i) F.row(ico.F.rows() + i) << 0, 1 + i, 2 + i;
  const long nc = n0 + 3;  // three vertices no face uses
  const CornerGather gather(F, nc);
  const long nf = F.rows();
  REQUIRE(gather.value_count() == 3 * nf + 1);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<double> values(static_cast<size_t>(3 * nf + 1));
  for (auto& v : values) v = u(rng);
  values.back() = 1e300;  // the padding slot: gather() zeroes it itself
  std::vector<double> expected(static_cast<size_t>(nc), 0.0), got(static_cast<size_t>(nc), -7.0);
  double total = 0;
  for (int k = 0; k < 3; ++k)
    for (long f = 0; f < nf; ++f) expected[static_cast<size_t>(F(f, k))] += values[static_cast<size_t>(k * nf + f)];
  for (double e : expected) total += e;
  const double sum = gather.gather(values.data(), got.data());
  for (long j = 0; j < nc; ++j)
    CHECK(got[static_cast<size_t>(j)] == Approx(expected[static_cast<size_t>(j)]).margin(1e-14));
  CHECK(got[static_cast<size_t>(nc - 1)] == 0.0);
  CHECK(sum == Approx(total).margin(1e-12));
}
