#pragma once
// The comparison view's input: the viewer's mouse and shortcuts routed to the active view, and the
// second cage's handles picked, dragged, rotated and scaled with the mouse in a Second cage view.
// The views, bindings and metrics they act on are state (app/state/compare_view.h).
#include <Eigen/Core>

#include "app/state/app_state.h"

namespace cagelab::app {

/// Runs the viewer's mouse and shortcut handling for the active view: swaps in its own camera when
/// the cameras are unlinked, and moves the second cage's handles in Second cage views.
void handle_compare_input(AppState& s, double mouse_x, double mouse_y);

/// A mouse motion of (dx, dy) pixels in the active view on the second cage's selection: a translation
/// in the camera plane, or with `rotate` a rotation about the selection's centroid (half a turn per
/// view height, as for the document's handles).
bool second_cage_drag(AppState& s, double dx, double dy, bool rotate);
/// Adds (or with `add` false removes) the second cage's handles whose projection with `cam` lies in
/// the rectangle from (x0, y0) to (x1, y1) (pixels of the active view) to (from) its selection.
void select_second_in_rectangle(AppState& s, const render::Camera& cam, double x0, double y0, double x1, double y1,
                                bool add);
/// Wheel notches on the second cage's selection: scales it about its centroid, 1% a notch.
bool second_cage_wheel(AppState& s, double notches);

}  // namespace cagelab::app
