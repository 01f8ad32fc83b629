#pragma once
// The transform gizmo on the selection: where its handles are on the canvas, which one is under the
// mouse, and the edit a drag of one makes (the same commands as the keys and typed values). It stands
// at the pivot (PosingTools) along the world axes X (red), Y (green) and Z (blue): arrows and plane
// squares to move, rings to rotate, boxes to scale along an axis, the centre to move in the camera's
// plane (or scale uniformly). No ImGui or OpenGL here: the overlay draws the layout, the viewer's
// mouse handling picks and drags.
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <vector>

#include "app/state/app_state.h"

namespace cagelab::app {

/// One handle of the gizmo.
struct GizmoPart {
  enum Kind { None, Axis, Plane, Ring, Centre };
  Kind kind = None;
  int axis = -1;  ///< Axis / Ring: the world axis; Plane: the axis normal to the plane
  bool operator==(const GizmoPart& o) const { return kind == o.kind && axis == o.axis; }
};

/// The gizmo as drawn this frame, in canvas pixels (framebuffer, top-left origin).
struct GizmoLayout {
  bool visible = false;
  GizmoKind kind = GizmoKind::Off;
  Eigen::RowVector3d origin = Eigen::RowVector3d::Zero();  ///< the pivot, in world space
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();
  std::array<Eigen::Vector2d, 3> tip{};                   ///< end of each axis handle
  std::array<bool, 3> axis_usable{};                      ///< false for an axis seen end-on
  std::array<double, 3> facing{};                         ///< |axis · view direction|: 1 for a ring seen face-on
  std::array<std::array<Eigen::Vector2d, 4>, 3> plane{};  ///< Move: the square of the plane normal to each axis
  std::array<std::vector<Eigen::Vector2d>, 3> ring;       ///< Rotate: the circle about each axis
  double radius_pixels = 0.0;                             ///< length of an axis handle on screen (unprojected)
  double world_length = 0.0;                              ///< the same in world units at the pivot
};

/// The layout for the current selection, pivot, camera and canvas; not visible without a selection,
/// with the gizmo off or the cage locked.
GizmoLayout gizmo_layout(const AppState& s);
/// The handle within a few pixels of (x, y), the nearest; None when there is none.
GizmoPart pick_gizmo(const GizmoLayout& g, double x, double y, double pixel_scale = 1.0);
/// The edit of dragging `part` from (x0, y0) to (x1, y1) (one mouse motion), applied as a command with
/// `gesture`; false when it moves nothing.
bool gizmo_drag(AppState& s, const GizmoLayout& g, const GizmoPart& part, double x0, double y0, double x1, double y1,
                std::uint64_t gesture);
/// "Move", "Rotate", "Scale" or "Off".
const char* gizmo_kind_name(GizmoKind k);

}  // namespace cagelab::app
