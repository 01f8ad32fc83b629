#pragma once
// The viewer window: GLFW + Dear ImGui + the canvas around an AppState. One frame at a time
// (frame()), so the command line, the benchmark and the tests drive the same loop.
#include <array>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "app/state/app_state.h"
#include "cagelab/status.h"
#include "render/image.h"

struct GLFWwindow;

namespace cagelab::render {
class Canvas;
}

namespace cagelab::app {

class CompareRenderer;

struct ViewerOptions {
  std::string character_path;  ///< with cage_path: opened at start (bound in the background)
  std::string cage_path;
  std::string scene_path;    ///< a scene file (FBX, glTF) instead of the two
  std::string session_path;  ///< a session file (.cagelab) instead of all of the above
  CoordKind coords = CoordKind::MeanValue;
  CoordParams coord_params;         ///< the parameters of the coordinate types (the harmonic grid)
  std::string weights_path;         ///< weights file instead of computing
  std::string camera_path;          ///< camera file instead of framing the scene
  std::string pose_path;            ///< posed cage file: the starting pose
  int width = 1600, height = 1000;  ///< window size (screen units)
  bool hidden = false;              ///< no visible window (tests)
  /// Read and write settings.json and imgui.ini in the config folder; autosave into the state folder
  /// (every CAGELAB_AUTOSAVE_SECONDS, default 120) and offer to recover an autosave.
  bool use_config = true;
  /// Run this many frames after the start-up binding has finished, then close (0: until closed).
  int quit_after_frames = 0;
  std::string screenshot_path;  ///< with quit_after_frames: the whole window, UI included
  /// Benchmark: this many frames of a scripted drag of a few handles; prints the median frame time.
  int bench_frames = 0;
  bool vsync = true;
};

struct BenchReport {
  int frames = 0;
  double median_ms = 0, mean_ms = 0, p90_ms = 0;
  double deform_ms = 0;  ///< median time in PosedCharacter::move_handles (via apply)
  double upload_ms = 0;  ///< median time of normals + buffer updates
  long vertices = 0, handles_moved = 0;
};

class Viewer {
 public:
  /// Opens the window and starts loading; nullptr with `error` when there is no display or OpenGL
  /// 3.3 core context.
  static std::unique_ptr<Viewer> create(const ViewerOptions& options, std::string& error);
  ~Viewer();
  Viewer(const Viewer&) = delete;
  Viewer& operator=(const Viewer&) = delete;

  /// One iteration of the loop (events, UI, canvas, swap); false once the window should close.
  bool frame();
  /// Loops until the window closes (or quit_after_frames / bench_frames end); the exit code.
  int run();

  AppState& state() { return *state_; }
  render::Canvas& canvas() { return *canvas_; }
  GLFWwindow* window() const { return window_; }

  /// The whole window as drawn in the last frame (UI included).
  render::Image window_image() const { return last_window_image_; }
  /// Renders the canvas alone (no UI) at `scale` × its size, optionally transparent.
  render::Image canvas_image(int scale, bool transparent);
  /// P / the Snapshot button: the canvas into the next free cagelab_NNNN.png of the snapshot folder.
  Status take_snapshot(std::string* written = nullptr);
  /// Runs the benchmark's scripted drag for `frames` frames (scripted_run.cpp, with --bench-frames).
  BenchReport bench(int frames);
  /// Files dropped on the window wait here until the next frame opens them.
  void drop_files(const std::vector<std::string>& paths);
  /// Asks every frame to keep the last window image (for --screenshot and tests).
  void keep_window_images(bool on) { keep_window_image_ = on; }
  /// Called every frame after the panels, inside the same error guard (tests and scripts).
  std::function<void(AppState&)> frame_hook;

 private:
  Viewer() = default;
  void sync_canvas();
  void layout_and_panels();
  /// Fills the side panels' rectangles (their ImGui backgrounds are transparent) with the colour
  /// ImGui's blend would have given, by a scissored clear.
  void fill_panel_backgrounds(int framebuffer_height, const std::array<float, 3>& clear_colour);
  void update_title();
  void update_scene_bounds();
  /// A close asked by the window or File > Quit: false (and the close cancelled) while the unsaved-
  /// changes question is pending.
  bool close_requested();
  /// Runs one part of a frame; an exception becomes an error message and the document is kept.
  template <typename F>
  void guarded(const char* what, F&& f);
  CompareRenderer& compare_renderer();

  ViewerOptions options_;
  GLFWwindow* window_ = nullptr;
  std::unique_ptr<AppState> state_;
  std::unique_ptr<render::Canvas> canvas_;
  std::unique_ptr<CompareRenderer> compare_renderer_;  ///< views 2-4 of the comparison view
  std::string config_folder_;
  std::string ini_path_;
  std::vector<std::string> dropped_;
  std::string title_;
  Revisions uploaded_;
  bool framed_ = false;
  std::vector<std::array<float, 4>> panel_rects_;  ///< side panels this frame: x, y, width, height (ImGui units)
  std::shared_ptr<const Mesh> framed_character_;
  bool imgui_ready_ = false;
  bool keep_window_image_ = false;
  render::Image last_window_image_;
  double last_upload_ms_ = 0.0;
  float weight_max_ = 1.0f;
  bool benchmarking_ = false;
  int idle_frames_ = 0;
  std::uint64_t event_count_ = 0, seen_events_ = 0;

  friend struct ViewerCallbacks;
};

/// Exit code of run_viewer() and `cagelab snapshot` when no window / OpenGL context can be opened.
constexpr int kExitNoDisplay = 3;

/// Opens the viewer and runs it; the process exit code. Prints the reason when no window can open.
int run_viewer(const ViewerOptions& options);

/// The next free `cagelab_NNNN.png` in `folder` (one past the largest number there).
std::string next_snapshot_path(const std::string& folder);

}  // namespace cagelab::app
