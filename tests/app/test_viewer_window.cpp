// The whole viewer in a hidden window: starts on the default scene, binds in the background, draws
// every panel and dialog for a few frames, takes snapshots, and runs the scripted drag.
#include <filesystem>

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include "app/panels/panels.h"
#include "app/viewer/viewer.h"
#include "viewer_test_util.h"
#include "render/canvas.h"
#include "render/gl_context.h"

using namespace cagelab;
using namespace cagelab::app;

TEST_CASE("the viewer starts on the default scene, draws every panel and writes snapshots", "[app]") {
  CAGELAB_OPEN_VIEWER(v);
  AppState& s = v->state();
  REQUIRE(s.has_character());
  REQUIRE(s.has_cage());
  // Binding runs in the background while frames are drawn.
  CHECK(v->frame());
  int frames = 1;
  while (s.ui.worker.busy() && frames < 100000) {
    REQUIRE(v->frame());
    ++frames;
  }
  REQUIRE(v->frame());
  REQUIRE(s.scene.binding != nullptr);
  CHECK(s.scene.binding->kind() == CoordKind::MeanValue);
  CHECK(s.ui.canvas_width > 100);
  CHECK(s.ui.canvas_height > 100);
  CHECK(s.ui.left_width > 0.0f);
  CHECK(s.ui.right_width > 0.0f);

  // Every panel, window and dialog, for a few frames each.
  s.ui.show_help = true;
  s.view.render.show_weights = true;
  s.view.render.wireframe = true;
  select_handles(s, {0, 1, 2});
  for (int i = 0; i < 3; ++i) REQUIRE(v->frame());
  s.ui.mode = Mode::Deform;
  s.view.render.shading = render::Shading::Flat;
  REQUIRE(apply(s, TranslateSelection{Eigen::RowVector3d(0.0, 0.05, 0.0)}));
  for (int i = 0; i < 3; ++i) REQUIRE(v->frame());
  open_file_dialog(s, FileAction::OpenCharacter);
  for (int i = 0; i < 3; ++i) REQUIRE(v->frame());
  s.ui.browser.close();
  report(s, MessageLevel::Error, "a test message");
  for (int i = 0; i < 3; ++i) REQUIRE(v->frame());
  s.ui.messages.clear();
  s.ui.pending_drop = cagelab_test::asset("cage.obj");
  for (int i = 0; i < 3; ++i) REQUIRE(v->frame());
  s.ui.pending_drop.clear();
  apply(s, SetCoords{CoordKind::None});
  s.view.render.shading = render::Shading::None;
  for (int i = 0; i < 3; ++i) REQUIRE(v->frame());
  apply(s, SetCoords{CoordKind::MeanValue});
  CHECK(s.scene.binding != nullptr);  // cached: instant
  CHECK(render::gl_error_text().empty());

  // The whole window, UI included.
  v->keep_window_images(true);
  REQUIRE(v->frame());
  const render::Image window = v->window_image();
  int fbw = 0, fbh = 0;
  glfwGetFramebufferSize(v->window(), &fbw, &fbh);
  CHECK(window.width == fbw);
  CHECK(window.height == fbh);

  // Numbered snapshots of the canvas alone, at ×1 and ×2, opaque and transparent.
  const std::string dir = cagelab_test::temp_folder("snapshots");
  s.ui.snapshot.folder = dir;
  std::string first, second;
  REQUIRE(v->take_snapshot(&first).ok);
  s.ui.snapshot.scale = 2;
  s.ui.snapshot.transparent = true;
  REQUIRE(v->take_snapshot(&second).ok);
  CHECK(std::filesystem::path(first).filename() == "cagelab_0001.png");
  CHECK(std::filesystem::path(second).filename() == "cagelab_0002.png");
  render::Image a, b;
  REQUIRE(render::read_png(first, a).ok);
  REQUIRE(render::read_png(second, b).ok);
  CHECK(a.width == s.ui.canvas_width);
  CHECK(a.height == s.ui.canvas_height);
  CHECK(b.width == 2 * s.ui.canvas_width);
  CHECK(a.pixel(0, 0)[3] == 255);
  CHECK(b.pixel(0, 0)[3] == 0);
  // The snapshot has no UI: its corner is the canvas background, unlike the window's corner (menu bar).
  const auto& bg = s.view.render.background;
  CHECK(std::abs(a.pixel(0, 0)[0] - int(bg[0] * 255 + 0.5f)) <= 2);

  // The P key's path: a request served by the next frame.
  s.ui.snapshot.scale = 1;
  s.ui.snapshot_requested = true;
  REQUIRE(v->frame());
  CHECK(std::filesystem::exists(dir + "/cagelab_0003.png"));
  std::filesystem::remove_all(dir);

  // Dropping a mesh opens it.
  v->drop_files({cagelab_test::asset("character.obj")});
  REQUIRE(v->frame());
  CHECK(s.document.character_path == cagelab_test::asset("character.obj"));

  // The scripted drag of the benchmark.
  const BenchReport r = v->bench(8);
  CHECK(r.frames == 8);
  CHECK(r.median_ms > 0.0);
  CHECK(r.handles_moved == 4);
  CHECK(s.undo_stack.size() >= 1);
}
