#include "app/viewer/viewer.h"

#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_opengl3.h>
#include <imgui.h>
#include <imgui_internal.h>  // ErrorCheckEndFrameRecover

#include "render/gl.h"
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "app/state/animation_state.h"
#include "app/state/commands.h"
#include "app/viewer/compare_input.h"
#include "app/viewer/compare_renderer.h"
#include "app/viewer/interaction.h"
#include "app/viewer/scripted_run.h"
#include "app/viewer/video_capture.h"
#include "app/panels/panels.h"
#include "app/state/session.h"
#include "app/state/settings.h"
#include "render/canvas.h"
#include "render/gl_context.h"

namespace cagelab::app {

namespace fs = std::filesystem;

// GLFW callbacks that only count events, so an idle viewer can sleep; ImGui's backend chains to them.
struct ViewerCallbacks {
  static Viewer* viewer(GLFWwindow* w) { return static_cast<Viewer*>(glfwGetWindowUserPointer(w)); }
  static void bump(GLFWwindow* w) {
    if (Viewer* v = viewer(w)) ++v->event_count_;
  }
  static void cursor(GLFWwindow* w, double, double) { bump(w); }
  static void button(GLFWwindow* w, int, int, int) { bump(w); }
  static void scroll(GLFWwindow* w, double, double) { bump(w); }
  static void key(GLFWwindow* w, int key, int, int action, int mods) {
    if (Viewer* v = viewer(w); v && action == GLFW_PRESS) v->state_->ui.key_presses.push_back({key, mods});
    bump(w);
  }
  static void character(GLFWwindow* w, unsigned int) { bump(w); }
  static void focus(GLFWwindow* w, int) { bump(w); }
  static void enter(GLFWwindow* w, int) { bump(w); }
  static void size(GLFWwindow* w, int, int) { bump(w); }
  static void refresh(GLFWwindow* w) { bump(w); }
  static void drop(GLFWwindow* w, int count, const char** paths) {
    Viewer* v = viewer(w);
    if (!v) return;
    std::vector<std::string> files(paths, paths + count);
    v->drop_files(files);
    bump(w);
  }
};

namespace {

double now_ms() {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

}  // namespace

std::string next_snapshot_path(const std::string& folder) {
  int highest = 0;
  std::error_code ec;
  for (fs::directory_iterator it(folder, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    int n = 0;
    char tail[8] = {0};
    if (std::sscanf(name.c_str(), "cagelab_%d.%4s", &n, tail) == 2 && std::string(tail) == "png")
      highest = std::max(highest, n);
  }
  char name[32];
  std::snprintf(name, sizeof name, "cagelab_%04d.png", highest + 1);
  return (fs::path(folder) / name).string();
}

std::unique_ptr<Viewer> Viewer::create(const ViewerOptions& options, std::string& error) {
  if (!render::init_glfw(error)) return nullptr;
  std::unique_ptr<Viewer> v(new Viewer());
  v->options_ = options;
  v->state_ = std::make_unique<AppState>();
  AppState& s = *v->state_;

  if (options.use_config) {
    v->config_folder_ = config_folder();
    const Status st = load_settings(v->config_folder_, s);
    if (!st) std::cerr << "cagelab: warning: " << st.message << "\n";
    for (const auto& w : st.warnings) std::cerr << "cagelab: warning: " << w << "\n";
  }

  glfwDefaultWindowHints();
  render::set_gl_window_hints();
  glfwWindowHint(GLFW_SCALE_TO_MONITOR, GLFW_TRUE);
  if (options.hidden) glfwWindowHint(GLFW_VISIBLE, GLFW_FALSE);
  v->window_ =
      glfwCreateWindow(std::max(options.width, 320), std::max(options.height, 240), "CageLab", nullptr, nullptr);
  if (!v->window_) {
    error = "cannot open an OpenGL 3.3 core window (is there a display? try xvfb-run)";
    return nullptr;
  }
  glfwMakeContextCurrent(v->window_);
  glfwSwapInterval(options.vsync && options.bench_frames == 0 ? 1 : 0);
  glfwSetWindowUserPointer(v->window_, v.get());
  glfwSetCursorPosCallback(v->window_, ViewerCallbacks::cursor);
  glfwSetMouseButtonCallback(v->window_, ViewerCallbacks::button);
  glfwSetScrollCallback(v->window_, ViewerCallbacks::scroll);
  glfwSetKeyCallback(v->window_, ViewerCallbacks::key);
  glfwSetCharCallback(v->window_, ViewerCallbacks::character);
  glfwSetWindowFocusCallback(v->window_, ViewerCallbacks::focus);
  glfwSetCursorEnterCallback(v->window_, ViewerCallbacks::enter);
  glfwSetFramebufferSizeCallback(v->window_, ViewerCallbacks::size);
  glfwSetWindowRefreshCallback(v->window_, ViewerCallbacks::refresh);
  glfwSetDropCallback(v->window_, ViewerCallbacks::drop);

  try {
    v->canvas_ = std::make_unique<render::Canvas>();
  } catch (const std::exception& e) {
    error = e.what();
    return nullptr;
  }

  // Dear ImGui, as in its example_glfw_opengl3: the backends chain to the callbacks above.
  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  ImGuiIO& io = ImGui::GetIO();
  if (!v->config_folder_.empty()) {
    std::error_code ec;
    fs::create_directories(v->config_folder_, ec);
    v->ini_path_ = (fs::path(v->config_folder_) / "imgui.ini").string();
    io.IniFilename = v->ini_path_.c_str();
  } else {
    io.IniFilename = nullptr;
  }
  ImGui::StyleColorsDark();
  ImGuiStyle& style = ImGui::GetStyle();
  style.WindowRounding = 0.0f;
  style.FrameRounding = 3.0f;
  style.GrabRounding = 3.0f;
  float xscale = 1.0f, yscale = 1.0f;
  glfwGetWindowContentScale(v->window_, &xscale, &yscale);
  const float content_scale = std::clamp(std::max(xscale, yscale), 1.0f, 4.0f);
  ImFontConfig font;
  font.SizePixels = std::round(13.0f * content_scale);
  io.Fonts->AddFontDefault(&font);
  style.ScaleAllSizes(content_scale);
  ImGui_ImplGlfw_InitForOpenGL(v->window_, true);
  ImGui_ImplOpenGL3_Init("#version 330 core");
  v->imgui_ready_ = true;

  s.view.camera.rotation = render::default_camera_rotation();
  // The scene: read now, bind in the background (progress in the Cage panel and on the canvas).
  s.document.coords = options.coords;
  s.ui.coord_params = options.coord_params;
  const bool auto_bind = s.ui.auto_bind;
  s.ui.auto_bind = false;
  bool loaded = false;
  if (!options.session_path.empty()) {
    loaded = open_session(s, options.session_path);
  } else if (!options.scene_path.empty()) {
    read_scene_for_import(s, options.scene_path);  // names that do not decide: picked in the FBX importer
    loaded = s.has_character() && s.has_cage();    // a scene of one mesh: the character alone, no binding
  } else if (!options.character_path.empty() && !options.cage_path.empty()) {
    loaded = load_scene(s, options.character_path, options.cage_path);
  } else if (!options.character_path.empty()) {  // a character alone: Generate cage… makes its cage
    load_character(s, options.character_path);
  }
  s.ui.auto_bind = auto_bind;
  const bool from_session = !options.session_path.empty();
  if (loaded) {
    if (!from_session && !options.weights_path.empty()) load_weights(s, options.weights_path);
    if (!s.scene.binding && s.document.coords != CoordKind::None) start_compute_weights(s, {s.document.coords});
    if (!from_session && !options.pose_path.empty()) load_pose(s, options.pose_path);
  }
  if (!options.camera_path.empty() && load_camera(s, options.camera_path)) v->framed_ = true;
  s.dirty = false;
  s.undo_stack.clear();
  if (options.use_config) start_autosave(s, state_folder(), autosave_interval_seconds());
  v->update_title();
  return v;
}

Viewer::~Viewer() {
  if (state_) {
    state_->ui.worker.cancel();
    state_->ui.worker.wait();
    state_->ui.cage_gen.task.cancel();
    state_->ui.cage_gen.task.wait();
    note_clean_exit(*state_);
    if (options_.use_config && !config_folder_.empty()) {
      const Status st = save_settings(config_folder_, *state_);
      if (!st) std::cerr << "cagelab: warning: " << st.message << "\n";
    }
  }
  if (window_) glfwMakeContextCurrent(window_);
  compare_renderer_.reset();
  canvas_.reset();
  if (imgui_ready_) {
    ImGui_ImplOpenGL3_Shutdown();
    ImGui_ImplGlfw_Shutdown();
    ImGui::DestroyContext();
  }
  if (window_) glfwDestroyWindow(window_);
}

void Viewer::drop_files(const std::vector<std::string>& paths) {
  dropped_.insert(dropped_.end(), paths.begin(), paths.end());
}

void Viewer::update_title() {
  const AppState& s = *state_;
  std::string t = "CageLab";
  if (!s.session.path.empty()) {
    t += " - " + fs::path(s.session.path).filename().string();
  } else if (s.has_character() || s.has_cage()) {
    t += " - ";
    if (s.has_character()) t += fs::path(s.document.character_path).filename().string();
    if (s.has_cage()) t += (s.has_character() ? " + " : "") + fs::path(s.document.cage_path).filename().string();
  }
  if (s.dirty) t += " *";
  if (t != title_) {
    title_ = t;
    glfwSetWindowTitle(window_, t.c_str());
  }
}

void Viewer::update_scene_bounds() {
  AppState& s = *state_;
  BoundingBox box = bounding_box(character_vertices(s));
  if (s.has_cage()) box.extend(s.document.cage_pose);
  if (box.empty()) return;
  const Eigen::RowVector3d c = box.centre();
  s.view.camera.scene_centre = {c[0], c[1], c[2]};
  s.view.camera.scene_radius = std::max(0.5 * box.diagonal(), 1e-9);
}

void Viewer::sync_canvas() {
  AppState& s = *state_;
  Revisions& up = uploaded_;
  const Revisions& rev = s.revisions;
  const double t0 = now_ms();
  bool bounds = false;
  if (rev.character_mesh != up.character_mesh) {
    if (s.has_character())
      canvas_->set_character(character_vertices(s), s.document.character->F, s.scene.character_front);
    else
      canvas_->set_character(Eigen::MatrixXd(0, 3), Eigen::MatrixXi(0, 3), render::FrontFace::None);
    up.character_mesh = rev.character_mesh;
    up.character_pose = rev.character_pose;
    up.weight_field = 0;
    bounds = true;
  } else if (rev.character_pose != up.character_pose) {
    if (s.has_character()) canvas_->update_character(character_vertices(s));
    up.character_pose = rev.character_pose;
    bounds = true;
  }
  if (rev.cage_mesh != up.cage_mesh) {
    if (s.has_cage())
      canvas_->set_cage(s.document.cage_pose, s.document.cage->F, s.document.cage->Q);
    else
      canvas_->set_cage(Eigen::MatrixXd(0, 3), Eigen::MatrixXi(0, 3));
    up.cage_mesh = rev.cage_mesh;
    up.cage_pose = rev.cage_pose;
    up.selection = 0;
    bounds = true;
  } else if (rev.cage_pose != up.cage_pose) {
    if (s.has_cage()) canvas_->update_cage(s.document.cage_pose);
    up.cage_pose = rev.cage_pose;
    bounds = true;
  }
  if (rev.selection != up.selection) {
    canvas_->set_selection(s.ui.selected);
    up.selection = rev.selection;
  }
  // The weight field is rebuilt only while the weight view is on.
  if (s.view.render.show_weights && rev.weight_field != up.weight_field) {
    const std::vector<float> field = weight_field(s);
    canvas_->set_character_values(field);
    weight_max_ = weight_field_max(field);
    up.weight_field = rev.weight_field;
  }
  if (bounds) update_scene_bounds();
  last_upload_ms_ = now_ms() - t0;
}

void Viewer::layout_and_panels() {
  AppState& s = *state_;
  ImGuiIO& io = ImGui::GetIO();
  const ImGuiViewport* vp = ImGui::GetMainViewport();
  s.ui.pixel_scale = io.DisplayFramebufferScale.x > 0 ? io.DisplayFramebufferScale.x : 1.0f;

  draw_menu_bar(s);
  const float top = vp->WorkPos.y;
  const float height = vp->WorkSize.y;
  const float W = vp->Size.x;
  const float fs = ImGui::GetFontSize();
  const ImGuiWindowFlags side_flags =
      ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoCollapse | ImGuiWindowFlags_NoBringToFrontOnFocus;

  // The side panels' backgrounds are filled by a scissored clear before ImGui draws (see
  // fill_panel_backgrounds): blending them over half a million pixels is a tenth of a software frame.
  panel_rects_.clear();
  const auto begin_side_panel = [&](const char* name) {
    ImGui::PushStyleColor(ImGuiCol_WindowBg, ImVec4(0, 0, 0, 0));
    const bool open = ImGui::Begin(name, nullptr, side_flags);
    ImGui::PopStyleColor();
    const ImVec2 p = ImGui::GetWindowPos(), z = ImGui::GetWindowSize();
    panel_rects_.push_back({p.x, p.y, z.x, z.y});
    return open;
  };
  float left = 0.0f, right = 0.0f;
  if (s.ui.show_left_column) {
    ImGui::SetNextWindowPos(ImVec2(vp->WorkPos.x, top), ImGuiCond_Always);
    ImGui::SetNextWindowSize(ImVec2(fs * 25.0f, height), ImGuiCond_FirstUseEver);
    ImGui::SetNextWindowSizeConstraints(ImVec2(fs * 16.0f, height), ImVec2(std::max(fs * 16.0f, W * 0.45f), height));
    if (begin_side_panel("CageLab##left")) {
      if (s.ui.show_fbx_importer) draw_fbx_importer_panel(s);
      draw_character_panel(s);
      draw_cage_panel(s);
      if (s.ui.show_animator) draw_animator_panel(s);
    }
    left = ImGui::GetWindowWidth();
    ImGui::End();
  }
  if (s.ui.show_tools) {
    ImGui::SetNextWindowPos(ImVec2(vp->WorkPos.x + W, top), ImGuiCond_Always, ImVec2(1.0f, 0.0f));
    ImGui::SetNextWindowSize(ImVec2(fs * 16.0f, height), ImGuiCond_FirstUseEver);
    ImGui::SetNextWindowSizeConstraints(ImVec2(fs * 11.0f, height), ImVec2(std::max(fs * 11.0f, W * 0.3f), height));
    if (begin_side_panel("Tools##right")) draw_tools_panel(s);
    right = ImGui::GetWindowWidth();
    ImGui::End();
  }
  s.ui.left_width = left;
  s.ui.right_width = right;
  draw_help_window(s);
  draw_dialogs(s);
  if (s.animation.record_requested) {
    s.animation.record_requested = false;
    start_recording(s, make_canvas_frame_renderer());
  }

  // The canvas: what the side panels leave, in framebuffer pixels.
  const ImVec2 lo(vp->WorkPos.x + left, top);
  const ImVec2 hi(vp->WorkPos.x + std::max(left + 16.0f, W - right), top + height);
  const double ps = s.ui.pixel_scale;
  const int cw = std::max(1, static_cast<int>(std::lround((hi.x - lo.x) * ps)));
  const int ch = std::max(1, static_cast<int>(std::lround((hi.y - lo.y) * ps)));
  const bool resized = cw != s.ui.canvas_width || ch != s.ui.canvas_height;
  s.ui.canvas_x = static_cast<int>(std::lround(lo.x * ps));
  s.ui.canvas_y = static_cast<int>(std::lround(lo.y * ps));
  s.ui.canvas_width = cw;
  s.ui.canvas_height = ch;
  if (s.session.camera_restored) {  // an opened session brought its camera: keep it
    s.session.camera_restored = false;
    framed_ = true;
    framed_character_ = s.document.character;
  }
  // Comparison view: the canvas narrows to the view under the mouse.
  layout_compare_views(s, s.ui.canvas_x, s.ui.canvas_y, cw, ch, io.MousePos.x * ps, io.MousePos.y * ps);
  // Frame the scene at start (unless a camera was given) and whenever a different character opens.
  if (s.has_character() && (!framed_ || s.document.character != framed_character_)) {
    if (framed_character_ || !framed_) frame_all(s);
    framed_ = true;
  }
  framed_character_ = s.document.character;
  (void)resized;

  handle_compare_input(s, io.MousePos.x * ps - s.ui.canvas_x, io.MousePos.y * ps - s.ui.canvas_y);
  const Mode effective = s.ui.drag.active ? s.ui.drag.mode : effective_mode(s, io.KeyShift, io.KeyAlt, io.KeyCtrl);
  draw_canvas_overlay(s, lo, hi, effective);
  draw_compare_overlay(s, lo, hi, effective);
  draw_metrics_window(s);
}

void Viewer::fill_panel_backgrounds(int framebuffer_height, const std::array<float, 3>& clear_colour) {
  // What ImGui's blend of the window background over the cleared window would give.
  const ImVec4 bg = ImGui::GetStyle().Colors[ImGuiCol_WindowBg];
  const float a = bg.w;
  glClearColor(a * bg.x + (1 - a) * clear_colour[0], a * bg.y + (1 - a) * clear_colour[1],
               a * bg.z + (1 - a) * clear_colour[2], 1.0f);
  const float ps = state_->ui.pixel_scale;
  glEnable(GL_SCISSOR_TEST);
  for (const std::array<float, 4>& r : panel_rects_) {
    const int x0 = static_cast<int>(std::lround(r[0] * ps)), x1 = static_cast<int>(std::lround((r[0] + r[2]) * ps));
    const int y0 = static_cast<int>(std::lround(r[1] * ps)), y1 = static_cast<int>(std::lround((r[1] + r[3]) * ps));
    glScissor(x0, framebuffer_height - y1, std::max(0, x1 - x0), std::max(0, y1 - y0));
    glClear(GL_COLOR_BUFFER_BIT);
  }
  glDisable(GL_SCISSOR_TEST);
}

CompareRenderer& Viewer::compare_renderer() {
  if (!compare_renderer_) compare_renderer_ = std::make_unique<CompareRenderer>();
  return *compare_renderer_;
}

render::Image Viewer::canvas_image(int scale, bool transparent) {
  AppState& s = *state_;
  render::RenderOptions o = s.view.render;
  o.handle_radius = handle_radius(s);
  o.weight_scale = s.view.normalise_weights ? 1.0f / weight_max_ : 1.0f;
  o.transparent_background = transparent;
  glfwMakeContextCurrent(window_);
  update_compare(s);
  sync_canvas();
  const int k = std::clamp(scale, 1, 8);
  if (comparing(s)) return compare_renderer().render_image(s, *canvas_, o, k);
  return canvas_->render_image(s.view.camera, o, s.ui.canvas_width * k, s.ui.canvas_height * k);
}

Status Viewer::take_snapshot(std::string* written) {
  AppState& s = *state_;
  s.ui.snapshot_requested = false;
  render::Image img;
  try {
    img = canvas_image(s.ui.snapshot.scale, s.ui.snapshot.transparent);
  } catch (const std::exception& e) {
    const Status st = Status::error(std::string("snapshot: ") + e.what());
    report_error(s, st.message);
    return st;
  }
  std::error_code ec;
  if (!fs::is_directory(s.ui.snapshot.folder, ec)) {
    const Status st = Status::error(s.ui.snapshot.folder + ": the snapshot folder does not exist");
    report_error(s, st.message);
    return st;
  }
  const std::string path = next_snapshot_path(s.ui.snapshot.folder);
  const Status st = render::write_png(path, img);
  if (!st) {
    report_error(s, st.message);
    return st;
  }
  s.ui.last_snapshot = path;
  report(s, MessageLevel::Info,
         "snapshot " + path + " (" + std::to_string(img.width) + "x" + std::to_string(img.height) + ")");
  if (written) *written = path;
  return st;
}

bool Viewer::close_requested() {
  AppState& s = *state_;
  if (!glfwWindowShouldClose(window_) && !s.ui.quit_requested) return false;
  s.ui.quit_requested = false;
  if (close_allowed(s)) {
    glfwSetWindowShouldClose(window_, GLFW_TRUE);
    return true;
  }
  glfwSetWindowShouldClose(window_, GLFW_FALSE);  // asked first: Save / Don't save / Cancel
  idle_frames_ = 0;
  return false;
}

template <typename F>
void Viewer::guarded(const char* what, F&& f) {
  try {
    f();
  } catch (const std::exception& e) {
    report_error(*state_, std::string(what) + ": " + e.what() + " (the document is kept; save it to be safe)");
  } catch (...) {
    report_error(*state_, std::string(what) + ": unknown error (the document is kept; save it to be safe)");
  }
}

bool Viewer::frame() {
  AppState& s = *state_;
  glfwMakeContextCurrent(window_);
  // Sleep between events only when nothing moves on its own (binding, drags, playback, recording).
  const bool busy = s.ui.worker.busy() || s.ui.cage_gen.task.busy() || s.ui.drag.active ||
                    options_.quit_after_frames > 0 || benchmarking_ || !dropped_.empty() || options_.hidden ||
                    s.animation.playing || animation_job_running(s) || metrics_pending(s);
  s.ui.key_presses.clear();  // the key callback collects this frame's presses
  if (busy || idle_frames_ < 3)
    glfwPollEvents();
  else
    glfwWaitEventsTimeout(0.25);
  if (event_count_ != seen_events_) {
    seen_events_ = event_count_;
    idle_frames_ = 0;
  } else {
    ++idle_frames_;
  }
  // Minimised: nothing to draw (as in Dear ImGui's examples); sleep until something happens.
  if (glfwGetWindowAttrib(window_, GLFW_ICONIFIED)) {
    glfwWaitEventsTimeout(0.1);
    return !close_requested();
  }
  if (close_requested()) return false;
  guarded("internal error", [&] {
    if (poll_weights(s)) idle_frames_ = 0;
    if (poll_generate_cage(s) || s.ui.cage_gen.task.busy()) idle_frames_ = 0;
    if (poll_scene_read(s) || scene_read_running(s)) idle_frames_ = 0;
    if (s.ui.worker.busy()) idle_frames_ = 0;
    if (!dropped_.empty()) {
      std::vector<std::string> files;
      files.swap(dropped_);
      for (const std::string& f : files) request(s, {PendingAction::Kind::OpenFile, FileAction::None, f});
    }
    if (!s.ui.drag.active) update_cage_check(s);
  });

  ImGui_ImplOpenGL3_NewFrame();
  ImGui_ImplGlfw_NewFrame();
  ImGui::NewFrame();
  bool ui_ok = false;
  guarded("internal error", [&] {
    layout_and_panels();
    if (frame_hook) frame_hook(s);
    ui_ok = true;
  });
  // A panel that threw left windows and ID scopes open: close them so the frame still ends well.
  if (!ui_ok) ImGui::ErrorCheckEndFrameRecover(nullptr);
  ImGui::Render();

  guarded("internal error while drawing", [&] {
    update_compare(s);
    sync_canvas();
  });
  guarded("autosave", [&] {
    if (autosave_if_due(s, now_ms() / 1000.0)) idle_frames_ = 0;
  });
  int fbw = 0, fbh = 0;
  glfwGetFramebufferSize(window_, &fbw, &fbh);
  glViewport(0, 0, fbw, fbh);
  const auto& bg = s.view.render.background;
  const std::array<float, 3> window_clear{bg[0] * 0.6f, bg[1] * 0.6f, bg[2] * 0.6f};
  glClearColor(window_clear[0], window_clear[1], window_clear[2], 1.0f);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  render::RenderOptions o = s.view.render;
  o.handle_radius = handle_radius(s);
  o.weight_scale = s.view.normalise_weights ? 1.0f / weight_max_ : 1.0f;
  o.transparent_background = false;
  const render::Viewport cv{s.ui.canvas_x, fbh - s.ui.canvas_y - s.ui.canvas_height, s.ui.canvas_width,
                            s.ui.canvas_height};
  if (comparing(s))
    compare_renderer().draw(s, *canvas_, o, fbh);
  else if (cv.width > 1 && cv.height > 1)
    canvas_->draw(s.view.camera, o, cv);
  glViewport(0, 0, fbw, fbh);
  fill_panel_backgrounds(fbh, window_clear);
  ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
  if (keep_window_image_) last_window_image_ = render::read_pixels(0, 0, fbw, fbh);
  if (s.ui.snapshot_requested) (void)take_snapshot();  // failures are reported to the user inside
  glfwSwapBuffers(window_);

  update_title();
  return !close_requested();
}

int Viewer::run() {
  if (options_.bench_frames > 0) return run_bench(*this, options_.bench_frames);
  if (options_.quit_after_frames > 0) return run_frames(*this, options_.quit_after_frames, options_.screenshot_path);
  while (frame()) {
  }
  return 0;
}

int run_viewer(const ViewerOptions& options) {
  std::string error;
  std::unique_ptr<Viewer> v = Viewer::create(options, error);
  if (!v) {
    std::cerr << "cagelab: " << error << "\n";
    return kExitNoDisplay;
  }
  return v->run();
}

}  // namespace cagelab::app
