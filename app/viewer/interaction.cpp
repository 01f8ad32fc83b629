#include "app/viewer/interaction.h"

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <imgui.h>

#include <cmath>

#include "app/state/commands.h"
#include "app/panels/panels.h"
#include "app/viewer/picking.h"
#include "app/state/session.h"

namespace cagelab::app {

namespace {

constexpr double kPi = 3.14159265358979323846;

Eigen::Vector3d to_eigen(const glm::dvec3& v) { return {v.x, v.y, v.z}; }

/// X / Y / Z held: 0 / 1 / 2; none: -1.
int held_axis() {
  if (ImGui::IsKeyDown(GLFW_KEY_X)) return 0;
  if (ImGui::IsKeyDown(GLFW_KEY_Y)) return 1;
  if (ImGui::IsKeyDown(GLFW_KEY_Z)) return 2;
  return -1;
}

Eigen::Vector3d camera_axis(const AppState& s, int axis) {
  const render::Camera& c = s.view.camera;
  return to_eigen(axis == 0 ? c.right() : axis == 1 ? c.up() : c.forward());
}

bool pressed(int key) { return ImGui::IsKeyPressed(key, false); }

}  // namespace

Mode effective_mode(const AppState& s, bool shift, bool alt, bool ctrl) {
  if (shift) return Mode::Select;
  if (alt) return Mode::Deselect;
  if (ctrl) return Mode::Deform;
  return s.ui.mode;
}

bool deform_drag(AppState& s, int button, double dx, double dy, int axis, std::uint64_t gesture) {
  if (selected_handles(s).empty() || (dx == 0.0 && dy == 0.0)) return false;
  const render::Camera& cam = s.view.camera;
  const Eigen::Vector3d right = to_eigen(cam.right()), up = to_eigen(cam.up()), forward = to_eigen(cam.forward());
  if (button == 1) {
    const Eigen::RowVector3d c = selection_centroid(s);
    const double px = cam.pixel_size_at({c[0], c[1], c[2]}, s.ui.canvas_height);
    Eigen::Vector3d d = (dx * right - dy * up) * px;
    if (axis == 0)
      d = d.dot(right) * right;
    else if (axis == 1)
      d = d.dot(up) * up;
    else if (axis == 2)
      d = forward * (-dy * px);  // dragging up pushes the selection away
    return apply(s, TranslateSelection{d.transpose()}, gesture);
  }
  // Rotation: half a turn per canvas height, like the camera's orbit.
  const double k = kPi / std::max(s.ui.canvas_height, 1);
  Eigen::Matrix3d R;
  if (axis == 0)
    R = Eigen::AngleAxisd(dy * k, right).toRotationMatrix();
  else if (axis == 1)
    R = Eigen::AngleAxisd(dx * k, up).toRotationMatrix();
  else if (axis == 2)
    R = Eigen::AngleAxisd(-dx * k, forward).toRotationMatrix();
  else
    R = drag_rotation(cam, dx, dy, s.ui.canvas_height);
  const Eigen::AngleAxisd aa(R);
  if (aa.angle() == 0.0) return false;
  return apply(s, RotateSelection{aa.axis(), aa.angle()}, gesture);
}

Eigen::Matrix3d drag_rotation(const render::Camera& cam, double dx, double dy, int canvas_height) {
  const double k = kPi / std::max(canvas_height, 1);
  return Eigen::AngleAxisd(dx * k, to_eigen(cam.up())).toRotationMatrix() *
         Eigen::AngleAxisd(dy * k, to_eigen(cam.right())).toRotationMatrix();
}

bool deform_wheel(AppState& s, double notches, int axis, std::uint64_t gesture) {
  if (selected_handles(s).empty() || notches == 0.0) return false;
  ScaleSelection cmd;
  cmd.factor = wheel_scale(notches);
  if (axis >= 0) cmd.axis = camera_axis(s, axis);
  return apply(s, cmd, gesture);
}

void handle_shortcuts(AppState& s, bool document_undo) {
  const ImGuiIO& io = ImGui::GetIO();
  if (io.WantCaptureKeyboard) return;
  const bool ctrl = io.KeyCtrl, shift = io.KeyShift;
  // During a drag, keys are constraints (Ctrl held + Z is "deform about Z", not undo).
  if (s.ui.drag.active) return;
  if (ctrl) {
    if (document_undo && pressed(GLFW_KEY_Z)) {
      if (shift)
        redo(s);
      else
        undo(s);
    }
    if (document_undo && pressed(GLFW_KEY_Y)) redo(s);
    if (pressed(GLFW_KEY_A)) select_all(s);
    if (pressed(GLFW_KEY_O)) request(s, {PendingAction::Kind::OpenDialog, FileAction::OpenCharacter});
    if (pressed(GLFW_KEY_N)) request(s, {PendingAction::Kind::New});
    if (pressed(GLFW_KEY_S) && s.has_character() && s.has_cage()) {
      if (shift)
        open_file_dialog(s, FileAction::SaveSession);
      else
        save_session_or_ask(s);
    }
    if (pressed(GLFW_KEY_Q)) s.ui.quit_requested = true;
    return;
  }
  if (io.KeyAlt) return;
  if (!shift) {
    if (pressed(GLFW_KEY_C)) s.ui.mode = Mode::Camera;
    if (pressed(GLFW_KEY_S)) s.ui.mode = Mode::Select;
    if (pressed(GLFW_KEY_R)) s.ui.mode = Mode::Deselect;
    if (pressed(GLFW_KEY_D)) s.ui.mode = Mode::Deform;
  }
  if (pressed(GLFW_KEY_F)) frame_all(s);
  if (pressed(GLFW_KEY_P)) s.ui.snapshot_requested = true;
  if (pressed(GLFW_KEY_W)) s.view.render.wireframe = !s.view.render.wireframe;
  if (pressed(GLFW_KEY_V)) s.view.render.show_weights = !s.view.render.show_weights;
  if (pressed(GLFW_KEY_ESCAPE)) deselect_all(s);
  if (pressed(GLFW_KEY_F1)) s.ui.show_help = !s.ui.show_help;
}

std::optional<SelectionRectangle> handle_canvas_mouse(AppState& s, double mx, double my, bool select_document) {
  const ImGuiIO& io = ImGui::GetIO();
  CanvasDrag& d = s.ui.drag;
  const bool inside = mx >= 0 && my >= 0 && mx < s.ui.canvas_width && my < s.ui.canvas_height;
  const bool free_mouse = !io.WantCaptureMouse;
  const double old_x = s.ui.mouse_x, old_y = s.ui.mouse_y;
  s.ui.mouse_in_canvas = inside && free_mouse;
  s.ui.mouse_x = mx;
  s.ui.mouse_y = my;
  const Mode mode = effective_mode(s, io.KeyShift, io.KeyAlt, io.KeyCtrl);
  const double click_slop = 3.0 * s.ui.pixel_scale;

  if (!d.active) {
    if (!s.ui.mouse_in_canvas) return std::nullopt;
    for (int b = 0; b < 3; ++b) {
      if (!ImGui::IsMouseClicked(b)) continue;
      d = CanvasDrag{};
      d.active = true;
      d.button = b;
      d.mode = mode;
      d.start_x = d.last_x = mx;
      d.start_y = d.last_y = my;
      if (mode == Mode::Deform) d.gesture = begin_gesture(s);
      break;
    }
    if (!d.active && io.MouseWheel != 0.0f) {
      const bool scale = mode == Mode::Deform && !selected_handles(s).empty() && !s.ui.cage_locked;
      if (scale)
        deform_wheel(s, io.MouseWheel, held_axis(), 0);
      else
        s.view.camera.zoom(io.MouseWheel);
    }
    // Weight probe, when the mouse moved over the canvas.
    if (!d.active && s.view.render.show_weights && s.view.weight_probe && s.scene.binding &&
        (mx != old_x || my != old_y || s.ui.probe_vertex < 0))
      s.ui.probe_vertex = probe_vertex(s, mx, my);
    return std::nullopt;
  }

  const double dx = mx - d.last_x, dy = my - d.last_y;
  if (!d.moved && std::hypot(mx - d.start_x, my - d.start_y) > click_slop) d.moved = true;
  const bool selecting = (d.mode == Mode::Select || d.mode == Mode::Deselect) && d.button == 0;
  if (dx != 0.0 || dy != 0.0) {
    if (d.button == 2 || (d.mode != Mode::Deform && d.button == 1)) {
      s.view.camera.pan(dx, dy, s.ui.canvas_height);
    } else if (d.mode == Mode::Camera && d.button == 0) {
      s.view.camera.orbit(dx, dy, s.ui.canvas_height);
    } else if (d.mode == Mode::Deform) {
      deform_drag(s, d.button, dx, dy, held_axis(), d.gesture);
    }
  }
  d.last_x = mx;
  d.last_y = my;
  if (io.MouseWheel != 0.0f && d.mode == Mode::Deform) deform_wheel(s, io.MouseWheel, held_axis(), d.gesture);

  std::optional<SelectionRectangle> finished;
  if (!ImGui::IsMouseDown(d.button)) {
    if (selecting && !select_document) {
      if (d.moved) finished = SelectionRectangle{d.start_x, d.start_y, mx, my, d.mode == Mode::Select};
    } else if (selecting) {
      const SelectOp op = d.mode == Mode::Select ? SelectOp::Add : SelectOp::Remove;
      if (d.moved)
        select_handles(s, handles_in_rectangle(s, d.start_x, d.start_y, mx, my), op);
      else {
        const int k = pick_handle(s, mx, my);
        if (k >= 0) select_handle(s, k, op);
      }
    }
    d = CanvasDrag{};
  }
  return finished;
}

}  // namespace cagelab::app
