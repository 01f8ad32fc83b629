#pragma once
// Mouse and keyboard on the canvas, turned into commands. Called by the viewer after the panels,
// with ImGui's input state; nothing here runs while ImGui wants the mouse or the keyboard.
#include <cmath>
#include <optional>

#include "app/state/app_state.h"

namespace cagelab::app {

/// The mode in effect: Shift held selects, Alt deselects, Ctrl deforms, from any mode.
Mode effective_mode(const AppState& s, bool shift, bool alt, bool ctrl);

/// Keyboard shortcuts (modes, F, P, W, V, undo / redo, selection, files); `document_undo` false
/// leaves Ctrl+Z / Ctrl+Y to the caller.
void handle_shortcuts(AppState& s, bool document_undo = true);

/// A selection rectangle the mouse has just finished, in canvas pixels.
struct SelectionRectangle {
  double x0, y0, x1, y1;
  bool add;  ///< Select (true) or Deselect
};

/// Mouse on the canvas: camera, click and rectangle selection, deformation drags, the wheel, the
/// weight probe. `mouse_x`, `mouse_y`: framebuffer pixels from the canvas's top-left corner. With
/// `select_document` false a finished selection click or rectangle leaves the document's selection
/// alone and a finished rectangle is returned instead (a view that shows another cage selects in that
/// cage itself).
std::optional<SelectionRectangle> handle_canvas_mouse(AppState& s, double mouse_x, double mouse_y,
                                                      bool select_document = true);

/// The deformation a mouse motion makes in Deform mode (the same commands the drag applies), for
/// scripts and tests: right button translates in the camera plane, left rotates about the
/// barycentre; `axis` 0/1/2 constrains to the camera's X / Y / Z, -1 for none.
bool deform_drag(AppState& s, int button, double dx, double dy, int axis, std::uint64_t gesture);
/// A pin drag's step in Pin mode: moves pin `pin`'s target by (dx, dy) pixels in the camera plane
/// through it (`axis` as for deform_drag) and poses the cage for the pins (move_pin); `final` ends the
/// drag with a solve to convergence.
bool pin_drag(AppState& s, int pin, double dx, double dy, int axis, bool final, std::uint64_t gesture);
/// Wheel notches in Deform mode: scales the selection about its centroid, 1% a notch.
bool deform_wheel(AppState& s, double notches, int axis, std::uint64_t gesture);

/// The rotation a free (no axis) rotating drag of (dx, dy) pixels makes: half a turn per canvas
/// height, about the camera's up axis for dx and its right axis for dy.
Eigen::Matrix3d drag_rotation(const render::Camera& cam, double dx, double dy, int canvas_height);
/// The scale factor of `notches` wheel notches: 1% a notch.
inline double wheel_scale(double notches) { return std::pow(1.01, notches); }

}  // namespace cagelab::app
