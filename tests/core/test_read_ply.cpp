// PLY reader: ascii / binary little and big endian, every scalar type, index lists of any type,
// other elements and properties skipped, truncated and oversized data rejected.
#include <cstring>
#include <sstream>

#include "cagelab/io/read_mesh.h"
#include "cagelab/io/read_ply.h"
#include "test_util.h"

using cagelab::Mesh;
using cagelab::Status;

namespace {

Status ply_from(const std::string& data, Mesh& m) {
  std::istringstream in(data);
  return cagelab::read_ply(in, "mem.ply", m);
}

const double kV[4][3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
const int kF[4][3] = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};

/// Appends `v` converted to the PLY type `type` in the given byte order.
void put(std::string& out, const std::string& type, double v, bool big) {
  unsigned char b[8];
  size_t n = 0;
  auto store = [&](auto x) {
    n = sizeof x;
    std::memcpy(b, &x, n);
  };
  if (type == "char" || type == "int8")
    store(static_cast<int8_t>(v));
  else if (type == "uchar" || type == "uint8")
    store(static_cast<uint8_t>(v));
  else if (type == "short" || type == "int16")
    store(static_cast<int16_t>(v));
  else if (type == "ushort" || type == "uint16")
    store(static_cast<uint16_t>(v));
  else if (type == "int" || type == "int32")
    store(static_cast<int32_t>(v));
  else if (type == "uint" || type == "uint32")
    store(static_cast<uint32_t>(v));
  else if (type == "float" || type == "float32")
    store(static_cast<float>(v));
  else
    store(static_cast<double>(v));
  if (big) std::reverse(b, b + n);
  out.append(reinterpret_cast<const char*>(b), n);
}

/// A tetrahedron in the given format, vertex type, list count type and index type, with extra
/// properties (scalar and list) and an extra element when `extras`.
std::string make_ply(const std::string& format, const std::string& vt, const std::string& ct, const std::string& it,
                     bool extras, const std::string& index_name = "vertex_indices") {
  std::string h = "ply\nformat " + format + " 1.0\ncomment test\nobj_info x\n";
  if (extras) h += "element material 1\nproperty uchar r\nproperty list uchar ushort ids\n";
  h += "element vertex 4\n";
  if (extras) h += "property float nx\n";
  h += "property " + vt + " x\nproperty " + vt + " y\n";
  if (extras) h += "property list int double blob\n";
  h += "property " + vt + " z\n";
  if (extras) h += "property uchar alpha\n";
  h += "element face 4\n";
  if (extras) h += "property int flags\n";
  h += "property list " + ct + " " + it + " " + index_name + "\n";
  if (extras) h += "property list uchar float texcoord\nelement edge 2\nproperty int v1\nproperty int v2\n";
  h += "end_header\n";
  const bool ascii = format == "ascii";
  const bool big = format == "binary_big_endian";
  std::string d;
  if (ascii) {
    if (extras) d += "7 3 1 2 3\n";
    for (auto& v : kV) {
      if (extras) d += "0.5 ";
      d += std::to_string(v[0]) + " " + std::to_string(v[1]) + " ";
      if (extras) d += "2 1.5 2.5 ";
      d += std::to_string(v[2]);
      if (extras) d += " 255";
      d += "\n";
    }
    for (auto& f : kF) {
      if (extras) d += "9 ";
      d += "3 " + std::to_string(f[0]) + " " + std::to_string(f[1]) + " " + std::to_string(f[2]);
      if (extras) d += " 2 0.5 0.5";
      d += "\n";
    }
    if (extras) d += "0 1\n2 3\n";
  } else {
    if (extras) {
      put(d, "uchar", 7, big);
      put(d, "uchar", 3, big);
      for (int k = 1; k <= 3; ++k) put(d, "ushort", k, big);
    }
    for (auto& v : kV) {
      if (extras) put(d, "float", 0.5, big);
      put(d, vt, v[0], big);
      put(d, vt, v[1], big);
      if (extras) {
        put(d, "int", 2, big);
        put(d, "double", 1.5, big);
        put(d, "double", 2.5, big);
      }
      put(d, vt, v[2], big);
      if (extras) put(d, "uchar", 255, big);
    }
    for (auto& f : kF) {
      if (extras) put(d, "int", 9, big);
      put(d, ct, 3, big);
      for (int k = 0; k < 3; ++k) put(d, it, f[k], big);
      if (extras) {
        put(d, "uchar", 2, big);
        put(d, "float", 0.5, big);
        put(d, "float", 0.5, big);
      }
    }
    if (extras)
      for (int k = 0; k < 4; ++k) put(d, "int", k, big);
  }
  return h + d;
}

void check_ply_tetra(const Mesh& m) {
  REQUIRE(m.V.rows() == 4);
  REQUIRE(m.F.rows() == 4);
  for (int i = 0; i < 4; ++i) {
    CHECK(m.V.row(i) == Eigen::RowVector3d(kV[i][0], kV[i][1], kV[i][2]));
    CHECK(m.F.row(i) == Eigen::RowVector3i(kF[i][0], kF[i][1], kF[i][2]));
  }
}

}  // namespace

TEST_CASE("PLY: every format, vertex type, count and index type", "[io]") {
  const std::vector<std::string> formats = {"ascii", "binary_little_endian", "binary_big_endian"};
  const std::vector<std::string> vtypes = {"char", "uchar", "short", "ushort", "int",   "uint",   "float",   "double",
                                           "int8", "uint8", "int16", "uint16", "int32", "uint32", "float32", "float64"};
  const std::vector<std::string> itypes = {"char", "uchar", "short", "ushort", "int", "uint", "int8", "uint32"};
  for (const auto& f : formats) {
    for (const auto& vt : vtypes) {
      for (bool extras : {false, true}) {
        INFO(f << " " << vt << " extras " << extras);
        Mesh m;
        Status s = ply_from(make_ply(f, vt, "uchar", "int", extras), m);
        REQUIRE(s.ok);
        check_ply_tetra(m);
      }
    }
    for (const auto& ct : itypes) {
      for (const auto& it : itypes) {
        INFO(f << " list " << ct << " " << it);
        Mesh m;
        Status s = ply_from(make_ply(f, "float", ct, it, true), m);
        REQUIRE(s.ok);
        check_ply_tetra(m);
      }
    }
    Mesh m;
    REQUIRE(ply_from(make_ply(f, "double", "uchar", "int", false, "vertex_index"), m).ok);
    check_ply_tetra(m);
  }
}

TEST_CASE("PLY: polygons are fan-split; files on disk", "[io]") {
  for (const char* name : {"cube_ascii.ply", "cube_binary_le.ply", "cube_binary_be.ply"}) {
    INFO(name);
    Mesh m;
    Status s = cagelab::read_mesh(cagelab_test::test_data(name), m);
    REQUIRE(s.ok);
    CHECK(m.V.rows() == 8);
    CHECK(m.F.rows() == 12);
    CHECK(m.triangulated);
    CHECK(m.polygon_count == 6);
    CHECK(m.V.row(6) == Eigen::RowVector3d(1, 1, 1));
    CHECK(m.F.row(0) == Eigen::RowVector3i(0, 3, 2));
    CHECK(m.F.row(1) == Eigen::RowVector3i(0, 2, 1));
  }
}

TEST_CASE("PLY: \\r\\n header lines are accepted", "[io]") {
  std::string t = make_ply("ascii", "float", "uchar", "int", true);
  std::string crlf;
  for (char c : t) {
    if (c == '\n') crlf += '\r';
    crlf += c;
  }
  Mesh m;
  REQUIRE(ply_from(crlf, m).ok);
  check_ply_tetra(m);
  std::string b = make_ply("binary_little_endian", "float", "uchar", "int", true);
  const size_t eh = b.find("end_header\n");
  b.replace(eh, 11, "end_header\r\n");
  Mesh mb;
  REQUIRE(ply_from(b, mb).ok);
  check_ply_tetra(mb);
}

TEST_CASE("PLY: errors name the line or the element and byte offset; output unchanged", "[io]") {
  const std::string le = make_ply("binary_little_endian", "float", "uchar", "int", false);
  const std::string asc = make_ply("ascii", "float", "uchar", "int", false);
  const size_t data_start = le.find("end_header\n") + 11;
  struct Case {
    std::string data, expect;
  };
  std::string nan_le = le;
  {
    const float q = std::numeric_limits<float>::quiet_NaN();
    std::memcpy(&nan_le[data_start + 12 + 4], &q, 4);  // vertex 1, y
  }
  std::string bad_index = le;
  {
    const int32_t big = 4;
    std::memcpy(&bad_index[data_start + 48 + 13 + 1 + 8], &big, 4);  // face 1, third index
  }
  std::string neg_count = make_ply("binary_big_endian", "float", "char", "int", false);
  neg_count[neg_count.find("end_header\n") + 11 + 48 + 13] = static_cast<char>(-2);
  std::string asc_nan = asc;
  asc_nan.replace(asc_nan.find("1.000000 0.000000 0.000000"), 8, "nan     ");
  const std::vector<Case> cases = {
      {"", "mem.ply:1: not a PLY file"},
      {"ply\nformat ascii 1.0\nelement vertex 4\n", "mem.ply: missing end_header"},
      {"ply\nelement vertex 4\nproperty float x\nend_header\n", "mem.ply: missing format"},
      {"ply\nformat binary_pdp_endian 1.0\nend_header\n", "mem.ply:2: unknown PLY format"},
      {"ply\nformat ascii 1.0\nproperty float x\nend_header\n", "mem.ply:3: property before any element"},
      {"ply\nformat ascii 1.0\nelement vertex 1\nproperty quad x\nend_header\n", "mem.ply:4: unknown type 'quad'"},
      {"ply\nformat ascii 1.0\nelement vertex -1\nend_header\n", "mem.ply:3: malformed element line"},
      {"ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nelement face 1\n"
       "property list uchar int vertex_indices\nend_header\n0 0\n1 0\n0 1\n3 0 1 2\n",
       "mem.ply: vertex element lacks x, y or z"},
      {"ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
       "end_header\n0 0 0\n1 0 0\n0 1 0\n",
       "mem.ply: no faces"},
      {"ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
       "element face 1\nproperty list uchar float vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n",
       "mem.ply: face indices are not of an integer type"},
      {"ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
       "element face 1\nproperty list float int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n",
       "mem.ply:8: list count type 'float' is not an integer type"},
      {"ply\nformat binary_little_endian 1.0\nelement vertex 1000000000000\nproperty float x\nproperty float y\n"
       "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n",
       "header declares 1000000000000 vertices"},
      {le.substr(0, le.size() - 3), "mem.ply: element 'face' 3 (byte offset "},
      {le.substr(0, data_start + 20), "vertices and 4 faces but only 20 bytes"},
      {le.substr(0, data_start + 52), "mem.ply: element 'face' 0 (byte offset " + std::to_string(data_start + 48) +
                                          "): list of 3 entries runs past the end"},
      {nan_le, "mem.ply: element 'vertex' 1 (byte offset " + std::to_string(data_start + 12) +
                   "): vertex coordinate is not finite"},
      {bad_index, "element 'face' 1 (byte offset " + std::to_string(data_start + 48 + 13) +
                      "): face index 4 out of range (4 vertices)"},
      {neg_count, "element 'face' 1"},
      {asc_nan, "mem.ply:13: vertex coordinate 'nan' is not finite"},
      {asc.substr(0, asc.size() - 8), "mem.ply:"},
  };
  for (const Case& c : cases) {
    INFO(c.expect);
    Mesh m;
    m.V = Eigen::MatrixXd::Constant(1, 3, 5.0);
    m.F = Eigen::MatrixXi::Constant(1, 3, 0);
    Status s = ply_from(c.data, m);
    CHECK_FALSE(s.ok);
    CHECK_THAT(s.message, Catch::Contains(c.expect));
    CHECK(m.V == Eigen::MatrixXd::Constant(1, 3, 5.0));
    CHECK(m.F == Eigen::MatrixXi::Constant(1, 3, 0));
  }
}
