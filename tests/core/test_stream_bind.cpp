// Streamed binding (stream_bind.h): deform_streaming and write_weights_streaming against bind(),
// Binding::deform and write_weights, for every type of the table; cancel and failure leave no file.
#include "cagelab/stream_bind.h"

#include <atomic>
#include <catch2/catch.hpp>
#include <cmath>

#include "cagelab/io/read_mesh.h"
#include "core/cage_fixtures.h"
#include "test_util.h"

using namespace cagelab;

namespace {

/// A non-affine pose: the cage twisted about z and its vertices pushed along a wave.
Eigen::MatrixXd stream_test_pose(const Mesh& cage) {
  const double L = bbox_diagonal(cage.V);
  Eigen::MatrixXd P = cage.V;
  for (Eigen::Index i = 0; i < P.rows(); ++i) {
    const double a = 0.4 * P(i, 2) / L, x = P(i, 0), y = P(i, 1);
    P(i, 0) = std::cos(a) * x - std::sin(a) * y;
    P(i, 1) = std::sin(a) * x + std::cos(a) * y + 0.05 * L * std::sin(7.0 * double(i));
  }
  return P;
}

struct StreamScene {
  std::string name;
  Mesh character, cage;
};

/// The test models: every `stride`-th vertex of the bundled character in its cage (more than four
/// blocks of `block` rows, a partial last one), and generated cages with points inside, on them and
/// outside (a few blocks of the small size).
std::vector<StreamScene> stream_scenes(long stride = 4, long block = kStreamBlock) {
  std::vector<StreamScene> out;
  StreamScene assets;
  assets.name = "assets";
  Mesh whole;
  REQUIRE(read_mesh(std::string(CAGELAB_ASSETS) + "/character.obj", whole));
  REQUIRE(read_mesh(std::string(CAGELAB_ASSETS) + "/cage.obj", assets.cage));
  assets.character.V.resize((whole.V.rows() + stride - 1) / stride, 3);
  for (Eigen::Index i = 0; i < assets.character.V.rows(); ++i) assets.character.V.row(i) = whole.V.row(stride * i);
  assets.character.F = whole.F.topRows(1);
  REQUIRE(assets.character.V.rows() > 4 * block);
  out.push_back(std::move(assets));
  for (const auto& c : cagelab_test::cages()) {
    StreamScene s;
    s.name = c.name;
    s.cage = c.cage;
    Eigen::MatrixXd inside = cagelab_test::points_inside(c.cage, 2 * 64 + 37, 5);
    const Eigen::MatrixXd mixed = cagelab_test::mixed_points(c.cage);
    s.character.V.resize(inside.rows() + mixed.rows(), 3);
    s.character.V << inside, mixed;
    s.character.F.resize(1, 3);
    s.character.F << 0, 1, 2;
    out.push_back(std::move(s));
  }
  return out;
}

/// The types optimised on the grid (bbw, lbc) stream through harmonic's path (one grid solve, then the
/// interpolation per block); their ADMM is slow on the small cages, so they run on the character only.
bool streamed_here(const StreamScene& scene, const CoordType& t) {
  return scene.name == "assets" || !t.on_grid || t.kind == CoordKind::Harmonic;
}

BindOptions stream_test_options() {
  BindOptions o;
  o.threads = 2;
  o.params[CoordParamId::Grid] = 12;  // small grids: the grid solves stay quick
  return o;
}

}  // namespace

TEST_CASE("deform_streaming equals bind and deform bit for bit for every type", "[deform][coords]") {
  const BindOptions options = stream_test_options();
  for (const StreamScene& scene : stream_scenes()) {
    const Eigen::MatrixXd pose = stream_test_pose(scene.cage);
    for (const CoordType& t : coord_types()) {
      if (!streamed_here(scene, t)) continue;
      INFO(scene.name << ", " << t.token);
      Binding b;
      const Status sb = bind(scene.character, scene.cage, t.kind, b, {}, options);
      REQUIRE(sb);
      const Eigen::MatrixXd stored = b.deform(pose);
      Eigen::MatrixXd streamed;
      const Status ss = deform_streaming(scene.character, scene.cage, t.kind, pose, streamed, {}, options);
      REQUIRE(ss);
      CHECK(cagelab_test::bit_equal(stored, streamed));
      CHECK(ss.warnings == sb.warnings);
      // Small blocks (many of them, a partial last one) give the same rows too.
      Eigen::MatrixXd small = Eigen::MatrixXd::Constant(scene.character.vertex_count(), 3, -1.0);
      const Status sm = bind_streaming(
          scene.character, scene.cage, t.kind,
          [&](long r0, long r1, const Binding& rows, int) {
            if (rows.vertex_count() != r1 - r0) return Status::error("wrong block");
            small.middleRows(r0, r1 - r0) = rows.deform(pose, 1);
            return Status::success();
          },
          {}, options, 64);
      REQUIRE(sm);
      CHECK(cagelab_test::bit_equal(stored, small));
    }
  }
}

TEST_CASE("write_weights_streaming writes today's weights file byte for byte", "[io][coords]") {
  const BindOptions options = stream_test_options();
  cagelab_test::TempDir dir;
  // The file is written in blocks of kStreamBlock / 4 rows.
  for (const StreamScene& scene : stream_scenes(16, kStreamBlock / 4)) {
    for (const CoordType& t : coord_types()) {
      if (!streamed_here(scene, t)) continue;
      INFO(scene.name << ", " << t.token);
      Binding b;
      REQUIRE(bind(scene.character, scene.cage, t.kind, b, {}, options));
      const std::string stored = dir.file("stored.txt"), streamed = dir.file("streamed.txt");
      REQUIRE(write_weights(stored, b.W(), b.Psi()));
      REQUIRE(write_weights_streaming(streamed, scene.character, scene.cage, t.kind, {}, options));
      CHECK(cagelab_test::slurp(stored) == cagelab_test::slurp(streamed));
    }
  }
  CHECK(cagelab_test::listing(dir.path) == std::vector<std::string>{"stored.txt", "streamed.txt"});
}

TEST_CASE("a cancelled or failed streamed run leaves no output", "[io][deform]") {
  const BindOptions options = stream_test_options();
  const std::vector<StreamScene> scenes = stream_scenes();
  const StreamScene& scene = scenes.front();  // many blocks
  cagelab_test::TempDir dir;
  const std::string out = dir.file("w.txt");
  for (const CoordType& t : coord_types()) {
    INFO(t.token);
    // Cancelled after the first reports: no file, and an existing one is left as it was.
    for (const bool existing : {false, true}) {
      if (existing) REQUIRE(write_file_atomically(out, std::string("old\n")));
      std::atomic<int> calls{0};
      const Progress cancel_soon = [&](double) { return ++calls < 2; };
      const Status s = write_weights_streaming(out, scene.character, scene.cage, t.kind, cancel_soon, options);
      REQUIRE_FALSE(s);
      CHECK(s.message == "cancelled");
      if (existing) {
        CHECK(cagelab_test::slurp(out) == "old\n");
        std::filesystem::remove(out);
      }
      CHECK(cagelab_test::listing(dir.path).empty());
      Eigen::MatrixXd V = Eigen::MatrixXd::Zero(2, 3);
      calls = 0;
      const Status d = deform_streaming(scene.character, scene.cage, t.kind, scene.cage.V, V, cancel_soon, options);
      CHECK(d.message == "cancelled");
      CHECK(V.rows() == 2);  // untouched
    }
  }
  // Bad input fails before anything is written.
  Mesh inward = scene.cage;
  inward.F.col(1).swap(inward.F.col(2));
  Status s = write_weights_streaming(out, scene.character, inward, CoordKind::Green, {}, options);
  CHECK_FALSE(s);
  CHECK(s.message.find("inward") != std::string::npos);
  s = write_weights_streaming(out, scene.character, scene.cage, CoordKind::None, {}, options);
  CHECK_FALSE(s);
  CHECK(cagelab_test::listing(dir.path).empty());
  Eigen::MatrixXd V;
  s = deform_streaming(scene.character, scene.cage, CoordKind::MeanValue, scene.cage.V.topRows(3), V, {}, options);
  CHECK_FALSE(s);
  CHECK(V.size() == 0);
  // A parameter out of range fails with bind()'s message, before any solve.
  BindOptions bad = options;
  for (CoordParam p : coord_params()) bad.params[p.id] = p.max + 1;
  for (const CoordType& t : coord_types()) {
    Binding b;
    const Status sb = bind(scene.character, scene.cage, t.kind, b, {}, bad);
    const Status ss = deform_streaming(scene.character, scene.cage, t.kind, scene.cage.V, V, {}, bad);
    CHECK(ss.ok == sb.ok);
    CHECK(ss.message == sb.message);
  }
  // A block that fails mid-way stops the stream with its message.
  std::atomic<long> blocks{0};
  s = bind_streaming(
      scene.character, scene.cage, CoordKind::MeanValue,
      [&](long r0, long, const Binding&, int) {
        ++blocks;
        return r0 >= 2 * kStreamBlock ? Status::error("block failed") : Status::success();
      },
      {}, options);
  CHECK(s.message == "block failed");
  CHECK(blocks.load() < (scene.character.vertex_count() + kStreamBlock - 1) / kStreamBlock);
}
