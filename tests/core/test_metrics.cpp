// Comparison metrics on cases with known answers: hand-made weights, a flat grid with a linear
// function, a tetrahedral cage (mean value coordinates are exactly barycentric there) and a box cage
// with a planar grid of points.
#include <cmath>

#include "cagelab/coords/harmonic.h"
#include "cagelab/coords/mean_value.h"
#include "cagelab/metrics.h"
#include "core/cage_fixtures.h"
#include "test_util.h"

using cagelab::Mesh;

namespace {

using cagelab_test::tet_cage;
using cagelab_test::unit_box;

// A (n+1)×(m+1) grid of points over [0, sx]×[0, sy] in the plane z = 0, two triangles per cell with
// alternating diagonals.
Mesh flat_grid(int n, int m, double sx, double sy) {
  Mesh g;
  g.V.resize((n + 1) * (m + 1), 3);
  for (int j = 0; j <= m; ++j)
    for (int i = 0; i <= n; ++i) g.V.row(j * (n + 1) + i) << sx * i / n, sy * j / m, 0;
  g.F.resize(2 * n * m, 3);
  int f = 0;
  for (int j = 0; j < m; ++j)
    for (int i = 0; i < n; ++i) {
      const int a = j * (n + 1) + i, b = a + 1, c = a + n + 1, d = c + 1;
      if ((i + j) % 2)
        g.F.row(f++) << a, b, d, g.F.row(f++) << a, d, c;
      else
        g.F.row(f++) << a, b, c, g.F.row(f++) << b, d, c;
    }
  return g;
}

// Barycentric coordinates (#P×4) of points P in the tetrahedron T (4×3).
Eigen::MatrixXd barycentric(const Eigen::MatrixXd& P, const Eigen::MatrixXd& T) {
  Eigen::Matrix4d A;
  A.topRows(3) = T.transpose();
  A.row(3).setOnes();
  Eigen::MatrixXd rhs(4, P.rows());
  rhs.topRows(3) = P.transpose();
  rhs.row(3).setOnes();
  return A.fullPivLu().solve(rhs).transpose();
}

}  // namespace

TEST_CASE("metrics: sign of hand-made weights", "[coords]") {
  Eigen::MatrixXd W(3, 4);
  W << 0.5, 0.5, 0.0, 0.0,  //
      1.2, -0.2, 0.0, 0.0,  //
      0.4, 0.3, 0.4, -0.1;
  CHECK(cagelab::min_weight(W) == -0.2);
  CHECK(cagelab::negative_share(W) == Approx(2.0 / 12.0));
  // Rounding noise of a zero weight does not count as negative; a real negative weight does.
  W(0, 2) = -1e-15;
  CHECK(cagelab::negative_share(W) == Approx(2.0 / 12.0));
  W(0, 3) = -1e-6;
  CHECK(cagelab::negative_share(W) == Approx(3.0 / 12.0));
  CHECK(cagelab::min_weight(Eigen::MatrixXd()) == 0.0);
  CHECK(cagelab::negative_share(Eigen::MatrixXd()) == 0.0);
}

TEST_CASE("metrics: support share of hand-made weights", "[coords]") {
  // 4 vertices, 2 handles: handle 0 above 0.01 on 3 vertices, handle 1 on 1 vertex (0.01 itself is out).
  Eigen::MatrixXd W(4, 2);
  W << 0.99, 0.01,  //
      0.5, 0.5,     //
      1.0, 0.0,     //
      0.005, -0.3;
  CHECK(cagelab::support_share(W) == Approx((3.0 / 4 + 1.0 / 4) / 2));
  CHECK(cagelab::support_share(W, 0.6) == Approx((2.0 / 4 + 0.0) / 2));
}

TEST_CASE("metrics: weight falloff along a line", "[coords]") {
  // 11 points on [0, 1] along x (bbox diagonal 1), one handle at the origin with weight exp(-5x):
  // at least 10% of the peak up to x = ln(10)/5 = 0.46, so the farthest such point is x = 0.4.
  Eigen::MatrixXd V = Eigen::MatrixXd::Zero(11, 3), C = Eigen::MatrixXd::Zero(1, 3);
  Eigen::MatrixXd W(11, 1);
  double num = 0, den = 0;
  for (int k = 0; k <= 10; ++k) {
    V(k, 0) = k / 10.0;
    W(k, 0) = std::exp(-5.0 * V(k, 0));
    num += W(k, 0) * V(k, 0);
    den += W(k, 0);
  }
  const cagelab::WeightFalloff f = cagelab::weight_falloff(V, C, W);
  CHECK(f.radius == Approx(0.4));
  CHECK(f.mean_distance == Approx(num / den));
  // The profile: bands of 0.1 diagonals, each pair counted once, the weight decreasing band by band.
  REQUIRE(f.band_mean.size() == 10);
  long pairs = 0;
  double total = 0;
  for (size_t b = 0; b < f.band_mean.size(); ++b) {
    pairs += f.band_count[b];
    if (f.band_count[b]) total += f.band_mean[b] * double(f.band_count[b]);
  }
  CHECK(pairs == 11);
  CHECK(total == Approx(W.sum()));
  CHECK(f.band_mean.front() > f.band_mean.back());
  // A second handle at the far end with the mirrored weight has the same radius and mean distance.
  Eigen::MatrixXd C2(2, 3), W2(11, 2);
  C2 << 0, 0, 0, 1, 0, 0;
  W2.col(0) = W.col(0);
  W2.col(1) = W.col(0).reverse();
  const cagelab::WeightFalloff f2 = cagelab::weight_falloff(V, C2, W2);
  CHECK(f2.radius == Approx(0.4));
  CHECK(f2.mean_distance == Approx(num / den));
}

TEST_CASE("metrics: cotangent Laplacian and Dirichlet energy on a flat grid", "[coords]") {
  const Mesh g = flat_grid(8, 5, 2.0, 1.0);
  const Eigen::SparseMatrix<double> L = cagelab::cotangent_laplacian(g.V, g.F);
  const Eigen::MatrixXd Ld = L;
  CHECK((Ld - Ld.transpose()).cwiseAbs().maxCoeff() < 1e-14);
  CHECK(Ld.rowwise().sum().cwiseAbs().maxCoeff() < 1e-13);
  // A linear function f = 3x - 2y + 5: ∫|∇f|² = area × |∇f|² = 2 × 13; a constant: 0.
  Eigen::MatrixXd W(g.V.rows(), 2);
  W.col(0) = 3 * g.V.col(0) - 2 * g.V.col(1) + Eigen::VectorXd::Constant(g.V.rows(), 5.0);
  W.col(1).setConstant(0.25);
  const Eigen::VectorXd e = cagelab::dirichlet_energies(g.V, g.F, W);
  CHECK(e[0] == Approx(26.0).epsilon(1e-12));
  CHECK(e[1] == Approx(0.0).margin(1e-12));
  CHECK(cagelab::dirichlet_energy(g.V, g.F, W) == Approx(13.0).epsilon(1e-12));
  // The energy is dimensionless: the same function on a scaled, rotated, moved copy of the surface.
  Eigen::Matrix3d R;
  R = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized());
  const Eigen::MatrixXd V2 = ((10.0 * g.V) * R.transpose()).rowwise() + Eigen::RowVector3d(4, -1, 2);
  CHECK(cagelab::dirichlet_energy(V2, g.F, W) == Approx(13.0).epsilon(1e-10));
}

TEST_CASE("metrics: deformation difference and rest error", "[coords]") {
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(4, 3), B = A;
  B.row(2) << 3, 4, 0;
  const cagelab::DeformationDifference d = cagelab::deformation_difference(A, B, 5.0);
  CHECK(d.max == Approx(1.0));
  CHECK(d.rms == Approx(std::sqrt(25.0 / 4) / 5));

  // Barycentric weights on a tetrahedron reproduce the points exactly.
  Mesh cage = tet_cage();
  cage.V << 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1;  // the corner tetrahedron, for easy normals
  Eigen::MatrixXd P(3, 3);
  P << 0.1, 0.2, 0.3, 0.25, 0.25, 0.25, 0.6, 0.1, 0.1;
  const Eigen::MatrixXd Wb = barycentric(P, cage.V);
  CHECK(cagelab::rest_error(P, cage.V, cage.F, Wb) < 1e-15);
  // Perturbing one weight pair moves point 0 by 0.1 × (corner 1 - corner 0) = 0.1 along x.
  Eigen::MatrixXd Wp = Wb;
  Wp(0, 1) += 0.1, Wp(0, 0) -= 0.1;
  CHECK(cagelab::rest_error(P, cage.V, cage.F, Wp) == Approx(0.1 / cagelab::bbox_diagonal(P)));
  // Green-style face term: points shifted by t along the unit normal of face 3 (x + y + z = 1).
  Eigen::MatrixXd Psi = Eigen::MatrixXd::Zero(3, 4);
  Psi.col(3) << 0.05, -0.02, 0.1;
  const Eigen::RowVector3d n = Eigen::RowVector3d(1, 1, 1).normalized();
  const Eigen::MatrixXd Pg = P + Psi.col(3) * n;
  CHECK(cagelab::rest_error(Pg, cage.V, cage.F, Wb, Psi) < 1e-15);
  CHECK(cagelab::rest_error(Pg, cage.V, cage.F, Wb) > 0.01);
  CHECK(cagelab::rest_error(P, cage.V) ==
        Approx(cagelab::deformation_difference(cage.V, P, 1).max / cagelab::bbox_diagonal(P)));
}

TEST_CASE("metrics: tetrahedral cage, mean value and harmonic against barycentric", "[coords]") {
  const Mesh cage = tet_cage();
  // A small character inside: a flat grid tilted into the tetrahedron.
  Mesh ch = flat_grid(6, 6, 0.25, 0.25);
  ch.V = ch.V.rowwise() + Eigen::RowVector3d(0.1, 0.1, 0.1);
  ch.V.col(2) += 0.2 * ch.V.col(0);
  const Eigen::MatrixXd B = barycentric(ch.V, cage.V);
  REQUIRE(B.minCoeff() > 0.01);

  Eigen::MatrixXd Wm;
  REQUIRE(cagelab::mean_value_coordinates(ch.V, cage.V, cage.F, Wm).ok);
  // Mean value coordinates of a tetrahedron are its barycentric coordinates.
  CHECK((Wm - B).cwiseAbs().maxCoeff() < 1e-10);
  const cagelab::WeightMetrics mb = cagelab::weight_metrics(ch.V, ch.F, cage.V, B);
  const cagelab::WeightMetrics mm = cagelab::weight_metrics(ch.V, ch.F, cage.V, Wm);
  CHECK(mm.negative_share == 0.0);
  CHECK(mm.min_weight == Approx(B.minCoeff()).margin(1e-10));
  CHECK(mm.locality_support_share == mb.locality_support_share);
  CHECK(mm.smoothness_dirichlet == Approx(mb.smoothness_dirichlet).epsilon(1e-8));
  CHECK(cagelab::rest_error(ch.V, cage.V, cage.F, Wm) < 1e-12);
  // The Dirichlet energy of barycentric coordinate j is known: area × |∇b_j|², with ∇b_j the
  // gradient of the linear function projected onto the (planar) character.
  {
    auto edge = [&](int a, int b) -> Eigen::Vector3d { return (ch.V.row(b) - ch.V.row(a)).transpose(); };
    const Eigen::Vector3d n = edge(0, 1).cross(edge(0, 7)).normalized();
    double area = 0;
    for (Eigen::Index f = 0; f < ch.F.rows(); ++f)
      area += 0.5 * edge(ch.F(f, 0), ch.F(f, 1)).cross(edge(ch.F(f, 0), ch.F(f, 2))).norm();
    // b = A⁻¹ (p, 1) with A = [Cᵀ; 1 1 1 1]: ∇b_j is the first three entries of row j of A⁻¹.
    Eigen::Matrix4d A;
    A.topRows(3) = cage.V.transpose();
    A.row(3).setOnes();
    const Eigen::Matrix4d Ai = A.inverse();
    double mean = 0;
    for (int j = 0; j < 4; ++j) {
      const Eigen::Vector3d gr = Ai.row(j).head<3>().transpose();
      mean += area * (gr - gr.dot(n) * n).squaredNorm() / 4;
    }
    CHECK(mb.smoothness_dirichlet == Approx(mean).epsilon(1e-10));
  }

  // Harmonic coordinates converge to the same answers.
  double prev = 1e9;
  for (int grid : {16, 32}) {
    Eigen::MatrixXd Wh;
    REQUIRE(cagelab::harmonic_coordinates(ch.V, cage, grid, Wh).ok);
    const cagelab::WeightMetrics mh = cagelab::weight_metrics(ch.V, ch.F, cage.V, Wh);
    CHECK(mh.negative_share == 0.0);
    CHECK(mh.min_weight >= 0.0);
    const double err = cagelab::rest_error(ch.V, cage.V, cage.F, Wh);
    CHECK(err < prev);
    prev = err;
    CHECK(mh.smoothness_dirichlet == Approx(mb.smoothness_dirichlet).epsilon(0.15));
    const cagelab::DeformationDifference dd = cagelab::deformation_difference(Wh * cage.V, Wm * cage.V, 1.0);
    CHECK(dd.max == Approx(cagelab::rest_error(ch.V, cage.V, cage.F, Wh) * cagelab::bbox_diagonal(ch.V)));
  }
}

TEST_CASE("metrics: box cage with a planar grid of points", "[coords]") {
  const Mesh cage = unit_box();
  // 3×3 points on the mid-plane z = 0.5 at x, y ∈ {0, 0.5, 1}: with the box's trilinear coordinates
  // corner (a, b, c) has weight |1-a-x| |1-b-y| / 2, non-zero on the 4 points of its quarter.
  Mesh plane = flat_grid(2, 2, 1.0, 1.0);
  plane.V.col(2).setConstant(0.5);
  Eigen::MatrixXd T(9, 8);
  for (int i = 0; i < 9; ++i)
    for (int c = 0; c < 8; ++c) {
      const double x = plane.V(i, 0), y = plane.V(i, 1);
      T(i, c) = ((c & 1) ? x : 1 - x) * ((c & 2) ? y : 1 - y) * 0.5;
    }
  const cagelab::WeightMetrics mt = cagelab::weight_metrics(plane.V, plane.F, cage.V, T);
  CHECK(mt.negative_share == 0.0);
  CHECK(mt.min_weight == 0.0);
  CHECK(mt.locality_support_share == Approx(4.0 / 9.0));
  CHECK(cagelab::rest_error(plane.V, cage.V, cage.F, T) < 1e-15);

  // Mean value coordinates of the convex box are positive inside: no negative weights, every handle
  // influencing every interior point.
  // (Trilinear weights there are at least 0.3 × 0.3 × 0.4 = 0.036.)
  Mesh inner = flat_grid(8, 8, 0.4, 0.4);
  inner.V = inner.V.rowwise() + Eigen::RowVector3d(0.3, 0.3, 0.4);
  Eigen::MatrixXd Wm, Wh;
  REQUIRE(cagelab::mean_value_coordinates(inner.V, cage.V, cage.F, Wm).ok);
  REQUIRE(cagelab::harmonic_coordinates(inner.V, cage, 24, Wh).ok);
  const cagelab::WeightMetrics mm = cagelab::weight_metrics(inner.V, inner.F, cage.V, Wm);
  const cagelab::WeightMetrics mh = cagelab::weight_metrics(inner.V, inner.F, cage.V, Wh);
  for (const cagelab::WeightMetrics* m : {&mm, &mh}) {
    CHECK(m->negative_share == 0.0);
    CHECK(m->min_weight > 0.0);
    CHECK(m->locality_support_share == 1.0);  // every weight above 0.01 this far from the faces
  }
  // Two smooth interpolants of nearly the same boundary data fall off alike.
  CHECK(mh.locality_falloff_radius == Approx(mm.locality_falloff_radius).epsilon(0.1));
  CHECK(mh.locality_falloff_mean_distance == Approx(mm.locality_falloff_mean_distance).epsilon(0.05));
  CHECK(cagelab::rest_error(inner.V, cage.V, cage.F, Wm) < 1e-10);
  CHECK(cagelab::rest_error(inner.V, cage.V, cage.F, Wh) < 0.5 / 24 / cagelab::bbox_diagonal(inner.V));
  // Both are smooth interpolants of nearly the same boundary data: their deformations agree closely.
  Eigen::MatrixXd pose = cage.V;
  pose.row(7) += Eigen::RowVector3d(0.3, 0.2, 0.4);
  const cagelab::DeformationDifference d =
      cagelab::deformation_difference(Wm * pose, Wh * pose, cagelab::bbox_diagonal(inner.V));
  CHECK(d.max < 0.05);
  CHECK(d.rms <= d.max);
}
