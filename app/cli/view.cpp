// `cagelab` (the viewer on the default scene) and `cagelab view`.
#include <iostream>
#include <memory>

#include "app/cli/cli.h"
#include "app/cli/options.h"
#include "app/cli/snapshot.h"
#include "app/viewer/viewer.h"

namespace cagelab::app {

namespace {

struct ViewerCli {
  SceneInput scene;
  std::string session;  ///< a .cagelab file instead of the scene options
  BindInput bind;
  std::string camera;
  std::string pose;
  std::string size = "1600x1000";
  int quit_after_frames = 0;
  std::string screenshot;
  int bench_frames = 0;
  bool hidden = false;
  bool no_config = false;
};

/// Options shared by the bare command and `view`: both write into the same fields.
void add_window_options(CLI::App* app, ViewerCli& o) {
  app->add_option("--quit-after-frames", o.quit_after_frames,
                  "Run this many frames (after the start-up binding) and quit")
      ->check(CLI::NonNegativeNumber);
  app->add_option("--screenshot", o.screenshot, "With --quit-after-frames: save the whole window (UI included)");
  app->add_option("--bench-frames", o.bench_frames,
                  "Drag a few handles for this many frames and print the median frame time")
      ->check(CLI::NonNegativeNumber);
  app->add_option("--window-size", o.size, "Window size, e.g. 1600x1000");
  app->add_flag("--hidden", o.hidden, "No visible window (scripts)");
  app->add_flag("--no-config", o.no_config, "Do not read or write the settings in the config folder");
}

int start_viewer(const ViewerCli& o, bool default_scene) {
  ViewerOptions v;
  if (!o.session.empty()) {
    if (!o.scene.mesh.empty() || !o.scene.cage.empty() || !o.scene.fbx.empty()) {
      std::cerr << "cagelab view: give a session file or --mesh and --cage (or --fbx), not both\n";
      return 2;
    }
    v.session_path = o.session;
  } else if (default_scene) {
    v.character_path = CAGELAB_ASSETS_DIR "/character.obj";
    v.cage_path = CAGELAB_ASSETS_DIR "/cage.obj";
  } else if (!o.scene.fbx.empty()) {
    v.scene_path = o.scene.fbx;
  } else {
    if (o.scene.mesh.empty()) {
      std::cerr << "cagelab view: give --mesh (and --cage, or generate one in the Cage panel), or --fbx\n";
      return 2;
    }
    if (o.scene.cage.empty() && (!o.bind.weights.empty() || !o.pose.empty())) {
      std::cerr << "cagelab view: --weights and --pose need --cage\n";
      return 2;
    }
    v.character_path = o.scene.mesh;
    v.cage_path = o.scene.cage;
  }
  const Status coords = parse_coords_option(o.bind.coords, v.coords, true);
  if (!coords) {
    std::cerr << "cagelab: " << coords.message << "\n";
    return 2;
  }
  v.coord_params = o.bind.params;
  if (!parse_size(o.size, v.width, v.height)) {
    std::cerr << "cagelab: --window-size: '" << o.size << "' is not WxH\n";
    return 2;
  }
  if (!o.screenshot.empty() && o.quit_after_frames == 0) {
    std::cerr << "cagelab: --screenshot needs --quit-after-frames N\n";
    return 2;
  }
  v.weights_path = o.bind.weights;
  v.camera_path = o.camera;
  v.pose_path = o.pose;
  v.quit_after_frames = o.quit_after_frames;
  v.screenshot_path = o.screenshot;
  v.bench_frames = o.bench_frames;
  v.hidden = o.hidden;
  v.use_config = !o.no_config;
  return run_viewer(v);
}

}  // namespace

void add_viewer_commands(CLI::App& cli, CommandRunner& run) {
  auto bare = std::make_shared<ViewerCli>();
  add_window_options(&cli, *bare);
  cli.add_option("session", bare->session, "A session file (.cagelab) to open instead of the bundled scene");
  cli.callback([&run, &cli, bare] {
    if (cli.get_subcommands().empty()) run = [bare] { return start_viewer(*bare, true); };
  });

  auto view = std::make_shared<ViewerCli>();
  CLI::App* v = cli.add_subcommand("view", "Open the viewer on a session, or on a character and its cage");
  v->add_option("session", view->session, "A session file (.cagelab) saved by the viewer");
  add_scene_options(v, view->scene);
  BindOptionsSpec spec;
  spec.allow_none = true;
  spec.threads = false;
  add_bind_options(v, view->bind, spec);
  v->add_option("--camera", view->camera, "Camera file (JSON) to start from");
  v->add_option("--pose", view->pose, "Posed cage (same vertex count as the cage) to start from");
  add_window_options(v, *view);
  v->callback([&run, view] { run = [view] { return start_viewer(*view, false); }; });
}

}  // namespace cagelab::app
