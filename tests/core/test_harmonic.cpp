// Harmonic coordinates on a grid: partition of unity, non-negativity, linear reproduction that
// improves as the grid refines, agreement with the exact answer on a tetrahedron, cancellation.
#include <atomic>
#include <cmath>
#include <limits>

#include "cagelab/coords/harmonic.h"
#include "core/cage_fixtures.h"
#include "test_util.h"

using cagelab::Mesh;
using cagelab::Status;

namespace {

// The corner tetrahedron (origin and the unit axes), outward counter-clockwise faces. Its faces pass
// through grid nodes.
Mesh aligned_tet() {
  Mesh m;
  m.V.resize(4, 3);
  m.V << 0, 0, 0,  //
      1, 0, 0,     //
      0, 1, 0,     //
      0, 0, 1;
  m.F.resize(4, 3);
  m.F << 0, 2, 1,  //
      0, 1, 3,     //
      0, 3, 2,     //
      1, 2, 3;
  return m;
}

using cagelab_test::tet_cage;  // a generic tetrahedron, same face order as aligned_tet()
using cagelab_test::unit_box;

// A closed UV sphere (ellipsoid) of rings × segments vertices plus two poles.
Mesh ellipsoid_cage(int rings, int segs, double rx, double ry, double rz) {
  Mesh m;
  const int nv = rings * segs + 2;
  m.V.resize(nv, 3);
  m.V.row(0) << 0, 0, rz;
  m.V.row(nv - 1) << 0, 0, -rz;
  for (int r = 0; r < rings; ++r)
    for (int s = 0; s < segs; ++s) {
      const double th = M_PI * (r + 1) / (rings + 1), ph = 2 * M_PI * s / segs;
      m.V.row(1 + r * segs + s) << rx * std::sin(th) * std::cos(ph), ry * std::sin(th) * std::sin(ph),
          rz * std::cos(th);
    }
  std::vector<Eigen::Vector3i> f;
  for (int s = 0; s < segs; ++s) f.emplace_back(0, 1 + s, 1 + (s + 1) % segs);
  for (int r = 0; r + 1 < rings; ++r)
    for (int s = 0; s < segs; ++s) {
      const int a = 1 + r * segs + s, b = 1 + r * segs + (s + 1) % segs, c = a + segs, d = b + segs;
      f.emplace_back(a, c, d);
      f.emplace_back(a, d, b);
    }
  for (int s = 0; s < segs; ++s)
    f.emplace_back(nv - 1, 1 + (rings - 1) * segs + (s + 1) % segs, 1 + (rings - 1) * segs + s);
  m.F.resize(Eigen::Index(f.size()), 3);
  for (size_t i = 0; i < f.size(); ++i) m.F.row(Eigen::Index(i)) = f[i].transpose();
  return m;
}

// Barycentric coordinates (n×4, each ≥ margin), deterministic.
Eigen::MatrixXd random_barycentric(int n, double margin) {
  Eigen::MatrixXd B(n, 4);
  unsigned s = 12345;
  auto rnd = [&] {
    s = s * 1664525u + 1013904223u;
    return (s >> 8) / double(1 << 24);
  };
  for (int i = 0; i < n; ++i) {
    double b[4], sum = 0;
    for (double& x : b) sum += (x = -std::log(1e-9 + rnd()));
    for (double& x : b) x = margin + (1 - 4 * margin) * x / sum;
    B.row(i) << b[0], b[1], b[2], b[3];
  }
  return B;
}

double max_row_sum_error(const Eigen::MatrixXd& W) { return (W.rowwise().sum().array() - 1.0).abs().maxCoeff(); }
double linear_error(const Eigen::MatrixXd& W, const Mesh& cage, const Eigen::MatrixXd& V) {
  return (W * cage.V - V).rowwise().norm().maxCoeff();
}

}  // namespace

TEST_CASE("harmonic: tetrahedron cage converges to the barycentric coordinates", "[coords]") {
  // The barycentric coordinates are linear, hence harmonic, and match the cage's piecewise-linear
  // boundary values: they are the exact harmonic coordinates of a tetrahedron.
  const Mesh cage = tet_cage();
  const Eigen::MatrixXd B = random_barycentric(300, 0.02);
  const Eigen::MatrixXd V = B * cage.V;
  double prev_lin = std::numeric_limits<double>::infinity(), prev_bary = prev_lin;
  for (int grid : {16, 32, 64}) {
    Eigen::MatrixXd W;
    const Status s = cagelab::harmonic_coordinates(V, cage, grid, W);
    REQUIRE(s.ok);
    REQUIRE(W.rows() == V.rows());
    REQUIRE(W.cols() == 4);
    const double h = 1.14 / grid;  // longest side of the bounding box: 1.14 along y
    CHECK(max_row_sum_error(W) < 1e-12);
    CHECK(W.minCoeff() >= 0.0);
    const double lin = linear_error(W, cage, V);
    const double lin_rms = std::sqrt((W * cage.V - V).rowwise().squaredNorm().mean());
    const double bary_rms = std::sqrt((W - B).array().square().mean());
    INFO("grid " << grid << ": linear error max " << lin << ", rms " << lin_rms << "; rms |W - barycentric| "
                 << bary_rms);
    // Boundary values next to unknowns come from cage points at most half a cell away; the error is
    // first order in the cell size (largest within a cell of the cage).
    CHECK(lin < 0.5 * h);
    CHECK(lin_rms < 0.7 * prev_lin);
    CHECK(bary_rms < 0.7 * prev_bary);
    prev_lin = lin_rms;
    prev_bary = bary_rms;
  }
  CHECK(prev_bary < 0.005);
}

TEST_CASE("harmonic: ellipsoid cage with ~100 handles", "[coords]") {
  const Mesh cage = ellipsoid_cage(9, 11, 1.0, 0.7, 1.2);
  REQUIRE(cage.V.rows() == 101);
  Eigen::MatrixXd V(400, 3);
  for (int i = 0; i < 400; ++i) {  // a spiral well inside
    const double t = i / 399.0, r = 0.6 * std::sqrt(t);
    V.row(i) << r * std::cos(40 * t), 0.7 * r * std::sin(40 * t), 1.2 * (2 * t - 1) * 0.7;
  }
  double prev = std::numeric_limits<double>::infinity();
  for (int grid : {16, 32}) {
    Eigen::MatrixXd W;
    const Status s = cagelab::harmonic_coordinates(V, cage, grid, W);
    REQUIRE(s.ok);
    CHECK(s.warnings.empty());
    CHECK(max_row_sum_error(W) < 1e-12);
    CHECK(W.minCoeff() >= 0.0);
    const double lin = linear_error(W, cage, V);
    CHECK(lin < 0.5 * 2.4 / grid);
    CHECK(lin < prev);
    prev = lin;
  }
}

TEST_CASE("harmonic: box cage, planar grid of points", "[coords]") {
  const Mesh cage = unit_box();
  Eigen::MatrixXd V(121, 3);
  for (int i = 0; i < 11; ++i)
    for (int j = 0; j < 11; ++j) V.row(11 * i + j) << 0.05 + 0.09 * i, 0.05 + 0.09 * j, 0.25;
  Eigen::MatrixXd W;
  REQUIRE(cagelab::harmonic_coordinates(V, cage, 24, W, {}, 2).ok);
  CHECK(W.minCoeff() >= 0.0);
  CHECK(max_row_sum_error(W) < 1e-12);
  // The z coordinate is reproduced: the four top corners (z = 1) carry z = 0.25 in total.
  const Eigen::VectorXd top = W.col(4) + W.col(5) + W.col(6) + W.col(7);
  CHECK((top.array() - 0.25).abs().maxCoeff() < 0.5 / 24);
  CHECK((W.array() > 0.0).all());  // every handle influences every point of the plane
}

TEST_CASE("harmonic: a cage whose faces pass through grid nodes is reproduced exactly", "[coords]") {
  // Every Dirichlet neighbour of an unknown then lies on the cage, where the boundary values are exact,
  // and the 7-point Laplacian is exact on linear functions.
  const Mesh box = unit_box();
  Eigen::MatrixXd V = Eigen::MatrixXd::Constant(60, 3, 0.5) + 0.45 * Eigen::MatrixXd::Random(60, 3);
  Eigen::MatrixXd W;
  REQUIRE(cagelab::harmonic_coordinates(V, box, 16, W).ok);
  CHECK(linear_error(W, box, V) < 1e-8);
}

TEST_CASE("harmonic: results do not depend on the thread count", "[coords]") {
  const Mesh cage = ellipsoid_cage(4, 6, 1.0, 1.0, 1.0);
  Eigen::MatrixXd V = 0.5 * Eigen::MatrixXd::Random(50, 3);
  Eigen::MatrixXd W1, W3;
  REQUIRE(cagelab::harmonic_coordinates(V, cage, 20, W1, {}, 1).ok);
  REQUIRE(cagelab::harmonic_coordinates(V, cage, 20, W3, {}, 3).ok);
  CHECK(W1 == W3);
}

TEST_CASE("harmonic: inward cage, open cage, points outside", "[coords]") {
  Mesh cage = aligned_tet();
  const Eigen::MatrixXd V = random_barycentric(40, 0.05) * cage.V;
  Eigen::MatrixXd W_out;
  REQUIRE(cagelab::harmonic_coordinates(V, cage, 24, W_out).ok);

  SECTION("inward orientation gives the same weights") {
    Mesh inward = cage;
    inward.F.col(1).swap(inward.F.col(2));
    Eigen::MatrixXd W_in;
    REQUIRE(cagelab::harmonic_coordinates(V, inward, 24, W_in).ok);
    CHECK((W_in - W_out).cwiseAbs().maxCoeff() < 1e-12);
  }
  SECTION("points outside the cage are reported and still get a partition of unity") {
    Eigen::MatrixXd P = V;
    P.row(0) << 2, 2, 2;
    P.row(1) << -1, 0.2, 0.2;
    Eigen::MatrixXd W;
    const Status s = cagelab::harmonic_coordinates(P, cage, 24, W);
    REQUIRE(s.ok);
    REQUIRE(s.warnings.size() == 1);
    CHECK(s.warnings[0].find("2 vertices") != std::string::npos);
    CHECK(max_row_sum_error(W) < 1e-12);
    CHECK(W.minCoeff() >= 0.0);
    // Point (-1, 0.2, 0.2): its closest cage point is (0, 0.2, 0.2) on face x = 0 (corners 0, 2, 3).
    CHECK(W(1, 1) == Approx(0.0).margin(1e-12));
  }
  SECTION("an open cage binds with a warning") {
    Mesh open = unit_box();
    open.F.conservativeResize(11, 3);
    const Eigen::MatrixXd P = Eigen::MatrixXd::Constant(5, 3, 0.5) + 0.2 * Eigen::MatrixXd::Random(5, 3);
    Eigen::MatrixXd W;
    const Status s = cagelab::harmonic_coordinates(P, open, 16, W);
    REQUIRE(s.ok);
    CHECK_FALSE(s.warnings.empty());
    CHECK(max_row_sum_error(W) < 1e-12);
  }
}

TEST_CASE("harmonic: cancellation leaves the output untouched", "[coords]") {
  const Mesh cage = ellipsoid_cage(5, 8, 1.0, 1.0, 1.0);
  const Eigen::MatrixXd V = 0.5 * Eigen::MatrixXd::Random(30, 3);
  const Eigen::MatrixXd sentinel = Eigen::MatrixXd::Constant(2, 2, 7.0);
  for (double stop_at : {0.0, 0.1, 0.5}) {
    Eigen::MatrixXd W = sentinel;
    std::atomic<int> calls{0};
    double last = -1;
    bool monotone = true;
    const cagelab::Progress progress = [&](double f) {
      ++calls;
      monotone &= f >= last && f <= 1.0;
      last = f;
      return f < stop_at;
    };
    const Status s = cagelab::harmonic_coordinates(V, cage, 24, W, progress, 2);
    INFO("stop at " << stop_at);
    CHECK_FALSE(s.ok);
    CHECK(s.message == "cancelled");
    CHECK(W == sentinel);
    CHECK(calls > 0);
    CHECK(monotone);
  }
  // And a progress that never cancels reaches 1.
  double last = 0;
  Eigen::MatrixXd W;
  REQUIRE(cagelab::harmonic_coordinates(V, cage, 16, W, [&](double f) { return last = f, true; }).ok);
  CHECK(last == 1.0);
}

TEST_CASE("harmonic: bad input fails cleanly", "[coords]") {
  const Mesh cage = tet_cage();
  const Eigen::MatrixXd V = random_barycentric(10, 0.1) * cage.V;
  const Eigen::MatrixXd sentinel = Eigen::MatrixXd::Constant(1, 1, 3.0);
  Eigen::MatrixXd W = sentinel;
  CHECK_FALSE(cagelab::harmonic_coordinates(Eigen::MatrixXd(0, 3), cage, 32, W).ok);
  CHECK_FALSE(cagelab::harmonic_coordinates(V, cage, 4, W).ok);
  CHECK_FALSE(cagelab::harmonic_coordinates(V, cage, 100000, W).ok);
  Eigen::MatrixXd Vnan = V;
  Vnan(3, 1) = std::numeric_limits<double>::quiet_NaN();
  CHECK_FALSE(cagelab::harmonic_coordinates(Vnan, cage, 32, W).ok);
  Mesh bad = cage;
  bad.F(2, 1) = 9;
  const Status s = cagelab::harmonic_coordinates(V, bad, 32, W);
  CHECK_FALSE(s.ok);
  CHECK(s.message.find("out of range") != std::string::npos);
  Mesh flat = cage;
  flat.V.setZero();
  CHECK_FALSE(cagelab::harmonic_coordinates(V, flat, 32, W).ok);
  CHECK(W == sentinel);
}
