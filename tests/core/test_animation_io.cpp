// Animation files in the original CageLab format: reading, writing, refusing bad files.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "cagelab/animation_io.h"
#include "cagelab/io/read_mesh.h"
#include "test_util.h"

using cagelab::Interpolation;
using cagelab::KeyframeTrack;
using cagelab::Status;

namespace {

using cagelab_test::max_abs;

Eigen::MatrixXd tetra_rest() {
  Eigen::MatrixXd C(4, 3);
  C << 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1;
  return C;
}

Status read_text(const std::string& text, const Eigen::MatrixXd& rest, KeyframeTrack& out,
                 const std::string& name = "mem.txt") {
  std::istringstream in(text);
  return cagelab::read_animation(in, name, rest, out);
}

/// A track that a failed read must leave exactly as it was.
KeyframeTrack sentinel_track() {
  KeyframeTrack t;
  t.set_interpolation(Interpolation::Smooth);
  REQUIRE(t.add(0.25, Eigen::MatrixXd::Constant(4, 3, 7.0)));
  REQUIRE(t.add(2.0, Eigen::MatrixXd::Constant(4, 3, -3.0)));
  return t;
}

bool same_track(const KeyframeTrack& a, const KeyframeTrack& b) {
  if (a.size() != b.size() || a.interpolation() != b.interpolation() || a.cage_vertex_count() != b.cage_vertex_count())
    return false;
  for (size_t i = 0; i < a.size(); ++i)
    if (a.keyframe(i).time != b.keyframe(i).time || a.keyframe(i).pose != b.keyframe(i).pose) return false;
  return true;
}

using cagelab_test::slurp;
using cagelab_test::TempDir;

}  // namespace

TEST_CASE("a small animation reads into rest + displacement poses", "[anim][io]") {
  const std::string text =
      "k 0.000000\r\n"
      "k 1.500000\r\n"
      "\n"
      "# vertices in order\n"
      "c 0 0 0 0\nc 0 0 0 0\nc 0 0 0 0\nc 0 0 0 0\n"
      "c 1 0.5 0 0\nc 1 0 0.25 0\nc 1 0 0 -1\nc 1 +1e-3 2 3\n";
  KeyframeTrack t;
  t.set_interpolation(Interpolation::Smooth);
  REQUIRE(read_text(text, tetra_rest(), t));
  REQUIRE(t.size() == 2);
  CHECK(t.interpolation() == Interpolation::Smooth);  // not part of the format: kept
  CHECK(t.cage_vertex_count() == 4);
  CHECK(t.keyframe(0).time == 0.0);
  CHECK(t.keyframe(1).time == 1.5);
  CHECK(t.keyframe(0).pose == tetra_rest());
  Eigen::MatrixXd expected = tetra_rest();
  expected(0, 0) += 0.5;
  expected(1, 1) += 0.25;
  expected(2, 2) += -1;
  expected(3, 0) += 1e-3;
  expected(3, 1) += 2;
  expected(3, 2) += 3;
  CHECK(t.keyframe(1).pose == expected);
}

TEST_CASE("keyframes out of time order are sorted with their poses", "[anim][io]") {
  const std::string text =
      "k 2\nk 0\n"
      "c 0 1 1 1\nc 0 1 1 1\nc 0 1 1 1\nc 0 1 1 1\n"
      "c 1 0 0 0\nc 1 0 0 0\nc 1 0 0 0\nc 1 0 0 0\n";
  KeyframeTrack t;
  REQUIRE(read_text(text, tetra_rest(), t));
  REQUIRE(t.size() == 2);
  CHECK(t.keyframe(0).time == 0.0);
  CHECK(t.keyframe(0).pose == tetra_rest());
  CHECK(t.keyframe(1).time == 2.0);
  CHECK(t.keyframe(1).pose == (tetra_rest().array() + 1.0).matrix());
}

TEST_CASE("write then read round-trips: 6 decimals by default, bit for bit at full precision", "[anim][io]") {
  KeyframeTrack t;
  Eigen::MatrixXd P = tetra_rest();
  REQUIRE(t.add(0.0, P));
  P(1, 0) = 1.0 / 3.0;
  P(2, 2) = -2.718281828459045;
  REQUIRE(t.add(0.1, P));
  P(3, 1) = 1e-7;
  REQUIRE(t.add(1.0 / 3.0, P));

  std::ostringstream os;
  REQUIRE(cagelab::write_animation(os, "mem.txt", t, tetra_rest()));
  const std::string text = os.str();
  CHECK(text.rfind("k 0.000000\nk 0.100000\nk 0.333333\nc 0 0.000000 0.000000 0.000000\n", 0) == 0);
  KeyframeTrack back;
  REQUIRE(read_text(text, tetra_rest(), back));
  REQUIRE(back.size() == 3);
  for (size_t i = 0; i < 3; ++i) {
    CHECK(std::abs(back.keyframe(i).time - t.keyframe(i).time) <= 5e-7);
    CHECK(max_abs(back.keyframe(i).pose - t.keyframe(i).pose) <= 5e-7 + 1e-15);
  }

  std::ostringstream full;
  cagelab::AnimationWriteOptions opt;
  opt.full_precision = true;
  REQUIRE(cagelab::write_animation(full, "mem.txt", t, tetra_rest(), opt));
  KeyframeTrack exact;
  REQUIRE(read_text(full.str(), tetra_rest(), exact));
  REQUIRE(exact.size() == 3);
  for (size_t i = 0; i < 3; ++i) {
    CHECK(exact.keyframe(i).time == t.keyframe(i).time);
    // The file holds fl(pose - rest) exactly; adding the rest back is within an ulp of the pose.
    const Eigen::MatrixXd err = exact.keyframe(i).pose - t.keyframe(i).pose;
    CHECK(max_abs(err) <= 4e-16 * 3.0);
  }
}

TEST_CASE("the writer refuses what the file cannot hold", "[anim][io]") {
  std::ostringstream os;
  CHECK_FALSE(cagelab::write_animation(os, "x.txt", KeyframeTrack(), tetra_rest()));
  KeyframeTrack t;
  REQUIRE(t.add(0.0, tetra_rest()));
  REQUIRE(t.add(1.0, tetra_rest()));
  const Status s = cagelab::write_animation(os, "x.txt", t, Eigen::MatrixXd::Zero(5, 3));  // another cage
  CHECK_FALSE(s);
  CHECK_THAT(s.message, Catch::StartsWith("x.txt: ") && Catch::Contains("5"));
  CHECK(os.str().empty());
}

TEST_CASE("saving to a file is atomic and a refused save keeps the old file", "[anim][io]") {
  TempDir dir;
  const std::string path = dir.file("walk.txt");
  KeyframeTrack t;
  REQUIRE(t.add(0.0, tetra_rest()));
  REQUIRE(t.add(1.0, (tetra_rest().array() * 2.0).matrix()));
  REQUIRE(cagelab::write_animation(path, t, tetra_rest()));
  const std::string saved = slurp(path);
  KeyframeTrack back;
  REQUIRE(cagelab::read_animation(path, tetra_rest(), back));
  CHECK(back.size() == 2);
  // A save that fails (wrong cage) leaves the file as it was.
  CHECK_FALSE(cagelab::write_animation(path, t, Eigen::MatrixXd::Zero(3, 3)));
  CHECK(slurp(path) == saved);
  CHECK_FALSE(cagelab::write_animation(dir.file("no_such_dir/walk.txt"), t, tetra_rest()));
}

TEST_CASE("the arm animation loads on its cage and survives save / load", "[anim][io]") {
  CAGELAB_REQUIRE_SHARED_DATA();
  cagelab::Mesh cage;
  REQUIRE(cagelab::read_mesh(cagelab_test::shared_data("arm/arm_cage.obj"), cage));
  REQUIRE(cage.vertex_count() == 58);
  const std::string anim_path = cagelab_test::shared_data("arm/arm_cageAnim.txt");
  KeyframeTrack t;
  const Status s = cagelab::read_animation(anim_path, cage.V, t);
  INFO(s.message);
  REQUIRE(s);
  REQUIRE(t.size() == 3);
  CHECK(t.keyframe(0).time == 0.0);
  CHECK(t.keyframe(1).time == 1.5);
  CHECK(t.keyframe(2).time == 3.0);
  CHECK(t.duration() == 3.0);
  CHECK(t.frame_count(10) == 31);
  // Keyframe 0 is the rest pose; keyframe 1 moves the cage.
  CHECK(t.keyframe(0).pose == cage.V);
  CHECK(max_abs(t.keyframe(1).pose - cage.V) > 1e-3);

  // Saved again at 6 decimals: the same text as the original file (the values it holds), and a
  // reload gives the same poses to the file's precision.
  std::ostringstream os;
  REQUIRE(cagelab::write_animation(os, "arm.txt", t, cage.V));
  KeyframeTrack back;
  REQUIRE(read_text(os.str(), cage.V, back));
  REQUIRE(back.size() == t.size());
  const double scale = cagelab::bbox_diagonal(cage.V);
  for (size_t i = 0; i < t.size(); ++i) {
    CHECK(back.keyframe(i).time == t.keyframe(i).time);
    CHECK(max_abs(back.keyframe(i).pose - t.keyframe(i).pose) <= 5e-7 + 1e-12 * scale);
  }
  // Every displacement value of the original file reappears in the saved text, in order.
  std::ifstream orig(anim_path);
  std::istringstream saved(os.str());
  std::string a, b;
  long lines = 0, differ = 0;
  while (std::getline(orig, a)) {
    if (!a.empty() && a.back() == '\r') a.pop_back();
    if (a.empty()) continue;
    REQUIRE(std::getline(saved, b));
    // The displacement is recomputed as (rest + d) - rest: off by far less than the printed digit, but
    // a negative zero comes back positive.
    for (std::string* l : {&a, &b})
      for (size_t at; (at = l->find(" -0.000000")) != std::string::npos;) l->erase(at + 1, 1);
    if (a != b) {
      UNSCOPED_INFO("differs: '" << a << "' saved as '" << b << "'");
      ++differ;
    }
    ++lines;
  }
  CHECK(lines == 3 + 3 * 58);
  CHECK(differ == 0);
}

TEST_CASE("the bundled default cage's test animation loads", "[anim][io]") {
  cagelab::Mesh cage;
  REQUIRE(cagelab::read_mesh(std::string(CAGELAB_ASSETS) + "/cage.obj", cage));
  KeyframeTrack t;
  const Status s = cagelab::read_animation(cagelab_test::test_data("anim/default_wave.txt"), cage.V, t);
  INFO(s.message);
  REQUIRE(s);
  CHECK(t.size() == 4);
  CHECK(t.duration() == 1.5);
  // Loading it for another cage is refused, naming the vertex counts.
  KeyframeTrack other = sentinel_track();
  const Status bad = cagelab::read_animation(cagelab_test::test_data("anim/default_wave.txt"), tetra_rest(), other);
  CHECK_FALSE(bad);
  CHECK_THAT(bad.message, Catch::Contains("112") && Catch::Contains("4"));
  CHECK(same_track(other, sentinel_track()));
}

TEST_CASE("every bad animation file fails with file:line and leaves the track unchanged", "[anim][io]") {
  const std::string dir = cagelab_test::test_data("bad");
  long seen = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    const std::string name = entry.path().filename().string();
    if (name.rfind("anim_", 0) != 0) continue;
    ++seen;
    KeyframeTrack t = sentinel_track();
    const Status s = cagelab::read_animation(entry.path().string(), tetra_rest(), t);
    INFO(name << ": " << s.message);
    CHECK_FALSE(s);
    CHECK_THAT(s.message, Catch::StartsWith(entry.path().string() + ":"));
    CHECK(s.message.find('\n') == std::string::npos);
    CHECK(same_track(t, sentinel_track()));
  }
  CHECK(seen >= 20);
}

TEST_CASE("bad animation files name the line and the problem", "[anim][io]") {
  struct Case {
    const char* file;
    const char* expected;
  };
  const Case cases[] = {
      {"anim_nan_time.txt", "anim_nan_time.txt:2: keyframe time 'nan' is not finite"},
      {"anim_duplicate_time.txt", "anim_duplicate_time.txt:2: keyframe time '0.500000' repeats line 1"},
      {"anim_index_out_of_range.txt", "anim_index_out_of_range.txt:7: keyframe index 2 out of range (2 keyframes)"},
      {"anim_nan_displacement.txt", "anim_nan_displacement.txt:8: displacement 'nan' is not finite"},
      {"anim_other_cage.txt", "the animation is for a cage of 5 vertices"},
      {"anim_smaller_cage.txt", "the animation is for a cage of 3 vertices"},
      {"anim_missing_lines.txt", "anim_missing_lines.txt:9: keyframe 1 has only 3 of 4 displacement lines"},
      {"anim_too_many_lines.txt", "anim_too_many_lines.txt:7: keyframe 0 has 5 displacement lines"},
      {"anim_key_after_displacements.txt", "anim_key_after_displacements.txt:6: keyframe line after"},
      {"anim_unknown_line.txt", "anim_unknown_line.txt:7: unknown line 'v 1 2 3'"},
      {"anim_empty.txt", "anim_empty.txt: no keyframes"},
      {"anim_fractional_index.txt", "keyframe index '1.0' is not an integer"},
  };
  for (const Case& c : cases) {
    KeyframeTrack t;
    const Status s = cagelab::read_animation(cagelab_test::test_data(std::string("bad/") + c.file), tetra_rest(), t);
    INFO(s.message);
    CHECK_FALSE(s);
    CHECK_THAT(s.message, Catch::Contains(c.expected));
    CHECK(t.empty());
  }
}

TEST_CASE("reading needs a cage", "[anim][io]") {
  KeyframeTrack t = sentinel_track();
  CHECK_FALSE(read_text("k 0\nc 0 0 0 0\n", Eigen::MatrixXd(0, 3), t));
  CHECK_FALSE(cagelab::read_animation(cagelab_test::test_data("anim/does_not_exist.txt"), tetra_rest(), t));
  CHECK_FALSE(cagelab::read_animation(cagelab_test::test_data("anim"), tetra_rest(), t));  // a directory
  CHECK(same_track(t, sentinel_track()));
}
