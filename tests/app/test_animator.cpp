// The animator state driven headless: keyframes from the cage pose, sampling and jumping change the
// document pose (and the posed character), playback is one undo step, animation files for another
// cage are refused, and a recording writes a PNG sequence (when OpenGL is available).
#include <catch2/catch.hpp>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <functional>
#include <thread>

#include "app/state/animation_state.h"
#include "app/app_test_util.h"
#include "app/state/commands.h"
#include "app/io/video_export.h"
#include "app/viewer/video_capture.h"
#include "render/gl_context.h"
#include "render/image.h"

using namespace cagelab;
using namespace cagelab::app;

namespace {

/// The default scene with keyframes at 0 s (rest) and 1 s (every handle moved by d).
Eigen::RowVector3d two_keyframes(AppState& s) {
  cagelab_test::open_default_scene(s);
  REQUIRE(add_keyframe(s, default_keyframe_time(s)));  // empty track: 0 s
  const Eigen::RowVector3d d(0.0, 0.1 * s.scene.cage_diagonal, 0.0);
  Eigen::MatrixXd moved = s.document.cage_pose;
  moved.rowwise() += d;
  REQUIRE(apply(s, SetCagePose{moved}));
  REQUIRE(default_keyframe_time(s) == 1.0);
  REQUIRE(add_keyframe(s, default_keyframe_time(s)));
  REQUIRE(animation_track(s).size() == 2);
  return d;
}

using cagelab_test::max_abs;

}  // namespace

TEST_CASE("keyframes come from the cage pose; seeking and jumping set the document pose", "[app][anim]") {
  AppState s;
  const Eigen::RowVector3d d = two_keyframes(s);
  const Eigen::MatrixXd rest = s.document.cage->V;
  const double tol = 1e-6 * s.scene.cage_diagonal;

  REQUIRE(jump_to_keyframe(s, 0));
  CHECK(s.document.cage_pose == rest);  // exact at keyframe times
  CHECK(max_abs(character_vertices(s) - s.document.character->V) <= tol);

  REQUIRE(seek_animation(s, 0.25));
  Eigen::MatrixXd expected = rest;
  expected.rowwise() += 0.25 * d;
  CHECK(max_abs(s.document.cage_pose - expected) <= 1e-12 * s.scene.cage_diagonal);
  // The character follows the pose as the core deforms it.
  CHECK(max_abs(character_vertices(s) - s.scene.binding->deform(s.document.cage_pose)) <= tol);

  REQUIRE(next_keyframe(s));
  CHECK(s.animation.time == 1.0);
  CHECK(s.document.cage_pose == animation_track(s).keyframe(1).pose);
  CHECK_FALSE(next_keyframe(s));
  REQUIRE(previous_keyframe(s));
  CHECK(s.animation.time == 0.0);
  CHECK(s.document.cage_pose == rest);

  // Seeking is clamped to the timeline.
  REQUIRE(seek_animation(s, 5.0));
  CHECK(s.animation.time == 1.0);

  // The time is taken: refused with a message, nothing changes.
  const size_t messages = s.ui.messages.size();
  CHECK_FALSE(add_keyframe(s, 1.0));
  CHECK(animation_track(s).size() == 2);
  CHECK(s.ui.messages.size() == messages + 1);

  // Editing a time keeps the list sorted and the selection on the edited keyframe.
  REQUIRE(set_keyframe_time(s, 0, 2.0));
  CHECK(animation_track(s).keyframe(1).time == 2.0);
  CHECK(s.animation.selected == 1);
  CHECK(animation_track(s).keyframe(1).pose == rest);
  REQUIRE(remove_keyframe(s, 0));
  CHECK(animation_track(s).size() == 1);
  CHECK(animation_track(s).keyframe(0).pose == rest);
}

TEST_CASE("playback advances at the speed, loops or stops, and is one undo step", "[app][anim]") {
  AppState s;
  const Eigen::RowVector3d d = two_keyframes(s);
  const Eigen::MatrixXd rest = s.document.cage->V;
  REQUIRE(jump_to_keyframe(s, 0));
  const size_t undo_before = s.undo_stack.size();

  s.animation.speed = 0.5;
  s.animation.loop = false;
  toggle_playback(s);
  REQUIRE(s.animation.playing);
  REQUIRE(advance_playback(s, 0.5));  // 0.25 s of animation
  CHECK(s.animation.time == Approx(0.25));
  Eigen::MatrixXd expected = rest;
  expected.rowwise() += 0.25 * d;
  CHECK(max_abs(s.document.cage_pose - expected) <= 1e-9 * s.scene.cage_diagonal);
  advance_playback(s, 0.5);
  advance_playback(s, 10.0);  // past the end: stops on the last pose
  CHECK_FALSE(s.animation.playing);
  CHECK(s.animation.time == 1.0);
  CHECK(s.document.cage_pose == animation_track(s).keyframe(1).pose);
  CHECK(s.undo_stack.size() == undo_before + 1);
  REQUIRE(undo(s));
  CHECK(s.document.cage_pose == rest);

  s.animation.loop = true;
  s.animation.speed = 1.0;
  s.animation.time = 0.0;
  toggle_playback(s);
  advance_playback(s, 1.25);
  CHECK(s.animation.playing);
  CHECK(s.animation.time == Approx(0.25));
  toggle_playback(s);
  CHECK_FALSE(s.animation.playing);
}

TEST_CASE("save and load an animation; a file for another cage is refused and changes nothing", "[app][anim][io]") {
  AppState s;
  two_keyframes(s);
  set_animation_interpolation(s, Interpolation::Smooth);
  const std::string dir = cagelab_test::temp_folder("animator");
  const std::string path = dir + "/wave.txt";
  REQUIRE(save_animation(s, path));

  AppState t;
  cagelab_test::open_default_scene(t);
  set_animation_interpolation(t, Interpolation::Smooth);
  REQUIRE(load_animation(t, path));
  REQUIRE(animation_track(t).size() == 2);
  CHECK(animation_track(t).interpolation() == Interpolation::Smooth);
  CHECK(max_abs(animation_track(t).keyframe(1).pose - animation_track(s).keyframe(1).pose) <= 1e-6);
  CHECK(t.document.cage_pose == animation_track(t).keyframe(0).pose);

  // Malformed and other-cage files: an error message, the track and the pose unchanged.
  REQUIRE(seek_animation(t, 0.5));
  const Eigen::MatrixXd pose = t.document.cage_pose;
  for (const char* bad : {"bad/anim_other_cage.txt", "bad/anim_nan_time.txt", "bad/anim_truncated.txt"}) {
    const size_t messages = t.ui.messages.size();
    CHECK_FALSE(load_animation(t, cagelab_test::test_data(bad)));
    CHECK(t.ui.messages.size() == messages + 1);
    CHECK(animation_track(t).size() == 2);
    CHECK(t.animation.time == 0.5);
    CHECK(t.document.cage_pose == pose);
  }
  std::filesystem::remove_all(dir);
}

TEST_CASE("the arm animation loads for the 58-vertex arm cage only", "[app][anim][io]") {
  CAGELAB_REQUIRE_SHARED_DATA();
  const std::string anim = cagelab_test::shared_data("arm/arm_cageAnim.txt");
  AppState arm;
  arm.ui.auto_bind = false;
  REQUIRE(load_scene(arm, cagelab_test::shared_data("arm/arm.obj"), cagelab_test::shared_data("arm/arm_cage.obj")));
  REQUIRE(arm.cage_vertex_count() == 58);
  REQUIRE(load_animation(arm, anim));
  CHECK(animation_track(arm).size() == 3);
  CHECK(animation_track(arm).duration() == 3.0);
  CHECK(animation_track(arm).frame_count(10) == 31);
  REQUIRE(jump_to_keyframe(arm, 1));
  CHECK(arm.document.cage_pose == animation_track(arm).keyframe(1).pose);
  CHECK(arm.document.cage_pose != arm.document.cage->V);

  AppState other;
  two_keyframes(other);
  const KeyframeTrack before = animation_track(other);
  const Eigen::MatrixXd pose = other.document.cage_pose;
  const size_t messages = other.ui.messages.size();
  CHECK_FALSE(load_animation(other, anim));
  REQUIRE(other.ui.messages.size() == messages + 1);
  CHECK(other.ui.messages.back().level == MessageLevel::Error);
  CHECK(animation_track(other).size() == before.size());
  CHECK(animation_track(other).keyframe(1).pose == before.keyframe(1).pose);
  CHECK(other.document.cage_pose == pose);
}

TEST_CASE("exporting the frames on the worker thread writes duration x fps + 1 meshes", "[app][anim]") {
  AppState s;
  two_keyframes(s);
  const std::string dir = cagelab_test::temp_folder("animator_export");
  s.animation.export_options.directory = dir;
  s.animation.export_options.prefix = "wave";
  s.animation.export_options.fps = 4;
  s.animation.export_options.character = false;
  s.animation.export_options.cage = true;
  REQUIRE(start_export_frames(s));
  while (animation_job_running(s)) {
    step_animation_job(s);
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  long files = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) files += e.is_regular_file();
  CHECK(files == 5);
  std::filesystem::remove_all(dir);
}

TEST_CASE("the Animator exports glTF morph targets on the worker thread", "[app][anim][gltf]") {
  AppState s;
  const Eigen::RowVector3d d = two_keyframes(s);
  const std::string dir = cagelab_test::temp_folder("animator_gltf");
  s.animation.gltf_path = dir + "/wave.glb";
  s.animation.gltf_every_frame = true;
  s.animation.gltf_fps = 4;  // 0, 0.25, ..., 1 s: 5 samples
  s.animation.gltf_with_cage = true;
  REQUIRE(start_export_gltf(s));
  CHECK_FALSE(start_export_gltf(s));  // one job at a time
  while (animation_job_running(s)) {
    step_animation_job(s);
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  // A GLB whose header gives its own length; the 5 samples are checked in depth by test_gltf_export.
  std::ifstream in(s.animation.gltf_path, std::ios::binary);
  REQUIRE(in);
  char magic[4] = {};
  std::uint32_t version = 0, length = 0;
  in.read(magic, 4);
  in.read(reinterpret_cast<char*>(&version), 4);
  in.read(reinterpret_cast<char*>(&length), 4);
  CHECK(std::string(magic, 4) == "glTF");
  CHECK(version == 2);
  CHECK(length == std::filesystem::file_size(s.animation.gltf_path));
  // Each morph target is #V (character) or #C (cage) float deltas per sample: the file holds at least those.
  const double floats = 3.0 * 5 * (s.document.character->vertex_count() + s.cage_vertex_count());
  CHECK(length > 4.0 * floats);
  CHECK(d.norm() > 0);
  // Without weights there is nothing to export, and nothing is written.
  REQUIRE(apply(s, SetCoords{CoordKind::None}));
  s.animation.gltf_path = dir + "/none.glb";
  CHECK_FALSE(start_export_gltf(s));
  CHECK_FALSE(std::filesystem::exists(dir + "/none.glb"));
  std::filesystem::remove_all(dir);
}

TEST_CASE("recording writes one PNG per frame at the fixed time step", "[app][anim]") {
  CAGELAB_REQUIRE_GL(context);
  AppState s;
  two_keyframes(s);
  s.ui.canvas_width = 64;
  s.ui.canvas_height = 48;
  const std::string dir = cagelab_test::temp_folder("animator_record");
  s.animation.record_folder = dir;
  s.animation.record_fps = 5;
  REQUIRE(start_recording(s, make_canvas_frame_renderer()));
  int steps = 0;
  while (animation_job_running(s) && steps < 100) step_animation_job(s), ++steps;
  CHECK(steps == 6);
  for (long k = 0; k < 6; ++k) {
    render::Image img;
    REQUIRE(render::read_png(frame_file_name(dir, k), img).ok);
    CHECK(img.width == 64);
    CHECK(img.height == 48);
  }
  CHECK_FALSE(std::filesystem::exists(frame_file_name(dir, 6)));
  CHECK(s.document.cage_pose == animation_track(s).keyframe(1).pose);
  std::filesystem::remove_all(dir);
}

namespace {

/// Times, poses (bit for bit) and interpolation of a track.
void require_same_track(const KeyframeTrack& got, const KeyframeTrack& want) {
  REQUIRE(got.size() == want.size());
  CHECK(got.interpolation() == want.interpolation());
  CHECK(got.cage_vertex_count() == want.cage_vertex_count());
  for (size_t i = 0; i < got.size(); ++i) {
    CHECK(got.keyframe(i).time == want.keyframe(i).time);
    CHECK(got.keyframe(i).pose == want.keyframe(i).pose);
  }
}

}  // namespace

TEST_CASE("keyframe edits are undone and redone exactly and mark the document dirty", "[app][anim]") {
  AppState s;
  two_keyframes(s);
  const Eigen::MatrixXd rest = s.document.cage->V;
  s.dirty = false;

  // Every edit: one undo step; undo gives back the track before it, redo the track after it.
  auto check_edit = [&](const char* what, const std::function<bool()>& edit) {
    INFO(what);
    const KeyframeTrack before = animation_track(s);
    const size_t undo_before = s.undo_stack.size();
    s.dirty = false;
    REQUIRE(edit());
    CHECK(s.dirty);
    CHECK(s.undo_stack.size() == undo_before + 1);
    const KeyframeTrack after = animation_track(s);
    REQUIRE(undo(s));
    require_same_track(animation_track(s), before);
    REQUIRE(redo(s));
    require_same_track(animation_track(s), after);
    CHECK(s.animation.selected < static_cast<long>(after.size()));
    CHECK(s.animation.time <= after.duration());
  };

  Eigen::MatrixXd bent = rest;
  bent.col(0) *= 1.5;
  REQUIRE(apply(s, SetCagePose{bent}));
  check_edit("add", [&] { return add_keyframe(s, 0.5); });
  CHECK(animation_track(s).keyframe(1).pose == bent);
  check_edit("move", [&] { return set_keyframe_time(s, 1, 3.0); });
  CHECK(animation_track(s).keyframe(2).time == 3.0);
  REQUIRE(apply(s, SetCagePose{rest}));
  check_edit("replace pose", [&] { return update_keyframe_pose(s, 2); });
  CHECK(animation_track(s).keyframe(2).pose == rest);
  check_edit("interpolation", [&] { return set_animation_interpolation(s, Interpolation::Smooth); });
  check_edit("delete", [&] { return remove_keyframe(s, 0); });
  check_edit("clear", [&] { return clear_keyframes(s); });
  CHECK(animation_track(s).empty());
  CHECK(s.animation.selected == -1);

  // Undo walks all the way back to the two keyframes, in order.
  while (animation_track(s).size() != 2 || animation_track(s).keyframe(1).time != 1.0) REQUIRE(undo(s));
  CHECK(animation_track(s).keyframe(0).pose == rest);

  // A refused edit adds no undo step; an unchanged time or pose adds none either.
  const size_t undo_before = s.undo_stack.size();
  CHECK_FALSE(add_keyframe(s, 1.0));
  CHECK_FALSE(set_keyframe_time(s, 0, -1.0));
  CHECK_FALSE(remove_keyframe(s, 7));
  CHECK(set_keyframe_time(s, 1, 1.0));
  REQUIRE(jump_to_keyframe(s, 1));
  const size_t after_jump = s.undo_stack.size();
  CHECK(update_keyframe_pose(s, 1));
  CHECK(s.undo_stack.size() == after_jump);
  CHECK(after_jump <= undo_before + 1);  // the jump's pose change only
}
