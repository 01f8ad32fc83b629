// Maximum entropy coordinates (Hormann, Sukumar 2008): the interior guarantees at three scales, both
// priors against a plain long double solve, the values on and outside the cage, the fallback of points
// that do not converge, cancelling and bad input.
#include <catch2/catch.hpp>
#include <cmath>
#include <vector>

#include "cagelab/coords/max_entropy.h"
#include "core/point_solve_checks.h"

using namespace cagelab;

namespace {

cagelab_test::PointKernel mec_kernel(MaxEntropyPrior prior) {
  return [prior](const Eigen::MatrixXd& V, const Mesh& cage, Eigen::MatrixXd& W, const Progress& p, int threads,
                 PointSolveReport* report, const point_solve_detail::Limits& limits) {
    return mec_detail::maximum_entropy_coordinates_limited(V, cage, prior, W, p, threads, report, limits);
  };
}

using MecReal = long double;
using MecVec = Eigen::Matrix<MecReal, 3, 1>;

/// The definition evaluated plainly in long double: the paper's face functions ρ from areas and the
/// van Oosterom–Strackee terms as written (lengths in units of the cage's diagonal), ρ̂ = ρ / (ρ + δ)
/// with δ the face's area (or its power 3/2), the priors as products of 1 / ρ̂, and an
/// undamped-then-halved Newton iteration on λ with the moments about x.
Eigen::VectorXd mec_reference(const Mesh& cage, const Eigen::RowVector3d& x, MaxEntropyPrior prior) {
  const long nc = cage.V.rows();
  const MecReal L = bbox_diagonal(cage.V);
  std::vector<MecVec> d(static_cast<size_t>(nc));
  for (long j = 0; j < nc; ++j)
    for (int c = 0; c < 3; ++c) d[j][c] = (MecReal(cage.V(j, c)) - MecReal(x[c])) / L;
  std::vector<MecReal> m(static_cast<size_t>(nc), 1);
  for (Eigen::Index f = 0; f < cage.F.rows(); ++f) {
    const MecVec& a = d[cage.F(f, 0)];
    const MecVec& b = d[cage.F(f, 1)];
    const MecVec& c = d[cage.F(f, 2)];
    const MecReal area = (b - a).cross(c - a).norm() / 2;
    MecReal rho, delta;
    if (prior == MaxEntropyPrior::Area) {
      rho = (a.cross(b).norm() + b.cross(c).norm() + c.cross(a).norm() - (b - a).cross(c - a).norm()) / 2;
      delta = area;
    } else {
      const MecReal N = a.dot(b.cross(c));
      const MecReal D =
          a.norm() * b.norm() * c.norm() + a.norm() * b.dot(c) + b.norm() * c.dot(a) + c.norm() * a.dot(b);
      rho = std::sqrt(N * N + D * D) + D;
      delta = std::pow(area, MecReal(1.5));
    }
    for (int k = 0; k < 3; ++k) m[cage.F(f, k)] *= (rho + delta) / rho;
  }
  MecVec lam = MecVec::Zero();
  std::vector<MecReal> w(static_cast<size_t>(nc));
  auto weights = [&](const MecVec& l) {
    MecReal Z = 0;
    for (long j = 0; j < nc; ++j) Z += w[j] = m[j] * std::exp(-l.dot(d[j]));
    for (auto& v : w) v /= Z;
    return std::log(Z);
  };
  MecReal F = weights(lam);
  for (int it = 0; it < 200; ++it) {
    MecVec g = MecVec::Zero();
    Eigen::Matrix<MecReal, 3, 3> H = Eigen::Matrix<MecReal, 3, 3>::Zero();
    for (long j = 0; j < nc; ++j) g -= w[j] * d[j], H += w[j] * d[j] * d[j].transpose();
    H -= g * g.transpose();
    if (g.norm() < 1e-18L) break;
    const MecVec step = -H.ldlt().solve(g);
    MecReal alpha = 1;
    for (int h = 0; h < 60; ++h, alpha /= 2) {
      const MecReal Ft = weights(lam + alpha * step);
      if (Ft <= F + 1e-4L * alpha * g.dot(step) + 1e-17L) {
        F = Ft;
        break;
      }
    }
    lam += alpha * step;
    F = weights(lam);
  }
  Eigen::VectorXd out(nc);
  for (long j = 0; j < nc; ++j) out[j] = static_cast<double>(w[j]);
  return out;
}

}  // namespace

TEST_CASE("maximum entropy coordinates: partition of unity, non-negative, linear precision, scale invariant",
          "[coords]") {
  SECTION("area prior") { cagelab_test::check_interior_guarantees(mec_kernel(MaxEntropyPrior::Area), 40); }
  SECTION("solid angle prior") { cagelab_test::check_interior_guarantees(mec_kernel(MaxEntropyPrior::SolidAngle), 40); }
}

TEST_CASE("maximum entropy coordinates agree with a plain long double solve of the paper's definition", "[coords]") {
  for (const auto prior : {MaxEntropyPrior::Area, MaxEntropyPrior::SolidAngle}) {
    for (const auto& c : cagelab_test::cages()) {
      INFO(c.name << " " << max_entropy_prior_token(prior));
      const Eigen::MatrixXd V = cagelab_test::points_inside(c.cage, 9, 31);
      const Eigen::MatrixXd W = cagelab_test::solve_ok(mec_kernel(prior), V, c.cage);
      for (Eigen::Index i = 0; i < V.rows(); ++i) {
        const Eigen::VectorXd r = mec_reference(c.cage, V.row(i), prior);
        CHECK((W.row(i).transpose() - r).cwiseAbs().maxCoeff() <= 1e-10);
      }
    }
  }
}

TEST_CASE("maximum entropy coordinates: the priors do not favour vertices of high valence", "[coords]") {
  // The poles of this sphere have 24 faces, the other vertices 6. With the plain prior Π 1/ρ_f the
  // poles held all the weight at the centre (two equator vertices 6e-31) and solves took up to 24 steps.
  const Mesh cage = uv_sphere(12, 24);
  const Eigen::MatrixXd V = cagelab_test::points_inside(cage, 400, 5);
  Eigen::MatrixXd centre = Eigen::MatrixXd::Zero(1, 3);
  for (const auto prior : {MaxEntropyPrior::Area, MaxEntropyPrior::SolidAngle}) {
    INFO(max_entropy_prior_token(prior));
    PointSolveReport report;
    const Eigen::MatrixXd W = cagelab_test::solve_ok(mec_kernel(prior), V, cage, &report);
    CHECK(report.failed.empty());
    CHECK(report.max_iterations <= 20);
    CHECK(cagelab_test::max_row_distance(W * cage.V, V) <= 1e-12 * bbox_diagonal(cage.V));
    // At the centre the two poles together weigh at most twice as much as two of the equator's vertices
    // (with Π 1/ρ_f they would hold nearly all the weight).
    const Eigen::MatrixXd Wc = cagelab_test::solve_ok(mec_kernel(prior), centre, cage);
    const Eigen::Index equator = 1 + 5 * 24;
    CHECK(Wc(0, 0) + Wc(0, cage.V.rows() - 1) <= 2 * (Wc(0, equator) + Wc(0, equator + 12)));
  }
}

TEST_CASE("maximum entropy coordinates: values on the cage are its triangles' barycentric coordinates", "[coords]") {
  SECTION("area prior") { cagelab_test::check_cage_values(mec_kernel(MaxEntropyPrior::Area)); }
  SECTION("solid angle prior") { cagelab_test::check_cage_values(mec_kernel(MaxEntropyPrior::SolidAngle)); }
}

TEST_CASE("maximum entropy coordinates: points outside take their closest point's values, with a warning", "[coords]") {
  cagelab_test::check_outside(mec_kernel(MaxEntropyPrior::Area));
}

TEST_CASE("maximum entropy coordinates: points that do not converge are reported and get the fallback", "[coords]") {
  cagelab_test::check_fallback(mec_kernel(MaxEntropyPrior::SolidAngle));
}

TEST_CASE("maximum entropy coordinates: a point 1e-10 of the diagonal from a cage vertex converges", "[coords]") {
  // There one prior outweighs the rest by ~1e50 and the Hessian is ~1e-30: the damped Newton has to cap
  // its steps and take the moments about the heaviest vertex.
  const Mesh cage = cagelab_test::bumpy_sphere(2);
  const double diag = bbox_diagonal(cage.V);
  Eigen::MatrixXd V(2, 3);
  const Eigen::RowVector3d a = cage.V.row(0), centre = cage.V.colwise().mean();
  V.row(0) = a + 1e-10 * diag * (centre - a).normalized();
  V.row(1) = a + 1e-6 * diag * (centre - a).normalized();
  for (const auto prior : {MaxEntropyPrior::Area, MaxEntropyPrior::SolidAngle}) {
    PointSolveReport report;
    const Eigen::MatrixXd W = cagelab_test::solve_ok(mec_kernel(prior), V, cage, &report);
    CHECK(report.failed.empty());
    CHECK(cagelab_test::max_row_distance(W * cage.V, V) <= 1e-12 * diag);
    CHECK(W(0, 0) >= 1.0 - 1e-8);
    CHECK(W(1, 0) >= 1.0 - 1e-4);
  }
}

TEST_CASE("maximum entropy coordinates: cancelling, bad input and threads", "[coords]") {
  cagelab_test::check_cancel_input_threads(mec_kernel(MaxEntropyPrior::Area));
}

TEST_CASE("maximum entropy priors: tokens read back", "[coords]") {
  for (const auto prior : {MaxEntropyPrior::Area, MaxEntropyPrior::SolidAngle}) {
    MaxEntropyPrior p = prior == MaxEntropyPrior::Area ? MaxEntropyPrior::SolidAngle : MaxEntropyPrior::Area;
    CHECK(parse_max_entropy_prior(max_entropy_prior_token(prior), p));
    CHECK(p == prior);
  }
  MaxEntropyPrior p = MaxEntropyPrior::SolidAngle;
  CHECK_FALSE(parse_max_entropy_prior("areas", p));
  CHECK(p == MaxEntropyPrior::SolidAngle);
}
