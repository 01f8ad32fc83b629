// The comparison view's controls: View > Comparison, the toolbar over the canvas, and one caption per
// view (its coordinate type, whether it is bound yet, and on the last view the difference heat map).
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <string>

#include "app/state/commands.h"
#include "app/panels/panels.h"

namespace cagelab::app {

namespace {

constexpr CompareLayout kLayouts[] = {CompareLayout::Single, CompareLayout::Two, CompareLayout::Four};
constexpr CompareMode kModes[] = {CompareMode::Deformation, CompareMode::Weights, CompareMode::SecondCage};

const ImGuiWindowFlags kFloating = ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_AlwaysAutoResize |
                                   ImGuiWindowFlags_NoSavedSettings | ImGuiWindowFlags_NoFocusOnAppearing |
                                   ImGuiWindowFlags_NoNav | ImGuiWindowFlags_NoMove;

/// A combo over `options`, each named by `label`: the chosen option, or `current`.
template <class T, class Options>
T choice_combo(const char* id, T current, const Options& options, const char* (*label)(T), float width) {
  T chosen = current;
  ImGui::SetNextItemWidth(width);
  if (ImGui::BeginCombo(id, label(current))) {
    for (T o : options)
      if (ImGui::Selectable(label(o), o == current)) chosen = o;
    ImGui::EndCombo();
  }
  return chosen;
}

/// A combo of the comparison's coordinate types; true when `kind` changed.
bool kind_combo(const char* id, CoordKind& kind, float width) {
  const CoordKind chosen = choice_combo(id, kind, compare_kinds(), coord_kind_label, width);
  const bool changed = chosen != kind;
  kind = chosen;
  return changed;
}

void layout_combo(AppState& s, float width) {
  const CompareLayout l = choice_combo("##layout", s.compare.layout, kLayouts, compare_layout_label, width);
  if (l != s.compare.layout) set_compare_layout(s, l);
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("Split the canvas into linked views");
}

void mode_combo(AppState& s, float width) {
  const CompareMode m = choice_combo("##compare_mode", s.compare.mode, kModes, compare_mode_label, width);
  if (m != s.compare.mode) set_compare_mode(s, m);
  if (ImGui::IsItemHovered())
    ImGui::SetTooltip(
        "Coordinate types: the same pose under each view's coordinates\n"
        "Handle weights: the selected handles' weights under each type\n"
        "Second cage: views 2-4 use a second cage with a pose of its own");
}

/// Binding state of view k, as a short text ("" when bound).
std::string binding_state(const AppState& s, int k) {
  if (view_is_bound(s, k) || view_kind(s, k) == CoordKind::None) return "";
  const bool running = s.ui.worker.busy() && std::find(s.ui.worker_kinds.begin(), s.ui.worker_kinds.end(),
                                                       view_kind(s, k)) != s.ui.worker_kinds.end();
  if (!running) return "not bound";
  char t[48];
  std::snprintf(t, sizeof t, "binding... %.0f%%", 100.0 * s.ui.worker.progress());
  return t;
}

void view_caption(AppState& s, int k, float to_ui, float bottom_margin) {
  CompareState& c = s.compare;
  const CompareViewSlot& v = c.views[static_cast<size_t>(k)];
  const float fs = ImGui::GetFontSize();
  const ImVec2 pos(static_cast<float>(v.x) * to_ui + 6.0f,
                   static_cast<float>(v.y + v.height) * to_ui - bottom_margin - 6.0f);
  ImGui::SetNextWindowPos(pos, ImGuiCond_Always, ImVec2(0.0f, 1.0f));
  ImGui::SetNextWindowBgAlpha(0.7f);
  const std::string id = "##compare_view" + std::to_string(k);
  if (ImGui::Begin(id.c_str(), nullptr, kFloating)) {
    ImGui::PushID(k);
    ImGui::Text("%d", k + 1);
    ImGui::SameLine();
    if (k == 0) {
      CoordKind kind = s.document.coords == CoordKind::None ? CoordKind::MeanValue : s.document.coords;
      if (kind_combo("##kind", kind, fs * 7.5f)) {
        apply(s, SetCoords{kind});
        if (!s.scene.binding) start_compute_weights(s, {kind});
      }
    } else if (kind_combo("##kind", c.views[static_cast<size_t>(k)].kind, fs * 7.5f)) {
      request_compare_bindings(s);
    }
    if (view_uses_second_cage(s, k)) {
      ImGui::SameLine();
      ImGui::TextDisabled("%s", std::filesystem::path(c.second.path).filename().string().c_str());
    }
    const std::string state = binding_state(s, k);
    if (!state.empty()) {
      ImGui::SameLine();
      ImGui::TextColored(ImVec4(1.0f, 0.7f, 0.4f, 1.0f), "%s", state.c_str());
      if (state == "not bound" && !s.ui.worker.busy()) {
        ImGui::SameLine();
        if (ImGui::SmallButton("Bind")) request_compare_bindings(s);
      }
    }
    if (k == difference_view(s)) {
      ImGui::Separator();
      ImGui::TextUnformatted("Difference");
      ImGui::SameLine();
      if (kind_combo("##a", c.difference_a, fs * 7.0f)) request_compare_bindings(s);
      ImGui::SameLine();
      ImGui::TextUnformatted("vs");
      ImGui::SameLine();
      if (kind_combo("##b", c.difference_b, fs * 7.0f)) request_compare_bindings(s);
      if (c.has_difference) {
        ImGui::Text("max %.3g  RMS %.3g  (bbox diagonals)", c.difference_stats.max, c.difference_stats.rms);
        const float w = fs * 16.0f;
        const ImVec2 p = ImGui::GetCursorScreenPos();
        draw_jet_bar(ImGui::GetWindowDrawList(), ImVec2(p.x + 2.0f, p.y + 2.0f), w, 100.0 * c.difference_range, "%");
        ImGui::Dummy(ImVec2(w + 4.0f, fs * 2.1f));
        float range = static_cast<float>(100.0 * c.difference_range);
        ImGui::SetNextItemWidth(w);
        if (ImGui::SliderFloat("##range", &range, 0.01f, 20.0f, "red at %.2f %% diag", ImGuiSliderFlags_Logarithmic))
          c.difference_range = std::clamp(static_cast<double>(range), 0.01, 20.0) / 100.0;
      } else {
        ImGui::TextDisabled("waiting for both bindings");
      }
    }
    ImGui::PopID();
  }
  ImGui::End();
}

}  // namespace

void draw_compare_menu(AppState& s) {
  if (ImGui::BeginMenu("Comparison")) {
    for (CompareLayout l : kLayouts)
      if (ImGui::MenuItem(compare_layout_label(l), nullptr, s.compare.layout == l)) set_compare_layout(s, l);
    ImGui::Separator();
    for (CompareMode m : kModes)
      if (ImGui::MenuItem(compare_mode_label(m), nullptr, s.compare.mode == m)) set_compare_mode(s, m);
    ImGui::Separator();
    bool linked = s.compare.link_cameras;
    if (ImGui::MenuItem("Link cameras", nullptr, &linked)) set_link_cameras(s, linked);
    if (ImGui::MenuItem("Difference heat map", nullptr, &s.compare.show_difference)) request_compare_bindings(s);
    if (ImGui::MenuItem("Load second cage...", nullptr, false, s.has_character()))
      open_file_dialog(s, FileAction::OpenSecondCage);
    ImGui::EndMenu();
  }
  ImGui::MenuItem("Metrics", nullptr, &s.compare.show_metrics);
}

void draw_compare_overlay(AppState& s, ImVec2 lo, ImVec2 hi, Mode effective) {
  CompareState& c = s.compare;
  const float fs = ImGui::GetFontSize();
  const float to_ui = static_cast<float>(1.0 / std::max(s.ui.pixel_scale, 1e-6));
  // The toolbar, under the mode badge.
  ImGui::SetNextWindowPos(ImVec2(lo.x + 6.0f, lo.y + fs * 1.9f), ImGuiCond_Always);
  ImGui::SetNextWindowBgAlpha(0.7f);
  if (ImGui::Begin("##compare_toolbar", nullptr, kFloating)) {
    layout_combo(s, fs * 11.0f);
    if (comparing(s)) {
      ImGui::SameLine();
      mode_combo(s, fs * 11.0f);
      ImGui::SameLine();
      bool linked = c.link_cameras;
      if (ImGui::Checkbox("Link cameras", &linked)) set_link_cameras(s, linked);
      ImGui::SameLine();
      if (ImGui::Checkbox("Heat map", &c.show_difference)) request_compare_bindings(s);
      if (c.mode == CompareMode::SecondCage) {  // on a row of its own: the toolbar stays within the canvas
        if (ImGui::Button("Second cage...")) open_file_dialog(s, FileAction::OpenSecondCage);
        if (c.second.mesh) {
          ImGui::SameLine();
          if (ImGui::Button("Rest pose##second")) reset_second_pose(s);
          ImGui::SameLine();
          ImGui::BeginDisabled(c.second.undo_poses.empty());
          if (ImGui::Button("Undo##second")) undo_second_pose(s);
          ImGui::EndDisabled();
          ImGui::SameLine();
          ImGui::BeginDisabled(c.second.redo_poses.empty());
          if (ImGui::Button("Redo##second")) redo_second_pose(s);
          ImGui::EndDisabled();
        }
      }
      if (s.ui.worker.busy()) {
        ImGui::SameLine();
        if (ImGui::Button("Cancel binding")) cancel_compute_weights(s);
      }
    }
  }
  ImGui::End();
  if (!comparing(s)) return;

  // The view that gets the mouse, outlined when the cameras are apart.
  ImDrawList* dl = ImGui::GetBackgroundDrawList();
  if (!c.link_cameras) {
    const CompareViewSlot& a = c.views[static_cast<size_t>(c.active_view)];
    dl->AddRect(ImVec2(a.x * to_ui + 1, a.y * to_ui + 1),
                ImVec2((a.x + a.width) * to_ui - 1, (a.y + a.height) * to_ui - 1), IM_COL32(255, 190, 90, 200), 0.0f, 0,
                2.0f);
  }
  // Captions: above the hint line for views on the bottom row.
  const ImGuiStyle& style = ImGui::GetStyle();
  const std::string hint_text = canvas_hint(s, effective);  // as tall as draw_canvas_overlay's hint line
  const float hint =
      ImGui::CalcTextSize(hint_text.c_str(), nullptr, false, hi.x - lo.x - 2.0f * style.WindowPadding.x).y +
      2.0f * style.FramePadding.y;
  for (int k = 0; k < view_count(c.layout); ++k) {
    const CompareViewSlot& v = c.views[static_cast<size_t>(k)];
    const bool bottom = (v.y + v.height) * to_ui >= hi.y - 2.0f;
    view_caption(s, k, to_ui, bottom ? hint : 0.0f);
  }
}

}  // namespace cagelab::app
