// Drawn over the canvas: the hint line at the bottom, the weight legend, the selection rectangle,
// the weight probe's tooltip and the binding progress.
#include "app/state/commands.h"
#include "app/panels/panels.h"
#include "app/viewer/picking.h"

namespace cagelab::app {

namespace {

/// The pins on the character: a disc at each pinned vertex (the dragged one ringed), and where a
/// target is away from its vertex (the solve cannot reach it) a line to a cross at the target.
void draw_pins(const AppState& s, ImDrawList* dl, float to_ui) {
  if (s.document.pins.empty() || comparing(s)) return;
  const Eigen::MatrixXd P = pinned_vertex_positions(s);
  const ImVec2 o(static_cast<float>(s.ui.canvas_x) * to_ui, static_cast<float>(s.ui.canvas_y) * to_ui);
  auto screen = [&](const Eigen::RowVector3d& p, bool& visible) {
    const Eigen::Vector3d q = project_to_canvas(s, p);
    visible = q.z() >= 0.0 && q.z() <= 1.0;
    return ImVec2(o.x + static_cast<float>(q.x()) * to_ui, o.y + static_cast<float>(q.y()) * to_ui);
  };
  const float r = static_cast<float>(kPinRadiusPixels);
  const int dragged = s.ui.drag.active && s.ui.drag.mode == Mode::Pin ? s.ui.drag.pin : -1;
  for (long k = 0; k < P.rows(); ++k) {
    bool seen = false, target_seen = false;
    const ImVec2 a = screen(P.row(k), seen);
    const ImVec2 t = screen(s.document.pins[static_cast<size_t>(k)].target, target_seen);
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

  // Rectangle selection in progress.
  const CanvasDrag& d = s.ui.drag;
  if (d.active && d.moved && d.button == 0 && (d.mode == Mode::Select || d.mode == Mode::Deselect)) {
    // Drag positions are from the corner of the view being dragged in (the whole canvas unless split).
    const ImVec2 o(static_cast<float>(s.ui.canvas_x) * to_ui, static_cast<float>(s.ui.canvas_y) * to_ui);
    const ImVec2 a(o.x + static_cast<float>(d.start_x) * to_ui, o.y + static_cast<float>(d.start_y) * to_ui);
    const ImVec2 b(o.x + static_cast<float>(d.last_x) * to_ui, o.y + static_cast<float>(d.last_y) * to_ui);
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
