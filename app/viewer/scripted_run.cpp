// The viewer run by script rather than by hand: the frame benchmark (--bench-frames) and a fixed
// number of frames with an optional screenshot (--quit-after-frames, --screenshot).
#include "app/viewer/scripted_run.h"

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <vector>

#include "app/state/commands.h"
#include "app/viewer/interaction.h"

namespace cagelab::app {

namespace {

/// Milliseconds on the steady clock.
double clock_ms() {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const size_t i = std::min(v.size() - 1, static_cast<size_t>(std::ceil(p * static_cast<double>(v.size())) - 1));
  return v[i];
}

}  // namespace

BenchReport Viewer::bench(int frames) {
  AppState& s = *state_;
  BenchReport r;
  // Warm up until the background binding is done (the viewer stays live meanwhile).
  while (s.ui.worker.busy() && frame()) {
  }
  poll_weights(s);
  frame();
  if (!s.has_cage() || !s.has_character()) return r;
  // A few handles at one end of the cage (largest x), dragged up and down in the camera plane.
  const Eigen::MatrixXd& C = s.document.cage_pose;
  std::vector<int> order(static_cast<size_t>(C.rows()));
  for (size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
  std::sort(order.begin(), order.end(), [&](int a, int b) { return C(a, 0) > C(b, 0); });
  order.resize(std::min<size_t>(order.size(), 4));
  select_handles(s, order, SelectOp::Replace);
  r.handles_moved = static_cast<long>(order.size());
  r.vertices = s.document.character->vertex_count();
  const std::uint64_t gesture = begin_gesture(s);
  const double pixels = 0.15 * s.ui.canvas_height;  // amplitude of the scripted drag, in pixels
  benchmarking_ = true;
  glfwSwapInterval(0);
  std::vector<double> frame_ms, deform_ms, upload_ms;
  double previous = 0.0;
  double last = clock_ms();
  for (int i = 1; i <= frames; ++i) {
    const double y = pixels * std::sin(2.0 * 3.14159265358979323846 * i / 60.0);
    const double t0 = clock_ms();
    deform_drag(s, 1, 0.0, y - previous, -1, gesture);
    deform_ms.push_back(clock_ms() - t0);
    previous = y;
    if (!frame()) break;
    upload_ms.push_back(last_upload_ms_);
    const double t = clock_ms();
    frame_ms.push_back(t - last);
    last = t;
  }
  benchmarking_ = false;
  glfwSwapInterval(options_.vsync ? 1 : 0);
  r.frames = static_cast<int>(frame_ms.size());
  r.median_ms = median(frame_ms);
  r.p90_ms = percentile(frame_ms, 0.9);
  for (double v : frame_ms) r.mean_ms += v;
  if (!frame_ms.empty()) r.mean_ms /= static_cast<double>(frame_ms.size());
  r.deform_ms = median(deform_ms);
  r.upload_ms = median(upload_ms);
  return r;
}

int run_bench(Viewer& v, int frames) {
  const BenchReport r = v.bench(frames);
  std::printf(
      "bench: %d frames, %ld vertices, %ld handles dragged: median %.2f ms (%.1f fps), mean %.2f ms, "
      "90%% under %.2f ms; deform %.2f ms, upload %.2f ms a frame\n",
      r.frames, r.vertices, r.handles_moved, r.median_ms, r.median_ms > 0 ? 1000.0 / r.median_ms : 0.0, r.mean_ms,
      r.p90_ms, r.deform_ms, r.upload_ms);
  std::fflush(stdout);
  return r.frames > 0 ? 0 : 1;
}

int run_frames(Viewer& v, int frames, const std::string& screenshot_path) {
  AppState& s = v.state();
  // The start-up binding finishes first (frames keep running), so the frames counted are bound.
  while (s.ui.worker.busy() && v.frame()) {
  }
  for (int i = 0; i < frames; ++i) {
    if (i + 1 == frames && !screenshot_path.empty()) v.keep_window_images(true);
    if (!v.frame()) break;
  }
  if (!screenshot_path.empty()) {
    const Status st = render::write_png(screenshot_path, v.window_image());
    if (!st) {
      std::cerr << "cagelab: error: " << st.message << "\n";
      return 1;
    }
  }
  for (const Message& m : s.ui.messages)
    if (m.level == MessageLevel::Error) return 1;
  return 0;
}

}  // namespace cagelab::app
