#pragma once
// Shared by the app tests: the default scene loaded once per test executable (and bound once with
// mean value coordinates), and a way to skip GL tests when there is no display.
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <memory>
#include <string>

#include "app/state/commands.h"
#include "cagelab/bind.h"
#include "cagelab/io/read_mesh.h"
#include "test_util.h"

namespace cagelab_test {

inline std::string asset(const std::string& name) { return std::string(CAGELAB_ASSETS) + "/" + name; }

struct DefaultScene {
  std::shared_ptr<const cagelab::Mesh> character, cage;
  std::shared_ptr<const cagelab::Binding> mvc;
};

/// assets/character.obj + cage.obj, read and bound (mean value) once.
inline const DefaultScene& default_scene() {
  static const DefaultScene scene = [] {
    DefaultScene d;
    auto m = std::make_shared<cagelab::Mesh>();
    auto c = std::make_shared<cagelab::Mesh>();
    REQUIRE(cagelab::read_mesh(asset("character.obj"), *m).ok);
    REQUIRE(cagelab::read_mesh(asset("cage.obj"), *c).ok);
    auto b = std::make_shared<cagelab::Binding>();
    REQUIRE(cagelab::bind(*m, *c, cagelab::CoordKind::MeanValue, *b).ok);
    d.character = m;
    d.cage = c;
    d.mvc = b;
    return d;
  }();
  return scene;
}

/// The bounding-box diagonal of the default character (the scale of tolerances).
inline double scene_scale() { return cagelab::bbox_diagonal(default_scene().character->V); }

/// A state holding the default scene, bound with mean value coordinates (no background work).
inline void open_default_scene(cagelab::app::AppState& s) {
  const DefaultScene& d = default_scene();
  s.ui.auto_bind = false;
  s.bindings.push_back({d.character, d.cage, cagelab::CoordKind::MeanValue, d.mvc, "test"});
  REQUIRE(cagelab::app::apply(
      s, cagelab::app::ReplaceScene{d.character, asset("character.obj"), d.cage, asset("cage.obj")}));
  REQUIRE(s.scene.binding != nullptr);
  s.undo_stack.clear();
  s.dirty = false;  // as after opening files: nothing to save yet
  s.ui.canvas_width = 800;
  s.ui.canvas_height = 600;
  s.view.camera.rotation = cagelab::render::default_camera_rotation();
  cagelab::app::frame_all(s);
}

/// True when the environment names a display server (X11 or Wayland) for windows and GL contexts.
inline bool have_display() {
  for (const char* name : {"DISPLAY", "WAYLAND_DISPLAY"}) {
    const char* value = std::getenv(name);
    if (value && *value) return true;
  }
  return false;
}

/// A fresh empty folder under the system's temporary folder.
inline std::string temp_folder(const std::string& name) {
  namespace fs = std::filesystem;
  const fs::path p = fs::temp_directory_path() / ("cagelab_test_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(p);
  fs::create_directories(p);
  return p.string();
}

}  // namespace cagelab_test

/// When no window could be opened (`error` says why): skips the rest of the test case if there is no
/// display at all, and fails it if there is one (then the window itself is what broke).
#define CAGELAB_NO_WINDOW(error)                                                                         \
  do {                                                                                                   \
    if (!cagelab_test::have_display()) CAGELAB_SKIP("no display (" << error << "); run under xvfb-run"); \
    FAIL("a display is set but no window opens: " << error);                                             \
  } while (0)

/// An OpenGL 3.3 context as `context` for a GL test case (see CAGELAB_NO_WINDOW when there is none).
#define CAGELAB_REQUIRE_GL(context)                                    \
  std::string gl_error_;                                               \
  auto context = cagelab::render::OffscreenContext::create(gl_error_); \
  if (!context) CAGELAB_NO_WINDOW(gl_error_)
