// fit_pose / FitPoseSolver (fit_pose.h) and the pins file reader (io/read_pose_pins.h).
#include <catch2/catch.hpp>
#include <random>

#include "cagelab/bind.h"
#include "cagelab/fit_pose.h"
#include "cagelab/io/read_mesh.h"
#include "cagelab/io/read_pose_pins.h"
#include "core/cage_fixtures.h"
#include "test_util.h"

using namespace cagelab;
using cagelab_test::max_row_distance;

namespace {

Binding bound(CoordKind kind, const Mesh& cage, int points, unsigned seed = 5) {
  Mesh character;
  character.V = cagelab_test::points_inside(cage, points, seed);
  character.F = Eigen::MatrixXi(1, 3);
  character.F << 0, 1, 2;
  Binding b;
  REQUIRE(bind(character, cage, kind, b));
  return b;
}

Eigen::Matrix3d rotation(double angle, Eigen::Vector3d axis) {
  return Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
}

/// A smooth non-rigid pose: each cage vertex turned about the y axis by an angle growing with its x.
Eigen::MatrixXd twisted(const Eigen::MatrixXd& C, double per_unit) {
  Eigen::MatrixXd P(C.rows(), 3);
  for (Eigen::Index i = 0; i < C.rows(); ++i)
    P.row(i) = (rotation(per_unit * C(i, 0), Eigen::Vector3d::UnitY()) * C.row(i).transpose()).transpose();
  return P;
}

/// The first n vertices of a fixed shuffle of the character, at their positions in `truth`.
std::vector<PosePin> pins_from(const Eigen::MatrixXd& truth, long n, unsigned seed = 11) {
  std::vector<long> order(static_cast<size_t>(truth.rows()));
  for (size_t i = 0; i < order.size(); ++i) order[i] = static_cast<long>(i);
  std::shuffle(order.begin(), order.end(), std::mt19937(seed));
  std::vector<PosePin> pins;
  for (long k = 0; k < n; ++k)
    pins.push_back({order[static_cast<size_t>(k)], truth.row(order[static_cast<size_t>(k)])});
  return pins;
}

double mean_error(const Binding& b, const Eigen::MatrixXd& P, const Eigen::MatrixXd& truth) {
  return (b.deform(P) - truth).rowwise().norm().mean();
}

Eigen::MatrixXd targets_of(const std::vector<PosePin>& pins) {
  Eigen::MatrixXd T(static_cast<long>(pins.size()), 3);
  for (size_t k = 0; k < pins.size(); ++k) T.row(static_cast<long>(k)) = pins[k].target;
  return T;
}

std::vector<long> vertices_of(const std::vector<PosePin>& pins) {
  std::vector<long> v;
  for (const PosePin& p : pins) v.push_back(p.vertex);
  return v;
}

}  // namespace

TEST_CASE("fit_pose recovers a rigid motion of the cage exactly", "[deform]") {
  const Mesh cage = cagelab_test::icosphere(1);
  for (CoordKind kind : {CoordKind::MeanValue, CoordKind::Green}) {
    INFO(coord_kind_label(kind));
    const Binding b = bound(kind, cage, 200);
    const Eigen::MatrixXd P =
        (cage.V * rotation(1.1, {1, 2, 0.5}).transpose()).rowwise() + Eigen::RowVector3d(0.3, -0.2, 0.7);
    const std::vector<PosePin> pins = pins_from(b.deform(P), 6);
    Eigen::MatrixXd fitted;
    REQUIRE(fit_pose(b, pins, {}, FitPoseOptions{}, fitted));
    CHECK(max_row_distance(fitted, P) < 1e-9);
  }
}

TEST_CASE("fit_pose reaches a translation from the rest pose, with either prior", "[deform]") {
  const Mesh cage = cagelab_test::icosphere(1);
  for (CoordKind kind : {CoordKind::MeanValue, CoordKind::Green}) {
    for (PosePrior prior : {PosePrior::Arap, PosePrior::Laplacian}) {
      INFO(coord_kind_label(kind) << (prior == PosePrior::Arap ? " arap" : " laplacian"));
      const Binding b = bound(kind, cage, 100);
      const Eigen::MatrixXd P = cage.V.rowwise() + Eigen::RowVector3d(0.4, 0.1, -0.3);
      FitPoseOptions o;
      o.prior = prior;
      o.rigid_start = false;  // from the rest pose only
      Eigen::MatrixXd fitted;
      REQUIRE(fit_pose(b, pins_from(b.deform(P), 3), {}, o, fitted));
      CHECK(max_row_distance(fitted, P) < 1e-8);
    }
  }
}

TEST_CASE("fit_pose: more pins, closer to the truth", "[deform]") {
  const Mesh cage = cagelab_test::icosphere(1);
  const Binding b = bound(CoordKind::MeanValue, cage, 400);
  const Eigen::MatrixXd truth = b.deform(twisted(cage.V, 0.8));
  double previous = std::numeric_limits<double>::infinity();
  for (long n : {2, 12, 60, 300}) {
    Eigen::MatrixXd fitted;
    REQUIRE(fit_pose(b, pins_from(truth, n), {}, FitPoseOptions{}, fitted));
    const double e = mean_error(b, fitted, truth);
    INFO(n << " pins: mean error " << e);
    CHECK(e < 0.7 * previous);
    previous = e;
  }
  CHECK(previous < 1e-3);  // 900 equations for 126 unknowns: the prior barely matters
}

TEST_CASE("fit_pose is a stationary point of its energy, Green-like types included", "[deform]") {
  const Mesh cage = cagelab_test::icosphere(1);
  for (CoordKind kind : {CoordKind::MeanValue, CoordKind::Green, CoordKind::Somigliana}) {
    INFO(coord_kind_label(kind));
    const Binding b = bound(kind, cage, 120);
    const std::vector<PosePin> pins = pins_from(b.deform(twisted(cage.V, 0.5)), 8);
    FitPoseOptions o;
    o.stiffness = 0.05;  // the pins cannot all be met: a genuine trade-off
    o.tolerance = 1e-12;
    FitPoseSolver solver;
    REQUIRE(solver.setup(b, vertices_of(pins), {}, o));
    const Eigen::MatrixXd T = targets_of(pins);
    Eigen::MatrixXd P;
    REQUIRE(solver.solve(T, cage.V, P));
    const double e0 = solver.energy(T, P);
    std::mt19937 rng(3);
    std::normal_distribution<double> n(0.0, 1.0);
    for (int trial = 0; trial < 4; ++trial) {
      Eigen::MatrixXd D(P.rows(), 3);
      for (Eigen::Index i = 0; i < D.size(); ++i) D.data()[i] = n(rng);
      D *= 1e-3 / D.norm();
      // At a minimum, moving either way costs (to second order) the same: the slope vanishes.
      const double ep = solver.energy(T, P + D), em = solver.energy(T, P - D);
      CHECK(ep > e0 - 1e-12);
      CHECK(em > e0 - 1e-12);
      CHECK(std::abs(ep - em) < 1e-3 * (ep + em - 2 * e0) + 1e-14);
    }
  }
}

TEST_CASE("fit_pose keeps locked cage vertices exactly where they start", "[deform]") {
  const Mesh cage = cagelab_test::icosphere(1);
  const Binding b = bound(CoordKind::MeanValue, cage, 200);
  const std::vector<int> locks = {0, 5, 17, 30};
  std::vector<PosePin> pins = pins_from(b.deform(cage.V), 4);
  for (PosePin& p : pins) p.target += Eigen::RowVector3d(0.3, 0.5, 0.0);
  for (PosePrior prior : {PosePrior::Arap, PosePrior::Laplacian}) {
    FitPoseOptions o;
    o.prior = prior;
    Eigen::MatrixXd fitted;
    REQUIRE(fit_pose(b, pins, locks, o, fitted));
    for (int c : locks) CHECK(fitted.row(c) == cage.V.row(c));
    CHECK(max_row_distance(fitted, cage.V) > 0.1);  // the rest moved
    // The solver object: locks keep the start pose's rows, whatever it is.
    FitPoseSolver solver;
    REQUIRE(solver.setup(b, vertices_of(pins), locks, o));
    const Eigen::MatrixXd start = fitted.array() + 0.01;
    Eigen::MatrixXd next;
    REQUIRE(solver.solve(targets_of(pins), start, next));
    for (int c : locks) CHECK(next.row(c) == start.row(c));
  }
}

TEST_CASE("FitPoseSolver: warm-started drag steps match one-shot solves", "[deform]") {
  const Mesh cage = cagelab_test::icosphere(1);
  const Binding b = bound(CoordKind::MeanValue, cage, 200);
  std::vector<PosePin> pins = pins_from(b.deform(cage.V), 5);
  FitPoseSolver solver;
  FitPoseOptions o;
  o.tolerance = 1e-12;
  o.iterations = 2000;
  REQUIRE(solver.setup(b, vertices_of(pins), {}, o));
  Eigen::MatrixXd P = cage.V;
  for (int step = 1; step <= 5; ++step) {
    pins[0].target += Eigen::RowVector3d(0.02, 0.03, 0.0);
    REQUIRE(solver.solve(targets_of(pins), P, P));  // in place
  }
  o.rigid_start = false;
  Eigen::MatrixXd once;
  REQUIRE(fit_pose(b, pins, {}, o, once));
  CHECK(max_row_distance(P, once) < 1e-6);
}

TEST_CASE("fit_pose refuses bad pins and locks, leaving the output untouched", "[deform]") {
  const Mesh cage = cagelab_test::icosphere(1);
  const Binding b = bound(CoordKind::MeanValue, cage, 50);
  const Eigen::MatrixXd untouched = Eigen::MatrixXd::Constant(3, 3, 7.0);
  const auto refused = [&](const std::vector<PosePin>& pins, const std::vector<int>& locks, const std::string& what) {
    Eigen::MatrixXd out = untouched;
    const Status s = fit_pose(b, pins, locks, FitPoseOptions{}, out);
    INFO(s.message);
    CHECK(!s.ok);
    CHECK(s.message.find(what) != std::string::npos);
    CHECK(out == untouched);
  };
  const Eigen::RowVector3d t(0, 0, 0);
  refused({}, {}, "no pinned vertices");
  refused({{3, t}, {50, t}}, {}, "pin 1: vertex 50 out of range (50 vertices)");
  refused({{-1, t}}, {}, "vertex -1 out of range");
  refused({{3, t}, {4, t}, {3, t}}, {}, "pin 2: vertex 3 pinned twice");
  refused({{3, t}, {4, Eigen::RowVector3d(0, std::nan(""), 0)}}, {}, "pin 1: target is not finite");
  refused({{3, t}}, {42}, "lock 0: cage vertex 42 out of range (42 cage vertices)");
  refused({{3, t}}, {2, 2}, "lock 1: cage vertex 2 locked twice");
  FitPoseSolver solver;
  REQUIRE(solver.setup(b, {1, 2}, {}));
  Eigen::MatrixXd out = untouched;
  CHECK(!solver.solve(Eigen::MatrixXd::Zero(3, 3), cage.V, out));     // 3 targets for 2 pins
  CHECK(!solver.solve(Eigen::MatrixXd::Zero(2, 3), untouched, out));  // start pose of the wrong shape
  CHECK(out == untouched);
}

TEST_CASE("read_pose_pins: lines, comments, and clear errors", "[io]") {
  std::vector<PosePin> pins;
  REQUIRE(parse_pose_pins("# vertex x y z\n\n3 0.5 -1 2e-1  # the hand\r\n  7\t1 2 3\n", "t.txt", 10, pins));
  REQUIRE(pins.size() == 2);
  CHECK(pins[0].vertex == 3);
  CHECK(pins[0].target == Eigen::RowVector3d(0.5, -1, 0.2));
  CHECK(pins[1].vertex == 7);
  const std::vector<PosePin> kept = pins;
  const auto refused = [&](const std::string& text, const std::string& what) {
    const Status s = parse_pose_pins(text, "t.txt", 10, pins);
    INFO(s.message);
    CHECK(!s.ok);
    CHECK(s.message == what);
    CHECK(pins.size() == kept.size());
  };
  refused("1 0 0 0\n10 0 0 0\n", "t.txt:2: vertex index 10 out of range (10 vertices)");
  refused("-1 0 0 0\n", "t.txt:1: vertex index -1 out of range (10 vertices)");
  refused("1 0 nan 0\n", "t.txt:1: coordinate 'nan' is not finite");
  refused("1 0 0 inf\n", "t.txt:1: coordinate 'inf' is not finite");
  refused("# nothing\n\n", "t.txt: no pins (each line: vertex index, then x y z)");
  refused("1 0 0 0\n2 0 0 0\n1 1 1 1\n", "t.txt:3: vertex 1 pinned twice (first on line 1)");
  refused("1 0 0\n", "t.txt:1: expected x y z after vertex index 1");
  refused("1 0 0 0 4\n", "t.txt:1: unexpected '4' after x y z");
  refused("one 0 0 0\n", "t.txt:1: expected a vertex index and x y z, got 'one'");
  refused("1.5 0 0 0\n", "t.txt:1: expected a vertex index and x y z, got '1.5'");
  refused("1 0 x 0\n", "t.txt:1: bad coordinate 'x'");
}

namespace {

/// The mean over `draws` draws of 30 random pins of the whole character's mean vertex error (fraction
/// of its diagonal) when fitting the published pose of a shared character, or -1 when it is absent.
double shared_fit_error(const std::string& dir, const std::string& mesh, const std::string& cage_file,
                        const std::string& pose_file, int draws) {
  Mesh character, cage, pose;
  if (!cagelab_test::have_shared_data()) return -1;
  REQUIRE(read_mesh(cagelab_test::shared_data(dir + mesh), character));
  REQUIRE(read_mesh(cagelab_test::shared_data(dir + cage_file), cage));
  REQUIRE(read_mesh(cagelab_test::shared_data(dir + pose_file), pose));
  Binding b;
  REQUIRE(bind(character, cage, CoordKind::MeanValue, b));
  const Eigen::MatrixXd truth = b.deform(pose.V);
  double sum = 0;
  for (int d = 0; d < draws; ++d) {
    Eigen::MatrixXd P;
    REQUIRE(fit_pose(b, pins_from(truth, 30, static_cast<unsigned>(d)), {}, FitPoseOptions{}, P));
    sum += mean_error(b, P, truth) / bbox_diagonal(character.V);
  }
  return sum / draws;
}

}  // namespace

TEST_CASE("fit_pose: 30 pins give back the published pose of the spiky box and the head", "[deform]") {
  const double box =
      shared_fit_error("spikybox/", "SpikyBox.obj", "SpikyBox_Cage.obj", "SpikyBox_Cage_Deformed.obj", 2);
  if (box < 0) CAGELAB_SKIP("no shared data (" << cagelab_test::shared_data() << ")");
  CHECK(box < 0.01);
  CHECK(shared_fit_error("manhead/", "ManHead.obj", "ManHead_Cage.obj", "ManHead_Cage_Deformed.obj", 2) < 0.01);
}

TEST_CASE("fit_pose: 30 pins give back the published pose of the ogre", "[deform][heavy]") {
  const double e = shared_fit_error("ogre/", "Ogre.obj", "Ogre_Cage.obj", "Ogre_Cage_Deformed.obj", 8);
  if (e < 0) CAGELAB_SKIP("no shared data (" << cagelab_test::shared_data() << ")");
  CHECK(e < 0.01);
}
