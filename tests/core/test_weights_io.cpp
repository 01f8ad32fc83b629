// Weight files: dense mean value / harmonic and Green layouts (bit-exact round trip), the original
// tool's 6-decimal layout, the sparse triple layout, and clear errors for every wrong shape.
#include <stdlib.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include "cagelab/value_limits.h"
#include "cagelab/weights_io.h"
#include "test_util.h"
#include "core/sentinels.h"

using cagelab::CoordKind;
using cagelab::Status;
using cagelab::WeightsFile;
namespace fs = std::filesystem;

using cagelab_test::bit_equal;
using cagelab_test::TempDir;

namespace {

Eigen::MatrixXd random_weights(unsigned seed, long rows, long cols) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  std::uniform_int_distribution<int> ex(-1070, 1020);
  Eigen::MatrixXd W(rows, cols);
  for (long i = 0; i < W.size(); ++i) {
    double d;
    do {
      if (rng() % 3 == 0) {
        const uint64_t bits = rng();
        std::memcpy(&d, &bits, 8);
      } else {
        d = std::ldexp(u(rng), rng() % 2 ? ex(rng) : 0);
      }
    } while (!std::isfinite(d) || std::abs(d) > cagelab::kMaxWeight);  // the readers refuse larger values
    W.data()[i] = d;
  }
  return W;
}

}  // namespace

TEST_CASE("weights: mean value layout round-trips bit for bit", "[io]") {
  TempDir dir;
  const Eigen::MatrixXd W = random_weights(1, 3000, 37);
  const std::string p = dir.file("w.txt");
  REQUIRE(cagelab::write_weights(p, W).ok);
  WeightsFile r;
  Status s = cagelab::read_weights(p, 3000, 37, 70, r);
  REQUIRE(s.ok);
  CHECK(r.kind == CoordKind::MeanValue);
  CHECK(bit_equal(r.W, W));
  CHECK(r.Psi.size() == 0);
  // The caller may say the vertex-only columns are harmonic weights.
  WeightsFile h;
  REQUIRE(cagelab::read_weights(p, 3000, 37, 70, h, CoordKind::Harmonic).ok);
  CHECK(h.kind == CoordKind::Harmonic);
  CHECK(bit_equal(h.W, W));
  // Single-threaded parse gives the same.
  WeightsFile one;
  REQUIRE(cagelab::read_weights(p, 3000, 37, 70, one, CoordKind::MeanValue, 1).ok);
  CHECK(bit_equal(one.W, W));
}

TEST_CASE("weights: Green layout holds phi then psi and round-trips", "[io]") {
  TempDir dir;
  const Eigen::MatrixXd Phi = random_weights(2, 5000, 8), Psi = random_weights(3, 5000, 12);
  const std::string p = dir.file("g.txt");
  REQUIRE(cagelab::write_weights(p, Phi, Psi).ok);
  WeightsFile r;
  REQUIRE(cagelab::read_weights(p, 5000, 8, 12, r).ok);
  CHECK(r.kind == CoordKind::Green);
  CHECK(bit_equal(r.W, Phi));
  CHECK(bit_equal(r.Psi, Psi));
  // Each line holds #C + #CF values, phi first.
  std::ifstream in(p);
  std::string first;
  std::getline(in, first);
  std::istringstream ls(first);
  std::vector<double> vals;
  for (std::string tok; ls >> tok;) vals.push_back(std::strtod(tok.c_str(), nullptr));
  REQUIRE(vals.size() == 20);
  CHECK(vals[0] == Phi(0, 0));
  CHECK(vals[8] == Psi(0, 0));
  // Streams too.
  std::stringstream ss;
  REQUIRE(cagelab::write_weights(ss, "mem", Phi, Psi).ok);
  WeightsFile r2;
  REQUIRE(cagelab::read_weights(ss, "mem", 5000, 8, 12, r2).ok);
  CHECK(bit_equal(r2.Psi, Psi));
}

TEST_CASE("weights: the original tool's layout (6 decimals, trailing space) reads", "[io]") {
  std::stringstream ss(
      "0.250000 0.250000 0.250000 0.250000 \n1.000000 0.000000 -0.000000 0.000000 \r\n"
      "0.100000 0.200000 0.300000 0.400000 \n\n");
  WeightsFile r;
  Status s = cagelab::read_weights(ss, "orig.txt", 3, 4, 4, r);
  REQUIRE(s.ok);
  CHECK(r.kind == CoordKind::MeanValue);
  CHECK(r.W(0, 0) == 0.25);
  CHECK(r.W(1, 0) == 1.0);
  CHECK(r.W(2, 3) == 0.4);
}

TEST_CASE("weights: wrong shapes and values fail with file:line and change nothing", "[io]") {
  struct Case {
    std::string text, expect;
  };
  const std::string row = "0.25 0.25 0.25 0.25\n";
  const std::vector<Case> cases = {
      {"", "w.txt: empty weights file"},
      {"\n\n", "w.txt: empty weights file"},
      {row + row + row, "w.txt: 3 lines, expected 4 (one per character vertex)"},
      {row + row + row + row + row, "w.txt: 5 lines, expected 4"},
      {"0.2 0.2 0.2 0.2 0.2\n",
       "w.txt:1: 5 values per line, expected 4 (one per cage vertex) or 9 (Green / Triquad Green: 4 phi + "
       "5 psi) or 56 (Somigliana: 36 phi + 20 psi)"},
      {row + row + "0.5 0.5\n" + row, "w.txt:3: 2 values, expected 4"},
      {row + row + "0.5 0.5 0 0 0\n" + row, "w.txt:3: more than 4 values"},
      {row + "0.25 nan 0.25 0.25\n" + row + row, "w.txt:2: value 'nan' is not finite"},
      {row + row + row + "0.25 0.25 -inf 0.25\n", "w.txt:4: value '-inf' is not finite"},
      {row + row + "0.25 0.25 1e999 0.25\n" + row, "w.txt:3: value '1e999' is not finite"},
      {row + row + "0.25 0.25 zero 0.25\n" + row, "w.txt:3: malformed number 'zero'"},
      {row + row + "0.25 0.25 0.2,5 0.25\n" + row, "w.txt:3: malformed number '0.2,5'"},
      {row + row + row + "0.25 \xff\xfe 0.25 0.25\n", "w.txt:4: malformed number '\\xff\\xfe'"},
      {row + "\n" + row + row, "w.txt:2: 0 values, expected 4"},
      {"0.5 0.25 0.25\n" + row + row + row, "w.txt:1: 3 values per line, expected 4"},  // not sparse: not indices
      // Sparse layout (three columns): indices checked, duplicates refused.
      {"0 0 1\n4 1 1\n", "w.txt:2: cage vertex 4 out of range (4 cage vertices)"},
      {"0 0 1\n1 4 1\n", "w.txt:2: mesh vertex 4 out of range (4 vertices)"},
      {"0 0 1\n-1 0 1\n", "w.txt:2: cage vertex -1 out of range"},
      {"0 0 1\n1 1 1\n0 0 0.5\n", "w.txt:3: pair (cage vertex 0, mesh vertex 0) already given on line 1"},
      {"0 0 1\n1 x 1\n", "w.txt:2: malformed mesh vertex index 'x'"},
      {"0 0 1\n1 1 nan\n", "w.txt:2: weight 'nan' is not finite"},
      {"0 0 1\n1 1\n", "w.txt:2: expected 'cage_vertex mesh_vertex weight'"},
  };
  for (const Case& c : cases) {
    INFO(c.text);
    WeightsFile w = cagelab_test::sentinel_weights();
    std::istringstream in(c.text);
    Status s = cagelab::read_weights(in, "w.txt", 4, 4, 5, w);
    CHECK_FALSE(s.ok);
    CHECK_THAT(s.message, Catch::Contains(c.expect));
    CHECK(cagelab_test::is_sentinel(w));
  }
  WeightsFile w = cagelab_test::sentinel_weights();
  Status s = cagelab::read_weights("/nonexistent/w.txt", 4, 4, 5, w);
  CHECK_THAT(s.message, Catch::Contains("/nonexistent/w.txt: no such file"));
  s = cagelab::read_weights(cagelab_test::test_data(""), 4, 4, 5, w);
  CHECK_THAT(s.message, Catch::Contains("is a directory"));
  CHECK(cagelab_test::is_sentinel(w));
}

TEST_CASE("weights: sparse triples, in memory and the arm dataset", "[io]") {
  std::istringstream in("1 0 0.5\n0 0 0.5\n2 1 1\n\n");
  WeightsFile r;
  REQUIRE(cagelab::read_weights(in, "s.txt", 2, 4, 4, r).ok);
  CHECK(r.kind == CoordKind::MeanValue);
  Eigen::MatrixXd expect = Eigen::MatrixXd::Zero(2, 4);
  expect(0, 0) = 0.5;
  expect(0, 1) = 0.5;
  expect(1, 2) = 1;
  CHECK(r.W == expect);

  CAGELAB_REQUIRE_SHARED_DATA();
  const std::string p = cagelab_test::shared_data("arm/arm_cage_cageWeights.txt");
  Eigen::MatrixXd W;
  REQUIRE(cagelab::read_sparse_weights(p, 2089, 58, W).ok);
  CHECK(W.rows() == 2089);
  CHECK(W.cols() == 58);
  CHECK(W(0, 0) == -0.000167);  // first line: "0 0 -0.000167"
  CHECK(W(0, 1) == 0.002031);   // "1 0 0.002031": cage vertex 1, mesh vertex 0
  // Each vertex's weights sum to one, up to the file's 6 decimals.
  double worst = 0;
  for (long i = 0; i < W.rows(); ++i) worst = std::max(worst, std::abs(W.row(i).sum() - 1.0));
  CHECK(worst < 58 * 1e-6);
  WeightsFile auto_detected;
  REQUIRE(cagelab::read_weights(p, 2089, 58, 112, auto_detected).ok);
  CHECK(auto_detected.W == W);
  // The wrong cage for this file is refused.
  Eigen::MatrixXd W2;
  Status s = cagelab::read_sparse_weights(p, 2089, 50, W2);
  CHECK_FALSE(s.ok);
  CHECK_THAT(s.message, Catch::Contains("arm_cage_cageWeights.txt:51: cage vertex 50 out of range"));
}

TEST_CASE("weights: writer refuses mismatched or non-finite matrices", "[io]") {
  TempDir dir;
  Eigen::MatrixXd W = Eigen::MatrixXd::Constant(3, 4, 0.25);
  CHECK_THAT(cagelab::write_weights(dir.file("a.txt"), W, Eigen::MatrixXd::Zero(2, 4)).message,
             Catch::Contains("a.txt: Psi has 2 rows but W has 3"));
  W(1, 1) = std::numeric_limits<double>::infinity();
  CHECK_THAT(cagelab::write_weights(dir.file("b.txt"), W).message, Catch::Contains("b.txt: cannot write non-finite"));
  CHECK(fs::is_empty(dir.path));
}

TEST_CASE("weights: a file of 2M numbers round-trips bit for bit", "[io]") {
  // Large enough for the reader's and the writer's threads to split it (their speed: cagelab-bench).
  TempDir dir;
  const long rows = 20000, cols = 100;
  const Eigen::MatrixXd W = Eigen::MatrixXd::Random(rows, cols);
  const std::string p = dir.file("big.txt");
  REQUIRE(cagelab::write_weights(p, W).ok);
  WeightsFile r;
  REQUIRE(cagelab::read_weights(p, rows, cols, 0, r).ok);
  CHECK(bit_equal(r.W, W));
}
