#pragma once
// Shared by the tests that run the whole viewer: a hidden window on the default scene.
#include <memory>
#include <string>

#include "app/viewer.h"
#include "app_test_util.h"

namespace cagelab_test {

/// The viewer on assets/character.obj + cage.obj in a hidden 1280×800 window, without the config
/// folder; null (with `error`) when no window can open.
inline std::unique_ptr<cagelab::app::Viewer> open_default_viewer(std::string& error) {
  cagelab::app::ViewerOptions o;
  o.character_path = asset("character.obj");
  o.cage_path = asset("cage.obj");
  o.hidden = true;
  o.use_config = false;
  o.width = 1280;
  o.height = 800;
  o.vsync = false;
  return cagelab::app::Viewer::create(o, error);
}

}  // namespace cagelab_test

/// Opens the default viewer as `v`, or skips the rest of the test case (with the reason) when no
/// window can open.
#define CAGELAB_REQUIRE_VIEWER(v)                                                             \
  std::string viewer_error_;                                                                  \
  std::unique_ptr<cagelab::app::Viewer> v = cagelab_test::open_default_viewer(viewer_error_); \
  if (!v) {                                                                                   \
    WARN("skipped: " << viewer_error_);                                                       \
    SUCCEED();                                                                                \
    return;                                                                                   \
  }
