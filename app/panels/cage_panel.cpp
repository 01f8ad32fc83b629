// Cage panel: load / save, draw, sphere size, coordinates, Compute Weights and Compute Several
// (background, progress, Cancel), weights files and the cage check.
#include <algorithm>
#include <filesystem>

#include "app/state/commands.h"
#include "app/panels/panels.h"
#include "app/state/session.h"

namespace cagelab::app {

namespace {

void yes_no(const char* what, bool good, const char* good_text, const char* bad_text) {
  ImGui::TextUnformatted(what);
  ImGui::SameLine(ImGui::GetFontSize() * 8.0f);
  if (good)
    ImGui::TextColored(ImVec4(0.5f, 0.9f, 0.5f, 1), "%s", good_text);
  else
    ImGui::TextColored(ImVec4(1.0f, 0.5f, 0.4f, 1), "%s", bad_text);
}

/// Generate cage…: the target count, the offset and the resolution, then a background run with
/// progress and Cancel (cage_gen_state.h).
void draw_generate_cage(AppState& s) {
  CageGenUi& g = s.ui.cage_gen;
  const bool running = g.task.busy();
  ImGui::BeginDisabled(!s.has_character() && !running);
  if (ImGui::Button("Generate cage...")) g.open = !g.open;
  if (ImGui::IsItemHovered(ImGuiHoveredFlags_AllowWhenDisabled))
    ImGui::SetTooltip("Builds a closed cage around the character, checked to enclose it, and binds it");
  ImGui::EndDisabled();
  // Open by itself for a character without a cage: the way to pose it.
  if (!(g.open || running || !s.has_cage()) || (!s.has_character() && !running)) return;
  ImGui::Indent();
  ImGui::BeginDisabled(running);
  const float width = ImGui::GetFontSize() * 8.0f;
  ImGui::SetNextItemWidth(width);
  if (ImGui::SliderInt("Vertices##gen", &g.vertices, 20, 2000, "%d", ImGuiSliderFlags_Logarithmic))
    g.vertices = std::max<int>(g.vertices, static_cast<int>(kMinCageVertices));
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("Target vertex count: the cage lands within 25%% of it");
  ImGui::SetNextItemWidth(width);
  if (ImGui::SliderFloat("Offset##gen", &g.offset_percent, 0.05f, 10.0f, "%.2f %% diag", ImGuiSliderFlags_Logarithmic))
    g.offset_percent = std::clamp(g.offset_percent, 0.01f, 25.0f);
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("Smallest distance from the cage to the character");
  ImGui::SetNextItemWidth(width);
  if (ImGui::SliderInt("Voxels##gen", &g.resolution, 0, 512, g.resolution == 0 ? "auto" : "%d"))
    if (g.resolution > 0) g.resolution = std::max(g.resolution, 16);
  if (ImGui::IsItemHovered())
    ImGui::SetTooltip(
        "Voxels on the character's longest side (auto: from the target count); finer keeps thin parts apart");
  if (ImGui::Button("Generate")) start_generate_cage(s);
  ImGui::EndDisabled();
  if (running) {
    char overlay[48];
    snprintf(overlay, sizeof overlay, "cage %.0f%%", 100.0 * g.task.progress());
    ImGui::ProgressBar(static_cast<float>(g.task.progress()), ImVec2(-ImGui::GetFontSize() * 5.0f, 0), overlay);
    ImGui::SameLine();
    if (ImGui::Button("Cancel##gen")) cancel_generate_cage(s);
  }
  ImGui::Unindent();
}

/// The cage's file name and counts, Load, Save and Rest pose, and Generate cage.
void draw_cage_file(AppState& s) {
  if (s.has_cage()) {
    ImGui::TextWrapped("%s", std::filesystem::path(s.document.cage_path).filename().string().c_str());
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s", s.document.cage_path.c_str());
    const Mesh& cage = *s.document.cage;
    if (cage.has_quads())
      ImGui::Text("%ld vertices, %ld faces (%ld quads)", cage.vertex_count(), cage.face_count() - cage.quad_count(),
                  cage.quad_count());
    else
      ImGui::Text("%ld vertices, %ld triangles", cage.vertex_count(), cage.face_count());
  } else {
    ImGui::TextDisabled("No cage: load one, or generate one around the character");
  }
  if (ImGui::Button("Load...")) request(s, {PendingAction::Kind::OpenDialog, FileAction::OpenCage});
  ImGui::SameLine();
  ImGui::BeginDisabled(!s.has_cage());
  if (ImGui::Button("Save...")) open_file_dialog(s, FileAction::SaveCage);
  if (ImGui::IsItemHovered(ImGuiHoveredFlags_AllowWhenDisabled))
    ImGui::SetTooltip("Saves the cage in its current pose");
  ImGui::SameLine();
  if (ImGui::Button("Rest pose")) apply(s, ResetPose{});
  ImGui::EndDisabled();
  draw_generate_cage(s);
}

/// The coordinate types (a radio button each, with its state) and the chosen type's parameters.
void draw_coordinate_choice(AppState& s) {
  ImGui::Separator();
  ImGui::TextUnformatted("Coordinates");
  std::vector<CoordKind> kinds = {CoordKind::None};
  for (const CoordType& t : coord_types()) kinds.push_back(t.kind);
  for (CoordKind k : kinds) {
    const bool ready = k == CoordKind::None || cached_binding(s, k) != nullptr;
    std::string label = coord_kind_label(k);
    if (k != CoordKind::None) label += ready ? "  (ready)" : "  (not computed)";
    if (ImGui::RadioButton(label.c_str(), s.document.coords == k)) apply(s, SetCoords{k});
    if (ImGui::IsItemHovered()) {
      if (ready && k != CoordKind::None)
        ImGui::SetTooltip("%s", binding_origin(s, k).c_str());
      else if (const CoordType* t = find_coord_type(k))
        ImGui::SetTooltip("%s", t->reference);
    }
  }
  // The parameters of the chosen type (a finer grid is more exact and slower).
  const CoordType* chosen = find_coord_type(s.document.coords);
  for (const CoordParam& p : coord_params()) {
    if (!chosen || !chosen->takes(p.id)) continue;
    const std::string label = std::string(p.label) + "##" + p.key;
    ImGui::SetNextItemWidth(ImGui::GetFontSize() * 8.0f);
    ImGui::BeginDisabled(s.ui.worker.busy() && !p.at_deform);
    if (p.choices) {
      const int value = static_cast<int>(s.ui.coord_params[p.id]);
      if (ImGui::BeginCombo(label.c_str(), coord_param_choice(p, value).c_str())) {
        for (int k = 0; !coord_param_choice(p, k).empty(); ++k)
          if (ImGui::Selectable(coord_param_choice(p, k).c_str(), k == value)) set_coord_param(s, p.id, k);
        ImGui::EndCombo();
      }
    } else if (p.integer) {
      int value = static_cast<int>(s.ui.coord_params[p.id]);
      if (ImGui::SliderInt(label.c_str(), &value, static_cast<int>(p.ui_min), static_cast<int>(p.ui_max)))
        set_coord_param(s, p.id, value);
    } else {
      float value = static_cast<float>(s.ui.coord_params[p.id]);
      if (ImGui::SliderFloat(label.c_str(), &value, static_cast<float>(p.ui_min), static_cast<float>(p.ui_max), "%.3f"))
        set_coord_param(s, p.id, value);
    }
    ImGui::EndDisabled();
    if (ImGui::IsItemHovered(ImGuiHoveredFlags_AllowWhenDisabled))
      ImGui::SetTooltip("%s (%g-%g)", p.help, p.ui_min, p.ui_max);
  }
}

/// Compute Weights, Compute Several, the running job's progress and Cancel, and the weights files.
void draw_compute(AppState& s) {
  const bool busy = s.ui.worker.busy();
  ImGui::BeginDisabled(busy || !s.has_character() || !s.has_cage());
  ImGui::BeginDisabled(s.document.coords == CoordKind::None);
  if (ImGui::Button("Compute Weights") && !start_compute_weights(s, {s.document.coords}))
    report(s, MessageLevel::Info, "those weights are already computed");
  ImGui::EndDisabled();
  if (ImGui::IsItemHovered(ImGuiHoveredFlags_AllowWhenDisabled))
    ImGui::SetTooltip(s.document.coords == CoordKind::None ? "Choose a coordinate type above first"
                                                           : "Computes the chosen coordinates in the background");
  ImGui::SameLine();
  if (ImGui::Button("Compute Several...")) ImGui::OpenPopup("compute_several");
  if (ImGui::IsItemHovered(ImGuiHoveredFlags_AllowWhenDisabled))
    ImGui::SetTooltip("Computes the checked types one after another, for comparing them");
  if (ImGui::BeginPopup("compute_several")) {
    std::vector<char>& checked = s.ui.compute_several;
    checked.resize(coord_types().size(), 0);
    std::vector<CoordKind> todo;
    for (size_t i = 0; i < coord_types().size(); ++i) {
      const CoordType& t = coord_types()[i];
      const bool ready = cached_binding(s, t.kind) != nullptr;
      bool on = checked[i] && !ready;
      ImGui::BeginDisabled(ready);
      if (ImGui::Checkbox((std::string(t.label) + (ready ? "  (ready)" : "")).c_str(), &on)) checked[i] = on;
      ImGui::EndDisabled();
      if (on) todo.push_back(t.kind);
    }
    ImGui::BeginDisabled(todo.empty());
    if (ImGui::Button("Compute")) {
      start_compute_weights(s, todo);
      ImGui::CloseCurrentPopup();
    }
    ImGui::EndDisabled();
    ImGui::EndPopup();
  }
  ImGui::EndDisabled();
  if (busy) {
    char overlay[64];
    snprintf(overlay, sizeof overlay, "%s %.0f%%", coord_kind_label(s.ui.worker.current_kind()),
             100.0 * s.ui.worker.progress());
    ImGui::ProgressBar(static_cast<float>(s.ui.worker.progress()), ImVec2(-ImGui::GetFontSize() * 5.0f, 0), overlay);
    ImGui::SameLine();
    if (ImGui::Button("Cancel")) cancel_compute_weights(s);
  }

  ImGui::BeginDisabled(!s.has_character() || !s.has_cage());
  if (ImGui::Button("Load Weights...")) open_file_dialog(s, FileAction::LoadWeights);
  ImGui::EndDisabled();
  ImGui::SameLine();
  ImGui::BeginDisabled(!s.scene.binding);
  if (ImGui::Button("Save Weights...")) open_file_dialog(s, FileAction::SaveWeights);
  ImGui::EndDisabled();
}

/// The cage check: closed, manifold, outward (with Flip), degenerate faces, character vertices outside.
void draw_cage_check(AppState& s) {
  ImGui::Separator();
  const CageReport& c = s.scene.cage_report;
  yes_no("Closed", c.closed, "yes", "no: holes");
  yes_no("Manifold", c.manifold, "yes", "no");
  yes_no("Orientation", c.consistently_oriented && c.orientation == CageOrientation::Outward, "outward",
         !c.consistently_oriented                   ? "inconsistent"
         : c.orientation == CageOrientation::Inward ? "inward"
                                                    : "unknown");
  if (c.orientation == CageOrientation::Inward) {
    ImGui::SameLine();
    if (ImGui::SmallButton("Flip")) apply(s, FlipCageOrientation{});
  }
  if (c.degenerate_faces > 0) yes_no("Faces", false, "", (std::to_string(c.degenerate_faces) + " degenerate").c_str());
  if (s.has_character()) {
    if (s.scene.vertices_outside < 0) {
      ImGui::TextDisabled("Vertices outside: checking...");
    } else {
      const std::string t =
          std::to_string(s.scene.vertices_outside) + " of " + std::to_string(s.document.character->vertex_count());
      yes_no("Outside", s.scene.vertices_outside == 0, "none", t.c_str());
    }
  }
}

}  // namespace

void draw_cage_panel(AppState& s) {
  if (!ImGui::CollapsingHeader("Cage", ImGuiTreeNodeFlags_DefaultOpen)) return;
  ImGui::PushID("cage");
  draw_cage_file(s);
  auto& r = s.view.render;
  ImGui::Checkbox("Draw", &r.draw_cage);
  ImGui::SameLine();
  ImGui::Checkbox("Handles", &r.draw_handles);
  float size = static_cast<float>(s.view.handle_size_percent);
  ImGui::SetNextItemWidth(-ImGui::CalcTextSize("Sphere size").x - ImGui::GetStyle().ItemInnerSpacing.x);
  if (ImGui::SliderFloat("Sphere size", &size, 0.05f, 5.0f, "%.2f %% diag", ImGuiSliderFlags_Logarithmic))
    s.view.handle_size_percent = std::clamp(size, 0.05f, 10.0f);

  draw_coordinate_choice(s);
  draw_compute(s);
  if (s.has_cage()) draw_cage_check(s);
  ImGui::PopID();
}

}  // namespace cagelab::app
