// Drawn over the canvas: the hint line at the bottom, the weight legend, the selection rectangle,
// the weight probe's tooltip and the binding progress.
#include "app/state/commands.h"
#include "app/panels/panels.h"
#include "app/state/gizmo.h"
#include "app/viewer/picking.h"

namespace cagelab::app {

namespace {

/// Where the overlay draws: ImGui's screen units for a point in canvas pixels (framebuffer pixels from
/// the corner of the canvas, or of the view under the mouse when split) or for a world point.
struct OverlaySpace {
  const AppState& s;
  float to_ui;  ///< ImGui units per framebuffer pixel
  ImVec2 pixel(double x, double y) const {
    return ImVec2((static_cast<float>(s.ui.canvas_x) + static_cast<float>(x)) * to_ui,
                  (static_cast<float>(s.ui.canvas_y) + static_cast<float>(y)) * to_ui);
  }
  ImVec2 pixel(const Eigen::Vector2d& p) const { return pixel(p.x(), p.y()); }
  /// `visible` false behind the eye or beyond the far plane.
  ImVec2 world(const Eigen::RowVector3d& p, bool& visible) const {
    const Eigen::Vector3d q = project_to_canvas(s, p);
    visible = q.z() >= 0.0 && q.z() <= 1.0;
    return pixel(q.x(), q.y());
  }
};

/// The pins on the character: a disc at each pinned vertex (the dragged one ringed), and where a
/// target is away from its vertex (the solve cannot reach it) a line to a cross at the target.
void draw_pins(const AppState& s, ImDrawList* dl, float to_ui) {
  if (s.document.pins.empty() || comparing(s)) return;
  const Eigen::MatrixXd P = pinned_vertex_positions(s);
  const OverlaySpace screen{s, to_ui};
  const float r = static_cast<float>(kPinRadiusPixels);
  const int dragged = s.ui.drag.active && s.ui.drag.mode == Mode::Pin ? s.ui.drag.pin : -1;
  for (long k = 0; k < P.rows(); ++k) {
    bool seen = false, target_seen = false;
    const ImVec2 a = screen.world(P.row(k), seen);
    const ImVec2 t = screen.world(s.document.pins[static_cast<size_t>(k)].target, target_seen);
    if (seen && target_seen && std::hypot(t.x - a.x, t.y - a.y) > 3.0f) {
      dl->AddLine(a, t, IM_COL32(255, 230, 80, 200), 1.5f);
      dl->AddLine(ImVec2(t.x - 4, t.y - 4), ImVec2(t.x + 4, t.y + 4), IM_COL32(255, 230, 80, 255), 2.0f);
      dl->AddLine(ImVec2(t.x - 4, t.y + 4), ImVec2(t.x + 4, t.y - 4), IM_COL32(255, 230, 80, 255), 2.0f);
    }
    if (!seen) continue;
    dl->AddCircleFilled(a, r, IM_COL32(255, 200, 0, 255));
    dl->AddCircle(a, r, IM_COL32(40, 20, 0, 255), 0, 1.5f);
    if (k == dragged) dl->AddCircle(a, r + 3.0f, IM_COL32(255, 255, 255, 255), 0, 2.0f);
  }
}

/// The posing tools over the canvas: the 3D cursor (a red and white ring), the pivot when it is not the
/// selection's centre (a cross), and the soft selection's share on each handle it reaches (an orange
/// ring, as opaque as the share).
void draw_posing_markers(AppState& s, ImDrawList* dl, float to_ui) {
  if (comparing(s) || !s.has_cage()) return;
  const OverlaySpace screen{s, to_ui};
  const PosingTools& t = s.document.tools;
  bool seen = false;
  if (t.pivot == PosingTools::Pivot::Cursor || s.ui.place_next == UiState::Place::Cursor) {
    const ImVec2 c = screen.world(t.cursor, seen);
    if (seen) {
      dl->AddCircle(c, 9.0f, IM_COL32(255, 255, 255, 255), 0, 2.0f);
      dl->AddCircle(c, 7.0f, IM_COL32(230, 40, 40, 255), 0, 2.0f);
      dl->AddLine(ImVec2(c.x - 13, c.y), ImVec2(c.x - 4, c.y), IM_COL32(20, 20, 20, 255), 1.5f);
      dl->AddLine(ImVec2(c.x + 4, c.y), ImVec2(c.x + 13, c.y), IM_COL32(20, 20, 20, 255), 1.5f);
      dl->AddLine(ImVec2(c.x, c.y - 13), ImVec2(c.x, c.y - 4), IM_COL32(20, 20, 20, 255), 1.5f);
      dl->AddLine(ImVec2(c.x, c.y + 4), ImVec2(c.x, c.y + 13), IM_COL32(20, 20, 20, 255), 1.5f);
    }
  }
  if (t.pivot == PosingTools::Pivot::Point) {
    const ImVec2 c = screen.world(t.point, seen);
    if (seen) {
      dl->AddLine(ImVec2(c.x - 8, c.y - 8), ImVec2(c.x + 8, c.y + 8), IM_COL32(80, 255, 120, 255), 2.5f);
      dl->AddLine(ImVec2(c.x - 8, c.y + 8), ImVec2(c.x + 8, c.y - 8), IM_COL32(80, 255, 120, 255), 2.5f);
      dl->AddCircle(c, 5.0f, IM_COL32(10, 40, 10, 255), 0, 1.5f);
    }
  }
  // Mirror on: the selection's partners, which take the mirrored edits, get a red ring.
  if (t.symmetry && s.view.render.draw_handles) {
    const std::vector<int>& partner = mirror_partners_for(s);
    const std::vector<int> sel = selected_handles(s);
    for (int i : sel) {
      if (partner.empty() || static_cast<size_t>(i) >= partner.size()) break;
      const int p = partner[static_cast<size_t>(i)];
      if (p == i || (static_cast<size_t>(p) < s.ui.selected.size() && s.ui.selected[static_cast<size_t>(p)])) continue;
      const ImVec2 c = screen.world(s.document.cage_pose.row(p), seen);
      if (seen) dl->AddCircle(c, 8.0f, IM_COL32(255, 70, 60, 255), 0, 2.0f);
    }
  }
  if (t.falloff > 0.0 && s.view.render.draw_handles) {
    const Eigen::VectorXd w = edit_weights(s);
    const float r = 9.0f;
    for (long i = 0; i < w.size(); ++i) {
      if (!(w[i] > 0.0 && w[i] < 1.0)) continue;
      const ImVec2 c = screen.world(s.document.cage_pose.row(i), seen);
      if (seen) dl->AddCircle(c, r, IM_COL32(255, 140, 0, static_cast<int>(60 + 195 * w[i])), 0, 2.5f);
    }
  }
}

/// The transform gizmo (gizmo.h) at the pivot; the handle under the mouse, or the one dragged, in yellow.
void draw_gizmo(const AppState& s, ImDrawList* dl, float to_ui) {
  const GizmoLayout g = gizmo_layout(s);
  if (!g.visible) return;
  const OverlaySpace screen{s, to_ui};
  const CanvasDrag& d = s.ui.drag;
  GizmoPart hot = d.active ? GizmoPart{static_cast<GizmoPart::Kind>(d.gizmo_part), d.gizmo_axis}
                           : pick_gizmo(g, s.ui.mouse_x, s.ui.mouse_y, s.ui.pixel_scale);
  if (!s.ui.mouse_in_canvas && !d.active) hot = GizmoPart{};
  const ImU32 axis_colour[3] = {IM_COL32(235, 60, 60, 255), IM_COL32(90, 220, 70, 255), IM_COL32(70, 130, 255, 255)};
  const ImU32 yellow = IM_COL32(255, 230, 60, 255);
  const ImVec2 c = screen.pixel(g.centre);
  for (int a = 0; a < 3; ++a) {
    const ImU32 col =
        hot == GizmoPart{GizmoPart::Axis, a} || hot == GizmoPart{GizmoPart::Ring, a} ? yellow : axis_colour[a];
    if (g.kind == GizmoKind::Rotate) {
      std::vector<ImVec2> pts;
      for (const Eigen::Vector2d& p : g.ring[a]) pts.push_back(screen.pixel(p));
      dl->AddPolyline(pts.data(), static_cast<int>(pts.size()), col, 0, 2.5f);
      continue;
    }
    if (!g.axis_usable[a]) continue;
    const ImVec2 tip = screen.pixel(g.tip[a]);
    dl->AddLine(ImVec2(c.x + 0.2f * (tip.x - c.x), c.y + 0.2f * (tip.y - c.y)), tip, col, 3.0f);
    const float dx = tip.x - c.x, dy = tip.y - c.y, len = std::max(1e-3f, std::hypot(dx, dy));
    const ImVec2 u(dx / len, dy / len), n(-u.y, u.x);
    if (g.kind == GizmoKind::Move) {  // an arrowhead
      dl->AddTriangleFilled(ImVec2(tip.x + 12 * u.x, tip.y + 12 * u.y), ImVec2(tip.x + 5 * n.x, tip.y + 5 * n.y),
                            ImVec2(tip.x - 5 * n.x, tip.y - 5 * n.y), col);
      const std::array<Eigen::Vector2d, 4>& q = g.plane[a];
      const ImU32 fill = hot == GizmoPart{GizmoPart::Plane, a} ? (yellow & 0x00ffffff) | 0xa0000000
                                                               : (axis_colour[a] & 0x00ffffff) | 0x60000000;
      dl->AddQuadFilled(screen.pixel(q[0]), screen.pixel(q[1]), screen.pixel(q[2]), screen.pixel(q[3]), fill);
    } else {  // a box
      dl->AddRectFilled(ImVec2(tip.x - 5, tip.y - 5), ImVec2(tip.x + 5, tip.y + 5), col);
    }
  }
  const bool centre_hot = hot == GizmoPart{GizmoPart::Centre, -1};
  dl->AddCircleFilled(c, 5.0f, centre_hot ? yellow : IM_COL32(240, 240, 240, 230));
  dl->AddCircle(c, 5.0f, IM_COL32(20, 20, 20, 255), 0, 1.5f);
}

}  // namespace

void draw_canvas_overlay(AppState& s, ImVec2 lo, ImVec2 hi, Mode effective) {
  ImDrawList* dl = ImGui::GetBackgroundDrawList();
  const float fs = ImGui::GetFontSize();
  const ImGuiStyle& style = ImGui::GetStyle();
  const float to_ui = static_cast<float>(1.0 / std::max(s.ui.pixel_scale, 1e-6));

  // Hint line.
  const std::string hint = canvas_hint(s, effective);
  const float wrap = hi.x - lo.x - 2.0f * style.WindowPadding.x;
  const ImVec2 size = ImGui::CalcTextSize(hint.c_str(), nullptr, false, wrap);
  const ImVec2 box0(lo.x, hi.y - size.y - 2.0f * style.FramePadding.y);
  dl->AddRectFilled(box0, hi, IM_COL32(20, 20, 24, 190));
  dl->AddText(ImGui::GetFont(), fs, ImVec2(lo.x + style.WindowPadding.x, box0.y + style.FramePadding.y),
              IM_COL32(235, 235, 235, 255), hint.c_str(), nullptr, wrap);

  // Mode badge and the cage lock, top-left.
  char badge[96];
  snprintf(badge, sizeof badge, "%s%s%s", mode_name(effective), s.ui.cage_locked ? "  |  cage locked" : "",
           s.document.coords == CoordKind::None ? "  |  No coords" : "");
  dl->AddRectFilled(ImVec2(lo.x + 6, lo.y + 6), ImVec2(lo.x + 14 + ImGui::CalcTextSize(badge).x, lo.y + 10 + fs),
                    IM_COL32(20, 20, 24, 170), 3.0f);
  dl->AddText(ImVec2(lo.x + 10, lo.y + 8), IM_COL32(255, 190, 90, 255), badge);

  // Binding progress, top centre.
  if (s.ui.worker.busy()) {
    char t[96];
    snprintf(t, sizeof t, "Computing %s coordinates... %.0f%%", coord_kind_label(s.ui.worker.current_kind()),
             100.0 * s.ui.worker.progress());
    const float w = std::min(360.0f, hi.x - lo.x - 20.0f);
    const ImVec2 p0(0.5f * (lo.x + hi.x) - 0.5f * w, lo.y + 8), p1(p0.x + w, p0.y + fs + 6);
    dl->AddRectFilled(p0, p1, IM_COL32(20, 20, 24, 200), 3.0f);
    dl->AddRectFilled(p0, ImVec2(p0.x + w * static_cast<float>(s.ui.worker.progress()), p1.y),
                      IM_COL32(200, 120, 40, 220), 3.0f);
    dl->AddText(ImVec2(p0.x + 8, p0.y + 3), IM_COL32(255, 255, 255, 255), t);
  }

  // Weight legend, top-right.
  if (s.view.render.show_weights && s.scene.binding) {
    const float w = fs * 12.0f;
    const ImVec2 p(hi.x - w - 16.0f, lo.y + 10.0f);
    dl->AddRectFilled(ImVec2(p.x - 8, p.y - 6),
                      ImVec2(hi.x - 6, p.y + fs * (s.view.render.show_negative ? 3.9f : 2.5f)),
                      IM_COL32(20, 20, 24, 170), 3.0f);
    draw_weight_legend(s, dl, p, w);
  }

  draw_pins(s, dl, to_ui);
  draw_posing_markers(s, dl, to_ui);
  draw_gizmo(s, dl, to_ui);

  // Rectangle selection in progress.
  const CanvasDrag& d = s.ui.drag;
  if (d.active && d.moved && d.button == 0 && (d.mode == Mode::Select || d.mode == Mode::Deselect)) {
    // Drag positions are from the corner of the view being dragged in (the whole canvas unless split).
    const OverlaySpace screen{s, to_ui};
    const ImVec2 a = screen.pixel(d.start_x, d.start_y), b = screen.pixel(d.last_x, d.last_y);
    const ImU32 c = d.mode == Mode::Select ? IM_COL32(255, 80, 60, 255) : IM_COL32(80, 140, 255, 255);
    dl->AddRectFilled(ImVec2(std::min(a.x, b.x), std::min(a.y, b.y)), ImVec2(std::max(a.x, b.x), std::max(a.y, b.y)),
                      (c & 0x00ffffff) | 0x30000000);
    dl->AddRect(ImVec2(std::min(a.x, b.x), std::min(a.y, b.y)), ImVec2(std::max(a.x, b.x), std::max(a.y, b.y)), c);
  }

  // Weight probe.
  if (s.view.render.show_weights && s.view.weight_probe && s.scene.binding && s.ui.mouse_in_canvas &&
      s.ui.probe_vertex >= 0 && !d.active) {
    ImGui::SetTooltip("weight %.4f (vertex %d)", probe_weight(s, s.ui.probe_vertex), s.ui.probe_vertex);
  }
}

}  // namespace cagelab::app
