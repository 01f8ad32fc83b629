// Frame export: file names, frame counts, and every written frame equal to the core's deformation of
// the sampled cage pose.
#include <catch2/catch.hpp>
#include <filesystem>

#include "cagelab/frame_export.h"
#include "cagelab/io/read_mesh.h"
#include "test_util.h"

using namespace cagelab;

namespace {

/// The cube [-1, 1]^3 as a closed, outward triangle cage.
Mesh cube_cage() {
  Mesh m;
  m.V.resize(8, 3);
  for (int i = 0; i < 8; ++i) m.V.row(i) << (i & 1 ? 1 : -1), (i & 2 ? 1 : -1), (i & 4 ? 1 : -1);
  m.F.resize(12, 3);
  m.F << 0, 2, 1, 1, 2, 3,  // z = -1
      4, 5, 6, 5, 7, 6,     // z = +1
      0, 1, 4, 1, 5, 4,     // y = -1
      2, 6, 3, 3, 6, 7,     // y = +1
      0, 4, 2, 2, 4, 6,     // x = -1
      1, 3, 5, 3, 7, 5;     // x = +1
  return m;
}

/// A small tetrahedron well inside the cube.
Mesh inner_character() {
  Mesh m;
  m.V.resize(4, 3);
  m.V << 0.1, 0.2, -0.3, 0.5, -0.1, 0.0, -0.2, 0.4, 0.2, 0.0, -0.3, 0.45;
  m.F.resize(4, 3);
  m.F << 0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3;
  return m;
}

KeyframeTrack cube_track(const Mesh& cage) {
  KeyframeTrack t;
  Eigen::MatrixXd P = cage.V;
  REQUIRE(t.add(0.0, P));
  P.col(0) *= 1.5;  // stretch along x
  REQUIRE(t.add(0.5, P));
  P.row(7) += Eigen::RowVector3d(0.3, 0.4, -0.2);  // pull one corner
  REQUIRE(t.add(1.25, P));
  return t;
}

long files_in(const std::string& dir) {
  if (!std::filesystem::is_directory(dir)) return 0;
  long n = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) n += e.is_regular_file();
  return n;
}

}  // namespace

TEST_CASE("frame file names sort and carry the time", "[anim][io]") {
  CHECK(frame_file_name("walk", 7, 4, 0.7, 3, "obj") == "walk_0007_0.700.obj");
  CHECK(frame_file_name("walk_cage", 12345, 5, 411.5, 3, "ply") == "walk_cage_12345_411.500.ply");
  std::vector<ExportFrame> frames(31);
  for (long k = 0; k < 31; ++k) frames[static_cast<size_t>(k)].index = k;
  CHECK(frame_number_width(frames) == 4);
  frames.back().index = 123456;
  CHECK(frame_number_width(frames) == 6);
  FrameExportOptions opt;
  opt.fps = 30;
  CHECK(export_time_decimals(opt) == 3);
  opt.fps = 20000;
  CHECK(export_time_decimals(opt) == 5);
}

TEST_CASE("the frame list runs from 0 s to the last keyframe at k / fps", "[anim]") {
  const Mesh cage = cube_cage();
  KeyframeTrack t;
  REQUIRE(t.add(0.0, cage.V));
  REQUIRE(t.add(3.0, cage.V));
  FrameExportOptions opt;
  opt.fps = 10;
  const auto frames = export_frame_list(t, opt);
  REQUIRE(frames.size() == 31);
  for (size_t k = 0; k < frames.size(); ++k) {
    CHECK(frames[k].index == static_cast<long>(k));
    CHECK(frames[k].time == static_cast<double>(k) / 10.0);
    CHECK(frames[k].keyframe == -1);
  }
  opt.keyframes_only = true;
  const auto keys = export_frame_list(t, opt);
  REQUIRE(keys.size() == 2);
  CHECK(keys[1].time == 3.0);
  CHECK(keys[1].keyframe == 1);
}

TEST_CASE("every exported frame is the deformation of the sampled pose", "[anim][deform]") {
  const Mesh cage = cube_cage(), character = inner_character();
  Binding b;
  REQUIRE(bind(character, cage, CoordKind::MeanValue, b));
  for (Interpolation interp : {Interpolation::Linear, Interpolation::Smooth}) {
    KeyframeTrack t = cube_track(cage);
    t.set_interpolation(interp);
    const cagelab_test::TempDir tmp;
    FrameExportOptions opt;
    opt.directory = tmp.file(interpolation_name(interp));
    opt.prefix = "cube";
    opt.fps = 4;
    opt.cage = true;
    std::vector<std::string> written;
    std::vector<double> reported;
    const Status s = export_frames(
        t, character, cage, &b, opt,
        [&](double f) {
          reported.push_back(f);
          return true;
        },
        &written);
    INFO(s.message);
    REQUIRE(s);
    const long n = t.frame_count(4);
    REQUIRE(n == 6);  // 0, 0.25, …, 1.25 s
    REQUIRE(written.size() == static_cast<size_t>(2 * n));
    CHECK(files_in(opt.directory) == 2 * n);
    REQUIRE(!reported.empty());
    CHECK(reported.back() == 1.0);
    CHECK(std::is_sorted(reported.begin(), reported.end()));
    for (long k = 0; k < n; ++k) {
      const double time = k / 4.0;
      const std::string stem = opt.directory + "/cube_" + frame_file_name("", k, 4, time, 3, "obj").substr(1);
      Mesh frame, cage_frame;
      REQUIRE(read_mesh(stem, frame));
      REQUIRE(
          read_mesh(opt.directory + "/cube_cage_" + frame_file_name("", k, 4, time, 3, "obj").substr(1), cage_frame));
      const Eigen::MatrixXd C = t.sample(time);
      INFO("frame " << k);
      CHECK(cage_frame.V == C);  // written at full precision: exact
      CHECK(cage_frame.F == cage.F);
      CHECK(frame.V == b.deform(C));
      CHECK(frame.F == character.F);
    }
  }
}

TEST_CASE("keyframes-only export writes the keyframe poses as PLY", "[anim][io]") {
  const Mesh cage = cube_cage(), character = inner_character();
  const KeyframeTrack t = cube_track(cage);
  const cagelab_test::TempDir tmp;
  FrameExportOptions opt;
  opt.directory = tmp.file("keys");
  opt.prefix = "k";
  opt.keyframes_only = true;
  opt.character = false;
  opt.cage = true;
  opt.format = ExportFormat::Ply;
  std::vector<std::string> written;
  REQUIRE(export_frames(t, character, cage, nullptr, opt, {}, &written));  // no binding needed for the cage
  REQUIRE(written.size() == 3);
  CHECK(std::filesystem::path(written[2]).filename() == "k_cage_0002_1.250.ply");
  for (size_t i = 0; i < 3; ++i) {
    Mesh m;
    REQUIRE(read_mesh(written[i], m));
    CHECK(m.V == t.keyframe(i).pose);
  }
}

TEST_CASE("a cancelled export stops after the frame it was at", "[anim]") {
  const Mesh cage = cube_cage(), character = inner_character();
  const KeyframeTrack t = cube_track(cage);
  const cagelab_test::TempDir tmp;
  FrameExportOptions opt;
  opt.directory = tmp.file("cancel");
  opt.character = false;
  opt.cage = true;
  opt.fps = 8;
  int calls = 0;
  std::vector<std::string> written;
  const Status s = export_frames(
      t, character, cage, nullptr, opt, [&](double) { return ++calls < 3; }, &written);
  CHECK_FALSE(s);
  CHECK(s.message == "cancelled");
  CHECK(written.size() == 2);  // progress at 0, after frame 0, after frame 1 → stop
  CHECK(files_in(opt.directory) == 2);
}

TEST_CASE("exports that cannot work are refused before writing", "[anim]") {
  const Mesh cage = cube_cage(), character = inner_character();
  const KeyframeTrack t = cube_track(cage);
  const cagelab_test::TempDir tmp;
  FrameExportOptions opt;
  opt.directory = tmp.file("refused");
  CHECK_FALSE(export_frames(t, character, cage, nullptr, opt));  // the character needs a binding
  opt.character = false;
  CHECK_FALSE(export_frames(t, character, cage, nullptr, opt));  // nothing chosen
  opt.cage = true;
  opt.fps = 0;
  CHECK_FALSE(export_frames(t, character, cage, nullptr, opt));
  opt.fps = 30;
  opt.prefix = "a/b";
  CHECK_FALSE(export_frames(t, character, cage, nullptr, opt));
  opt.prefix = "ok";
  CHECK_FALSE(export_frames(KeyframeTrack(), character, cage, nullptr, opt));
  Mesh other = cage;
  other.V.conservativeResize(7, 3);
  CHECK_FALSE(export_frames(t, character, other, nullptr, opt));  // track for another cage
  CHECK(files_in(opt.directory) == 0);
}
