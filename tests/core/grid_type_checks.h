#pragma once
// Checks shared by the tests of the coordinate types optimised on the harmonic grid (bounded biharmonic
// weights, local barycentric coordinates): a kernel under test is a function (V, cage, grid, W,
// progress, threads, settings) → Status.
#include <Eigen/Core>
#include <catch2/catch.hpp>
#include <cmath>
#include <functional>
#include <string>

#include "cagelab/coords/grid_weights.h"
#include "cagelab/coords/mean_value.h"
#include "cagelab/metrics.h"
#include "core/cage_fixtures.h"

namespace cagelab_test {

using GridKernel = std::function<cagelab::Status(const Eigen::MatrixXd& V, const cagelab::Mesh& cage, int grid,
                                                 Eigen::MatrixXd& W, const cagelab::Progress& progress, int threads,
                                                 const cagelab::GridSolverSettings& settings)>;

/// Points on the cage's faces (face f, barycentric (0.2, 0.3, 0.5) rotated by f) and the hat functions
/// of the cage vertices there (#points × #C).
inline void points_on_faces(const cagelab::Mesh& cage, Eigen::MatrixXd& P, Eigen::MatrixXd& hats) {
  const Eigen::Index nF = cage.F.rows();
  P.resize(nF, 3);
  hats = Eigen::MatrixXd::Zero(nF, cage.V.rows());
  const double b[3] = {0.2, 0.3, 0.5};
  for (Eigen::Index f = 0; f < nF; ++f) {
    P.row(f).setZero();
    for (int k = 0; k < 3; ++k) {
      const double t = b[(k + f) % 3];
      P.row(f) += t * cage.V.row(cage.F(f, k));
      hats(f, cage.F(f, k)) += t;
    }
  }
}

/// The share of weights above 0.01 (per handle, averaged) of mean value coordinates at V.
inline double mvc_support_share(const Eigen::MatrixXd& V, const cagelab::Mesh& cage) {
  Eigen::MatrixXd W;
  if (!cagelab::mean_value_coordinates(V, cage.V, cage.F, W).ok) return -1;
  return cagelab::support_share(W);
}

/// A cage of one flat box, thinner than a cell of any grid the tests use.
inline cagelab::Mesh flat_box() {
  cagelab::Mesh m = unit_box();
  m.V.col(2) *= 0.01;
  return m;
}

/// The checks every grid type passes: the optimisation that runs out of iterations says so, a cage
/// thinner than a cell everywhere says so, cancellation and bad input leave W untouched and name the type.
inline void check_grid_kernel_messages(const GridKernel& kernel, const std::string& name) {
  const cagelab::Mesh cage = icosphere(1);
  const Eigen::MatrixXd V = points_inside(cage, 40, 11);
  const Eigen::MatrixXd sentinel = Eigen::MatrixXd::Constant(2, 2, 7.0);
  {
    cagelab::GridSolverSettings one;
    one.max_iterations = 1;
    Eigen::MatrixXd W;
    const cagelab::Status s = kernel(V, cage, 16, W, {}, 2, one);
    REQUIRE(s.ok);
    bool said = false;
    for (const std::string& w : s.warnings) said |= w.find(name + ": the optimisation did not converge in 1 iter") == 0;
    CHECK(said);
    CHECK((W.rowwise().sum().array() - 1.0).abs().maxCoeff() < 1e-6);
  }
  {
    const cagelab::Mesh thin = flat_box();
    const Eigen::MatrixXd P = (Eigen::MatrixXd(3, 3) << 0.5, 0.5, 0.005, 0.2, 0.7, 0.004, 0.9, 0.1, 0.006).finished();
    Eigen::MatrixXd W;
    const cagelab::Status s = kernel(P, thin, 16, W, {}, 2, {});
    REQUIRE(s.ok);
    bool said = false;
    for (const std::string& w : s.warnings) said |= w.find("thinner than a grid cell everywhere") != std::string::npos;
    CHECK(said);
    CHECK((W.rowwise().sum().array() - 1.0).abs().maxCoeff() < 1e-9);
  }
  for (double stop_at : {0.0, 0.2, 0.6}) {
    Eigen::MatrixXd W = sentinel;
    const cagelab::Status s = kernel(V, cage, 16, W, [&](double f) { return f < stop_at; }, 2, {});
    CAPTURE(stop_at);
    CHECK_FALSE(s.ok);
    CHECK(s.message == "cancelled");
    CHECK(W == sentinel);
  }
  Eigen::MatrixXd W = sentinel;
  cagelab::Status s = kernel(V, cage, 4, W, {}, 2, {});
  CHECK_FALSE(s.ok);
  CHECK(s.message.find(name + ": grid 4 out of range") == 0);
  Eigen::MatrixXd Vnan = V;
  Vnan(3, 1) = std::nan("");
  s = kernel(Vnan, cage, 16, W, {}, 2, {});
  CHECK_FALSE(s.ok);
  CHECK(s.message.find(name) == 0);
  CHECK(W == sentinel);
}

}  // namespace cagelab_test
