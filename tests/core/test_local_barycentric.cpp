// Local barycentric coordinates on the harmonic grid: non-negative, a partition of unity, linear
// reproduction that improves as the grid refines, the hat functions on the cage, more local than mean
// value coordinates, the weighting schemes, and the messages of an unconverged optimisation, a cage
// thinner than the grid, cancellation and bad input.
#include "cagelab/coords/harmonic.h"
#include "cagelab/coords/local_barycentric.h"
#include "core/grid_type_checks.h"
#include "test_util.h"

using cagelab::LbcWeighting;
using cagelab::Mesh;
using cagelab::Status;

namespace {

Status lbc_kernel(const Eigen::MatrixXd& V, const Mesh& cage, int grid, Eigen::MatrixXd& W,
                  const cagelab::Progress& progress, int threads, const cagelab::GridSolverSettings& settings) {
  return cagelab::local_barycentric_coordinates(V, cage, grid, LbcWeighting::Square, W, progress, threads, settings);
}

double lbc_rest_error(const Eigen::MatrixXd& W, const Mesh& cage, const Eigen::MatrixXd& V) {
  return (W * cage.V - V).rowwise().norm().maxCoeff();
}

}  // namespace

// [heavy]: under the sanitizers the weighting schemes' case below covers the same properties at one grid.
TEST_CASE("lbc: non-negative, a partition of unity, linear reproduction improving with the grid", "[coords][heavy]") {
  const Mesh cage = cagelab_test::icosphere(1);
  const Eigen::MatrixXd V = cagelab_test::points_inside(cage, 150, 5);
  double previous = 1e9;
  for (int grid : {12, 24}) {
    CAPTURE(grid);
    const double cell = (cage.V.colwise().maxCoeff() - cage.V.colwise().minCoeff()).maxCoeff() / grid;
    Eigen::MatrixXd W;
    const Status s = cagelab::local_barycentric_coordinates(V, cage, grid, LbcWeighting::Square, W, {}, 2);
    REQUIRE(s.ok);
    REQUIRE(W.cols() == cage.V.rows());
    CHECK((W.rowwise().sum().array() - 1.0).abs().maxCoeff() < 1e-6);
    CHECK(W.minCoeff() >= 0.0);
    const double rest = lbc_rest_error(W, cage, V);
    CHECK(rest < 0.75 * cell);
    CHECK(rest < previous);
    previous = rest;
  }
}

TEST_CASE("lbc: the hat functions on the cage; more local than mean value and harmonic coordinates",
          "[coords][heavy]") {
  const Mesh cage = cagelab_test::bumpy_sphere(1);
  Eigen::MatrixXd P, hats, Wf;
  cagelab_test::points_on_faces(cage, P, hats);
  REQUIRE(cagelab::local_barycentric_coordinates(P, cage, 24, LbcWeighting::Square, Wf, {}, 2).ok);
  CHECK((Wf - hats).cwiseAbs().maxCoeff() < 0.15);
  const Eigen::MatrixXd V = cagelab_test::points_inside(cage, 300, 9);
  Eigen::MatrixXd W, Wh;
  REQUIRE(cagelab::local_barycentric_coordinates(V, cage, 24, LbcWeighting::Square, W, {}, 2).ok);
  REQUIRE(cagelab::harmonic_coordinates(V, cage, 24, Wh, {}, 2).ok);
  const double lbc = cagelab::support_share(W), mvc = cagelab_test::mvc_support_share(V, cage);
  INFO("support share: lbc " << lbc << ", harmonic " << cagelab::support_share(Wh) << ", mvc " << mvc);
  CHECK(lbc < mvc);
  CHECK(lbc < cagelab::support_share(Wh));
}

TEST_CASE("lbc: every weighting scheme gives coordinates; the schemes differ", "[coords]") {
  const Mesh cage = cagelab_test::box();
  const Eigen::MatrixXd V = cagelab_test::points_inside(cage, 60, 4);
  Eigen::MatrixXd first;
  for (LbcWeighting w :
       {LbcWeighting::Constant, LbcWeighting::Linear, LbcWeighting::Square, LbcWeighting::SquareRoot}) {
    CAPTURE(int(w));
    Eigen::MatrixXd W;
    REQUIRE(cagelab::local_barycentric_coordinates(V, cage, 16, w, W, {}, 2).ok);
    CHECK((W.rowwise().sum().array() - 1.0).abs().maxCoeff() < 1e-6);
    CHECK(W.minCoeff() >= 0.0);
    CHECK(lbc_rest_error(W, cage, V) < 0.1);
    if (first.size() == 0)
      first = W;
    else
      CHECK((W - first).cwiseAbs().maxCoeff() > 1e-3);
  }
}

TEST_CASE("lbc: unconverged, too thin, cancelled and bad input say so", "[coords]") {
  cagelab_test::check_grid_kernel_messages(lbc_kernel, "local barycentric coordinates");
}
