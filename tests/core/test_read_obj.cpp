// OBJ reader: face syntaxes, negative indices, polygons, exact coordinates, errors with line numbers.
#include <tiny_obj_loader.h>

#include <cstring>
#include <random>
#include <sstream>

#include "cagelab/io/read_mesh.h"
#include "cagelab/io/read_obj.h"
#include "cagelab/value_limits.h"
#include "test_util.h"
#include "core/sentinels.h"

using cagelab::Mesh;
using cagelab::Status;

namespace {

Status obj_from(const std::string& text, Mesh& m, const std::string& name = "mem.obj") {
  std::istringstream in(text);
  return cagelab::read_obj(in, name, m);
}

const char* kTetra =
    "v 0 0 0\n"
    "v 1 0 0\n"
    "v 0 1 0\n"
    "v 0 0 1\n";

bool same(const Mesh& a, const Mesh& b) {
  return a.V.rows() == b.V.rows() && a.F.rows() == b.F.rows() && a.V == b.V && a.F == b.F &&
         a.triangulated == b.triangulated && a.polygon_count == b.polygon_count;
}

}  // namespace

TEST_CASE("OBJ: plain triangles keep vertex and face order", "[io]") {
  Mesh m;
  Status s = obj_from(std::string(kTetra) + "f 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n", m);
  REQUIRE(s.ok);
  REQUIRE(m.V.rows() == 4);
  REQUIRE(m.F.rows() == 4);
  CHECK(m.V.row(1) == Eigen::RowVector3d(1, 0, 0));
  CHECK(m.V.row(3) == Eigen::RowVector3d(0, 0, 1));
  CHECK(m.F.row(0) == Eigen::RowVector3i(0, 2, 1));
  CHECK(m.F.row(3) == Eigen::RowVector3i(1, 2, 3));
  CHECK_FALSE(m.triangulated);
  CHECK(m.polygon_count == 4);
}

TEST_CASE("OBJ: every face corner syntax gives the same faces", "[io]") {
  const std::string head =
      std::string(kTetra) + "vt 0 0\nvt 1 0\nvt 0 1\nvt 1 1\nvn 0 0 1\nvn 0 1 0\nvn 1 0 0\nvn 1 1 1\n";
  const std::vector<std::string> faces = {
      "f 1 3 2\nf 1 2 4\n",
      "f 1/1 3/3 2/2\nf 1/1 2/2 4/4\n",
      "f 1//1 3//3 2//2\nf 1//1 2//2 4//4\n",
      "f 1/1/1 3/3/3 2/2/2\nf 1/1/1 2/2/2 4/4/4\n",
      "f -4 -2 -3\nf -4/-4 -3/-3 -1/-1\n",
      "f -4//-1 -2//-2 -3//-3\nf 1/-4/-4 -3/2/2 4//4\n",
  };
  for (const std::string& f : faces) {
    INFO(f);
    Mesh m;
    Status s = obj_from(head + f, m);
    REQUIRE(s.ok);
    REQUIRE(m.F.rows() == 2);
    CHECK(m.F.row(0) == Eigen::RowVector3i(0, 2, 1));
    CHECK(m.F.row(1) == Eigen::RowVector3i(0, 1, 3));
  }
}

TEST_CASE("OBJ: negative indices are relative to the vertices read so far", "[io]") {
  Mesh m;
  REQUIRE(obj_from("v 0 0 0\nv 1 0 0\nv 0 1 0\nf -3 -2 -1\nv 0 0 1\nf -4 -3 -1\n", m).ok);
  REQUIRE(m.F.rows() == 2);
  CHECK(m.F.row(0) == Eigen::RowVector3i(0, 1, 2));
  CHECK(m.F.row(1) == Eigen::RowVector3i(0, 1, 3));
}

TEST_CASE("OBJ: polygons are fan-split from the first corner", "[io]") {
  Mesh m;
  REQUIRE(obj_from("v 0 0 0\nv 1 0 0\nv 2 1 0\nv 1 2 0\nv 0 1 0\nf 1 2 3 4 5\nf 1 2 3\n", m).ok);
  REQUIRE(m.F.rows() == 4);
  CHECK(m.F.row(0) == Eigen::RowVector3i(0, 1, 2));
  CHECK(m.F.row(1) == Eigen::RowVector3i(0, 2, 3));
  CHECK(m.F.row(2) == Eigen::RowVector3i(0, 3, 4));
  CHECK(m.F.row(3) == Eigen::RowVector3i(0, 1, 2));
  CHECK(m.triangulated);
  CHECK(m.polygon_count == 2);
}

TEST_CASE("OBJ: groups, objects, materials, lines and extra vertex fields are accepted", "[io]") {
  Mesh m;
  const std::string text =
      "# comment\nmtllib missing.mtl\no first\ng a\nv 0 0 0 1\nv 1 0 0 0.5 0.5 0.5\nv 0 1 0\nusemtl red\n"
      "s 1\nf 1 2 3\ng b\nv 0 0 1\nl 1 4\np 2\nf 1 2 4\n  \t\nvn 0 0 1\n";
  Status s = obj_from(text, m);
  REQUIRE(s.ok);
  CHECK(m.V.rows() == 4);
  CHECK(m.F.rows() == 2);
  CHECK(m.F.row(1) == Eigen::RowVector3i(0, 1, 3));
}

TEST_CASE("OBJ: coordinates are read exactly (same doubles as strtod)", "[io]") {
  std::mt19937_64 rng(7);
  std::vector<double> vals;
  std::uniform_real_distribution<double> u(-1, 1);
  std::uniform_int_distribution<int> ex(-300, 300);
  while (vals.size() < 3000) {
    uint64_t bits = rng();
    double d;
    std::memcpy(&d, &bits, 8);
    if (vals.size() % 2 == 0) d = std::ldexp(u(rng), ex(rng));                          // tiny and huge exponents
    if (std::isfinite(d) && std::abs(d) <= cagelab::kMaxCoordinate) vals.push_back(d);  // larger ones are refused
  }
  vals.push_back(4.9406564584124654e-324);  // smallest subnormal
  vals.push_back(2.2250738585072014e-308);  // smallest normal
  vals.push_back(cagelab::kMaxCoordinate);  // largest accepted
  vals.push_back(-0.0);
  while (vals.size() % 3) vals.push_back(0.1);
  std::string text;
  std::vector<double> want;  // what strtod makes of each printed value
  char buf[64];
  for (size_t i = 0; i < vals.size(); ++i) {
    std::snprintf(buf, sizeof buf, "%.17g", vals[i]);
    want.push_back(std::strtod(buf, nullptr));
    text += (i % 3 == 0 ? "v " : " ") + std::string(buf) + (i % 3 == 2 ? "\n" : "");
  }
  text += "f 1 2 3\n";
  Mesh m;
  REQUIRE(obj_from(text, m).ok);
  REQUIRE(m.V.rows() == static_cast<long>(vals.size() / 3));
  size_t diff = 0;
  for (size_t i = 0; i < vals.size(); ++i) {
    const double got = m.V(static_cast<long>(i / 3), static_cast<long>(i % 3));
    if (std::memcmp(&got, &want[i], sizeof got) != 0 || std::memcmp(&got, &vals[i], sizeof got) != 0) ++diff;
  }
  CHECK(diff == 0);

  // Why the reader parses coordinates itself: tinyobjloader's own number parser is not exact.
  tinyobj::attrib_t attrib;
  std::vector<tinyobj::shape_t> shapes;
  std::vector<tinyobj::material_t> materials;
  std::string warn, err;
  std::istringstream in(text);
  REQUIRE(tinyobj::LoadObj(&attrib, &shapes, &materials, &warn, &err, &in, nullptr, false));
  size_t tiny_diff = 0;
  for (size_t i = 0; i < vals.size(); ++i)
    if (std::memcmp(&attrib.vertices[i], &vals[i], sizeof(double)) != 0) ++tiny_diff;
  WARN("tinyobjloader's parser differs from strtod on " << tiny_diff << " of " << vals.size() << " values");
}

TEST_CASE("OBJ: \\r\\n, \\r and \\n line ends may be mixed", "[io]") {
  Mesh m;
  REQUIRE(obj_from("v 0 0 0\r\nv 1 0 0\nv 0 1 0\rv 0 0 1\r\n\r\nf 1 3 2\nf 1 2 4\r\nf 1 4 3\nf 2 3 4", m).ok);
  CHECK(m.V.rows() == 4);
  CHECK(m.F.rows() == 4);
  Mesh d;
  REQUIRE(cagelab::read_mesh(cagelab_test::test_data("mixed_line_endings.obj"), d).ok);
  CHECK(same(m, d));
}

TEST_CASE("OBJ: errors name the line; the output is unchanged", "[io]") {
  struct Case {
    std::string text;
    std::string expect;
  };
  const std::string t = kTetra;
  const std::vector<Case> cases = {
      {t + "f 1 2 3\nf 0 1 2\n", "mem.obj:6: face index 0"},
      {t + "f 1 2 3\nf 1 2 5\n", "mem.obj:6: face index 5 out of range (4 vertices)"},
      {t + "f 1 2 -5\n", "mem.obj:5: face index -5 out of range"},
      {"v 0 0 0\nv 1 0 0\nf 1 2 -3\nv 0 1 0\n", "mem.obj:3: face index -3 out of range"},
      {t + "f 1 2\n", "mem.obj:5: face has 2 corners"},
      {t + "f 1\n", "mem.obj:5: face has 1 corners"},
      {t + "f\n", "mem.obj:5: face has 0 corners"},
      {"v 0 0 0\nv 1 nan 0\nv 0 1 0\nf 1 2 3\n", "mem.obj:2: vertex coordinate 'nan' is not finite"},
      {"v 0 0 0\nv 1 0 inf\nv 0 1 0\nf 1 2 3\n", "mem.obj:2: vertex coordinate 'inf' is not finite"},
      {"v 0 0 0\nv 1 0 1e400\nv 0 1 0\nf 1 2 3\n", "mem.obj:2: vertex coordinate '1e400' is not finite"},
      {"v 0 0 0\nv 1 0\nv 0 1 0\nf 1 2 3\n", "mem.obj:2: vertex has 2 coordinates"},
      {"v 0 0 0\nv 1 0 zz\nv 0 1 0\nf 1 2 3\n", "mem.obj:2: malformed vertex coordinate 'zz'"},
      {t + "f 1 2 3/\n", "mem.obj:5: malformed face corner '3/'"},
      {t + "f 1 2 3//\n", "mem.obj:5: malformed face corner"},
      {t + "f 1 2 a\n", "mem.obj:5: malformed face corner 'a'"},
      {t + "f 1 2 3/1/2/4\n", "mem.obj:5: malformed face corner"},
      {t, "mem.obj: no faces"},
      {"# nothing\n", "mem.obj: no vertices"},
      {"", "mem.obj: no vertices"},
  };
  for (const Case& c : cases) {
    INFO(c.text);
    Mesh m = cagelab_test::sentinel_mesh();
    const Mesh before = m;
    Status s = obj_from(c.text, m);
    CHECK_FALSE(s.ok);
    CHECK_THAT(s.message, Catch::Contains(c.expect));
    CHECK(same(m, before));
  }
}

TEST_CASE("OBJ: a text parsed in pieces gives what one pass gives", "[io]") {
  // Big files are cut at line starts and parsed in parallel: every cut must give the same mesh, or the
  // same first error with the same line.
  std::mt19937 rng(5);
  std::string big;
  const char* ends[] = {"\n", "\r\n", "\r"};
  int nv = 0;
  for (int i = 0; i < 600; ++i) {
    const std::string end = ends[rng() % 3];
    const int r = int(rng() % 10);
    if (r < 4 || nv < 5) {
      big += "v " + std::to_string(rng() % 1000) + ".25 " + std::to_string(i) + " -" + std::to_string(rng() % 7) + end;
      ++nv;
    } else if (r < 6) {
      big += "f " + std::to_string(1 + rng() % nv) + " " + std::to_string(1 + rng() % nv) + "/2 -1" + end;
    } else if (r < 7) {
      big += "f -1 -2 -3 -4" + end;  // a quad
    } else if (r < 8) {
      big += "  f 1 2 3 4 5" + end;  // a polygon, indented
    } else {
      big += (r == 8 ? "# v 1 2 3" : "vn 0 0 1") + end;
    }
  }
  const std::string t = kTetra;
  const std::vector<std::string> texts = {
      big,
      big + "f 1 2 " + std::to_string(nv + 1) + "\n" + big,   // forward index out of range, found at the end
      big + "v 1 2 zz\n" + big + "f 0 1 2\n",                 // the first of two errors wins
      big + "f 1 -" + std::to_string(nv + 1) + " 2\n" + big,  // relative index out of range, late
      t + "f 1 2 3\nf 1 2 4\n",
      t + "f 1 2 3\nf 1 2\n",
      "v 0 0 0\rv 1 0 0\rv 0 1 0\rf 1 2 3\r",
      "",
  };
  for (const std::string& text : texts) {
    Mesh one = cagelab_test::sentinel_mesh();
    const Status s1 = cagelab::io_detail::parse_obj_text(text, "mem.obj", one, 1);
    for (size_t pieces = 2; pieces <= 9; ++pieces) {
      INFO(text.substr(0, 60) << " in " << pieces << " pieces");
      Mesh m = cagelab_test::sentinel_mesh();
      const Status s = cagelab::io_detail::parse_obj_text(text, "mem.obj", m, pieces);
      CHECK(s.ok == s1.ok);
      CHECK(s.message == s1.message);
      CHECK(same(m, one));
      CHECK(m.Q == one.Q);
      CHECK(m.QF == one.QF);
      CHECK(m.large_polygons == one.large_polygons);
    }
  }
  Mesh m;
  REQUIRE(cagelab::io_detail::parse_obj_text(big, "mem.obj", m, 1));
  CHECK(m.V.rows() == nv);
  CHECK(m.Q.rows() > 0);
}

TEST_CASE("OBJ: a 10 MB line neither crashes nor floods the message", "[io]") {
  const std::string big(10u << 20, '7');
  {
    Mesh m;
    Status s = obj_from("# " + big + "\n" + kTetra + "f 1 2 3\n", m);
    CHECK(s.ok);  // a long comment is fine
  }
  {
    Mesh m = cagelab_test::sentinel_mesh();
    Status s = obj_from(std::string(kTetra) + "v 1 2 " + big + "x\nf 1 2 3\n", m);
    REQUIRE_FALSE(s.ok);
    CHECK_THAT(s.message, Catch::StartsWith("mem.obj:5: malformed vertex coordinate"));
    CHECK(s.message.size() < 200);
  }
}

TEST_CASE("OBJ: files from disk, by extension, any case", "[io]") {
  Mesh m;
  REQUIRE(cagelab::read_mesh(cagelab_test::test_data("cube_quads.obj"), m).ok);
  CHECK(m.V.rows() == 8);
  CHECK(m.F.rows() == 12);
  CHECK(m.triangulated);
  CHECK(m.polygon_count == 6);
  Mesh t;
  REQUIRE(cagelab::read_mesh(cagelab_test::test_data("non_utf8_comment.obj"), t).ok);
  CHECK(t.F.rows() == 4);
}

TEST_CASE("OBJ: the shared datasets load", "[io]") {
  CAGELAB_REQUIRE_SHARED_DATA();
  for (const char* f : {"ogre/Ogre.obj", "ogre/ogre_cage_tri.obj", "arm/arm.obj", "arm/arm_cage.obj",
                        "manhead/ManHead.obj", "spikybox/SpikyBox.obj"}) {
    INFO(f);
    Mesh m;
    Status s = cagelab::read_mesh(cagelab_test::shared_data(f), m);
    CHECK(s.ok);
    CHECK(m.V.rows() > 0);
    CHECK(m.F.rows() > 0);
    CHECK(m.V.allFinite());
    CHECK(m.F.minCoeff() >= 0);
    CHECK(m.F.maxCoeff() < m.V.rows());
  }
}
