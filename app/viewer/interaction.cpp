#include "app/viewer/interaction.h"

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <imgui.h>

#include <cmath>

#include "app/state/commands.h"
#include "app/state/gizmo.h"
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

/// The world motion of a drag of (dx, dy) pixels at point p: in the camera plane through p, one
/// pixel there per pixel of the mouse; `axis` 0 / 1 keeps its camera X / Y part, 2 moves along the
/// view (dragging up pushes away).
Eigen::RowVector3d drag_offset(const AppState& s, const Eigen::RowVector3d& p, double dx, double dy, int axis) {
  const render::Camera& cam = s.view.camera;
  const Eigen::Vector3d right = to_eigen(cam.right()), up = to_eigen(cam.up());
  const double px = cam.pixel_size_at({p[0], p[1], p[2]}, s.ui.canvas_height);
  Eigen::Vector3d d = (dx * right - dy * up) * px;
  if (axis == 0)
    d = d.dot(right) * right;
  else if (axis == 1)
    d = d.dot(up) * up;
  else if (axis == 2)
    d = to_eigen(cam.forward()) * (-dy * px);
  return d.transpose();
}

/// The click of Tools > Pick pivot / Place cursor: the handle under the mouse, else the character
/// vertex under it.
void place_pivot_or_cursor(AppState& s, double mx, double my) {
  const UiState::Place what = s.ui.place_next;
  s.ui.place_next = UiState::Place::Nothing;
  Eigen::RowVector3d p;
  const int h = pick_handle(s, mx, my);
  const int v = h < 0 ? probe_vertex(s, mx, my) : -1;
  if (h >= 0)
    p = s.document.cage_pose.row(h);
  else if (v >= 0)
    p = character_vertices(s).row(v);
  else {
    report(s, MessageLevel::Info, "nothing there: click on the character or a handle");
    return;
  }
  PosingTools t = s.document.tools;
  if (what == UiState::Place::Pivot) {
    t.point = p;
    t.pivot = PosingTools::Pivot::Point;
  } else {
    t.cursor = p;
    t.pivot = PosingTools::Pivot::Cursor;
  }
  apply(s, SetPosingTools{t});
}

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
  if (button == 1) return apply(s, TranslateSelection{drag_offset(s, selection_centroid(s), dx, dy, axis)}, gesture);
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

bool pin_drag(AppState& s, int pin, double dx, double dy, int axis, bool final, std::uint64_t gesture) {
  if (pin < 0 || pin >= static_cast<int>(s.document.pins.size())) return false;
  const Eigen::RowVector3d t = s.document.pins[static_cast<size_t>(pin)].target;
  const Eigen::RowVector3d d = drag_offset(s, t, dx, dy, axis);
  if (d.isZero(0.0) && !final) return false;
  return move_pin(s, pin, t + d, final, gesture);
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
  // During a drag, keys are constraints (Ctrl held + Z is "deform about Z", not undo). A drag whose
  // button is already up ends this frame: a key tapped right after a click is a shortcut.
  if (s.ui.drag.active && ImGui::IsMouseDown(s.ui.drag.button)) return;
  const std::vector<KeyPress> presses = s.ui.key_presses;  // a shortcut may change the state
  for (const KeyPress& k : presses) {
    const bool ctrl = k.mods & GLFW_MOD_CONTROL, shift = k.mods & GLFW_MOD_SHIFT, alt = k.mods & GLFW_MOD_ALT;
    if (ctrl) {
      if (document_undo && k.key == GLFW_KEY_Z) shift ? redo(s) : undo(s);
      if (document_undo && k.key == GLFW_KEY_Y) redo(s);
      if (k.key == GLFW_KEY_A) select_all(s);
      if (k.key == GLFW_KEY_O) request(s, {PendingAction::Kind::OpenDialog, FileAction::OpenCharacter});
      if (k.key == GLFW_KEY_N) request(s, {PendingAction::Kind::New});
      if (k.key == GLFW_KEY_S && s.has_character() && s.has_cage()) {
        if (shift)
          open_file_dialog(s, FileAction::SaveSession);
        else
          save_session_or_ask(s);
      }
      if (k.key == GLFW_KEY_Q) s.ui.quit_requested = true;
      continue;
    }
    if (alt) continue;
    if (!shift) {
      if (k.key == GLFW_KEY_C) s.ui.mode = Mode::Camera;
      if (k.key == GLFW_KEY_S) s.ui.mode = Mode::Select;
      if (k.key == GLFW_KEY_R) s.ui.mode = Mode::Deselect;
      if (k.key == GLFW_KEY_D) s.ui.mode = Mode::Deform;
      if (k.key == GLFW_KEY_H) s.ui.mode = Mode::Pin;
    }
    if (k.key == GLFW_KEY_G && !shift)  // the gizmo: Move, Rotate, Scale, Off
      s.ui.gizmo = static_cast<GizmoKind>((static_cast<int>(s.ui.gizmo) + 1) % 4);
    if (k.key == GLFW_KEY_F) frame_all(s);
    if (k.key == GLFW_KEY_P) s.ui.snapshot_requested = true;
    if (k.key == GLFW_KEY_W) s.view.render.wireframe = !s.view.render.wireframe;
    if (k.key == GLFW_KEY_V) s.view.render.show_weights = !s.view.render.show_weights;
    if (k.key == GLFW_KEY_ESCAPE && s.ui.place_next != UiState::Place::Nothing)
      s.ui.place_next = UiState::Place::Nothing;  // Esc cancels a pick first
    else if (k.key == GLFW_KEY_ESCAPE)
      deselect_all(s);
    if (k.key == GLFW_KEY_F1) s.ui.show_help = !s.ui.show_help;
  }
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
  Mode mode = effective_mode(s, io.KeyShift, io.KeyAlt, io.KeyCtrl);
  if (mode == Mode::Pin && comparing(s)) mode = Mode::Camera;  // pins live in the single view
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
      // The gizmo takes presses in Camera and Deform mode (selecting and pinning click through it).
      if (b == 0 && (mode == Mode::Camera || mode == Mode::Deform) && s.ui.place_next == UiState::Place::Nothing) {
        const GizmoPart part = pick_gizmo(gizmo_layout(s), mx, my, s.ui.pixel_scale);
        if (part.kind != GizmoPart::None) {
          d.gizmo_part = part.kind;
          d.gizmo_axis = part.axis;
          d.gesture = begin_gesture(s);
          break;
        }
      }
      if (s.ui.place_next != UiState::Place::Nothing && b == 0) {
        place_pivot_or_cursor(s, mx, my);
        d.placing = true;
        break;
      }
      if (mode == Mode::Pin && b == 0) {
        // Grab a pin, or pin the character point under the mouse and grab that (one undo step with the drag).
        d.gesture = begin_gesture(s);
        d.pin = pick_pin(s, mx, my);
        if (d.pin < 0) {
          const int v = probe_vertex(s, mx, my);
          if (v >= 0) d.pin = add_pin(s, v, d.gesture);
        }
      }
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
    if (d.placing) {
      // The press placed the pivot or the cursor: the rest of the drag does nothing.
    } else if (d.gizmo_part != GizmoPart::None && d.button == 0) {
      const GizmoPart part{static_cast<GizmoPart::Kind>(d.gizmo_part), d.gizmo_axis};
      gizmo_drag(s, gizmo_layout(s), part, d.last_x, d.last_y, mx, my, d.gesture);
    } else if (d.button == 2 || (d.mode != Mode::Deform && d.button == 1)) {
      s.view.camera.pan(dx, dy, s.ui.canvas_height);
    } else if ((d.mode == Mode::Camera || (d.mode == Mode::Pin && d.pin < 0)) && d.button == 0) {
      s.view.camera.orbit(dx, dy, s.ui.canvas_height);
    } else if (d.mode == Mode::Pin && d.button == 0) {
      pin_drag(s, d.pin, dx, dy, held_axis(), false, d.gesture);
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
    } else if (d.placing || d.gizmo_part != GizmoPart::None) {
    } else if (d.mode == Mode::Pin) {
      const bool dragged = mx != d.start_x || my != d.start_y;
      if (d.button == 0 && d.pin >= 0 && dragged) pin_drag(s, d.pin, 0.0, 0.0, -1, true, d.gesture);
      if (d.button == 1 && !d.moved) remove_pin(s, pick_pin(s, mx, my));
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
