// Character panel: load / save, shading, colour, wireframe, the weight view with its legend and probe.
#include <filesystem>

#include "app/state/commands.h"
#include "app/panels/panels.h"
#include "app/state/session.h"
#include "render/colormap.h"

namespace cagelab::app {

namespace {
ImU32 to_u32(const std::array<float, 3>& c) { return ImGui::ColorConvertFloat4ToU32(ImVec4(c[0], c[1], c[2], 1.0f)); }
}  // namespace

void draw_jet_bar(ImDrawList* dl, ImVec2 pos, float width, double top, const char* unit) {
  const float h = ImGui::GetFontSize() * 0.9f;
  const int segments = 16;
  for (int i = 0; i < segments; ++i) {
    const auto a = render::jet(float(i) / segments), b = render::jet(float(i + 1) / segments);
    const ImVec2 p0(pos.x + width * i / segments, pos.y), p1(pos.x + width * (i + 1) / segments, pos.y + h);
    const ImU32 ca = ImGui::ColorConvertFloat4ToU32(ImVec4(a[0], a[1], a[2], 1)),
                cb = ImGui::ColorConvertFloat4ToU32(ImVec4(b[0], b[1], b[2], 1));
    dl->AddRectFilledMultiColor(p0, p1, ca, cb, cb, ca);
  }
  dl->AddRect(pos, ImVec2(pos.x + width, pos.y + h), IM_COL32(0, 0, 0, 160));
  char label[32];
  const ImU32 text = ImGui::GetColorU32(ImGuiCol_Text);
  const float ty = pos.y + h + 2.0f;
  dl->AddText(ImVec2(pos.x, ty), text, "0");
  snprintf(label, sizeof label, "%.2g%s", 0.5 * top, unit);
  dl->AddText(ImVec2(pos.x + width * 0.5f - ImGui::CalcTextSize(label).x * 0.5f, ty), text, label);
  snprintf(label, sizeof label, "%.2g%s", top, unit);
  dl->AddText(ImVec2(pos.x + width - ImGui::CalcTextSize(label).x, ty), text, label);
}

void draw_weight_legend(AppState& s, ImDrawList* dl, ImVec2 pos, float width) {
  const float top = s.view.render.weight_scale > 0 ? 1.0f / s.view.render.weight_scale : 1.0f;
  draw_jet_bar(dl, pos, width, top, "");
  const float h = ImGui::GetFontSize() * 0.9f;
  const ImU32 text = ImGui::GetColorU32(ImGuiCol_Text);
  const float ty = pos.y + h + 2.0f;
  if (s.view.render.show_negative) {
    const ImVec2 q(pos.x, ty + ImGui::GetFontSize() + 4.0f);
    dl->AddRectFilled(q, ImVec2(q.x + h, q.y + h), to_u32(s.view.render.negative_colour));
    dl->AddText(ImVec2(q.x + h + 6.0f, q.y - 1.0f), text, "negative weights");
  }
}

void draw_character_panel(AppState& s) {
  if (!ImGui::CollapsingHeader("Character", ImGuiTreeNodeFlags_DefaultOpen)) return;
  ImGui::PushID("character");
  auto& r = s.view.render;
  if (s.has_character()) {
    const auto& m = *s.document.character;
    ImGui::TextWrapped("%s", std::filesystem::path(s.document.character_path).filename().string().c_str());
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s", s.document.character_path.c_str());
    ImGui::Text("%ld vertices, %ld triangles", m.vertex_count(), m.face_count());
    if (s.scene.binding)
      ImGui::TextColored(ImVec4(0.5f, 0.9f, 0.5f, 1), "Bound: %s", coord_kind_label(bound_kind(s)));
    else if (s.document.coords == CoordKind::None)
      ImGui::TextDisabled("Not deformed (No coords)");
    else if (s.ui.worker.busy() && s.scene.posed_binding)
      ImGui::TextColored(ImVec4(1.0f, 0.85f, 0.4f, 1), "Binding %s... %.0f%% (%s shown meanwhile)",
                         coord_kind_label(s.document.coords), 100.0 * s.ui.worker.progress(),
                         coord_kind_label(s.scene.posed_binding->kind()));
    else if (s.ui.worker.busy())
      ImGui::TextColored(ImVec4(1.0f, 0.85f, 0.4f, 1), "Binding... %.0f%%", 100.0 * s.ui.worker.progress());
    else if (!s.has_cage())
      ImGui::TextColored(ImVec4(1.0f, 0.6f, 0.4f, 1), "No cage: load or generate one in the Cage panel");
    else
      ImGui::TextColored(ImVec4(1.0f, 0.6f, 0.4f, 1), "Not bound: Compute Weights in the Cage panel");
  } else {
    ImGui::TextDisabled("No character: load one (OBJ, OFF, PLY)");
  }
  if (ImGui::Button("Load...")) request(s, {PendingAction::Kind::OpenDialog, FileAction::OpenCharacter});
  ImGui::SameLine();
  ImGui::BeginDisabled(!s.has_character());
  if (ImGui::Button("Save...")) open_file_dialog(s, FileAction::SaveCharacter);
  if (ImGui::IsItemHovered(ImGuiHoveredFlags_AllowWhenDisabled))
    ImGui::SetTooltip("Saves the character as shown (deformed)");
  ImGui::EndDisabled();

  ImGui::Checkbox("Draw", &r.draw_character);
  ImGui::SameLine();
  ImGui::Checkbox("Wireframe", &r.wireframe);
  ImGui::SameLine();
  ImGui::ColorEdit3("Colour", r.character_colour.data(), ImGuiColorEditFlags_NoInputs);
  ImGui::Checkbox("Cull back faces", &r.cull_back_faces);
  if (ImGui::IsItemHovered())
    ImGui::SetTooltip(
        "Skips the hidden back faces of a closed, consistently oriented character (faster).\n"
        "Turn off to see it from inside, or folded parts of a deformed character.\n"
        "Open meshes are always drawn two-sided.");

  int shading = r.shading == render::Shading::None ? 0 : r.shading == render::Shading::Flat ? 1 : 2;
  ImGui::TextUnformatted("Shading");
  ImGui::SameLine();
  bool changed = ImGui::RadioButton("None", &shading, 0);
  ImGui::SameLine();
  changed |= ImGui::RadioButton("Flat", &shading, 1);
  ImGui::SameLine();
  changed |= ImGui::RadioButton("Smooth", &shading, 2);
  if (changed)
    r.shading = shading == 0 ? render::Shading::None : shading == 1 ? render::Shading::Flat : render::Shading::Smooth;

  ImGui::Checkbox("Show cage weights", &r.show_weights);
  if (r.show_weights) {
    ImGui::Indent();
    if (!s.scene.binding)
      ImGui::TextDisabled("No weights yet: Compute Weights");
    else if (selected_handles(s).empty())
      ImGui::TextDisabled("Select handles to see their summed weights");
    ImGui::Checkbox("Negative weights in magenta", &r.show_negative);
    ImGui::Checkbox("Normalise to the maximum", &s.view.normalise_weights);
    ImGui::Checkbox("Probe under the mouse", &s.view.weight_probe);
    const float w = ImGui::GetContentRegionAvail().x - 8.0f;
    const ImVec2 p = ImGui::GetCursorScreenPos();
    draw_weight_legend(s, ImGui::GetWindowDrawList(), ImVec2(p.x + 2.0f, p.y + 2.0f), w);
    ImGui::Dummy(ImVec2(w, ImGui::GetFontSize() * (r.show_negative ? 3.6f : 2.2f)));
    if (s.view.weight_probe && s.ui.probe_vertex >= 0 && s.scene.binding) {
      ImGui::Text("Vertex %d: %.4f", s.ui.probe_vertex, probe_weight(s, s.ui.probe_vertex));
    }
    ImGui::Unindent();
  }
  ImGui::PopID();
}

}  // namespace cagelab::app
