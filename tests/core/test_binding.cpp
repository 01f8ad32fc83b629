// bind(), Binding (deform, from_weights) and PosedCharacter (set_pose, move_handles).
#include "cagelab/bind.h"

#include <atomic>
#include <catch2/catch.hpp>
#include <chrono>
#include <limits>
#include <random>
#include <thread>

#include "core/cage_fixtures.h"

using namespace cagelab;
using cagelab_test::max_row_distance;

namespace {

Mesh character_in(const Mesh& cage, int n, unsigned seed = 3) {
  Mesh m;
  m.V = cagelab_test::points_inside(cage, n, seed);
  m.F = Eigen::MatrixXi(1, 3);
  m.F << 0, 1, 2;
  return m;
}

/// A random pose: every cage vertex moved by up to 20% of the diagonal.
Eigen::MatrixXd random_pose(const Mesh& cage, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-0.1, 0.1);
  const double L = bbox_diagonal(cage.V);
  Eigen::MatrixXd P = cage.V;
  for (Eigen::Index i = 0; i < P.rows(); ++i)
    for (int d = 0; d < 3; ++d) P(i, d) += u(rng) * L;
  return P;
}

}  // namespace

TEST_CASE("bind reproduces the rest pose for both kinds", "[coords][deform]") {
  const Mesh cage = cagelab_test::bumpy_sphere(2);
  const Mesh character = character_in(cage, 400);
  const double L = bbox_diagonal(cage.V);
  for (CoordKind kind : {CoordKind::MeanValue, CoordKind::Green}) {
    Binding b;
    const Status s = bind(character, cage, kind, b);
    REQUIRE(s.ok);
    CHECK(b.kind() == kind);
    CHECK(b.vertex_count() == character.vertex_count());
    CHECK(b.cage_vertex_count() == cage.vertex_count());
    CHECK(b.cage_face_count() == cage.face_count());
    CHECK(b.W().rows() == character.vertex_count());
    CHECK(b.W().cols() == cage.vertex_count());
    if (kind == CoordKind::Green) {
      CHECK(b.Psi().rows() == character.vertex_count());
      CHECK(b.Psi().cols() == cage.face_count());
    } else {
      CHECK(b.Psi().size() == 0);
    }
    CHECK(max_row_distance(b.deform(cage.V), character.V) <= 1e-10 * L);
    CHECK(b.deform(Eigen::MatrixXd::Zero(3, 3)).rows() == 0);  // wrong shape
  }
}

TEST_CASE("the thread count does not change the weights", "[coords]") {
  const Mesh cage = cagelab_test::bumpy_sphere(1);
  const Mesh character = character_in(cage, 300);
  for (CoordKind kind : {CoordKind::MeanValue, CoordKind::Green}) {
    Binding one, three;
    BindOptions o1, o3;
    o1.threads = 1;
    o3.threads = 3;
    REQUIRE(bind(character, cage, kind, one, {}, o1).ok);
    REQUIRE(bind(character, cage, kind, three, {}, o3).ok);
    CHECK(one.W() == three.W());
    CHECK(one.Psi() == three.Psi());
  }
}

TEST_CASE("bind rejects bad input and leaves the binding untouched", "[coords]") {
  const Mesh cage = cagelab_test::box();
  const Mesh character = character_in(cage, 20);
  Binding b;
  REQUIRE(bind(character, cage, CoordKind::MeanValue, b).ok);
  const Eigen::MatrixXd W = b.W();

  Mesh empty;
  CHECK_FALSE(bind(empty, cage, CoordKind::MeanValue, b).ok);
  CHECK_FALSE(bind(character, empty, CoordKind::Green, b).ok);
  Mesh nan_char = character;
  nan_char.V(3, 1) = std::numeric_limits<double>::quiet_NaN();
  CHECK_FALSE(bind(nan_char, cage, CoordKind::MeanValue, b).ok);
  Mesh bad_cage = cage;
  bad_cage.F(5, 2) = 8;
  const Status s = bind(character, bad_cage, CoordKind::Green, b);
  CHECK_FALSE(s.ok);
  CHECK(s.message.find("vertex 8") != std::string::npos);
  CHECK_FALSE(bind(character, cage, CoordKind::None, b).ok);
  CHECK(b.kind() == CoordKind::MeanValue);
  CHECK(b.W() == W);
}

TEST_CASE("cancelling a bind returns 'cancelled' and leaves the binding untouched", "[coords]") {
  const Mesh cage = cagelab_test::bumpy_sphere(2);
  const Mesh character = character_in(cage, 200);
  Binding b;
  REQUIRE(bind(character, cage, CoordKind::Green, b).ok);
  const Eigen::MatrixXd W = b.W(), Psi = b.Psi();

  for (CoordKind kind : {CoordKind::MeanValue, CoordKind::Green}) {
    // At once.
    Status s = bind(character, cage, kind, b, [](double) { return false; });
    CHECK_FALSE(s.ok);
    CHECK(s.message == "cancelled");
    // Midway, on several threads: progress only ever comes from this thread.
    Mesh big = character_in(cage, 3000, 11);
    const std::thread::id me = std::this_thread::get_id();
    std::atomic<int> calls{0}, foreign{0};
    BindOptions opt;
    opt.threads = 3;
    s = bind(
        big, cage, kind, b,
        [&](double f) {
          if (std::this_thread::get_id() != me) ++foreign;
          ++calls;
          return f < 0.01 && calls < 2;
        },
        opt);
    CHECK_FALSE(s.ok);
    CHECK(s.message == "cancelled");
    CHECK(foreign == 0);
  }
  CHECK(b.kind() == CoordKind::Green);
  CHECK(b.W() == W);
  CHECK(b.Psi() == Psi);
}

TEST_CASE("progress reaches 1 from the calling thread", "[coords]") {
  const Mesh cage = cagelab_test::icosphere(1);
  const Mesh character = character_in(cage, 500);
  const std::thread::id me = std::this_thread::get_id();
  double last = -1;
  bool monotone = true, same_thread = true;
  Binding b;
  BindOptions opt;
  opt.threads = 2;
  REQUIRE(bind(
              character, cage, CoordKind::MeanValue, b,
              [&](double f) {
                monotone = monotone && f >= last && f <= 1.0;
                same_thread = same_thread && std::this_thread::get_id() == me;
                last = f;
                return true;
              },
              opt)
              .ok);
  CHECK(monotone);
  CHECK(same_thread);
  CHECK(last == 1.0);
}

TEST_CASE("from_weights checks shapes and reproduces the deformation", "[coords][deform]") {
  const Mesh cage = cagelab_test::bumpy_sphere(1);
  const Mesh character = character_in(cage, 100);
  const Eigen::MatrixXd P = random_pose(cage, 5);
  for (CoordKind kind : {CoordKind::MeanValue, CoordKind::Green}) {
    Binding b, c;
    REQUIRE(bind(character, cage, kind, b).ok);
    REQUIRE(Binding::from_weights(cage, kind, b.W(), b.Psi(), c).ok);
    CHECK(c.kind() == kind);
    CHECK(c.deform(P) == b.deform(P));
  }
  Binding b;
  REQUIRE(bind(character, cage, CoordKind::Green, b).ok);
  Binding c;
  CHECK_FALSE(Binding::from_weights(cage, CoordKind::Green, b.W(), Eigen::MatrixXd(), c).ok);
  CHECK_FALSE(Binding::from_weights(cage, CoordKind::MeanValue, b.W(), b.Psi(), c).ok);
  CHECK_FALSE(Binding::from_weights(cage, CoordKind::MeanValue, b.W().leftCols(5), Eigen::MatrixXd(), c).ok);
  CHECK_FALSE(Binding::from_weights(cage, CoordKind::Green, b.W(), b.Psi().leftCols(3), c).ok);
  CHECK_FALSE(Binding::from_weights(cage, CoordKind::None, b.W(), Eigen::MatrixXd(), c).ok);
  Eigen::MatrixXd Wnan = b.W();
  Wnan(0, 0) = std::numeric_limits<double>::infinity();
  CHECK_FALSE(Binding::from_weights(cage, CoordKind::MeanValue, Wnan, Eigen::MatrixXd(), c).ok);
  CHECK(c.kind() == CoordKind::None);
}

TEST_CASE("PosedCharacter: full re-pose and incremental updates agree with deform", "[deform]") {
  const Mesh cage = cagelab_test::bumpy_sphere(2);
  const Mesh character = character_in(cage, 2000);
  const double L = bbox_diagonal(cage.V);
  // Somigliana with and without bulging: without it a drag changes only the moved vertices' terms,
  // with it every face's traction (a re-pose); both with the fitted similarity changing every step.
  struct Case {
    CoordKind kind;
    double nu, gamma;
  };
  for (const Case& c : {Case{CoordKind::MeanValue, 0, 0}, Case{CoordKind::Green, 0, 0},
                        Case{CoordKind::Somigliana, 0.3, 0.0}, Case{CoordKind::Somigliana, 0.3, 1.5}}) {
    const CoordKind kind = c.kind;
    INFO(coord_kind_name(kind) << " nu " << c.nu << " gamma " << c.gamma);
    BindOptions o;
    o.params[CoordParamId::Nu] = c.nu;
    o.params[CoordParamId::Gamma] = c.gamma;
    Binding b;
    REQUIRE(bind(character, cage, kind, b, {}, o).ok);
    PosedCharacter pose(b);
    CHECK(max_row_distance(pose.vertices(), character.V) <= 1e-6 * L);  // float weights
    CHECK(pose.cage() == cage.V);

    const Eigen::MatrixXd P = random_pose(cage, 9);
    pose.set_pose(P);
    const Eigen::MatrixXd full = b.deform(P);
    CHECK(max_row_distance(pose.vertices(), full) <= 1e-6 * L);

    // Many drags of a few handles: the incremental result equals a full re-pose of the same
    // (float-weight) map to double rounding, and deform() to float rounding.
    std::mt19937 rng(21);
    std::uniform_int_distribution<int> pick(0, static_cast<int>(cage.V.rows()) - 1);
    std::uniform_real_distribution<double> u(-0.02, 0.02);
    Eigen::MatrixXd Q = P;
    PosedCharacter reference(b);
    const int steps = kind == CoordKind::Somigliana ? 60 : 200;
    for (int step = 0; step < steps; ++step) {
      std::vector<int> moved;
      for (int k = 0; k < 1 + step % 5; ++k) moved.push_back(pick(rng));
      for (int j : moved)
        for (int d = 0; d < 3; ++d) Q(j, d) += u(rng) * L;
      pose.move_handles(moved, Q);
      if (step % 20 == 19) {
        reference.set_pose(Q);
        CHECK(max_row_distance(pose.vertices(), reference.vertices()) <= 1e-12 * L);
      }
    }
    CHECK(pose.cage() == Q);
    const Eigen::MatrixXd incremental = pose.vertices();
    CHECK(max_row_distance(incremental, b.deform(Q)) <= 1e-6 * L);
    pose.set_pose(Q);
    CHECK(max_row_distance(incremental, pose.vertices()) <= 1e-12 * L);
  }
}

TEST_CASE("Green deformation follows a similarity of the cage", "[coords][deform]") {
  const Mesh cage = cagelab_test::bumpy_sphere(2);
  const Mesh character = character_in(cage, 300);
  Binding b;
  REQUIRE(bind(character, cage, CoordKind::Green, b).ok);
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  const double k = 2.5;
  const Eigen::RowVector3d t(0.3, -1.0, 4.0);
  const Eigen::MatrixXd P = (k * cage.V * R.transpose()).rowwise() + t;
  const Eigen::MatrixXd expected = (k * character.V * R.transpose()).rowwise() + t;
  CHECK(max_row_distance(b.deform(P), expected) <= 1e-10 * k * bbox_diagonal(cage.V));
  PosedCharacter pose(b);
  std::vector<int> all(static_cast<size_t>(cage.V.rows()));
  for (size_t i = 0; i < all.size(); ++i) all[i] = static_cast<int>(i);
  pose.move_handles(all, P);
  CHECK(max_row_distance(pose.vertices(), expected) <= 1e-6 * k * bbox_diagonal(cage.V));
}

TEST_CASE("parallel blocks: every block runs once, claimed in runs, and cancelling stops the rest", "[binding]") {
  for (long per_claim : {1L, 3L, 16L, 1000L}) {
    for (long n : {0L, 1L, 31L, 32L, 33L, 1000L}) {
      std::vector<std::atomic<int>> runs(static_cast<size_t>(n));
      for (auto& r : runs) r.store(0);
      std::atomic<long> calls{0};
      const bool done = parallel_blocks(
          n, 32, 2, Progress{},
          [&](long b, long e, int) {
            CHECK(b % 32 == 0);
            CHECK(e - b <= 32);
            CHECK(e <= n);
            for (long i = b; i < e; ++i) ++runs[static_cast<size_t>(i)];
            ++calls;
          },
          per_claim);
      CHECK(done);
      CHECK(calls == (n + 31) / 32);
      for (long i = 0; i < n; ++i) CHECK(runs[static_cast<size_t>(i)] == 1);
    }
  }
  // The calling thread reports progress between its claims; a false return stops the rest.
  std::atomic<long> calls{0};
  int reports = 0;
  const bool done = parallel_blocks(
      100000, 32, 1, [&](double) { return ++reports < 2; },
      [&](long, long, int) {
        ++calls;
        std::this_thread::sleep_for(std::chrono::microseconds(200));
      },
      4);
  CHECK_FALSE(done);
  CHECK(calls < 100000 / 32);
  CHECK(calls % 4 == 0);  // whole claims only
}
