// OFF reader: header variants, comments, polygons, counts checked against the data.
#include <sstream>

#include "cagelab/io/read_mesh.h"
#include "cagelab/io/read_off.h"
#include "test_util.h"

using cagelab::Mesh;
using cagelab::Status;

namespace {

Status off_from(const std::string& text, Mesh& m) {
  std::istringstream in(text);
  return cagelab::read_off(in, "mem.off", m);
}

const char* kBody =
    "0 0 0\n1 0 0\n0 1 0\n0 0 1\n"
    "3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";

void check_tetra(const Mesh& m) {
  REQUIRE(m.V.rows() == 4);
  REQUIRE(m.F.rows() == 4);
  CHECK(m.V.row(1) == Eigen::RowVector3d(1, 0, 0));
  CHECK(m.V.row(3) == Eigen::RowVector3d(0, 0, 1));
  CHECK(m.F.row(0) == Eigen::RowVector3i(0, 2, 1));
  CHECK(m.F.row(3) == Eigen::RowVector3i(1, 2, 3));
  CHECK_FALSE(m.triangulated);
}

}  // namespace

TEST_CASE("OFF: counts on the header line or the next, comments and blank lines anywhere", "[io]") {
  const std::vector<std::string> texts = {
      std::string("OFF\n4 4 6\n") + kBody,
      std::string("OFF 4 4 6\n") + kBody,
      std::string("OFF 4 4\n") + kBody,
      std::string("# leading comment\n\nOFF # header comment\n\n# counts next\n4 4 6 # counts\n") +
          "0 0 0 # v0\n\n1 0 0\n# between vertices\n0 1 0\n0 0 1\n3 0 2 1 # face\n\n3 0 1 3\n3 0 3 2\n3 1 2 3",
      std::string("OFF\r\n4 4 6\r\n0 0 0\r\n1 0 0\n0 1 0\r0 0 1\r\n3 0 2 1\n3 0 1 3\r\n3 0 3 2\n3 1 2 3\r\n"),
      std::string("  OFF\n\t4  4\t 6 \n") + kBody,
      std::string("4 4 6\n") + kBody,  // no header word
      std::string("OFF\n4 4 6\n") + "+0 0 0\n1.0e0 0 0\n0 1 -0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n",
  };
  for (const std::string& t : texts) {
    INFO(t);
    Mesh m;
    Status s = off_from(t, m);
    REQUIRE(s.ok);
    check_tetra(m);
  }
}

TEST_CASE("OFF: COFF / NOFF / CNOFF skip colour and normal fields", "[io]") {
  const std::vector<std::string> texts = {
      "COFF\n4 4 6\n0 0 0 255 0 0 255\n1 0 0 0 255 0 255\n0 1 0 0 0 255 255\n0 0 1 9 9 9 9\n"
      "3 0 2 1 255 0 0\n3 0 1 3\n3 0 3 2 0.5 0.5 0.5 1\n3 1 2 3\n",
      "NOFF\n4 4 6\n0 0 0 -1 -1 -1\n1 0 0 1 0 0\n0 1 0 0 1 0\n0 0 1 0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n",
      "CNOFF\n4 4 6\n0 0 0 -1 -1 -1 1 1 1 1\n1 0 0 1 0 0 1 1 1 1\n0 1 0 0 1 0 1 1 1 1\n0 0 1 0 0 1 1 1 1 1\n"
      "3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n",
  };
  for (const std::string& t : texts) {
    INFO(t);
    Mesh m;
    REQUIRE(off_from(t, m).ok);
    check_tetra(m);
  }
}

TEST_CASE("OFF: polygons of any size are fan-split", "[io]") {
  Mesh m;
  REQUIRE(off_from("OFF\n6 2 0\n0 0 0\n1 0 0\n2 1 0\n1 2 0\n0 1 0\n0 0 1\n5 0 1 2 3 4\n3 0 1 5\n", m).ok);
  REQUIRE(m.F.rows() == 4);
  CHECK(m.F.row(0) == Eigen::RowVector3i(0, 1, 2));
  CHECK(m.F.row(2) == Eigen::RowVector3i(0, 3, 4));
  CHECK(m.F.row(3) == Eigen::RowVector3i(0, 1, 5));
  CHECK(m.triangulated);
  CHECK(m.polygon_count == 2);

  Mesh c;
  REQUIRE(cagelab::read_mesh(cagelab_test::test_data("cube.off"), c).ok);
  CHECK(c.V.rows() == 8);
  CHECK(c.F.rows() == 12);
  CHECK(c.triangulated);
}

TEST_CASE("OFF: errors name the line; the output is unchanged", "[io]") {
  struct Case {
    std::string text, expect;
  };
  const std::vector<Case> cases = {
      {"", "mem.off: empty file"},
      {"# only a comment\n", "mem.off: empty file"},
      {"OFX\n", "mem.off:1: not an OFF file"},
      {"OFF\n", "missing vertex and face counts"},
      {"OFF\n4\n", "mem.off:2: missing face count"},
      {"OFF\n4 x 0\n", "mem.off:2: malformed count 'x'"},
      {"OFF\n1000000000000 1000000000000 0\n0 0 0\n", "mem.off:2: declares 1000000000000 vertices"},
      {"OFF\n40 4 0\n" + std::string(kBody), "mem.off:2: declares 40 vertices and 4 faces but only"},
      {"OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n" + std::string(30, ' '),
       "mem.off:10: file ends after 3 of 4 faces"},
      {"OFF\n4 4 0\n0 0 0\n1 0 0\n0 nan 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n",
       "mem.off:5: vertex coordinate 'nan' is not finite"},
      {"OFF\n4 4 0\n0 0 0\n1 0 0\n0 -inf 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n",
       "mem.off:5: vertex coordinate"},
      {"OFF\n4 4 0\n0 0 0\n1 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n", "mem.off:4: vertex has fewer"},
      {"OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 4\n3 0 3 2\n3 1 2 3\n",
       "mem.off:8: face index 4 out of range (4 vertices)"},
      {"OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 -1 2\n3 1 2 3\n", "mem.off:9: face index -1"},
      {"OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n2 0 1\n3 0 3 2\n3 1 2 3\n", "mem.off:8: face has 2 corners"},
      {"OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n1 0\n3 0 1 3\n3 0 3 2\n3 1 2 3\n", "mem.off:7: face has 1 corners"},
      {"OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n4 0 1 3\n3 0 3 2\n3 1 2 3\n",
       "mem.off:8: face declares 4 corners but lists 3"},
      {"OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n1000000 0 1 3\n3 0 3 2\n3 1 2 3\n",
       "mem.off:8: face declares 1000000 corners"},
      {"OFF\n4 0 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n", "mem.off:2: no faces"},
      {"OFF\n0 0 0\n", "mem.off:2: no vertices"},
      {"OFF\n-4 4 0\n", "mem.off:2: negative"},
  };
  for (const Case& c : cases) {
    INFO(c.text);
    Mesh m;
    m.V = Eigen::MatrixXd::Constant(1, 3, 5.0);
    m.F = Eigen::MatrixXi::Constant(1, 3, 0);
    Status s = off_from(c.text, m);
    CHECK_FALSE(s.ok);
    CHECK_THAT(s.message, Catch::Contains(c.expect));
    CHECK(m.V == Eigen::MatrixXd::Constant(1, 3, 5.0));
    CHECK(m.F == Eigen::MatrixXi::Constant(1, 3, 0));
  }
}

TEST_CASE("OFF: a 10 MB line is handled", "[io]") {
  Mesh m;
  Status s = off_from("OFF\n# " + std::string(10u << 20, 'c') + "\n4 4 0\n" + kBody, m);
  REQUIRE(s.ok);
  check_tetra(m);
  Status bad = off_from("OFF\n4 4 0\n0 0 0\n1 0 " + std::string(10u << 20, '1') + "x\n0 1 0\n0 0 1\n" +
                            "3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n",
                        m);
  REQUIRE_FALSE(bad.ok);
  CHECK_THAT(bad.message, Catch::StartsWith("mem.off:4: malformed vertex coordinate"));
  CHECK(bad.message.size() < 200);
}
