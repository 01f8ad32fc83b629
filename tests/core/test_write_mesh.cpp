// Mesh writers: every format round-trips bit for bit through the readers; bad meshes are refused.
#include <stdlib.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include "cagelab/io/read_mesh.h"
#include "cagelab/io/write_mesh.h"
#include "cagelab/value_limits.h"
#include "core/quad_fixtures.h"
#include "test_util.h"

using cagelab::Mesh;
using cagelab::Status;
namespace fs = std::filesystem;

using cagelab_test::bit_equal;
using cagelab_test::TempDir;

namespace {

/// Random doubles of every magnitude: raw bit patterns, tiny and huge exponents, subnormals, ±0.
Mesh random_mesh(unsigned seed, long nv, long nf) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  std::uniform_int_distribution<int> ex(-1074, 1023);
  Mesh m;
  m.V.resize(nv, 3);
  for (long i = 0; i < nv; ++i) {
    for (int c = 0; c < 3; ++c) {
      double d;
      do {
        const int kind = static_cast<int>(rng() % 4);
        if (kind == 0) {
          const uint64_t bits = rng();
          std::memcpy(&d, &bits, 8);
        } else if (kind == 1) {
          d = std::ldexp(u(rng), ex(rng));
        } else if (kind == 2) {
          d = u(rng);
        } else {
          d = std::ldexp(u(rng), -1060);  // subnormal
        }
      } while (!std::isfinite(d) || std::abs(d) > cagelab::kMaxCoordinate);  // the readers refuse larger
      m.V(i, c) = d;
    }
  }
  m.V(0, 0) = -0.0;
  m.V(0, 1) = 0.0;
  m.V(0, 2) = 4.9406564584124654e-324;
  if (nv > 1) m.V.row(1) << cagelab::kMaxCoordinate, -2.2250738585072014e-308, 0.1;  // largest accepted
  std::uniform_int_distribution<int> idx(0, static_cast<int>(nv - 1));
  m.F.resize(nf, 3);
  for (long f = 0; f < nf; ++f)
    for (int c = 0; c < 3; ++c) m.F(f, c) = idx(rng);
  m.polygon_count = nf;
  return m;
}

}  // namespace

TEST_CASE("write_mesh: every format reads back bit for bit", "[io]") {
  TempDir dir;
  const Mesh m = random_mesh(11, 2000, 3000);
  struct Case {
    const char* name;
    cagelab::WriteOptions opt;
  };
  const std::vector<Case> cases = {{"a.obj", {}},          {"a.off", {}},     {"a.ply", {true}},
                                   {"ascii.ply", {false}}, {"UPPER.OBJ", {}}, {"Mixed.Ply", {false}}};
  for (const Case& c : cases) {
    INFO(c.name);
    const std::string path = dir.file(c.name);
    Status s = cagelab::write_mesh(path, m, c.opt);
    REQUIRE(s.ok);
    Mesh r;
    s = cagelab::read_mesh(path, r);
    REQUIRE(s.ok);
    CHECK(bit_equal(r.V, m.V));
    CHECK(r.F == m.F);
    CHECK_FALSE(r.triangulated);
    CHECK(r.polygon_count == m.F.rows());
  }
  // The binary PLY really is binary and little-endian; the ascii one is text.
  std::ifstream in(dir.file("a.ply"), std::ios::binary);
  std::string head(200, '\0');
  in.read(&head[0], 200);
  CHECK_THAT(head, Catch::Contains("format binary_little_endian 1.0"));
  std::ifstream in2(dir.file("ascii.ply"), std::ios::binary);
  std::string head2(100, '\0');
  in2.read(&head2[0], 100);
  CHECK_THAT(head2, Catch::Contains("format ascii 1.0"));
}

TEST_CASE("write_mesh: to a stream in each format", "[io]") {
  const Mesh m = random_mesh(5, 50, 60);
  using F = cagelab::MeshFormat;
  for (F f : {F::Obj, F::Off, F::PlyAscii, F::PlyBinary}) {
    std::stringstream ss;
    REQUIRE(cagelab::write_mesh(ss, "mem", m, f).ok);
    Mesh r;
    Status s = f == F::Obj   ? cagelab::read_obj(ss, "mem", r)
               : f == F::Off ? cagelab::read_off(ss, "mem", r)
                             : cagelab::read_ply(ss, "mem", r);
    REQUIRE(s.ok);
    CHECK(bit_equal(r.V, m.V));
    CHECK(r.F == m.F);
  }
}

TEST_CASE("write_mesh: the test files survive a write-read cycle", "[io]") {
  TempDir dir;
  for (const char* name : {"cube_quads.obj", "cube.off", "cube_binary_be.ply", "tetra.obj"}) {
    INFO(name);
    Mesh a;
    REQUIRE(cagelab::read_mesh(cagelab_test::test_data(name), a).ok);
    for (const char* out : {"x.obj", "x.off", "x.ply"}) {
      REQUIRE(cagelab::write_mesh(dir.file(out), a).ok);
      Mesh b;
      REQUIRE(cagelab::read_mesh(dir.file(out), b).ok);
      CHECK(bit_equal(a.V, b.V));
      CHECK(a.F == b.F);
    }
  }
}

TEST_CASE("write_mesh: refuses what could not be read back, and leaves no file", "[io]") {
  TempDir dir;
  Mesh m = random_mesh(3, 4, 4);
  CHECK_THAT(cagelab::write_mesh(dir.file("a.stl"), m).message, Catch::Contains("a.stl: unknown mesh format '.stl'"));
  CHECK_THAT(cagelab::write_mesh(dir.file("noext"), m).message, Catch::Contains("noext: unknown mesh format"));
  Mesh bad = m;
  bad.F(2, 1) = 4;
  CHECK_THAT(cagelab::write_mesh(dir.file("bad.obj"), bad).message, Catch::Contains("bad.obj: face 2 has index 4"));
  bad = m;
  bad.V(1, 1) = std::numeric_limits<double>::quiet_NaN();
  CHECK_THAT(cagelab::write_mesh(dir.file("nan.ply"), bad).message,
             Catch::Contains("nan.ply: cannot write non-finite"));
  CHECK(fs::is_empty(dir.path));
  Status s = cagelab::write_mesh(dir.file("missing_folder/a.obj"), m);
  CHECK_FALSE(s.ok);
  CHECK_THAT(s.message, Catch::Contains("missing_folder/a.obj"));
  s = cagelab::write_mesh(dir.path.string(), m);
  CHECK_FALSE(s.ok);
}

TEST_CASE("write mesh: quads are written as quads and read back as the same quads", "[io]") {
  TempDir dir;
  const Mesh m = cagelab_test::quad_prism(0.3);
  for (const char* name : {"q.obj", "q.off", "q.ply", "qa.ply"}) {
    const std::string path = (dir.path / name).string();
    cagelab::WriteOptions opt;
    opt.binary_ply = std::string(name) != "qa.ply";
    REQUIRE(cagelab::write_mesh(path, m, opt).ok);
    Mesh r;
    REQUIRE(cagelab::read_mesh(path, r).ok);
    CHECK(r.V == m.V);
    CHECK(r.F == m.F);
    CHECK(r.Q == m.Q);
    CHECK(r.QF == m.QF);
    CHECK(r.polygon_count == 5);
  }
  // The file holds 2 triangles and 3 quads, not 8 triangles.
  const std::string obj = (dir.path / "q.obj").string();
  std::ifstream in(obj);
  long tri = 0, quad = 0;
  for (std::string line; std::getline(in, line);)
    if (line.rfind("f ", 0) == 0) {
      std::istringstream ls(line.substr(2));
      long n = 0;
      for (std::string t; ls >> t;) ++n;
      tri += n == 3, quad += n == 4;
    }
  CHECK(tri == 2);
  CHECK(quad == 3);
  // Quads that do not match their triangles are refused before anything is written.
  Mesh bad = m;
  bad.QF(0) = 1;
  CHECK_FALSE(cagelab::write_mesh((dir.path / "bad.obj").string(), bad).ok);
  CHECK_FALSE(fs::exists(dir.path / "bad.obj"));
}
