#pragma once
// Shared by the tests that open the whole viewer: a hidden window on the default scene, skipped with
// the reason when there is no display.
#include <memory>
#include <string>

#include "app/viewer/viewer.h"
#include "app_test_util.h"

namespace cagelab_test {

/// The viewer on assets/character.obj + cage.obj in a hidden window of `width`×`height`, without the
/// settings in the config folder; null with `error` when there is no display.
inline std::unique_ptr<cagelab::app::Viewer> open_test_viewer(std::string& error, int width = 1280, int height = 800) {
  cagelab::app::ViewerOptions o;
  o.character_path = asset("character.obj");
  o.cage_path = asset("cage.obj");
  o.hidden = true;
  o.use_config = false;
  o.width = width;
  o.height = height;
  o.vsync = false;
  return cagelab::app::Viewer::create(o, error);
}

}  // namespace cagelab_test

/// Opens the test viewer as `v` (see CAGELAB_NO_WINDOW when it cannot).
#define CAGELAB_OPEN_VIEWER(v, ...)                                      \
  std::string viewer_error_;                                             \
  auto v = cagelab_test::open_test_viewer(viewer_error_, ##__VA_ARGS__); \
  if (!v) CAGELAB_NO_WINDOW(viewer_error_)
