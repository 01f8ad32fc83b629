// The FBX importer and the Animator drawn in a hidden viewer window: a scene whose names do not decide
// lists its meshes; keyframes, playback and an undone keyframe edit go through the panels' frames. The
// window images read back from the framebuffer show the side panels beside a canvas that has the
// character drawn on its background; they are written to $CAGELAB_SCREENSHOTS (when set) to be looked at.
#include <array>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <map>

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

/// A rectangle of the window image, in framebuffer pixels from the top-left.
struct Rect {
  int x0, y0, x1, y1;
  long area() const { return long(x1 - x0) * (y1 - y0); }
};

/// The share of a rectangle's pixels within 3 (per channel) of `rgb` (0..1).
double share_of_colour(const render::Image& img, const Rect& r, const std::array<float, 3>& rgb) {
  long n = 0;
  for (int y = r.y0; y < r.y1; ++y)
    for (int x = r.x0; x < r.x1; ++x) {
      const std::uint8_t* p = img.pixel(x, y);
      bool near = true;
      for (int c = 0; c < 3; ++c) near = near && std::abs(p[c] - std::lround(rgb[c] * 255.0f)) <= 3;
      n += near;
    }
  return double(n) / double(std::max(1L, r.area()));
}

/// The most common colour of a rectangle and its share of the pixels.
std::pair<std::array<int, 3>, double> dominant_colour(const render::Image& img, const Rect& r) {
  std::map<std::array<int, 3>, long> count;
  for (int y = r.y0; y < r.y1; ++y)
    for (int x = r.x0; x < r.x1; ++x) {
      const std::uint8_t* p = img.pixel(x, y);
      ++count[{p[0], p[1], p[2]}];
    }
  auto best = count.begin();
  for (auto it = count.begin(); it != count.end(); ++it)
    if (it->second > best->second) best = it;
  return {best->first, double(best->second) / double(std::max(1L, r.area()))};
}

/// Whether a pixel is `base` as the character's shader lights it, base·k + s in every channel with one
/// diffuse factor k (0.28 ambient to 1) and one grey specular s (0 to 0.12): fitted by least squares.
bool lit_character_pixel(const std::uint8_t* p, const std::array<float, 3>& base) {
  double mb = 0, mp = 0;
  for (int c = 0; c < 3; ++c) mb += base[c] / 3.0, mp += p[c] / 255.0 / 3.0;
  double sbb = 0, sbp = 0;
  for (int c = 0; c < 3; ++c) sbb += (base[c] - mb) * (base[c] - mb), sbp += (base[c] - mb) * (p[c] / 255.0 - mp);
  const double k = sbp / sbb, s = mp - k * mb;
  double worst = 0;
  for (int c = 0; c < 3; ++c) worst = std::max(worst, std::abs(base[c] * k + s - p[c] / 255.0));
  return k > 0.2 && k < 1.1 && s > -0.03 && s < 0.16 && worst < 3.0 / 255.0;
}

/// The window image has the side panels and the canvas where the last frame laid them out: the canvas
/// shows its background around the character, lit in the character's colour; the panels are another
/// colour (their own background), not the canvas showing through.
void check_window_pixels(const AppState& s, const render::Image& img) {
  const auto& bg = s.view.render.background;
  REQUIRE(img.width >= s.ui.canvas_x + s.ui.canvas_width);
  REQUIRE(img.height >= s.ui.canvas_y + s.ui.canvas_height);
  REQUIRE(s.ui.canvas_x > 0);                              // the left column
  REQUIRE(s.ui.canvas_x + s.ui.canvas_width < img.width);  // the Tools column
  const int y0 = s.ui.canvas_y, y1 = s.ui.canvas_y + s.ui.canvas_height;
  const Rect canvas{s.ui.canvas_x, y0, s.ui.canvas_x + s.ui.canvas_width, y1};
  const Rect left{0, y0, s.ui.canvas_x, y1}, right{canvas.x1, y0, img.width, y1};

  const double canvas_bg = share_of_colour(img, canvas, bg);
  INFO("canvas " << canvas.x0 << ".." << canvas.x1 << " x " << y0 << ".." << y1 << ": background share " << canvas_bg);
  CHECK(canvas_bg > 0.4);
  for (const Rect& panel : {left, right}) {
    const auto [colour, share] = dominant_colour(img, panel);
    INFO("panel " << panel.x0 << ".." << panel.x1 << ": colour " << colour[0] << " " << colour[1] << " " << colour[2]
                  << " on " << share << " of it");
    CHECK(share_of_colour(img, panel, bg) < 0.02);
    CHECK(share > 0.4);  // its own background
    int distance = 0;
    for (int c = 0; c < 3; ++c) distance += std::abs(colour[c] - int(std::lround(bg[c] * 255.0f)));
    CHECK(distance > 12);
  }

  // The character: lit pixels of its colour in the canvas, around the canvas's middle.
  long lit = 0, lit_middle = 0;
  const int qx = (canvas.x1 - canvas.x0) / 4, qy = (y1 - y0) / 4;
  const Rect middle{canvas.x0 + qx, y0 + qy, canvas.x1 - qx, y1 - qy};
  for (int y = y0; y < y1; ++y)
    for (int x = canvas.x0; x < canvas.x1; ++x)
      if (lit_character_pixel(img.pixel(x, y), s.view.render.character_colour)) {
        ++lit;
        lit_middle += x >= middle.x0 && x < middle.x1 && y >= middle.y0 && y < middle.y1;
      }
  INFO("character pixels: " << lit << " of " << canvas.area() << ", " << lit_middle << " in the middle half");
  CHECK(lit > canvas.area() / 50);
  CHECK(lit_middle > lit / 2);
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
  check_window_pixels(s, frames_and_screenshot(*v, "fbx_importer_pick"));

  s.ui.fbx.cage = 1;
  REQUIRE(import_picked_meshes(s));
  bind(*v);
  check_window_pixels(s, frames_and_screenshot(*v, "fbx_importer_imported"));
  CHECK(s.document.cage_path == path + "#1");  // picked by hand: its index
  std::filesystem::remove_all(dir);
}

TEST_CASE("the Animator with keyframes, playing, and after an undone keyframe edit", "[app][anim]") {
  CAGELAB_OPEN_VIEWER(v, 1600, 1000);
  AppState& s = v->state();
  bind(*v);
  s.ui.show_fbx_importer = false;  // room for the whole Animator
  check_window_pixels(s, frames_and_screenshot(*v, "animator_empty", 4, true));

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
  check_window_pixels(s, frames_and_screenshot(*v, "animator_keyframes", 4, true));
  open_tree_node("animator", "Export frames");
  open_tree_node("animator", "Record video");
  check_window_pixels(s, frames_and_screenshot(*v, "animator_exports", 4, true));

  REQUIRE(set_animation_interpolation(s, Interpolation::Smooth));
  toggle_playback(s);
  REQUIRE(s.animation.playing);
  advance_playback(s, 1.4);
  check_window_pixels(s, frames_and_screenshot(*v, "animator_playing", 2, true));
  toggle_playback(s);

  REQUIRE(remove_keyframe(s, 3));
  REQUIRE(animation_track(s).size() == 3);
  REQUIRE(undo(s));
  CHECK(animation_track(s).size() == 4);
  check_window_pixels(s, frames_and_screenshot(*v, "animator_after_undo", 4, true));
}

TEST_CASE("a character alone gets a cage from Generate cage, drawn and bound", "[app][cage_gen]") {
  ViewerOptions o;
  o.character_path = cagelab_test::asset("character.obj");
  o.hidden = true;
  o.use_config = false;
  o.width = 1600;
  o.height = 1000;
  o.vsync = false;
  std::string error;
  std::unique_ptr<Viewer> v = Viewer::create(o, error);
  if (!v) CAGELAB_NO_WINDOW(error);
  AppState& s = v->state();
  s.session.state_folder = cagelab_test::temp_folder("panels_cage_gen");
  REQUIRE(s.has_character());
  REQUIRE_FALSE(s.has_cage());
  s.ui.show_fbx_importer = false;
  const std::array<float, 3> cage_rgb{s.view.render.cage_colour[0], s.view.render.cage_colour[1],
                                      s.view.render.cage_colour[2]};
  render::Image before = frames_and_screenshot(*v, "generate_cage_before");
  const Rect canvas{s.ui.canvas_x, s.ui.canvas_y, s.ui.canvas_x + s.ui.canvas_width,
                    s.ui.canvas_y + s.ui.canvas_height};
  CHECK(share_of_colour(before, canvas, cage_rgb) < 1e-4);

  REQUIRE(start_generate_cage(s));
  int frames = 0;
  while (s.ui.cage_gen.task.busy() && frames++ < 100000) REQUIRE(v->frame());
  REQUIRE(v->frame());
  REQUIRE(s.has_cage());
  CHECK(s.scene.cage_report.ok());
  CHECK(s.scene.vertices_outside <= 0);
  bind(*v);
  const render::Image after = frames_and_screenshot(*v, "generate_cage_after");
  check_window_pixels(s, after);
  INFO("cage-coloured share of the canvas: " << share_of_colour(after, canvas, cage_rgb));
  CHECK(share_of_colour(after, canvas, cage_rgb) > 2e-3);
  std::filesystem::remove_all(s.session.state_folder);
}
