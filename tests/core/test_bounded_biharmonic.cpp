// Bounded biharmonic weights on the harmonic grid: bounds and partition of unity, the hat functions on
// the cage, more local than mean value coordinates, not linearly precise, thread independence, and the
// messages of an unconverged optimisation, a cage thinner than the grid, cancellation and bad input.
#include "cagelab/coords/bounded_biharmonic.h"
#include "cagelab/coords/harmonic.h"
#include "core/grid_type_checks.h"
#include "test_util.h"

using cagelab::Mesh;
using cagelab::Status;

namespace {

Status bbw_kernel(const Eigen::MatrixXd& V, const Mesh& cage, int grid, Eigen::MatrixXd& W,
                  const cagelab::Progress& progress, int threads, const cagelab::GridSolverSettings& settings) {
  return cagelab::bounded_biharmonic_weights(V, cage, grid, W, progress, threads, settings);
}

}  // namespace

TEST_CASE("bbw: bounded, a partition of unity, the hat functions on the cage", "[coords]") {
  for (const auto& cc : {cagelab_test::CageCase{"box", cagelab_test::box()},
                         cagelab_test::CageCase{"icosphere", cagelab_test::icosphere(1)}}) {
    CAPTURE(cc.name);
    const Mesh& cage = cc.cage;
    const int grid = 24;
    const double cell = (cage.V.colwise().maxCoeff() - cage.V.colwise().minCoeff()).maxCoeff() / grid;
    const Eigen::MatrixXd V = cagelab_test::points_inside(cage, 200, 5);
    Eigen::MatrixXd W;
    const Status s = cagelab::bounded_biharmonic_weights(V, cage, grid, W, {}, 2);
    REQUIRE(s.ok);
    REQUIRE(W.rows() == V.rows());
    REQUIRE(W.cols() == cage.V.rows());
    CHECK((W.rowwise().sum().array() - 1.0).abs().maxCoeff() < 1e-6);
    CHECK(W.minCoeff() >= 0.0);
    CHECK(W.maxCoeff() <= 1.0);
    // On the faces: the hat functions, to the grid's accuracy (the boundary values sit on closest points
    // at most half a cell away; the interpolation reaches a cell into the cage).
    Eigen::MatrixXd P, hats, Wf;
    cagelab_test::points_on_faces(cage, P, hats);
    REQUIRE(cagelab::bounded_biharmonic_weights(P, cage, grid, Wf, {}, 2).ok);
    CHECK((Wf - hats).cwiseAbs().maxCoeff() < 0.15);
    // Not linearly precise: the rest pose is off by more than a percent of the cage's size, several times
    // what harmonic coordinates on the same grid miss by.
    Eigen::MatrixXd Wh;
    REQUIRE(cagelab::harmonic_coordinates(V, cage, grid, Wh, {}, 2).ok);
    const double bbw_rest = (W * cage.V - V).rowwise().norm().maxCoeff();
    const double harmonic_rest = (Wh * cage.V - V).rowwise().norm().maxCoeff();
    CHECK(harmonic_rest < 0.75 * cell);
    CHECK(bbw_rest > 0.01 * cagelab::bbox_diagonal(cage.V));
    CHECK(bbw_rest > 4.0 * harmonic_rest);
  }
}

TEST_CASE("bbw: more local than mean value and harmonic coordinates", "[coords]") {
  const Mesh cage = cagelab_test::bumpy_sphere(1);
  const Eigen::MatrixXd V = cagelab_test::points_inside(cage, 300, 9);
  Eigen::MatrixXd W, Wh;
  REQUIRE(cagelab::bounded_biharmonic_weights(V, cage, 24, W, {}, 2).ok);
  REQUIRE(cagelab::harmonic_coordinates(V, cage, 24, Wh, {}, 2).ok);
  const double bbw = cagelab::support_share(W), mvc = cagelab_test::mvc_support_share(V, cage);
  INFO("support share: bbw " << bbw << ", harmonic " << cagelab::support_share(Wh) << ", mvc " << mvc);
  CHECK(bbw < mvc);
  CHECK(bbw < cagelab::support_share(Wh));
}

TEST_CASE("bbw: the solved grid interpolates to the same weights; threads do not change them", "[coords]") {
  const Mesh cage = cagelab_test::icosphere(1);
  const Eigen::MatrixXd V = cagelab_test::points_inside(cage, 60, 3);
  Eigen::MatrixXd W1, W2, Wg;
  REQUIRE(cagelab::bounded_biharmonic_weights(V, cage, 16, W1, {}, 1).ok);
  REQUIRE(cagelab::bounded_biharmonic_weights(V, cage, 16, W2, {}, 3).ok);
  CHECK(W1 == W2);
  cagelab::HarmonicGrid solved;
  REQUIRE(cagelab::bbw_grid_solve(cage, 16, solved, {}, 2).ok);
  REQUIRE(cagelab::harmonic_interpolate(solved, V, Wg).ok);
  CHECK(cagelab_test::bit_equal(Wg, W1));
}

TEST_CASE("bbw: unconverged, too thin, cancelled and bad input say so", "[coords]") {
  cagelab_test::check_grid_kernel_messages(bbw_kernel, "bounded biharmonic weights");
}
