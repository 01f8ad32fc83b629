// The FBX importer and the Animator drawn in a hidden viewer window: a scene whose names do not decide
// lists its meshes; keyframes, playback and an undone keyframe edit go through the panels' frames. The
// window images are written to $CAGELAB_SCREENSHOTS (when set) to be looked at.
#include <catch2/catch.hpp>
#include <cstdlib>
#include <filesystem>

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <imgui_internal.h>

#include "app/state/animation_state.h"
#include "app/state/fbx_importer_state.h"
#include "app/io/scene_import.h"
#include "app/viewer/viewer.h"
#include "render/image.h"
#include "viewer_test_util.h"

using namespace cagelab;
using namespace cagelab::app;

namespace {

/// Draws a few frames, keeping the last window image; writes it as $CAGELAB_SCREENSHOTS/<name>.png.
/// `bottom`: the left column scrolled to its end (the Animator).
render::Image frames_and_screenshot(Viewer& v, const std::string& name, int frames = 4, bool bottom = false) {
  v.keep_window_images(true);
  for (int i = 0; i < frames; ++i) {
    if (ImGuiWindow* w = ImGui::FindWindowByName("CageLab##left"); w && bottom) ImGui::SetScrollY(w, 1e6f);
    REQUIRE(v.frame());
  }
  render::Image img = v.window_image();
  if (const char* dir = std::getenv("CAGELAB_SCREENSHOTS")) {
    std::filesystem::create_directories(dir);
    REQUIRE(render::write_png(std::string(dir) + "/" + name + ".png", img).ok);
  }
  return img;
}

/// Opens a tree node of the left column, as a click would (`scope` is the panel's PushID).
void open_tree_node(const char* scope, const char* label) {
  ImGuiWindow* w = ImGui::FindWindowByName("CageLab##left");
  REQUIRE(w);
  w->StateStorage.SetInt(ImHashStr(label, 0, ImHashStr(scope, 0, w->ID)), 1);
}

void bind(Viewer& v) {
  AppState& s = v.state();
  int frames = 0;
  while (s.ui.worker.busy() && frames++ < 100000) REQUIRE(v.frame());
  REQUIRE(v.frame());
  REQUIRE(s.scene.binding != nullptr);
}

}  // namespace

TEST_CASE("the FBX importer lists a scene's meshes for a pick and imports them", "[app][io]") {
  CAGELAB_OPEN_VIEWER(v, 1600, 1000);
  AppState& s = v->state();
  bind(*v);
  const std::string dir = cagelab_test::temp_folder("fbx_screen");
  const std::string path = dir + "/props.fbx";
  REQUIRE(write_scene_file(path, *s.document.character, *s.document.cage, "Body", "Shell").ok);

  // A drop reads on the worker thread; the frames keep running meanwhile.
  v->drop_files({path});
  REQUIRE(v->frame());                                                              // opens the drop: the read starts
  if (scene_read_running(s)) frames_and_screenshot(*v, "fbx_importer_reading", 1);  // when the read is slow enough
  int frames = 0;
  while ((frames < 2 || scene_read_running(s)) && frames++ < 100000) REQUIRE(v->frame());
  REQUIRE(s.ui.fbx.scene);
  CHECK_FALSE(s.ui.fbx.names_decide);
  CHECK(s.document.character_path == cagelab_test::asset("character.obj"));
  const render::Image img = frames_and_screenshot(*v, "fbx_importer_pick");
  CHECK(img.width > 0);

  s.ui.fbx.cage = 1;
  REQUIRE(import_picked_meshes(s));
  bind(*v);
  frames_and_screenshot(*v, "fbx_importer_imported");
  CHECK(s.document.cage_path == path + "#1");  // picked by hand: its index
  std::filesystem::remove_all(dir);
}

TEST_CASE("the Animator with keyframes, playing, and after an undone keyframe edit", "[app][anim]") {
  CAGELAB_OPEN_VIEWER(v, 1600, 1000);
  AppState& s = v->state();
  bind(*v);
  s.ui.show_fbx_importer = false;  // room for the whole Animator
  frames_and_screenshot(*v, "animator_empty", 4, true);

  const Eigen::MatrixXd rest = s.document.cage_pose;
  const double lift = 0.15 * s.scene.cage_diagonal;
  REQUIRE(add_keyframe(s, 0.0));
  for (int k = 1; k <= 3; ++k) {
    Eigen::MatrixXd pose = rest;
    for (long i = 0; i < pose.rows(); ++i)
      if (pose(i, 0) > 0) pose(i, 1) += (k % 2 ? lift : -lift) * pose(i, 0) / s.scene.cage_diagonal * 2.0;
    REQUIRE(apply(s, SetCagePose{pose}));
    REQUIRE(add_keyframe(s, default_keyframe_time(s)));
  }
  REQUIRE(jump_to_keyframe(s, 1));
  frames_and_screenshot(*v, "animator_keyframes", 4, true);
  open_tree_node("animator", "Export frames");
  open_tree_node("animator", "Record video");
  frames_and_screenshot(*v, "animator_exports", 4, true);

  REQUIRE(set_animation_interpolation(s, Interpolation::Smooth));
  toggle_playback(s);
  REQUIRE(s.animation.playing);
  advance_playback(s, 1.4);
  frames_and_screenshot(*v, "animator_playing", 2, true);
  toggle_playback(s);

  REQUIRE(remove_keyframe(s, 3));
  REQUIRE(animation_track(s).size() == 3);
  REQUIRE(undo(s));
  CHECK(animation_track(s).size() == 4);
  frames_and_screenshot(*v, "animator_after_undo", 4, true);
}
