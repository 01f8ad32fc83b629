#pragma once
// Screen-space queries on the canvas: which handle is under the mouse, which handles a rectangle
// covers, which character vertex a ray hits (the weight probe). Coordinates are framebuffer pixels
// from the canvas's top-left corner, with the canvas size of the UI state.
#include <vector>

#include "app/state/app_state.h"

namespace cagelab::app {

/// The handle whose sphere (or a few pixels around its centre) is under (x, y), the nearest to the
/// eye when several are; -1 when none.
int pick_handle(const AppState& s, double x, double y);
/// The pin (on the character) drawn under (x, y), the nearest to the eye when several are; -1 when none.
int pick_pin(const AppState& s, double x, double y);
/// Handles whose centres project inside the rectangle spanned by the two corners (in front of the eye).
std::vector<int> handles_in_rectangle(const AppState& s, double x0, double y0, double x1, double y1);
/// The same for the points P (#P×3) seen by `cam` in a canvas of the UI state's size.
std::vector<int> points_in_rectangle(const render::Camera& cam, const AppState& s, const Eigen::MatrixXd& P, double x0,
                                     double y0, double x1, double y1);
/// The character vertex nearest to where the ray through (x, y) first hits the shown surface; -1 on a miss.
int probe_vertex(const AppState& s, double x, double y);
/// Screen position of a world point (x, y in canvas pixels, z depth in [0, 1]).
Eigen::Vector3d project_to_canvas(const AppState& s, const Eigen::RowVector3d& p);

}  // namespace cagelab::app
