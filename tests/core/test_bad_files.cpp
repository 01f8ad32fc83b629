// The hostile-file corpus of tests/data/bad/: every mesh and weight file there must fail with a clear
// message naming the file (and the line where there is one) and leave the output untouched; the
// cage_* files load but must not pass the cage checks. Also generated cases: a directory instead of
// a file, a missing file, 10 MB lines.
#include <stdlib.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <map>

#include "cagelab/cage_check.h"
#include "cagelab/io/read_mesh.h"
#include "cagelab/weights_io.h"
#include "test_util.h"
#include "core/sentinels.h"

using cagelab::Mesh;
using cagelab::Status;
namespace fs = std::filesystem;

using cagelab_test::TempDir;

namespace {

/// What each message must contain, beyond the file name (files not listed: the file name only).
const std::map<std::string, std::string> kExpect = {
    {"obj_empty.obj", "obj_empty.obj: no vertices"},
    {"obj_comments_only.obj", "obj_comments_only.obj: no vertices"},
    {"obj_no_faces.obj", "obj_no_faces.obj: no faces"},
    {"obj_truncated.obj", "obj_truncated.obj:7: face has 2 corners"},
    {"obj_truncated_vertex.obj", "obj_truncated_vertex.obj:4: vertex has 2 coordinates"},
    {"obj_nan_coordinate.obj", "obj_nan_coordinate.obj:3: vertex coordinate 'nan' is not finite"},
    {"obj_inf_coordinate.obj", "obj_inf_coordinate.obj:4: vertex coordinate '-inf' is not finite"},
    {"obj_overflow_coordinate.obj", "obj_overflow_coordinate.obj:2: vertex coordinate '1e999' is not finite"},
    {"obj_garbage_coordinate.obj", "obj_garbage_coordinate.obj:3: malformed vertex coordinate '1.0.0'"},
    {"obj_index_zero.obj", "obj_index_zero.obj:6: face index 0"},
    {"obj_index_out_of_range.obj", "obj_index_out_of_range.obj:7: face index 9 out of range (4 vertices)"},
    {"obj_index_huge.obj", "obj_index_huge.obj:6: face index '99999999999999999999' out of range"},
    {"obj_negative_index_out_of_range.obj", "obj_negative_index_out_of_range.obj:6: face index -5 out of range"},
    {"obj_face_one_vertex.obj", "obj_face_one_vertex.obj:6: face has 1 corners"},
    {"obj_face_two_vertices.obj", "obj_face_two_vertices.obj:7: face has 2 corners"},
    {"obj_malformed_corner.obj", "obj_malformed_corner.obj:8: malformed face corner 'x4'"},
    {"obj_non_utf8_coordinate.obj", "obj_non_utf8_coordinate.obj:3: malformed vertex coordinate '\\xff\\xfe'"},
    {"off_empty.off", "off_empty.off: empty file"},
    {"off_bad_header.off", "off_bad_header.off:1: not an OFF file"},
    {"off_huge_counts.off", "off_huge_counts.off:2: declares 1000000000000 vertices and 1000000000000 faces"},
    {"off_counts_larger_than_data.off", "off_counts_larger_than_data.off:2: declares 400 vertices"},
    {"off_truncated.off", "off_truncated.off:10: face declares 3 corners but lists 2"},
    {"off_missing_faces.off", "off_missing_faces.off:20: file ends after 4 of 40 faces"},
    {"off_nan_coordinate.off", "off_nan_coordinate.off:4: vertex coordinate 'NaN' is not finite"},
    {"off_inf_coordinate.off", "off_inf_coordinate.off:5: vertex coordinate 'inf' is not finite"},
    {"off_index_out_of_range.off", "off_index_out_of_range.off:8: face index 4 out of range (4 vertices)"},
    {"off_negative_index.off", "off_negative_index.off:9: face index -1 out of range"},
    {"off_face_one_vertex.off", "off_face_one_vertex.off:7: face has 1 corners"},
    {"off_face_two_vertices.off", "off_face_two_vertices.off:8: face has 2 corners"},
    {"off_face_size_mismatch.off", "off_face_size_mismatch.off:8: face declares 4 corners but lists 3"},
    {"off_no_faces.off", "off_no_faces.off:2: no faces"},
    {"off_no_vertices.off", "off_no_vertices.off:2: no vertices"},
    {"off_negative_counts.off", "off_negative_counts.off:2: negative vertex or face count"},
    {"off_vertex_two_coordinates.off", "off_vertex_two_coordinates.off:4: vertex has fewer than 3 coordinates"},
    {"off_non_utf8_bytes.off", "off_non_utf8_bytes.off:5: malformed vertex coordinate '\\xe9\\xff'"},
    {"ply_empty.ply", "ply_empty.ply:1: not a PLY file"},
    {"ply_not_ply.ply", "ply_not_ply.ply:1: not a PLY file"},
    {"ply_no_end_header.ply", "ply_no_end_header.ply: missing end_header"},
    {"ply_unknown_format.ply", "ply_unknown_format.ply:2: unknown PLY format 'binary_middle_endian'"},
    {"ply_unknown_type.ply", "ply_unknown_type.ply:4: unknown type 'float128'"},
    {"ply_missing_z.ply", "ply_missing_z.ply: vertex element lacks x, y or z"},
    {"ply_no_faces.ply", "ply_no_faces.ply: no faces"},
    {"ply_float_indices.ply", "ply_float_indices.ply: face indices are not of an integer type"},
    {"ply_ascii_huge_counts.ply", "ply_ascii_huge_counts.ply: header declares 1000000000000 vertices"},
    {"ply_binary_huge_counts.ply", "ply_binary_huge_counts.ply: header declares 2000000000 vertices"},
    {"ply_ascii_truncated.ply", "ply_ascii_truncated.ply:17: file ends in element 'face' 3 of 4"},
    {"ply_ascii_nan.ply", "ply_ascii_nan.ply:11: vertex coordinate 'nan' is not finite"},
    {"ply_ascii_inf.ply", "ply_ascii_inf.ply:13: vertex coordinate '-inf' is not finite"},
    {"ply_ascii_index_out_of_range.ply", "ply_ascii_index_out_of_range.ply:16: face index 7 out of range (4 vertices)"},
    {"ply_ascii_negative_index.ply", "ply_ascii_negative_index.ply:16: face index -3 out of range"},
    {"ply_ascii_face_two_vertices.ply", "ply_ascii_face_two_vertices.ply:15: face has 2 corners"},
    {"ply_ascii_face_one_vertex.ply", "ply_ascii_face_one_vertex.ply:16: face has 1 corners"},
    {"ply_ascii_garbage.ply", "ply_ascii_garbage.ply:12: malformed vertex coordinate '1x'"},
    {"ply_binary_truncated.ply", "ply_binary_truncated.ply: element 'face' 3 (byte offset "},
    {"ply_binary_truncated_vertices.ply",
     "ply_binary_truncated_vertices.ply: header declares 4 vertices and 4 faces "
     "but only 30 bytes"},
    {"ply_binary_list_too_long.ply", "ply_binary_list_too_long.ply: element 'face' 3 (byte offset "},
    {"ply_binary_wrong_index_size.ply", "ply_binary_wrong_index_size.ply: element 'face' "},
    {"ply_binary_nan.ply", "ply_binary_nan.ply: element 'vertex' 1 (byte offset "},
    {"ply_binary_inf.ply", "ply_binary_inf.ply: element 'vertex' 3 (byte offset "},
    {"ply_binary_index_out_of_range.ply", "ply_binary_index_out_of_range.ply: element 'face' 3 (byte offset "},
    {"ply_binary_negative_index.ply", "): face index -1 out of range (4 vertices)"},
    {"ply_binary_face_two_vertices.ply", "ply_binary_face_two_vertices.ply: element 'face' 2 (byte offset "},
    {"ply_binary_negative_list_count.ply", "ply_binary_negative_list_count.ply: element 'face' 3 (byte offset "},
    {"ply_element_without_properties.ply",
     "ply_element_without_properties.ply:7: element 'marker' has "
     "1005555555555555 items but no properties"},
    {"weights_empty.txt", "weights_empty.txt: empty weights file"},
    {"weights_wrong_columns.txt",
     "weights_wrong_columns.txt:1: 5 values per line, expected 4 (one per cage vertex) "
     "or 8 (Green / Triquad Green: 4 phi + 4 psi) or 52 (Somigliana: 36 phi + 16 psi)"},
    {"weights_wrong_rows.txt", "weights_wrong_rows.txt: 3 lines, expected 4 (one per character vertex)"},
    {"weights_too_many_rows.txt", "weights_too_many_rows.txt: 5 lines, expected 4"},
    {"weights_ragged_row.txt", "weights_ragged_row.txt:3: 3 values, expected 4"},
    {"weights_nan.txt", "weights_nan.txt:2: value 'nan' is not finite"},
    {"weights_inf.txt", "weights_inf.txt:4: value 'inf' is not finite"},
    {"weights_garbage.txt", "weights_garbage.txt:3: malformed number 'zero'"},
    {"weights_non_utf8.txt", "weights_non_utf8.txt:4: malformed number '\\xff\\xfe'"},
    {"weights_green_ragged.txt", "weights_green_ragged.txt:3: 7 values, expected 8"},
    {"weights_sparse_out_of_range.txt", "weights_sparse_out_of_range.txt:4: cage vertex 4 out of range"},
    {"weights_sparse_mesh_index_out_of_range.txt", "weights_sparse_mesh_index_out_of_range.txt:3: mesh vertex 7 out"},
    {"weights_sparse_duplicate.txt",
     "weights_sparse_duplicate.txt:4: pair (cage vertex 0, mesh vertex 0) already "
     "given on line 1"},
    {"weights_sparse_garbage.txt", "weights_sparse_garbage.txt:2: malformed mesh vertex index 'x'"},
};

bool starts_with(const std::string& s, const std::string& p) { return s.compare(0, p.size(), p) == 0; }

}  // namespace

TEST_CASE("bad files: every mesh and weight file of tests/data/bad fails cleanly", "[io]") {
  const fs::path dir = cagelab_test::test_data("bad");
  REQUIRE(fs::is_directory(dir));
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(dir)) files.push_back(e.path());
  std::sort(files.begin(), files.end());
  size_t meshes = 0, weights = 0;
  for (const fs::path& p : files) {
    const std::string name = p.filename().string();
    const std::string path = p.string();
    INFO(name);
    if (starts_with(name, "cage_")) continue;  // loadable cages with defects: next test
    Status s;
    if (cagelab::is_mesh_file(name)) {
      Mesh m = cagelab_test::sentinel_mesh();
      s = cagelab::read_mesh(path, m);
      CHECK(cagelab_test::is_sentinel(m));
      ++meshes;
    } else if (starts_with(name, "weights_")) {
      // For a 4-vertex character in a tetrahedron cage (4 vertices, 4 faces).
      cagelab::WeightsFile w = cagelab_test::sentinel_weights();
      s = cagelab::read_weights(path, 4, 4, 4, w);
      CHECK(cagelab_test::is_sentinel(w));
      ++weights;
    } else {
      continue;  // other readers' files (animations, sessions, ...) are tested by their own suites
    }
    INFO(s.message);
    CHECK_FALSE(s.ok);
    CHECK_THAT(s.message, Catch::Contains(name));
    CHECK(s.message.find('\n') == std::string::npos);
    CHECK(s.message.size() < 300);
    auto it = kExpect.find(name);
    if (it != kExpect.end()) CHECK_THAT(s.message, Catch::Contains(it->second));
  }
  CHECK(meshes >= 60);
  CHECK(weights >= 15);
  // Every expectation refers to a file that exists.
  for (const auto& e : kExpect) {
    INFO(e.first);
    CHECK(fs::exists(dir / e.first));
  }
}

TEST_CASE("bad files: cages with holes, inverted, inconsistent, non-manifold or too small", "[io]") {
  const std::string dir = cagelab_test::test_data("bad/");
  Mesh m;
  for (const char* name : {"cage_open.obj", "cage_inverted.obj", "cage_inconsistent.obj", "cage_non_manifold.obj"}) {
    INFO(name);
    REQUIRE(cagelab::read_mesh(dir + name, m).ok);
    CHECK_FALSE(cagelab::check_cage(m).ok());
  }
  REQUIRE(cagelab::read_mesh(dir + "cage_too_small.obj", m).ok);
  CHECK(cagelab::check_cage(m).ok());
  Mesh character;
  REQUIRE(cagelab::read_mesh(cagelab_test::test_data("cube_quads.obj"), character).ok);
  CHECK(cagelab::count_outside(character.V, m) == 8);
}

TEST_CASE("bad files: the good oddities load", "[io]") {
  for (const char* name : {"mixed_line_endings.obj", "non_utf8_comment.obj"}) {
    INFO(name);
    Mesh m;
    Status s = cagelab::read_mesh(cagelab_test::test_data(name), m);
    CHECK(s.ok);
    CHECK(m.F.rows() == 4);
  }
}

TEST_CASE("bad files: directories, missing files, unknown extensions", "[io]") {
  TempDir tmp;
  const fs::path d = tmp.path / "folder.obj";
  fs::create_directory(d);
  for (const std::string ext : {".obj", ".off", ".ply"}) {
    const fs::path dd = tmp.path / ("folder" + ext);
    fs::create_directories(dd);
    Mesh m = cagelab_test::sentinel_mesh();
    Status s = cagelab::read_mesh(dd.string(), m);
    CHECK_FALSE(s.ok);
    CHECK_THAT(s.message, Catch::Contains("folder" + ext + ": is a directory"));
    CHECK(cagelab_test::is_sentinel(m));
    s = cagelab::read_mesh((tmp.path / ("missing" + ext)).string(), m);
    CHECK_THAT(s.message, Catch::Contains("missing" + ext + ": no such file"));
    CHECK(cagelab_test::is_sentinel(m));
  }
  cagelab::WeightsFile w = cagelab_test::sentinel_weights();
  Status s = cagelab::read_weights(d.string(), 4, 4, 4, w);
  CHECK_THAT(s.message, Catch::Contains("folder.obj: is a directory"));
  CHECK(cagelab_test::is_sentinel(w));
  const fs::path stl = tmp.path / "mesh.stl";
  std::ofstream(stl) << "solid x\n";
  Mesh m = cagelab_test::sentinel_mesh();
  s = cagelab::read_mesh(stl.string(), m);
  CHECK_THAT(s.message, Catch::Contains("mesh.stl: unknown mesh format '.stl'"));
  CHECK(cagelab_test::is_sentinel(m));
  // Unreadable file (permissions do not stop root, so only checked for other users).
  const fs::path locked = tmp.path / "locked.obj";
  std::ofstream(locked) << "v 0 0 0\n";
  fs::permissions(locked, fs::perms::none);
  if (::access(locked.c_str(), R_OK) != 0) {
    s = cagelab::read_mesh(locked.string(), m);
    CHECK_THAT(s.message, Catch::Contains("locked.obj: cannot open"));
    CHECK(cagelab_test::is_sentinel(m));
  }
}

TEST_CASE("bad files: 10 MB lines in every reader", "[io]") {
  TempDir tmp;
  const std::string big(10u << 20, '9');
  struct Case {
    std::string name, text, expect;
  };
  const std::vector<Case> cases = {
      // (long vertex lines of OBJ and OFF: test_read_obj.cpp, test_read_off.cpp)
      {"long_face.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3 " + big + "\n", "long_face.obj:4: face index"},
      {"long.ply", "ply\nformat ascii 1.0\ncomment " + big + "\nelement vertex 1\nproperty float x\nend_header\n" + big,
       "long.ply"},
      {"long_header.ply", "ply\nformat ascii 1.0\nelement " + big + "\nend_header\n",
       "long_header.ply:3: malformed element"},
      {"weights_long.txt", "0.25 0.25 0.25 " + big + "x\n", "weights_long.txt:1: malformed number"},
  };
  for (const Case& c : cases) {
    INFO(c.name);
    const fs::path p = tmp.path / c.name;
    std::ofstream(p, std::ios::binary) << c.text;
    Status s;
    if (starts_with(c.name, "weights_")) {
      cagelab::WeightsFile w = cagelab_test::sentinel_weights();
      s = cagelab::read_weights(p.string(), 1, 3, 1, w);
      CHECK(cagelab_test::is_sentinel(w));
    } else {
      Mesh m = cagelab_test::sentinel_mesh();
      s = cagelab::read_mesh(p.string(), m);
      CHECK(cagelab_test::is_sentinel(m));
    }
    CHECK_FALSE(s.ok);
    CHECK_THAT(s.message, Catch::Contains(c.expect));
    CHECK(s.message.size() < 300);
  }
}
