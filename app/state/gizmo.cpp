#include "app/state/gizmo.h"

#include <algorithm>
#include <cmath>

#include "app/state/commands.h"

namespace cagelab::app {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kHandlePixels = 90.0;  // an axis handle's length on screen (ImGui units)
constexpr int kRingSegments = 64;

Eigen::Vector2d to_screen(const AppState& s, const Eigen::RowVector3d& p, bool* in_front = nullptr) {
  const glm::dvec3 q = s.view.camera.project({p[0], p[1], p[2]}, s.ui.canvas_width, s.ui.canvas_height);
  if (in_front) *in_front = q.z >= 0.0 && q.z <= 1.0;
  return {q.x, q.y};
}

double distance_to_segment(const Eigen::Vector2d& p, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double t = std::clamp((p - a).dot(ab) / std::max(ab.squaredNorm(), 1e-12), 0.0, 1.0);
  return (p - (a + t * ab)).norm();
}

Eigen::Vector3d camera_vector(const glm::dvec3& v) { return {v.x, v.y, v.z}; }

}  // namespace

const char* gizmo_kind_name(GizmoKind k) {
  switch (k) {
    case GizmoKind::Move:
      return "Move";
    case GizmoKind::Rotate:
      return "Rotate";
    case GizmoKind::Scale:
      return "Scale";
    default:
      return "Off";
  }
}

GizmoLayout gizmo_layout(const AppState& s) {
  GizmoLayout g;
  g.kind = s.ui.gizmo;
  if (g.kind == GizmoKind::Off || !s.has_cage() || s.ui.cage_locked || selected_handles(s).empty() || comparing(s))
    return g;
  g.origin = pivot_point(s);
  bool in_front = false;
  g.centre = to_screen(s, g.origin, &in_front);
  if (!in_front) return g;
  g.radius_pixels = kHandlePixels * s.ui.pixel_scale;
  g.world_length =
      g.radius_pixels * s.view.camera.pixel_size_at({g.origin[0], g.origin[1], g.origin[2]}, s.ui.canvas_height);
  for (int a = 0; a < 3; ++a) {
    const Eigen::RowVector3d e = Eigen::RowVector3d::Unit(a);
    g.tip[a] = to_screen(s, g.origin + g.world_length * e);
    g.axis_usable[a] = (g.tip[a] - g.centre).norm() > 0.15 * g.radius_pixels;
    g.facing[a] = std::abs(camera_vector(s.view.camera.forward())[a]);
    const int b = (a + 1) % 3, c = (a + 2) % 3;
    const Eigen::RowVector3d eb = Eigen::RowVector3d::Unit(b), ec = Eigen::RowVector3d::Unit(c);
    const double lo = 0.25 * g.world_length, hi = 0.45 * g.world_length;
    g.plane[a] = {to_screen(s, g.origin + lo * eb + lo * ec), to_screen(s, g.origin + hi * eb + lo * ec),
                  to_screen(s, g.origin + hi * eb + hi * ec), to_screen(s, g.origin + lo * eb + hi * ec)};
    g.ring[a].clear();
    for (int k = 0; k <= kRingSegments; ++k) {
      const double t = 2.0 * kPi * k / kRingSegments;
      g.ring[a].push_back(to_screen(s, g.origin + g.world_length * (std::cos(t) * eb + std::sin(t) * ec)));
    }
  }
  g.visible = true;
  return g;
}

GizmoPart pick_gizmo(const GizmoLayout& g, double x, double y, double pixel_scale) {
  GizmoPart best;
  if (!g.visible) return best;
  const Eigen::Vector2d p(x, y);
  const double reach = 6.0 * pixel_scale;
  double best_d = reach;
  auto consider = [&](GizmoPart::Kind kind, int axis, double d) {
    if (d <= best_d) best_d = d, best = {kind, axis};
  };
  consider(GizmoPart::Centre, -1, std::max(0.0, (p - g.centre).norm() - 4.0 * pixel_scale));
  for (int a = 0; a < 3; ++a) {
    if (g.kind == GizmoKind::Rotate) {
      // Where rings cross, the one seen most face-on wins (an edge-on ring turns the selection in depth).
      const double edge_on = 3.0 * pixel_scale * (1.0 - g.facing[a]);
      for (size_t k = 0; k + 1 < g.ring[a].size(); ++k)
        consider(GizmoPart::Ring, a, distance_to_segment(p, g.ring[a][k], g.ring[a][k + 1]) + edge_on);
      continue;
    }
    if (g.axis_usable[a])
      consider(GizmoPart::Axis, a, distance_to_segment(p, g.centre + 0.2 * (g.tip[a] - g.centre), g.tip[a]));
    if (g.kind == GizmoKind::Move) {
      // Inside the plane square (a convex quadrilateral on screen): distance 0.
      const std::array<Eigen::Vector2d, 4>& q = g.plane[a];
      double sign = 0.0;
      bool inside = true;
      for (int k = 0; k < 4; ++k) {
        const Eigen::Vector2d e = q[(k + 1) % 4] - q[k], r = p - q[k];
        const double c = e.x() * r.y() - e.y() * r.x();
        if (sign == 0.0) sign = c;
        if (c * sign < 0.0) inside = false;
      }
      const double area = std::abs((q[2] - q[0]).x() * (q[3] - q[1]).y() - (q[2] - q[0]).y() * (q[3] - q[1]).x());
      if (inside && area > 20.0 * pixel_scale * pixel_scale) consider(GizmoPart::Plane, a, 0.0);
    }
  }
  return best;
}

bool gizmo_drag(AppState& s, const GizmoLayout& g, const GizmoPart& part, double x0, double y0, double x1, double y1,
                std::uint64_t gesture) {
  if (!g.visible || part.kind == GizmoPart::None || (x0 == x1 && y0 == y1)) return false;
  const Eigen::Vector2d delta(x1 - x0, y1 - y0);
  const render::Camera& cam = s.view.camera;
  const Eigen::Vector3d right = camera_vector(cam.right()), up = camera_vector(cam.up()),
                        forward = camera_vector(cam.forward());
  const double world_per_pixel = g.world_length / std::max(g.radius_pixels, 1e-12);
  if (part.kind == GizmoPart::Centre) {
    if (g.kind == GizmoKind::Scale) {
      ScaleSelection cmd;
      cmd.factor = std::exp(-delta.y() / std::max(g.radius_pixels, 1.0));
      return apply(s, cmd, gesture);
    }
    const Eigen::Vector3d d = (delta.x() * right - delta.y() * up) * world_per_pixel;
    return apply(s, TranslateSelection{d.transpose()}, gesture);
  }
  const int a = part.axis;
  const Eigen::Vector3d axis = Eigen::Vector3d::Unit(a);
  if (part.kind == GizmoPart::Ring) {
    // The angle the mouse sweeps about the gizmo's centre on screen; screen y points down, so a sweep
    // that looks counterclockwise is negative there, and it turns positively about an axis that
    // points at the eye.
    const Eigen::Vector2d u = Eigen::Vector2d(x0, y0) - g.centre, v = Eigen::Vector2d(x1, y1) - g.centre;
    if (u.norm() < 2.0 || v.norm() < 2.0) return false;
    const double swept = std::atan2(u.x() * v.y() - u.y() * v.x(), u.dot(v));
    const double angle = axis.dot(forward) < 0.0 ? -swept : swept;
    return apply(s, RotateSelection{axis, angle}, gesture);
  }
  if (part.kind == GizmoPart::Plane) {
    if (g.facing[a] < 0.2) return false;  // the plane seen edge-on
    // The mouse's motion in the camera plane, without its part along the plane's normal.
    Eigen::Vector3d d = (delta.x() * right - delta.y() * up) * world_per_pixel;
    d -= d.dot(axis) * axis;
    return apply(s, TranslateSelection{d.transpose()}, gesture);
  }
  // Axis: the mouse's motion along the axis as drawn on screen.
  const Eigen::Vector2d screen_axis = g.tip[a] - g.centre;
  const double length = screen_axis.norm();
  if (length < 1e-9) return false;
  const double along = delta.dot(screen_axis / length);  // pixels along the drawn axis
  if (g.kind == GizmoKind::Scale) {
    ScaleSelection cmd;
    cmd.factor = std::max(0.05, 1.0 + along / length);
    cmd.axis = axis;
    return apply(s, cmd, gesture);
  }
  // The drawn axis is `length` pixels for world_length units.
  return apply(s, TranslateSelection{(axis * (along * g.world_length / length)).transpose()}, gesture);
}

}  // namespace cagelab::app
