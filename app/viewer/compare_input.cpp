#include "app/viewer/compare_input.h"

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <imgui.h>

#include <algorithm>
#include <cmath>

#include "app/state/commands.h"
#include "app/viewer/interaction.h"
#include "app/viewer/picking.h"

namespace cagelab::app {

namespace {

long second_selection_count(const SecondCage& c) {
  long n = 0;
  for (size_t i = 0; i < c.selected.size() && i < static_cast<size_t>(c.pose.rows()); ++i) n += c.selected[i] != 0;
  return n;
}

Eigen::RowVector3d second_selection_centroid(const SecondCage& c) {
  Eigen::RowVector3d sum = Eigen::RowVector3d::Zero();
  for (size_t i = 0; i < c.selected.size() && i < static_cast<size_t>(c.pose.rows()); ++i)
    if (c.selected[i]) sum += c.pose.row(static_cast<Eigen::Index>(i));
  return sum / static_cast<double>(std::max(1L, second_selection_count(c)));
}

/// The handle of the second cage under (x, y) in the active view, or -1. During handle_compare_input,
/// where the active view's camera is s.view.camera.
int pick_second_handle(const AppState& s, double x, double y) {
  const SecondCage& c = s.compare.second;
  const render::Camera& cam = s.view.camera;
  const double w = s.ui.canvas_width, h = s.ui.canvas_height;
  const double reach = std::max(8.0 * s.ui.pixel_scale, 1.0);
  int best = -1;
  double best_z = 2.0;
  for (Eigen::Index i = 0; i < c.pose.rows(); ++i) {
    const glm::dvec3 p{c.pose(i, 0), c.pose(i, 1), c.pose(i, 2)};
    const glm::dvec3 q = cam.project(p, w, h);
    if (q.z < 0 || q.z > 1) continue;
    const double radius = std::max(reach, handle_radius(s) / std::max(cam.pixel_size_at(p, h), 1e-12));
    if (std::hypot(q.x - x, q.y - y) <= radius && q.z < best_z) best = static_cast<int>(i), best_z = q.z;
  }
  return best;
}

/// second_cage_drag with the active view's camera given (during input it is s.view.camera).
bool drag_second_selection(AppState& s, const render::Camera& cam, double dx, double dy, bool rotate) {
  const SecondCage& c = s.compare.second;
  if (second_selection_count(c) == 0 || (dx == 0.0 && dy == 0.0)) return false;
  if (rotate) return transform_second_selection(s, drag_rotation(cam, dx, dy, s.ui.canvas_height));
  const Eigen::Vector3d right(cam.right().x, cam.right().y, cam.right().z), up(cam.up().x, cam.up().y, cam.up().z);
  const Eigen::RowVector3d centre = second_selection_centroid(c);
  const double px = cam.pixel_size_at({centre[0], centre[1], centre[2]}, s.ui.canvas_height);
  translate_second_selection(s, ((dx * right - dy * up) * px).transpose());
  return true;
}

/// Clicks and drags on the second cage's handles in a Second cage view: true when it took the mouse.
bool second_cage_mouse(AppState& s, double mx, double my) {
  CompareState& c = s.compare;
  if (c.second_drag) {
    if (!ImGui::IsMouseDown(0)) {
      c.second_drag = false;
      return true;
    }
    const double dx = mx - c.second_last_x, dy = my - c.second_last_y;
    c.second_last_x = mx;
    c.second_last_y = my;
    drag_second_selection(s, s.view.camera, dx, dy, ImGui::GetIO().KeyCtrl);  // Ctrl held: rotate
    return true;
  }
  const ImGuiIO& io = ImGui::GetIO();
  if (s.ui.drag.active || io.WantCaptureMouse) return false;
  if (mx < 0 || my < 0 || mx >= s.ui.canvas_width || my >= s.ui.canvas_height) return false;
  if (io.KeyCtrl && io.MouseWheel != 0.0f && second_selection_count(c.second) > 0) {  // Ctrl + wheel: scale
    push_second_undo(s);
    second_cage_wheel(s, io.MouseWheel);
    return true;
  }
  if (!ImGui::IsMouseClicked(0)) return false;
  const int k = pick_second_handle(s, mx, my);
  if (k < 0) return false;
  if (!io.KeyShift) std::fill(c.second.selected.begin(), c.second.selected.end(), 0);
  c.second.selected[static_cast<size_t>(k)] = 1;
  ++c.second.revision;
  push_second_undo(s);
  c.second_drag = true;
  c.second_last_x = mx;
  c.second_last_y = my;
  return true;
}

}  // namespace

void handle_compare_input(AppState& s, double mx, double my) {
  CompareState& c = s.compare;
  const int k = comparing(s) ? c.active_view : 0;
  const bool own_camera = k > 0 && !c.link_cameras;
  if (own_camera) std::swap(s.view.camera, c.views[static_cast<size_t>(k)].camera);
  const bool second = view_uses_second_cage(s, k) && comparing(s);
  // In a Second cage view, undo and redo act on the second cage's pose.
  const ImGuiIO& io = ImGui::GetIO();
  if (second && !io.WantCaptureKeyboard && !c.second_drag) {
    if (key_pressed(s.ui, GLFW_KEY_Z, GLFW_MOD_CONTROL)) undo_second_pose(s);
    if (key_pressed(s.ui, GLFW_KEY_Z, GLFW_MOD_CONTROL | GLFW_MOD_SHIFT) ||
        key_pressed(s.ui, GLFW_KEY_Y, GLFW_MOD_CONTROL))
      redo_second_pose(s);
  }
  handle_shortcuts(s, !second);
  if (second) {
    if (!second_cage_mouse(s, mx, my)) {
      // Anything but a handle: the camera, and Shift / Alt + drag a rectangle that selects / deselects
      // the second cage's handles (the document's are not in this view).
      const Mode mode = s.ui.mode;
      s.ui.mode = Mode::Camera;
      const std::optional<SelectionRectangle> r = handle_canvas_mouse(s, mx, my, false);
      s.ui.mode = mode;
      if (r) select_second_in_rectangle(s, s.view.camera, r->x0, r->y0, r->x1, r->y1, r->add);
    }
  } else {
    handle_canvas_mouse(s, mx, my);
  }
  if (own_camera) std::swap(s.view.camera, c.views[static_cast<size_t>(k)].camera);
}

bool second_cage_drag(AppState& s, double dx, double dy, bool rotate) {
  return drag_second_selection(s, view_camera(s, s.compare.active_view), dx, dy, rotate);
}

void select_second_in_rectangle(AppState& s, const render::Camera& cam, double x0, double y0, double x1, double y1,
                                bool add) {
  SecondCage& c = s.compare.second;
  for (int i : points_in_rectangle(cam, s, c.pose, x0, y0, x1, y1))
    if (static_cast<size_t>(i) < c.selected.size()) c.selected[static_cast<size_t>(i)] = add ? 1 : 0;
  ++c.revision;
}

bool second_cage_wheel(AppState& s, double notches) {
  if (notches == 0.0 || !std::isfinite(notches)) return false;
  return transform_second_selection(s, Eigen::Matrix3d::Identity() * wheel_scale(notches));
}

}  // namespace cagelab::app
